//! Symbolic mechanics: kinematics, Jacobians, `M`, `C`, `g`, inverse and forward
//! dynamics, energies, linearisation and the Cass form of a [`Model`], built by tracing
//! the recursive algorithms (Newton–Euler, composite rigid body, articulated body) with
//! symbolic scalars.
//!
//! One file per algorithm: `kinematics` (poses, point Jacobians, centre of mass), `rnea`,
//! `crba` (with the Christoffel symbols, the Coriolis matrix and the Cass form), `aba`,
//! `ldlt`, `energy`, `linearisation`; `tracer` holds the shared state and helpers,
//! `catalogue` the identity ([`FunctionId`]) and doc of every generated function.
//!
//! Structural zeros and ones of the joint axes and offsets fold away on construction, so
//! operation counts land near hand-optimised code and grow linearly (RNEA, ABA) or
//! quadratically (`M`) with the number of joints; the Christoffel-based quantities and
//! the unrolled LDLᵀ solve are cubic, which is why they are left out of large models by
//! default ([`CUBIC_DOF_LIMIT`](crate::description::CUBIC_DOF_LIMIT)).
//!
//! **Invariant:** no tokens, no IO, no YAML: the output is [`Derivation`], a list of
//! named symbolic quantities grouped into the functions to emit.

mod aba;
mod catalogue;
mod crba;
mod energy;
mod hydro;
mod kinematics;
mod ldlt;
mod linearisation;
mod rnea;
pub(crate) mod spatial;
mod tracer;

pub use catalogue::FunctionId;
pub use hydro::{drag_integrals, planar_base_axes, plane_normal as plane_normal_of};

use crate::description::{Model, QuantityKind};
use crate::symbolic::{Graph, Id, Quantity, SymbolicError};
use tracer::Tracer;

/// Graph size (nodes) above which a derivation stops with [`DerivationError::TooLarge`]:
/// about 1 GiB of graph and a minute of emission, four times the 100-joint chain with
/// every default quantity (BENCHMARKS.md has the curve).
pub const DEFAULT_NODE_LIMIT: usize = 4_000_000;

/// Which argument arrays a derived function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Argument {
    /// Joint positions `q`.
    Q,
    /// Joint velocities `qd`.
    Qd,
    /// Joint accelerations `qdd`.
    Qdd,
    /// Joint torques `tau`.
    Tau,
    /// The immersion `β_b` (a scalar, `0 ≤ β_b ≤ 1`) of the buoyancy.
    Immersion,
}

/// One function to generate: its outputs and the arguments it takes.
#[derive(Clone, Debug)]
pub struct DerivedFunction {
    /// Which function it is.
    pub id: FunctionId,
    /// Function name (`id.name()`).
    pub name: String,
    /// Doc comment (units, frames, dimensions, source of the formula).
    pub doc: String,
    /// Arguments, besides the symbolic parameters (which every function takes when the
    /// model has any).
    pub arguments: Vec<Argument>,
    /// Outputs, as [`FunctionId::outputs`] lists them.
    pub outputs: Vec<Quantity>,
}

impl DerivedFunction {
    /// Every output entry, in order: the roots to evaluate, count or emit.
    pub fn roots(&self) -> Vec<Id> {
        self.outputs
            .iter()
            .flat_map(|q| q.entries.iter().copied())
            .collect()
    }

    /// The quantity it belongs to.
    pub fn kind(&self) -> QuantityKind {
        self.id.quantity()
    }
}

/// Everything derived from one model, in one graph.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The graph holding every expression.
    pub graph: Graph,
    /// `q` symbols in coordinate order.
    pub q: Vec<Id>,
    /// `qd` symbols.
    pub qd: Vec<Id>,
    /// `qdd` symbols.
    pub qdd: Vec<Id>,
    /// `tau` symbols.
    pub tau: Vec<Id>,
    /// Symbolic parameters, in the model's order; empty when all are folded.
    pub params: Vec<Id>,
    /// The immersion symbol `beta_b` of models with hydrodynamics.
    pub immersion: Option<Id>,
    /// Functions to emit, in a fixed order.
    pub functions: Vec<DerivedFunction>,
}

/// Why a model could not be derived.
#[derive(Clone, Debug, PartialEq)]
pub enum DerivationError {
    /// A model built in code breaks an invariant of [`Model::check`].
    InvalidModel(String),
    /// A symbolic-layer error (names that are not identifiers).
    Symbolic(SymbolicError),
    /// The expression graph outgrew its limit: the model is too large for the
    /// quantities asked of it.
    TooLarge {
        /// What was being traced.
        what: String,
        /// Degrees of freedom of the model.
        dof: usize,
        /// Nodes in the graph when tracing stopped.
        nodes: usize,
        /// The limit.
        limit: usize,
        /// Whether `nodes` is the estimate made before tracing.
        estimated: bool,
    },
}

impl std::fmt::Display for DerivationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DerivationError::InvalidModel(m) => write!(f, "invalid model: {m}"),
            DerivationError::Symbolic(e) => write!(f, "{e}"),
            DerivationError::TooLarge {
                what,
                dof,
                nodes,
                limit,
                estimated,
            } => {
                if *estimated {
                    write!(
                        f,
                        "the model is too large to generate: {what} of its {dof} degrees of \
                         freedom would take about {nodes} expression nodes, over the limit of \
                         {limit}"
                    )?;
                } else {
                    write!(
                        f,
                        "the model is too large to generate: tracing {what} of its {dof} \
                         degrees of freedom reached {nodes} expression nodes, over the limit \
                         of {limit}"
                    )?;
                }
                write!(
                    f,
                    "; ask for fewer quantities with `generate:` (the Coriolis matrix and \
                     the Cass form grow as the cube of the degrees of freedom; poses, \
                     Jacobians, the mass matrix and the linearisation as the square)"
                )
            }
        }
    }
}

impl std::error::Error for DerivationError {}

impl From<SymbolicError> for DerivationError {
    fn from(e: SymbolicError) -> Self {
        DerivationError::Symbolic(e)
    }
}

/// An upper estimate of the graph size a derivation of `model` reaches, so that a model
/// far too large fails at once instead of after minutes. With `S = Σ` over links of the
/// number of moving joints from the base to the link (`n(n+1)/2` for a chain of `n`),
/// measured on chains of 10 to 40 spatial joints: poses, centre of mass and its
/// Jacobian, and `M` each take about `25 S` nodes, the linearisation `60 S`, the
/// Christoffel symbols (Coriolis matrix, Cass form) `17 n S`, everything else `600 n`.
pub fn estimated_nodes(model: &Model) -> usize {
    let n = model.dof();
    let mut depth = vec![0usize; model.links.len()];
    for (i, link) in model.links.iter().enumerate() {
        let own = usize::from(link.joint.dof.is_some());
        depth[i] = own
            + link
                .parent
                .map_or(0, |p| depth.get(p).copied().unwrap_or(0));
    }
    let s: usize = depth.iter().sum();
    let q = &model.quantities;
    let has = |k: QuantityKind| q.contains(&k);
    let mut nodes = 25 * s + 600 * n;
    for k in [
        QuantityKind::CentreOfMass,
        QuantityKind::CentreOfMassJacobian,
        QuantityKind::Jacobians,
        QuantityKind::MassMatrix,
        QuantityKind::Energy,
    ] {
        if has(k) {
            nodes = nodes.saturating_add(25 * s);
        }
    }
    if has(QuantityKind::Linearisation) {
        nodes = nodes.saturating_add(60 * s);
    }
    if has(QuantityKind::CoriolisMatrix) || has(QuantityKind::CassForm) {
        nodes = nodes.saturating_add(17usize.saturating_mul(n).saturating_mul(s));
    }
    nodes
}

impl Derivation {
    /// The symbolic parameters' names, in the order of the `p` argument.
    pub fn parameter_names(&self) -> Vec<String> {
        self.params
            .iter()
            .filter_map(|&id| self.graph.as_symbol(id))
            .map(|s| self.graph.symbol_info(s).name.clone())
            .collect()
    }

    /// Derives every quantity the model asks for, within [`DEFAULT_NODE_LIMIT`] nodes.
    ///
    /// # Errors
    /// [`DerivationError::InvalidModel`] for a model built in code that breaks an
    /// invariant (the loader guarantees them), [`DerivationError::TooLarge`] when the
    /// graph outgrows the limit, and a symbolic error for names that are not
    /// identifiers.
    pub fn new(model: &Model) -> Result<Derivation, DerivationError> {
        Derivation::with_node_limit(model, DEFAULT_NODE_LIMIT)
    }

    /// [`Derivation::new`] with another graph-size limit.
    ///
    /// # Errors
    /// As [`Derivation::new`].
    pub fn with_node_limit(model: &Model, limit: usize) -> Result<Derivation, DerivationError> {
        model.check().map_err(DerivationError::InvalidModel)?;
        let estimate = estimated_nodes(model);
        if estimate > limit {
            return Err(DerivationError::TooLarge {
                what: "the quantities asked".into(),
                dof: model.dof(),
                nodes: estimate,
                limit,
                estimated: true,
            });
        }
        let mut t = Tracer::new(model, limit)?;
        t.check_size("the link poses")?;
        let mut functions = Vec::new();
        for &kind in &model.quantities {
            t.derive(kind, &mut functions)?;
        }
        Ok(Derivation {
            graph: t.g,
            q: t.q,
            qd: t.qd,
            qdd: t.qdd,
            tau: t.tau,
            params: t.params,
            immersion: t.immersion,
            functions,
        })
    }

    /// The function of a given identity, if the model generates it.
    pub fn function(&self, id: &FunctionId) -> Option<&DerivedFunction> {
        self.functions.iter().find(|f| &f.id == id)
    }

    /// The forward dynamics the model has: the LDLᵀ solve when generated, else the
    /// articulated-body algorithm.
    pub fn forward_dynamics(&self) -> Option<&DerivedFunction> {
        self.function(&FunctionId::ForwardDynamics)
            .or_else(|| self.function(&FunctionId::ForwardDynamicsAba))
    }
}

#[cfg(test)]
mod tests;

/// The coordinate-dependent link-model quantities a state-space system's formulas name
/// (`description::system::link::formula_quantity`), on a graph of their own whose
/// symbols are the model's `q{i}`, `qd{i}` and `qdd{i}`: positions from the forward
/// kinematics, velocities and accelerations by differentiating them on the graph
/// (`v = Σ ∂p/∂q_j q̇_j`, `a = Σ ∂v/∂q_j q̇_j + Σ ∂v/∂q̇_j q̈_j`).
///
/// # Errors
/// [`DerivationError`] when the graph cannot be built.
pub fn link_quantities(
    model: &Model,
    quantities: &[crate::description::system::link::FormulaQuantity],
) -> Result<(Graph, Vec<Id>), DerivationError> {
    use crate::description::system::link::{FormulaQuantity, PointMotion, PointRef};
    let mut t = Tracer::new(model, DEFAULT_NODE_LIMIT).map_err(DerivationError::from)?;
    let mut roots = Vec::with_capacity(quantities.len());
    for q in quantities {
        let root = match *q {
            FormulaQuantity::Rotation(link, frame, r, c) => match frame {
                Some(f) => t.frame_world(f).0[r][c],
                None => t.poses[link].r_world[r][c],
            },
            FormulaQuantity::Point(point, motion, axis) => {
                let p = match point {
                    PointRef::Origin(l) => t.poses[l].p_world,
                    PointRef::Com(l) => t.com_world(l),
                    PointRef::Frame(f) => t.frame_origin_world(f),
                }[axis];
                let rate =
                    |t: &mut Tracer, x: Id, wrt: &[Id], by: &[Id]| -> Result<Id, DerivationError> {
                        let mut terms = Vec::with_capacity(wrt.len());
                        for (&w, &b) in wrt.iter().zip(by) {
                            let d = t.g.derivative(x, w).map_err(DerivationError::from)?;
                            terms.push(t.g.mul(d, b));
                        }
                        Ok(t.g.sum(&terms))
                    };
                let (qs, qds, qdds) = (t.q.clone(), t.qd.clone(), t.qdd.clone());
                match motion {
                    PointMotion::Position => p,
                    PointMotion::Velocity => rate(&mut t, p, &qs, &qds)?,
                    PointMotion::Acceleration => {
                        let v = rate(&mut t, p, &qs, &qds)?;
                        let a1 = rate(&mut t, v, &qs, &qds)?;
                        let a2 = rate(&mut t, v, &qds, &qdds)?;
                        t.g.add(a1, a2)
                    }
                }
            }
        };
        roots.push(root);
    }
    let graph = std::mem::replace(&mut t.g, Graph::new());
    Ok((graph, roots))
}
