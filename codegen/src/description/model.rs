//! The validated, typed model every later stage works on: plain numbers in SI units, no
//! YAML types.
//!
//! Geometry is normalised to one convention whatever the file used (classic DH, modified
//! DH, or origin + axis): the frame of link `i` is
//! `parent_from_link = origin · motion(axis, q_i)`, where `origin` is a constant rigid
//! transform from the parent's frame (the world for a root link) and `motion` is a
//! rotation by `q_i` about `axis` (revolute), a translation by `q_i · axis` (prismatic) or
//! the identity (fixed). `axis` is a unit vector in the link's own frame (equivalently in
//! the joint frame: the motion leaves it unchanged). Inertial data are expressed in the
//! link frame. A classic-DH link, whose declared frame sits at the distal end, is
//! re-expressed this way by the loader: its inertial data move into the joint frame and
//! the constant distal transform moves into its children's origins; the declared frame
//! survives as a named [`Frame`].

use crate::anthropometry::MassDistribution;

/// A rigid transform `x ↦ rotation · x + translation` (target-from-source).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation (m).
    pub translation: [f64; 3],
}

impl Pose {
    /// The identity.
    pub const IDENTITY: Pose = Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0, 0.0, 0.0],
    };

    /// A pure translation.
    pub fn from_translation(t: [f64; 3]) -> Pose {
        Pose {
            translation: t,
            ..Pose::IDENTITY
        }
    }

    /// URDF convention: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`, then the translation.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        Pose {
            rotation: [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ],
            translation: xyz,
        }
    }

    /// Rotation about a coordinate axis (0 = x, 1 = y, 2 = z).
    pub fn rotation_about(axis: usize, angle: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        let rotation = match axis {
            0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        };
        Pose {
            rotation,
            translation: [0.0; 3],
        }
    }

    /// `self · other` (apply `other` first).
    pub fn compose(&self, other: &Pose) -> Pose {
        let mut rotation = [[0.0; 3]; 3];
        let mut translation = self.translation;
        for i in 0..3 {
            for j in 0..3 {
                rotation[i][j] = (0..3)
                    .map(|k| self.rotation[i][k] * other.rotation[k][j])
                    .sum();
            }
            translation[i] += (0..3)
                .map(|k| self.rotation[i][k] * other.translation[k])
                .sum::<f64>();
        }
        Pose {
            rotation,
            translation,
        }
    }

    /// Applies the transform to a point.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let mut out = self.translation;
        for (i, o) in out.iter_mut().enumerate() {
            *o += (0..3).map(|k| self.rotation[i][k] * p[k]).sum::<f64>();
        }
        out
    }

    /// Rotates a vector (no translation).
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = (0..3).map(|k| self.rotation[i][k] * v[k]).sum();
        }
        out
    }
}

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by `q` (rad) about the axis.
    Revolute,
    /// Translation by `q` (m) along the axis.
    Prismatic,
    /// No motion, no degree of freedom.
    Fixed,
}

/// The joint that attaches a link to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name, unique in the model.
    pub name: String,
    /// Kind of motion.
    pub kind: JointKind,
    /// Constant transform parent-from-joint (before the motion).
    pub origin: Pose,
    /// Unit axis of the motion, in the link frame; `[0, 0, 1]` for fixed joints.
    pub axis: [f64; 3],
    /// Index of the joint's coordinate in `q`, `None` for a fixed joint. Coordinates are
    /// numbered in the order the moving joints appear in the file.
    pub dof: Option<usize>,
}

/// One rigid link with the joint that attaches it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Link name, unique in the model.
    pub name: String,
    /// Index of the parent link in [`Model::links`], `None` for a link attached to the
    /// world (the fixed base). Always smaller than this link's own index.
    pub parent: Option<usize>,
    /// The joint to the parent.
    pub joint: Joint,
    /// Mass properties in the link frame: mass (kg, non-negative), centre of mass (m),
    /// inertia tensor about the centre of mass (kg·m², symmetric positive semi-definite,
    /// all zero for a massless link).
    pub inertial: MassDistribution,
}

/// A named frame rigidly attached to a link (for Jacobians and kinematics outputs).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name, unique among frames and links.
    pub name: String,
    /// Index of the link it is attached to.
    pub link: usize,
    /// Constant transform link-from-frame.
    pub offset: Pose,
}

/// Degrees of freedom above which the quantities whose generated size grows as the cube
/// of the degrees of freedom (the Christoffel-symbol Coriolis matrix, the Cass form and
/// the unrolled LDLᵀ forward dynamics) are left out unless the model file asks for them
/// in `generate:`; forward dynamics then comes from the articulated-body algorithm
/// alone, whose size grows linearly.
pub const CUBIC_DOF_LIMIT: usize = 16;

/// A quantity the generator can emit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum QuantityKind {
    /// Forward kinematics of every link frame (`world_from_<link>`).
    Kinematics,
    /// Centre of mass of every link and of the whole body, and the total mass.
    CentreOfMass,
    /// Whole-body centre-of-mass Jacobian (3×N).
    CentreOfMassJacobian,
    /// Geometric Jacobians (6×N, angular rows first) of the frames named in
    /// [`Model::jacobian_frames`].
    Jacobians,
    /// Joint-space inertia matrix `M(q)` (N×N).
    MassMatrix,
    /// Coriolis/centrifugal matrix `C(q, qd)` from Christoffel symbols (N×N).
    CoriolisMatrix,
    /// Coriolis/centrifugal torques `C(q, qd)·qd` (N).
    Coriolis,
    /// Gravity torques `g(q)` (N).
    Gravity,
    /// Inverse dynamics `tau(q, qd, qdd)` (N).
    InverseDynamics,
    /// Forward dynamics `qdd(q, qd, tau)` (N).
    ForwardDynamics,
    /// Kinetic and potential energy.
    Energy,
    /// `M` and `dg/dq` at the pose [`Model::linearisation_pose`].
    Linearisation,
    /// Cass's form `A qdd + B qd qd + C qd² − G = T`.
    CassForm,
    /// Generalised force of buoyancy, `β_b` a runtime argument (sub-models with
    /// hydrodynamics only).
    Buoyancy,
    /// Generalised force of quadratic drag, exact and as published (sub-models with
    /// hydrodynamics only).
    Drag,
    /// Reynolds number of every drag line (sub-models with hydrodynamics only).
    Reynolds,
}

impl QuantityKind {
    /// Every quantity, in emission order.
    pub const ALL: [QuantityKind; 13] = [
        QuantityKind::Kinematics,
        QuantityKind::CentreOfMass,
        QuantityKind::CentreOfMassJacobian,
        QuantityKind::Jacobians,
        QuantityKind::MassMatrix,
        QuantityKind::CoriolisMatrix,
        QuantityKind::Coriolis,
        QuantityKind::Gravity,
        QuantityKind::InverseDynamics,
        QuantityKind::ForwardDynamics,
        QuantityKind::Energy,
        QuantityKind::Linearisation,
        QuantityKind::CassForm,
    ];

    /// What a simulated plant is derived with: its kinematics, centre of mass and
    /// Jacobians, and the rigid-body dynamics (a balance plant adds the linearisation,
    /// a sub-model [`QuantityKind::HYDRO`]).
    pub const PLANT: [QuantityKind; 9] = [
        QuantityKind::Kinematics,
        QuantityKind::CentreOfMass,
        QuantityKind::CentreOfMassJacobian,
        QuantityKind::Jacobians,
        QuantityKind::MassMatrix,
        QuantityKind::Coriolis,
        QuantityKind::Gravity,
        QuantityKind::InverseDynamics,
        QuantityKind::ForwardDynamics,
    ];

    /// The hydrodynamic quantities, generated for the sub-models of a model's
    /// `hydrodynamics:` section (never listed in `generate:`).
    pub const HYDRO: [QuantityKind; 3] = [
        QuantityKind::Buoyancy,
        QuantityKind::Drag,
        QuantityKind::Reynolds,
    ];

    /// The name used in model files.
    pub fn name(self) -> &'static str {
        match self {
            QuantityKind::Buoyancy => "buoyancy",
            QuantityKind::Drag => "drag",
            QuantityKind::Reynolds => "reynolds",
            QuantityKind::Kinematics => "kinematics",
            QuantityKind::CentreOfMass => "com",
            QuantityKind::CentreOfMassJacobian => "com_jacobian",
            QuantityKind::Jacobians => "jacobians",
            QuantityKind::MassMatrix => "mass_matrix",
            QuantityKind::CoriolisMatrix => "coriolis_matrix",
            QuantityKind::Coriolis => "coriolis",
            QuantityKind::Gravity => "gravity",
            QuantityKind::InverseDynamics => "inverse_dynamics",
            QuantityKind::ForwardDynamics => "forward_dynamics",
            QuantityKind::Energy => "energy",
            QuantityKind::Linearisation => "linearisation",
            QuantityKind::CassForm => "cass_form",
        }
    }

    /// Whether the generated size of this quantity grows as the cube of the degrees of
    /// freedom (see [`CUBIC_DOF_LIMIT`]).
    pub fn is_cubic(self) -> bool {
        matches!(self, QuantityKind::CoriolisMatrix | QuantityKind::CassForm)
    }

    /// The quantities generated when a model file has no `generate:`: all of them, less
    /// the cubic ones above [`CUBIC_DOF_LIMIT`] degrees of freedom.
    pub fn defaults(dof: usize) -> Vec<QuantityKind> {
        QuantityKind::ALL
            .into_iter()
            .filter(|q| dof <= CUBIC_DOF_LIMIT || !q.is_cubic())
            .collect()
    }

    /// The quantity of a model-file name.
    pub fn from_name(name: &str) -> Option<QuantityKind> {
        QuantityKind::ALL.into_iter().find(|q| q.name() == name)
    }
}

/// One inertial value of one link that stays a runtime input of the generated functions
/// instead of being folded in as a constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ParameterField {
    /// `mass`.
    Mass,
    /// `com.x`, `com.y`, `com.z` (index 0, 1, 2).
    Com(usize),
    /// `inertia.ixx` … : `(row, col)` with `row <= col`.
    Inertia(usize, usize),
}

/// A symbolic parameter: `links[link]`'s `field`. Its runtime name is
/// `<link name>_<field>` (`hat_mass`, `hat_com_z`, `hat_ixy`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SymbolicParameter {
    /// Index of the link.
    pub link: usize,
    /// Which value.
    pub field: ParameterField,
}

/// A validated model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Model name (a Rust identifier: the generated module's name).
    pub name: String,
    /// Workspace-relative path of the file it came from, for headers and messages.
    pub source: String,
    /// The exact bytes it was loaded from, hashed into generated headers.
    pub source_text: String,
    /// Gravitational acceleration in the world frame (m/s²); default `[0, 0, -9.81]`.
    pub gravity: [f64; 3],
    /// Links, every parent before its children.
    pub links: Vec<Link>,
    /// Extra named frames.
    pub frames: Vec<Frame>,
    /// Quantities to generate, in [`QuantityKind::ALL`] order without repetition.
    pub quantities: Vec<QuantityKind>,
    /// Names of frames or links whose geometric Jacobians are generated.
    pub jacobian_frames: Vec<String>,
    /// Joint positions of the linearisation pose (N); default all zero.
    pub linearisation_pose: Vec<f64>,
    /// Parameters kept symbolic, in file order.
    pub symbolic: Vec<SymbolicParameter>,
    /// The patient whose anthropometry the model took, if any.
    pub patient: Option<PatientRef>,
    /// LQR weights of the model's `control: lqr:` section, if any.
    pub lqr: Option<LqrSpec>,
    /// The water and what of the model meets it (`hydrodynamics:`), if any.
    pub hydro: Option<Hydrodynamics>,
    /// For a sub-model derived by [`Model::sub_model`]: where it came from.
    pub sub_model_of: Option<SubModelOf>,
}

/// Density of water at 30 °C (kg/m³; Kong et al. 2010, eq. 1).
pub const WATER_DENSITY: f64 = 995.7;
/// Kinematic viscosity of water at 30 °C (m²/s; Kong et al. 2010, eq. 4, read as
/// kinematic: SEEDS E9).
pub const WATER_KINEMATIC_VISCOSITY: f64 = 8.009e-7;
/// Drag coefficient of a body segment (Kong et al. 2010, eq. 5).
pub const SEGMENT_DRAG_COEFFICIENT: f64 = 0.2;

/// The water a model is immersed in and what of it meets the water (`hydrodynamics:`),
/// every geometric value in link frames of the model it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Hydrodynamics {
    /// Water density ρ_w (kg/m³).
    pub water_density: f64,
    /// Kinematic viscosity ν_w (m²/s).
    pub kinematic_viscosity: f64,
    /// Body density ρ_b (kg/m³), for volumes from masses.
    pub body_density: f64,
    /// Where the volumes came from.
    pub volume: VolumeSource,
    /// Lines along which drag is integrated.
    pub lines: Vec<DragLine>,
    /// Bodies on which buoyancy acts.
    pub bodies: Vec<BuoyantBody>,
    /// Sub-models to generate (`sub_models:`), derived by [`Model::sub_model`].
    pub sub_models: Vec<SubModelSpec>,
}

/// Where buoyant volumes come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeSource {
    /// Each segment's solid (a segment without one: its mass over ρ_b).
    Solids,
    /// Every segment's mass over ρ_b (Kong's single ratio ρ_w/ρ_b).
    Density,
}

/// A straight line of a link along which quadratic cross-flow drag is integrated.
#[derive(Clone, Debug, PartialEq)]
pub struct DragLine {
    /// The link (index in [`Model::links`]).
    pub link: usize,
    /// What it is (the segment or part), for docs and diagnostics.
    pub name: String,
    /// First point, link frame (m).
    pub start: [f64; 3],
    /// Unit direction, link frame.
    pub direction: [f64; 3],
    /// Length (m).
    pub length: f64,
    /// Width presented to the flow at the start and at the end (m), linear between.
    pub width: [f64; 2],
    /// Drag coefficient C_d.
    pub coefficient: f64,
}

/// A volume of a link on which buoyancy acts.
#[derive(Clone, Debug, PartialEq)]
pub struct BuoyantBody {
    /// The link (index in [`Model::links`]).
    pub link: usize,
    /// What it is, for docs.
    pub name: String,
    /// Volume (m³).
    pub volume: f64,
    /// Centre of buoyancy (the volume's centroid), link frame (m).
    pub centre: [f64; 3],
}

/// A sub-model to derive from the model's tree (`hydrodynamics.sub_models`): the chain
/// from `base` (which becomes the fixed base, or the link a virtual planar base carries)
/// to `tip`, re-rooted at `base`.
#[derive(Clone, Debug, PartialEq)]
pub struct SubModelSpec {
    /// Module name (an identifier).
    pub name: String,
    /// The base link (index in [`Model::links`]).
    pub base: usize,
    /// The last link of the chain.
    pub tip: usize,
    /// How the base moves.
    pub base_motion: BaseMotion,
}

/// How a sub-model's base moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseMotion {
    /// Fixed where the model's zero pose puts it (a stance foot flat on the ground).
    Fixed,
    /// Three leading coordinates `base_x`, `base_z` (m) and `base_pitch` (rad) in the
    /// plane of the chain, zero at the model's zero pose, whose values and rates the
    /// caller supplies (a swing leg hanging from a moving pelvis, SEEDS E7, E18).
    Planar,
}

/// Where a sub-model came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SubModelOf {
    /// The full model's name.
    pub model: String,
    /// For each coordinate of the sub-model, the full model's coordinate it is (same
    /// value, same sign), or `None` for a virtual base coordinate.
    pub coordinates: Vec<Option<usize>>,
    /// How the base moves.
    pub base_motion: BaseMotion,
}

/// The weights and pose of an LQR design (`control: lqr:`), in coordinate order: the
/// state is `x = [q − q*; qd]`.
#[derive(Clone, Debug, PartialEq)]
pub struct LqrSpec {
    /// The joint order the file wrote the weights in (validated: every moving joint once).
    pub joints: Vec<String>,
    /// State weight `Q` (2N×2N, rows), symmetric positive semi-definite.
    pub q: Vec<Vec<f64>>,
    /// Input weight `R` (N×N, rows), symmetric positive definite.
    pub r: Vec<Vec<f64>>,
    /// The linearisation pose `q*` (N, rad or m).
    pub pose: Vec<f64>,
}

/// The patient file a model was built for, as generated headers name it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PatientRef {
    /// The patient's name.
    pub name: String,
    /// The file, as labelled when loaded.
    pub source: String,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
}

impl Model {
    /// Number of degrees of freedom (moving joints).
    pub fn dof(&self) -> usize {
        self.links.iter().filter(|l| l.joint.dof.is_some()).count()
    }

    /// The moving joints' names, in coordinate order.
    pub fn joint_names(&self) -> Vec<&str> {
        let mut joints: Vec<(usize, &str)> = self
            .links
            .iter()
            .filter_map(|l| l.joint.dof.map(|d| (d, l.joint.name.as_str())))
            .collect();
        joints.sort();
        joints.into_iter().map(|(_, n)| n).collect()
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.inertial.mass).sum()
    }

    /// The plant of a balance experiment (Cass 2008, chapter 5): every inertial value of
    /// every link with mass a runtime parameter, so that a run can scale masses,
    /// inertias and centre-of-mass distances (SEEDS E57); Jacobians of `push_points`
    /// besides the model's own; and the quantities a simulation needs.
    pub fn balance_plant(&self, push_points: &[String]) -> Model {
        let mut model = self.clone();
        let mut symbolic = Vec::new();
        for (i, link) in model.links.iter().enumerate() {
            if link.inertial.mass <= 0.0 {
                continue;
            }
            symbolic.push(SymbolicParameter {
                link: i,
                field: ParameterField::Mass,
            });
            symbolic.extend((0..3).map(|k| SymbolicParameter {
                link: i,
                field: ParameterField::Com(k),
            }));
            symbolic.extend(
                [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
                    .into_iter()
                    .map(|(a, b)| SymbolicParameter {
                        link: i,
                        field: ParameterField::Inertia(a, b),
                    }),
            );
        }
        model.symbolic = symbolic;
        for p in push_points {
            if !model.jacobian_frames.contains(p) {
                model.jacobian_frames.push(p.clone());
            }
        }
        model.quantities = QuantityKind::PLANT.to_vec();
        model.quantities.push(QuantityKind::Linearisation);
        model
    }

    /// The value the description gives a symbolic parameter (its default at run time).
    pub fn parameter_value(&self, p: &SymbolicParameter) -> f64 {
        let i = &self.links[p.link].inertial;
        match p.field {
            ParameterField::Mass => i.mass,
            ParameterField::Com(k) => i.com[k.min(2)],
            ParameterField::Inertia(a, b) => i.inertia[a.min(2)][b.min(2)],
        }
    }

    /// Every symbolic parameter's value ([`Model::parameter_value`]), in the order of the
    /// generated functions' `p` argument.
    pub fn parameter_values(&self) -> Vec<f64> {
        self.symbolic
            .iter()
            .map(|p| self.parameter_value(p))
            .collect()
    }

    /// Checks the structural invariants the later stages rely on, for models built in
    /// code rather than loaded (the loader guarantees them): parents before children,
    /// coordinates numbered `0..N` once each, unit axes, indices in range, finite numbers.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn check(&self) -> Result<(), String> {
        let n = self.dof();
        let mut seen = vec![false; n];
        for (i, l) in self.links.iter().enumerate() {
            let name = &l.name;
            if l.parent.is_some_and(|p| p >= i) {
                return Err(format!(
                    "link `{name}`: its parent must come before it in `links`"
                ));
            }
            if let Some(d) = l.joint.dof {
                if d >= n || std::mem::replace(&mut seen[d], true) {
                    return Err(format!(
                        "link `{name}`: coordinate {d} is out of 0..{n} or used twice"
                    ));
                }
                let norm: f64 = l.joint.axis.iter().map(|x| x * x).sum::<f64>().sqrt();
                if (norm - 1.0).abs() > 1e-9 {
                    return Err(format!(
                        "link `{name}`: the joint axis must be a unit vector"
                    ));
                }
            }
            let i = &l.inertial;
            let numbers = l
                .joint
                .origin
                .rotation
                .iter()
                .flatten()
                .chain(&l.joint.origin.translation)
                .chain(&l.joint.axis)
                .chain(&i.com)
                .chain(i.inertia.iter().flatten())
                .chain(std::iter::once(&i.mass));
            if numbers.into_iter().any(|x| !x.is_finite()) || i.mass < 0.0 {
                return Err(format!(
                    "link `{name}`: numbers must be finite and the mass non-negative"
                ));
            }
        }
        if self.frames.iter().any(|f| f.link >= self.links.len()) {
            return Err("a frame is attached to a link that does not exist".into());
        }
        if self.symbolic.iter().any(|p| p.link >= self.links.len()) {
            return Err("a symbolic parameter names a link that does not exist".into());
        }
        if self.linearisation_pose.len() != n || self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(format!(
                "the linearisation pose needs {n} values and gravity must be finite"
            ));
        }
        Ok(())
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}
