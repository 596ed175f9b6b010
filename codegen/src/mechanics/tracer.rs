//! The [`Tracer`]: a model's symbols, inertias and link poses on one graph, the helpers
//! every traced algorithm shares (joint motion subspaces, motion and force transforms
//! between a link and its parent), and the memoised quantities that several functions
//! reuse (`M`, its Christoffel symbols, `g`).

use super::spatial::{self, M3, V3};
use super::DerivationError;
use crate::description::{JointKind, Model, ParameterField, SymbolicParameter};
use crate::symbolic::{Graph, Id, SymbolKind, SymbolicError};

/// Symbolic inertial data of one link (constants, or parameter symbols).
#[derive(Clone, Copy, Debug)]
pub(super) struct LinkInertia {
    pub mass: Id,
    pub com: V3,
    /// About the centre of mass, link axes.
    pub inertia: M3,
}

/// Kinematic state of one link frame traced from the base.
#[derive(Clone, Copy, Debug)]
pub(super) struct LinkPose {
    /// Rotation parent-from-link.
    pub r_parent: M3,
    /// Position of the link origin in the parent frame.
    pub p_parent: V3,
    /// Rotation world-from-link.
    pub r_world: M3,
    /// Position of the link origin in the world.
    pub p_world: V3,
}

/// A spatial vector `(angular, linear)` in link coordinates: a motion `(ω, v)` or a
/// force `(n, f)` (moment, force).
pub(super) type Spatial = (V3, V3);

/// Traces the model's algorithms on a shared graph.
pub(super) struct Tracer<'m> {
    pub model: &'m Model,
    pub g: Graph,
    pub q: Vec<Id>,
    pub qd: Vec<Id>,
    pub qdd: Vec<Id>,
    pub tau: Vec<Id>,
    pub params: Vec<Id>,
    /// `beta_b`, declared for models with hydrodynamics.
    pub immersion: Option<Id>,
    pub inertia: Vec<LinkInertia>,
    pub poses: Vec<LinkPose>,
    /// Graph size above which tracing stops with [`DerivationError::TooLarge`].
    pub node_limit: usize,
    /// `M(q)`, traced once and shared by every quantity that needs it.
    mass_matrix: Option<Vec<Vec<Id>>>,
    /// Christoffel symbols of `M`.
    christoffel: Option<Vec<Vec<Vec<Id>>>>,
    /// `g(q)`.
    gravity: Option<Vec<Id>>,
}

/// The runtime name of a symbolic parameter: `<link>_<field>` (`hat_mass`, `hat_com_z`,
/// `hat_ixy`).
pub(crate) fn parameter_name(model: &Model, p: &SymbolicParameter) -> String {
    const AXIS: [&str; 3] = ["x", "y", "z"];
    let link = &model.links[p.link].name;
    let field = match p.field {
        ParameterField::Mass => "mass".to_string(),
        ParameterField::Com(i) => format!("com_{}", AXIS[i.min(2)]),
        ParameterField::Inertia(i, j) => format!("i{}{}", AXIS[i.min(2)], AXIS[j.min(2)]),
    };
    format!("{link}_{field}")
}

impl<'m> Tracer<'m> {
    pub fn new(model: &'m Model, node_limit: usize) -> Result<Self, SymbolicError> {
        let mut g = Graph::new();
        let n = model.dof();
        let declare = |g: &mut Graph, prefix: &str, kind| -> Result<Vec<Id>, SymbolicError> {
            (0..n)
                .map(|i| g.symbol(&format!("{prefix}{i}"), kind))
                .collect()
        };
        let q = declare(&mut g, "q", SymbolKind::JointPosition)?;
        let qd = declare(&mut g, "qd", SymbolKind::JointVelocity)?;
        let qdd = declare(&mut g, "qdd", SymbolKind::JointAcceleration)?;
        let tau = declare(&mut g, "tau", SymbolKind::Torque)?;
        let mut inertia = Vec::with_capacity(model.links.len());
        for link in &model.links {
            let i = &link.inertial;
            inertia.push(LinkInertia {
                mass: g.constant(i.mass),
                com: spatial::v3_const(&mut g, i.com),
                inertia: spatial::m3_const(&mut g, i.inertia),
            });
        }
        let mut params = Vec::new();
        for p in &model.symbolic {
            let s = g.symbol(&parameter_name(model, p), SymbolKind::Parameter)?;
            params.push(s);
            let li = &mut inertia[p.link];
            match p.field {
                ParameterField::Mass => li.mass = s,
                ParameterField::Com(k) => li.com[k.min(2)] = s,
                ParameterField::Inertia(a, b) => {
                    li.inertia[a.min(2)][b.min(2)] = s;
                    li.inertia[b.min(2)][a.min(2)] = s;
                }
            }
        }
        let immersion = match model.hydro {
            Some(_) => Some(g.symbol("beta_b", SymbolKind::Input)?),
            None => None,
        };
        let mut t = Tracer {
            model,
            g,
            q,
            qd,
            qdd,
            tau,
            params,
            immersion,
            inertia,
            poses: Vec::new(),
            node_limit,
            mass_matrix: None,
            christoffel: None,
            gravity: None,
        };
        t.poses = t.trace_poses();
        Ok(t)
    }

    /// Number of degrees of freedom.
    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// [`DerivationError::TooLarge`] once the graph has outgrown its limit; the long
    /// loops call it so that a model too large to generate fails early and clearly.
    pub fn check_size(&self, what: &str) -> Result<(), DerivationError> {
        let nodes = self.g.len();
        if nodes > self.node_limit {
            return Err(DerivationError::TooLarge {
                what: what.to_string(),
                dof: self.n(),
                nodes,
                limit: self.node_limit,
                estimated: false,
            });
        }
        Ok(())
    }

    /// The joint axis of link `i` in its own frame.
    pub fn axis(&mut self, i: usize) -> V3 {
        spatial::v3_const(&mut self.g, self.model.links[i].joint.axis)
    }

    /// The coordinate and motion subspace `S` of link `i`'s joint, as a spatial motion
    /// in link coordinates: `(a, 0)` for a revolute joint about the unit axis `a`,
    /// `(0, a)` for a prismatic one; `None` for a fixed joint (Featherstone 2008,
    /// Table 4.1).
    pub fn motion_subspace(&mut self, i: usize) -> Option<(usize, Spatial)> {
        let joint = &self.model.links[i].joint;
        let (dof, kind) = (joint.dof?, joint.kind);
        let a = self.axis(i);
        let zero = spatial::v3_zero(&mut self.g);
        match kind {
            JointKind::Revolute => Some((dof, (a, zero))),
            JointKind::Prismatic => Some((dof, (zero, a))),
            JointKind::Fixed => None,
        }
    }

    /// `Sᵀ f`: the component of a spatial force along a motion subspace (the joint
    /// torque or force it transmits).
    pub fn project(&mut self, s: Spatial, f: Spatial) -> Id {
        let g = &mut self.g;
        let a = spatial::dot(g, s.0, f.0);
        let b = spatial::dot(g, s.1, f.1);
        g.add(a, b)
    }

    /// A spatial motion `(ω, v)` of the parent expressed at link `i`'s origin in its
    /// axes: `ω' = Eω`, `v' = E(v + ω × r)` with `E = R_parentᵀ`, `r = p_parent`.
    pub fn motion_to_child(&mut self, i: usize, (w, v): Spatial) -> Spatial {
        let pose = self.poses[i];
        let g = &mut self.g;
        let w_in = spatial::mul_tv(g, &pose.r_parent, w);
        let wxr = spatial::cross(g, w, pose.p_parent);
        let v_sum = spatial::add(g, v, wxr);
        (w_in, spatial::mul_tv(g, &pose.r_parent, v_sum))
    }

    /// A spatial force `(n, f)` on link `i` at its origin, in its axes, expressed at the
    /// parent's origin in the parent's axes: `f' = R f`, `n' = R n + r × f'` with
    /// `R = R_parent`, `r = p_parent` (the transpose of [`Tracer::motion_to_child`]).
    pub fn force_to_parent(&mut self, i: usize, (n, f): Spatial) -> Spatial {
        let pose = self.poses[i];
        let g = &mut self.g;
        let f_p = spatial::mul_v(g, &pose.r_parent, f);
        let n_p = spatial::mul_v(g, &pose.r_parent, n);
        let rxf = spatial::cross(g, pose.p_parent, f_p);
        (spatial::add(g, n_p, rxf), f_p)
    }

    /// First moment `h = m c` and rotational inertia `Ī = I_c − m [c]×²` of link `i`
    /// about its origin (parallel-axis theorem).
    pub fn inertia_at_origin(&mut self, i: usize) -> (V3, M3) {
        let li = self.inertia[i];
        let g = &mut self.g;
        let h = spatial::scale(g, li.mass, li.com);
        let sc = spatial::skew(g, li.com);
        let sh = spatial::skew(g, h);
        let shift = spatial::mul_m(g, &sc, &sh);
        let mut ibar = li.inertia;
        for a in 0..3 {
            for b in 0..3 {
                ibar[a][b] = g.sub(li.inertia[a][b], shift[a][b]);
            }
        }
        (h, ibar)
    }

    /// True when link `ancestor` is `link` or one of its ancestors.
    pub fn supports(&self, ancestor: usize, link: usize) -> bool {
        let mut k = Some(link);
        while let Some(i) = k {
            if i == ancestor {
                return true;
            }
            k = self.model.links[i].parent;
        }
        false
    }

    /// `M(q)`, traced on first use.
    pub fn mass_matrix(&mut self) -> Vec<Vec<Id>> {
        if self.mass_matrix.is_none() {
            self.mass_matrix = Some(self.crba());
        }
        self.mass_matrix.clone().unwrap_or_default()
    }

    /// Christoffel symbols of `M`, derived on first use.
    pub fn christoffel_symbols(&mut self) -> Result<Vec<Vec<Vec<Id>>>, DerivationError> {
        if self.christoffel.is_none() {
            let m = self.mass_matrix();
            self.christoffel = Some(self.christoffel(&m)?);
        }
        Ok(self.christoffel.clone().unwrap_or_default())
    }

    /// `g(q)`, traced on first use.
    pub fn gravity_torques(&mut self) -> Vec<Id> {
        if self.gravity.is_none() {
            self.gravity = Some(self.rnea(None, None, true));
        }
        self.gravity.clone().unwrap_or_default()
    }
}
