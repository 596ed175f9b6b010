//! The catalogue of generated functions: [`FunctionId`] names each one, with its
//! arguments, output shapes and doc text, and [`Tracer::derive`] builds the functions of
//! one [`QuantityKind`]. The generator, `exodyn eval`, the trait implementations and the
//! tests all refer to functions through [`FunctionId`], never through string literals.

use super::spatial;
use super::tracer::Tracer;
use super::{Argument, DerivationError, DerivedFunction};
use crate::description::{Model, QuantityKind, CUBIC_DOF_LIMIT};
use crate::symbolic::{Id, Quantity, Shape};

/// The identity of one generated function.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FunctionId {
    /// `world_from_<frame>`: the world pose `[R | p]` (3×4) of a link or named frame.
    Pose(String),
    /// `total_mass`.
    TotalMass,
    /// `centre_of_mass`: the whole-body centre of mass (3).
    CentreOfMass,
    /// `link_centres_of_mass`: every link's centre of mass (links × 3).
    LinkCentresOfMass,
    /// `com_jacobian` (3×N).
    ComJacobian,
    /// `jacobian_<frame>`: the geometric Jacobian (6×N) of a link or named frame.
    Jacobian(String),
    /// `mass_matrix`: `M(q)` (N×N).
    MassMatrix,
    /// `coriolis_matrix`: `C(q, qd)` (N×N) from Christoffel symbols.
    CoriolisMatrix,
    /// `coriolis`: `C(q, qd) qd` (N).
    Coriolis,
    /// `nonlinear_effects`: `C(q, qd) qd + g(q)` (N).
    NonlinearEffects,
    /// `gravity`: `g(q)` (N).
    Gravity,
    /// `inverse_dynamics`: `tau(q, qd, qdd)` (N).
    InverseDynamics,
    /// `forward_dynamics`: `qdd(q, qd, tau)` (N) by an unrolled LDLᵀ solve; only up to
    /// [`CUBIC_DOF_LIMIT`] degrees of freedom.
    ForwardDynamics,
    /// `forward_dynamics_aba`: `qdd(q, qd, tau)` (N) by the articulated-body algorithm.
    ForwardDynamicsAba,
    /// `mass_matrix_and_bias`: `M(q)` (N×N) and `C(q, qd) qd + g(q)` (N) in one call.
    MassMatrixAndBias,
    /// `kinetic_energy` (scalar).
    KineticEnergy,
    /// `potential_energy` (scalar).
    PotentialEnergy,
    /// `linearisation`: `M(q*)` and `∂g/∂q(q*)` (N×N each) at the model's pose.
    Linearisation,
    /// `cass_form`: Cass's `A`, `B`, `C`, `G`.
    CassForm,
    /// `buoyancy`: the generalised force of buoyancy at immersion `beta_b` (N).
    Buoyancy,
    /// `drag`: the generalised force of the distributed quadratic drag (N).
    Drag,
    /// `drag_published`: Kong et al.'s printed drag recursion (N).
    DragPublished,
    /// `reynolds`: the Reynolds number of every drag line.
    Reynolds,
}

impl FunctionId {
    /// The functions of the rigid-body dynamics, in emission order, that the runtime's
    /// `RigidBodyDynamics` trait is implemented with.
    pub const DYNAMICS: [FunctionId; 6] = [
        FunctionId::MassMatrix,
        FunctionId::Coriolis,
        FunctionId::Gravity,
        FunctionId::NonlinearEffects,
        FunctionId::InverseDynamics,
        FunctionId::ForwardDynamics,
    ];

    /// The generated function's name.
    pub fn name(&self) -> String {
        match self {
            FunctionId::Pose(frame) => format!("world_from_{frame}"),
            FunctionId::Jacobian(frame) => format!("jacobian_{frame}"),
            other => other.fixed_name().unwrap_or_default().to_string(),
        }
    }

    /// The name of a function that does not depend on a frame.
    fn fixed_name(&self) -> Option<&'static str> {
        Some(match self {
            FunctionId::Pose(_) | FunctionId::Jacobian(_) => return None,
            FunctionId::TotalMass => "total_mass",
            FunctionId::CentreOfMass => "centre_of_mass",
            FunctionId::LinkCentresOfMass => "link_centres_of_mass",
            FunctionId::ComJacobian => "com_jacobian",
            FunctionId::MassMatrix => "mass_matrix",
            FunctionId::CoriolisMatrix => "coriolis_matrix",
            FunctionId::Coriolis => "coriolis",
            FunctionId::NonlinearEffects => "nonlinear_effects",
            FunctionId::Gravity => "gravity",
            FunctionId::InverseDynamics => "inverse_dynamics",
            FunctionId::ForwardDynamics => "forward_dynamics",
            FunctionId::ForwardDynamicsAba => "forward_dynamics_aba",
            FunctionId::MassMatrixAndBias => "mass_matrix_and_bias",
            FunctionId::KineticEnergy => "kinetic_energy",
            FunctionId::PotentialEnergy => "potential_energy",
            FunctionId::Linearisation => "linearisation",
            FunctionId::CassForm => "cass_form",
            FunctionId::Buoyancy => "buoyancy",
            FunctionId::Drag => "drag",
            FunctionId::DragPublished => "drag_published",
            FunctionId::Reynolds => "reynolds",
        })
    }

    /// The quantity of the model file (`generate:`) that emits this function.
    pub fn quantity(&self) -> QuantityKind {
        match self {
            FunctionId::Pose(_) => QuantityKind::Kinematics,
            FunctionId::TotalMass | FunctionId::CentreOfMass | FunctionId::LinkCentresOfMass => {
                QuantityKind::CentreOfMass
            }
            FunctionId::ComJacobian => QuantityKind::CentreOfMassJacobian,
            FunctionId::Jacobian(_) => QuantityKind::Jacobians,
            FunctionId::MassMatrix => QuantityKind::MassMatrix,
            FunctionId::CoriolisMatrix => QuantityKind::CoriolisMatrix,
            FunctionId::Coriolis | FunctionId::NonlinearEffects => QuantityKind::Coriolis,
            FunctionId::Gravity => QuantityKind::Gravity,
            FunctionId::InverseDynamics => QuantityKind::InverseDynamics,
            FunctionId::ForwardDynamics
            | FunctionId::ForwardDynamicsAba
            | FunctionId::MassMatrixAndBias => QuantityKind::ForwardDynamics,
            FunctionId::KineticEnergy | FunctionId::PotentialEnergy => QuantityKind::Energy,
            FunctionId::Linearisation => QuantityKind::Linearisation,
            FunctionId::CassForm => QuantityKind::CassForm,
            FunctionId::Buoyancy => QuantityKind::Buoyancy,
            FunctionId::Drag | FunctionId::DragPublished => QuantityKind::Drag,
            FunctionId::Reynolds => QuantityKind::Reynolds,
        }
    }

    /// The state arguments, in order (the symbolic parameters `p` follow when the model
    /// has any).
    pub fn arguments(&self) -> &'static [Argument] {
        use Argument::{Immersion, Qd, Qdd, Tau, Q};
        match self {
            FunctionId::Buoyancy => &[Q, Immersion],
            FunctionId::Drag | FunctionId::DragPublished | FunctionId::Reynolds => &[Q, Qd],
            FunctionId::TotalMass | FunctionId::Linearisation => &[],
            FunctionId::Pose(_)
            | FunctionId::CentreOfMass
            | FunctionId::LinkCentresOfMass
            | FunctionId::ComJacobian
            | FunctionId::Jacobian(_)
            | FunctionId::MassMatrix
            | FunctionId::Gravity
            | FunctionId::PotentialEnergy
            | FunctionId::CassForm => &[Q],
            FunctionId::CoriolisMatrix
            | FunctionId::Coriolis
            | FunctionId::NonlinearEffects
            | FunctionId::MassMatrixAndBias
            | FunctionId::KineticEnergy => &[Q, Qd],
            FunctionId::InverseDynamics => &[Q, Qd, Qdd],
            FunctionId::ForwardDynamics | FunctionId::ForwardDynamicsAba => &[Q, Qd, Tau],
        }
    }

    /// The outputs' names and shapes for a model with `n` degrees of freedom and `links`
    /// links.
    pub fn outputs(&self, n: usize, links: usize) -> Vec<(String, Shape)> {
        self.outputs_with(n, links, 0)
    }

    /// [`FunctionId::outputs`] for a model with `lines` drag lines.
    pub fn outputs_with(&self, n: usize, links: usize, lines: usize) -> Vec<(String, Shape)> {
        let pairs = n * n.saturating_sub(1) / 2;
        let one = |name: &str, shape| vec![(name.to_string(), shape)];
        match self {
            FunctionId::Pose(_) => one(&self.name(), Shape::Matrix(3, 4)),
            FunctionId::Jacobian(_) => one(&self.name(), Shape::Matrix(6, n)),
            FunctionId::TotalMass => one("total_mass", Shape::Scalar),
            FunctionId::CentreOfMass => one("com", Shape::Vector(3)),
            FunctionId::LinkCentresOfMass => one("link_coms", Shape::Matrix(links, 3)),
            FunctionId::ComJacobian => one("com_jacobian", Shape::Matrix(3, n)),
            FunctionId::MassMatrix => one("mass_matrix", Shape::Matrix(n, n)),
            FunctionId::CoriolisMatrix => one("coriolis_matrix", Shape::Matrix(n, n)),
            FunctionId::Coriolis => one("coriolis", Shape::Vector(n)),
            FunctionId::NonlinearEffects => one("nonlinear_effects", Shape::Vector(n)),
            FunctionId::Gravity => one("gravity", Shape::Vector(n)),
            FunctionId::InverseDynamics => one("tau", Shape::Vector(n)),
            FunctionId::ForwardDynamics | FunctionId::ForwardDynamicsAba => {
                one("qdd", Shape::Vector(n))
            }
            FunctionId::MassMatrixAndBias => vec![
                ("mass_matrix".into(), Shape::Matrix(n, n)),
                ("bias".into(), Shape::Vector(n)),
            ],
            FunctionId::KineticEnergy => one("kinetic_energy", Shape::Scalar),
            FunctionId::PotentialEnergy => one("potential_energy", Shape::Scalar),
            FunctionId::Linearisation => vec![
                ("mass_matrix".into(), Shape::Matrix(n, n)),
                ("gravity_jacobian".into(), Shape::Matrix(n, n)),
            ],
            FunctionId::Buoyancy => one("buoyancy", Shape::Vector(n)),
            FunctionId::Drag | FunctionId::DragPublished => one("drag", Shape::Vector(n)),
            FunctionId::Reynolds => one("reynolds", Shape::Vector(lines)),
            FunctionId::CassForm => {
                let mut out = vec![("cass_a".to_string(), Shape::Matrix(n, n))];
                if pairs > 0 {
                    out.push(("cass_b".into(), Shape::Matrix(n, pairs)));
                }
                out.push(("cass_c".into(), Shape::Matrix(n, n)));
                out.push(("cass_g".into(), Shape::Vector(n)));
                out
            }
        }
    }

    /// The function's doc comment for `model`: what it computes, units, dimensions and
    /// the source of the algorithm.
    pub fn doc(&self, model: &Model) -> String {
        let n = model.dof();
        match self {
            FunctionId::Pose(frame) => match model.frames.iter().find(|f| &f.name == frame) {
                Some(f) => format!(
                    "Pose of frame `{frame}` (on link `{}`) in the world, `[R | p]` (3×4).",
                    model.links[f.link].name
                ),
                None => format!(
                    "Pose of link `{frame}` in the world, `[R | p]` (3×4: rotation world-from-link, origin in m)."
                ),
            },
            FunctionId::TotalMass => "Total mass of the model (kg).".into(),
            FunctionId::CentreOfMass => "Whole-body centre of mass in the world (m).".into(),
            FunctionId::LinkCentresOfMass => "Centre of mass of every link in the world, one row per link in model order (m).".into(),
            FunctionId::ComJacobian => format!("Jacobian of the whole-body centre of mass, d com / d q (3×{n}, m/rad or m/m)."),
            FunctionId::Jacobian(frame) => format!(
                "Geometric Jacobian of frame `{frame}` (6×{n}): rows 0–2 angular velocity, rows 3–5 linear velocity of the frame origin, both in world coordinates."
            ),
            FunctionId::MassMatrix => format!("Joint-space inertia matrix M(q) ({n}×{n}, symmetric positive definite), by the composite-rigid-body algorithm (Featherstone 2008, Table 6.2)."),
            FunctionId::CoriolisMatrix => format!("Coriolis/centrifugal matrix C(q, qd) ({n}×{n}) from Christoffel symbols of M, so that dM/dt − 2C is skew-symmetric and C(q, qd)·qd equals `coriolis`."),
            FunctionId::Coriolis => format!("Coriolis and centrifugal torques C(q, qd)·qd ({n}), by recursive Newton–Euler with zero acceleration and no gravity (N·m or N)."),
            FunctionId::NonlinearEffects => format!("Bias torques C(q, qd)·qd + g(q) ({n}), by recursive Newton–Euler with zero acceleration."),
            FunctionId::Gravity => format!("Gravity torques g(q) = dV/dq ({n}): the joint torques that hold the pose against gravity (N·m or N)."),
            FunctionId::InverseDynamics => format!("Inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q) ({n}), by recursive Newton–Euler (Featherstone 2008, Table 5.1)."),
            FunctionId::ForwardDynamics => format!("Forward dynamics qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q)) ({n}), with an unrolled LDLᵀ factorisation of M; no pivoting, no branches."),
            FunctionId::ForwardDynamicsAba => {
                let note = if n > CUBIC_DOF_LIMIT {
                    format!("the only forward dynamics of models above {CUBIC_DOF_LIMIT} degrees of freedom, where the unrolled LDLᵀ solve would be cubic in size")
                } else {
                    "cheaper than `forward_dynamics` from about 15 joints on, same results to rounding".to_string()
                };
                format!("Forward dynamics qdd(q, qd, tau) ({n}) by the articulated-body algorithm (Featherstone 2008, Table 7.1): O(n) operations; {note}.")
            }
            FunctionId::MassMatrixAndBias => format!("M(q) ({n}×{n}) and C(q, qd) qd + g(q) ({n}) in one call, sharing the joint sines and cosines."),
            FunctionId::KineticEnergy => "Kinetic energy Σ ½ m v_c² + ½ ωᵀ I_c ω (J).".into(),
            FunctionId::PotentialEnergy => "Gravitational potential energy −Σ m gᵀ c, zero at the world origin (J).".into(),
            FunctionId::Linearisation => {
                let pose: Vec<String> = model.linearisation_pose.iter().map(|v| format!("{v}")).collect();
                format!(
                    "Linearisation of the unforced dynamics about q* = [{}], qd = 0: M(q*) and dg/dq(q*) ({n}×{n} each), so that M δqdd + (dg/dq) δq = δtau.",
                    pose.join(", ")
                )
            }
            FunctionId::Buoyancy => {
                let h = model.hydro.as_ref();
                let ratio = h.map_or(0.0, |h| h.water_density / h.body_density);
                format!(
                    "Generalised force of buoyancy ({n}) at immersion `beta_b` (0: dry, 1: fully immersed): the buoyant forces ρ_w V g↑ (ρ_w = {} kg/m³) at the centres of buoyancy of the immersed segments, mapped by their Jacobians; for uniform density β_b (ρ_w/ρ_b) g(q) = β_b·{ratio:.5}·g(q), the part of the holding torque the water takes (Kong et al. 2010, eqs. 1–3; SEEDS E8) (N·m or N).",
                    h.map_or(0.0, |h| h.water_density)
                )
            }
            FunctionId::Drag => format!("Generalised force of quadratic cross-flow drag ({n}) distributed along each drag line: Q = ∫ −½ ρ_w C_d w(s) |u| u n · ∂p(s)/∂q ds with the sign of the normal velocity u kept on both sides of its zero crossing (Kong et al. 2010, eq. 5; SEEDS E2, E4). Never adds energy: qd · drag ≤ 0 (N·m or N)."),
            FunctionId::DragPublished => format!("Drag ({n}) as Kong et al. (2010) print it (eqs. 10–11): per joint from the tip, −ρ_w C_d r P(v sin φ, ω, l) minus the next joint's term, P the squared integrand's moment. Kept to reproduce the paper's figures: it resists motion in one direction and assists it in the other (SEEDS E2, E4); use `drag` otherwise (N·m or N)."),
            FunctionId::Reynolds => {
                let lines = model.hydro.as_ref().map_or(0, |h| h.lines.len());
                format!("Reynolds number of each of the {lines} drag lines, in the order of `DRAG_LINES`: the line's largest normal speed times its mean width over the kinematic viscosity (Kong et al. 2010, eq. 4; a diagnostic: the quadratic law is used throughout, SEEDS E21).")
            }
            FunctionId::CassForm => format!(
                "The seed's form `A(q) qdd + B(q) [qd qd] + C(q) [qd²] − G(q) = T` (Cass 2008, §4.3): A = M; B ({n}×{}) multiplies the products qd_j qd_k for j < k in lexicographic order; C ({n}×{n}) multiplies qd_j²; G = −g is the generalised gravity force. `B [qd qd] + C [qd²] = C(q, qd) qd`.",
                n * n.saturating_sub(1) / 2
            ),
        }
    }
}

impl std::fmt::Display for FunctionId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

impl Tracer<'_> {
    /// A derived function of `id` with these outputs.
    fn function(&self, id: FunctionId, outputs: Vec<Quantity>) -> DerivedFunction {
        DerivedFunction {
            name: id.name(),
            doc: id.doc(self.model),
            arguments: id.arguments().to_vec(),
            id,
            outputs,
        }
    }

    /// Traces the functions of quantity `kind` and appends them to `out`.
    pub fn derive(
        &mut self,
        kind: QuantityKind,
        out: &mut Vec<DerivedFunction>,
    ) -> Result<(), DerivationError> {
        let n = self.n();
        let model = self.model;
        let matrix = |id: &FunctionId, rows: &[Vec<Id>]| Quantity::matrix(&id.name(), rows);
        match kind {
            QuantityKind::Kinematics => {
                for (i, link) in model.links.iter().enumerate() {
                    let pose = self.poses[i];
                    let rows = pose_rows(&pose.r_world, &pose.p_world);
                    let id = FunctionId::Pose(link.name.clone());
                    out.push(self.function(id.clone(), vec![matrix(&id, &rows)?]));
                    self.check_size("the link poses")?;
                }
                for (k, frame) in model.frames.iter().enumerate() {
                    let (r, p) = self.frame_world(k);
                    let id = FunctionId::Pose(frame.name.clone());
                    out.push(self.function(id.clone(), vec![matrix(&id, &pose_rows(&r, &p))?]));
                }
            }
            QuantityKind::CentreOfMass => {
                let total = self.total_mass();
                let (com, _) = self.com_and_jacobian();
                out.push(self.function(
                    FunctionId::TotalMass,
                    vec![Quantity::scalar("total_mass", total)],
                ));
                out.push(self.function(
                    FunctionId::CentreOfMass,
                    vec![Quantity::vector("com", com.to_vec())],
                ));
                let coms: Vec<Vec<Id>> = (0..model.links.len())
                    .map(|i| self.com_world(i).to_vec())
                    .collect();
                out.push(self.function(
                    FunctionId::LinkCentresOfMass,
                    vec![Quantity::matrix("link_coms", &coms)?],
                ));
            }
            QuantityKind::CentreOfMassJacobian => {
                let (_, jac) = self.com_and_jacobian();
                let rows: Vec<Vec<Id>> =
                    (0..3).map(|r| jac.iter().map(|c| c[r]).collect()).collect();
                let id = FunctionId::ComJacobian;
                out.push(self.function(id.clone(), vec![matrix(&id, &rows)?]));
            }
            QuantityKind::Jacobians => {
                for frame_name in &model.jacobian_frames {
                    let (link, p) = if let Some(i) = model.link_index(frame_name) {
                        (i, self.poses[i].p_world)
                    } else if let Some(k) = model.frames.iter().position(|f| &f.name == frame_name)
                    {
                        (model.frames[k].link, self.frame_origin_world(k))
                    } else {
                        continue;
                    };
                    let (lin, ang) = self.point_jacobian(link, p);
                    let mut rows: Vec<Vec<Id>> =
                        (0..3).map(|r| ang.iter().map(|c| c[r]).collect()).collect();
                    rows.extend((0..3).map(|r| lin.iter().map(|c| c[r]).collect::<Vec<Id>>()));
                    let id = FunctionId::Jacobian(frame_name.clone());
                    out.push(self.function(id.clone(), vec![matrix(&id, &rows)?]));
                    self.check_size("the frame Jacobians")?;
                }
            }
            QuantityKind::MassMatrix => {
                let m = self.mass_matrix();
                self.check_size("the mass matrix")?;
                let id = FunctionId::MassMatrix;
                out.push(self.function(id.clone(), vec![matrix(&id, &m)?]));
            }
            QuantityKind::CoriolisMatrix => {
                let c = self.coriolis_matrix()?;
                let id = FunctionId::CoriolisMatrix;
                out.push(self.function(id.clone(), vec![matrix(&id, &c)?]));
            }
            QuantityKind::Coriolis => {
                let qd = self.qd.clone();
                let c = self.rnea(Some(&qd), None, false);
                out.push(
                    self.function(FunctionId::Coriolis, vec![Quantity::vector("coriolis", c)]),
                );
                let b = self.rnea(Some(&qd), None, true);
                out.push(self.function(
                    FunctionId::NonlinearEffects,
                    vec![Quantity::vector("nonlinear_effects", b)],
                ));
            }
            QuantityKind::Gravity => {
                let gq = self.gravity_torques();
                out.push(self.function(FunctionId::Gravity, vec![Quantity::vector("gravity", gq)]));
            }
            QuantityKind::InverseDynamics => {
                let (qd, qdd) = (self.qd.clone(), self.qdd.clone());
                let tau = self.rnea(Some(&qd), Some(&qdd), true);
                out.push(self.function(
                    FunctionId::InverseDynamics,
                    vec![Quantity::vector("tau", tau)],
                ));
            }
            QuantityKind::ForwardDynamics => {
                let qd = self.qd.clone();
                let m = self.mass_matrix();
                let bias = self.rnea(Some(&qd), None, true);
                if n <= CUBIC_DOF_LIMIT {
                    let rhs: Vec<Id> = (0..n).map(|i| self.g.sub(self.tau[i], bias[i])).collect();
                    let qdd = self.solve_spd(&m, &rhs);
                    out.push(self.function(
                        FunctionId::ForwardDynamics,
                        vec![Quantity::vector("qdd", qdd)],
                    ));
                }
                let aba = self.aba();
                self.check_size("the articulated-body algorithm")?;
                out.push(self.function(
                    FunctionId::ForwardDynamicsAba,
                    vec![Quantity::vector("qdd", aba)],
                ));
                out.push(self.function(
                    FunctionId::MassMatrixAndBias,
                    vec![
                        Quantity::matrix("mass_matrix", &m)?,
                        Quantity::vector("bias", bias),
                    ],
                ));
            }
            QuantityKind::Energy => {
                let ke = self.kinetic_energy();
                self.check_size("the kinetic energy")?;
                let pe = self.potential_energy();
                out.push(self.function(
                    FunctionId::KineticEnergy,
                    vec![Quantity::scalar("kinetic_energy", ke)],
                ));
                out.push(self.function(
                    FunctionId::PotentialEnergy,
                    vec![Quantity::scalar("potential_energy", pe)],
                ));
            }
            QuantityKind::Linearisation => {
                let (m0, dg0) = self.linearisation()?;
                out.push(self.function(
                    FunctionId::Linearisation,
                    vec![
                        Quantity::matrix("mass_matrix", &m0)?,
                        Quantity::matrix("gravity_jacobian", &dg0)?,
                    ],
                ));
            }
            QuantityKind::CassForm => {
                let outputs = self.cass_form()?;
                out.push(self.function(FunctionId::CassForm, outputs));
            }
            QuantityKind::Buoyancy => {
                let Some(beta) = self.immersion else {
                    return Err(DerivationError::InvalidModel(
                        "buoyancy needs a model with hydrodynamics".into(),
                    ));
                };
                let b = self.buoyancy(beta);
                out.push(
                    self.function(FunctionId::Buoyancy, vec![Quantity::vector("buoyancy", b)]),
                );
            }
            QuantityKind::Drag => {
                let exact = self.drag();
                out.push(self.function(FunctionId::Drag, vec![Quantity::vector("drag", exact)]));
                let published = self.drag_published();
                out.push(self.function(
                    FunctionId::DragPublished,
                    vec![Quantity::vector("drag", published)],
                ));
            }
            QuantityKind::Reynolds => {
                let re = self.reynolds();
                out.push(
                    self.function(FunctionId::Reynolds, vec![Quantity::vector("reynolds", re)]),
                );
            }
        }
        self.check_size(kind.name())
    }
}

/// The rows of `[R | p]`.
fn pose_rows(r: &spatial::M3, p: &spatial::V3) -> Vec<Vec<Id>> {
    (0..3)
        .map(|k| vec![r[k][0], r[k][1], r[k][2], p[k]])
        .collect()
}
