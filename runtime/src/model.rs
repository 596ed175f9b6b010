//! Traits that every generated model implements, so that controllers, estimators and
//! simulators are written once for every model. `N` is the number of degrees of freedom;
//! arrays are fixed-size, in joint order; matrices are row-major (`m[row][col]`).
//!
//! The scalar is a type parameter of the model value (`cass5::Model::<f32>::default()`),
//! exposed as [`Plant::Real`], so calls need no turbofish.
//! **Invariant:** no method panics or allocates; fallible results are `Option`s.

use crate::Real;

/// A generated model: its scalar and name. Every other model trait builds on it.
pub trait Plant {
    /// The scalar the model computes in (`f32` or `f64`).
    type Real: Real;
    /// The model's name, as its description gives it.
    const NAME: &'static str;
    /// SHA-256 of the description the model was generated from (hex; empty if unknown).
    const SOURCE_SHA256: &'static str = "";
    /// SHA-256 of the patient file it was sized for (hex; empty without one).
    const PATIENT_SHA256: &'static str = "";
    /// Names of the moving joints, in coordinate order.
    fn joint_names(&self) -> &'static [&'static str];
}

/// The equation of motion `M(q) qdd + C(q, qd) qd + g(q) = tau` (`g` the torque that holds
/// the pose).
pub trait RigidBodyDynamics<const N: usize>: Plant {
    /// Joint-space inertia matrix `M(q)`, symmetric positive definite.
    fn mass_matrix(&self, q: &[Self::Real; N]) -> [[Self::Real; N]; N];
    /// Coriolis and centrifugal torques `C(q, qd) qd`.
    fn coriolis(&self, q: &[Self::Real; N], qd: &[Self::Real; N]) -> [Self::Real; N];
    /// Gravity torques `g(q)`: the torques that hold the pose.
    fn gravity(&self, q: &[Self::Real; N]) -> [Self::Real; N];
    /// `C(q, qd) qd + g(q)` in one evaluation.
    fn nonlinear_effects(&self, q: &[Self::Real; N], qd: &[Self::Real; N]) -> [Self::Real; N];
    /// `M(q)` and `C(q, qd) qd + g(q)` in one call, sharing the joint sines and cosines.
    fn mass_matrix_and_bias(
        &self,
        q: &[Self::Real; N],
        qd: &[Self::Real; N],
    ) -> ([[Self::Real; N]; N], [Self::Real; N]);
    /// Inverse dynamics `tau(q, qd, qdd)`.
    fn inverse_dynamics(
        &self,
        q: &[Self::Real; N],
        qd: &[Self::Real; N],
        qdd: &[Self::Real; N],
    ) -> [Self::Real; N];
    /// Forward dynamics `qdd(q, qd, tau)` as generated: straight-line, no check; a
    /// singular `M` or a non-finite input gives non-finite entries.
    fn forward_dynamics_unchecked(
        &self,
        q: &[Self::Real; N],
        qd: &[Self::Real; N],
        tau: &[Self::Real; N],
    ) -> [Self::Real; N];
    /// Forward dynamics `qdd(q, qd, tau)`, or `None` when an input is not finite or `M`
    /// is singular (the result is not finite).
    #[inline]
    fn forward_dynamics(
        &self,
        q: &[Self::Real; N],
        qd: &[Self::Real; N],
        tau: &[Self::Real; N],
    ) -> Option<[Self::Real; N]> {
        let inputs = q.iter().chain(qd).chain(tau);
        if !inputs.into_iter().all(|x| x.is_finite()) {
            return None;
        }
        let qdd = self.forward_dynamics_unchecked(q, qd, tau);
        qdd.iter().all(|x| x.is_finite()).then_some(qdd)
    }
}

/// Whole-body centre of mass.
pub trait CentreOfMass<const N: usize>: Plant {
    /// Total mass (kg).
    fn total_mass(&self) -> Self::Real;
    /// Centre of mass in the world (m).
    fn centre_of_mass(&self, q: &[Self::Real; N]) -> [Self::Real; 3];
    /// `d com / d q` (3×N).
    fn com_jacobian(&self, q: &[Self::Real; N]) -> [[Self::Real; N]; 3];
}

/// Mechanical energy.
pub trait Energy<const N: usize>: Plant {
    /// Kinetic energy (J).
    fn kinetic_energy(&self, q: &[Self::Real; N], qd: &[Self::Real; N]) -> Self::Real;
    /// Gravitational potential energy (J).
    fn potential_energy(&self, q: &[Self::Real; N]) -> Self::Real;
}

/// The linearisation of the unforced dynamics about the model's pose `q*` (`qd = 0`):
/// `M(q*) δqdd + (∂g/∂q)(q*) δq = δtau`, the design model of LQR balance control.
pub trait Linearisation<const N: usize>: Plant {
    /// The pose `q*` (rad or m).
    fn linearisation_pose(&self) -> [Self::Real; N];
    /// `M(q*)` (N×N).
    fn linearised_mass_matrix(&self) -> [[Self::Real; N]; N];
    /// `(∂g/∂q)(q*)` (N×N), the gravity stiffness; Cass's `G_L` is its negative.
    fn gravity_stiffness(&self) -> [[Self::Real; N]; N];
}

/// A rigid pose `[R | p]`: rotation world-from-frame and the frame origin in the world (m),
/// row-major 3×4.
pub type Pose<T> = [[T; 4]; 3];

/// Poses and geometric Jacobians of the model's named frames (links and the frames of
/// its description), by index into [`Kinematics::frame_names`].
pub trait Kinematics<const N: usize>: Plant {
    /// Names of the frames with a generated pose, in index order.
    fn frame_names(&self) -> &'static [&'static str];
    /// Names of the frames with a generated Jacobian.
    fn jacobian_frame_names(&self) -> &'static [&'static str];
    /// World pose of frame `index` of [`Kinematics::frame_names`]; `None` out of range.
    fn frame_pose(&self, index: usize, q: &[Self::Real; N]) -> Option<Pose<Self::Real>>;
    /// Geometric Jacobian (6×N: angular rows, then linear rows of the frame origin, world
    /// coordinates) of frame `index` of [`Kinematics::jacobian_frame_names`].
    fn frame_jacobian(&self, index: usize, q: &[Self::Real; N]) -> Option<[[Self::Real; N]; 6]>;
    /// Index of a frame by name, for [`Kinematics::frame_pose`].
    fn frame_index(&self, name: &str) -> Option<usize> {
        self.frame_names().iter().position(|n| *n == name)
    }
    /// Index of a frame by name, for [`Kinematics::frame_jacobian`].
    fn jacobian_index(&self, name: &str) -> Option<usize> {
        self.jacobian_frame_names().iter().position(|n| *n == name)
    }
}

/// The symbolic parameters of a model generated with some inertial values kept as
/// runtime inputs (`symbolic:` in the description; simulators vary them per run).
pub trait Parameters: Plant {
    /// Parameter names (`<link>_mass`, `<link>_com_z`, `<link>_ixy`, …), in order.
    fn parameter_names(&self) -> &'static [&'static str];
    /// The values, in [`Parameters::parameter_names`] order.
    fn parameters(&self) -> &[Self::Real];
    /// The values, to change.
    fn parameters_mut(&mut self) -> &mut [Self::Real];
}

/// LQR balance gains designed when the model was generated (`control: lqr:`), for the
/// split law of [`crate::control::balance`].
pub trait LqrDesign<const N: usize>: Plant {
    /// `K_p + ∂g/∂q` (N·m/rad), row-major.
    fn lqr_split_stiffness(&self) -> [[f64; N]; N];
    /// `K_p` (N·m/rad).
    fn lqr_kp(&self) -> [[f64; N]; N];
    /// `K_d` (N·m·s/rad).
    fn lqr_kd(&self) -> [[f64; N]; N];
    /// `(∂g/∂q)(q*)` (N·m/rad).
    fn lqr_gravity_stiffness(&self) -> [[f64; N]; N];
}

/// Which drag law a [`Hydrodynamics`] model evaluates (Kong et al. 2010; SEEDS E2, E4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DragMode {
    /// The generalised force of the distributed quadratic drag, its sign kept (the
    /// default: it never adds energy).
    #[default]
    Exact,
    /// The paper's printed recursion, to reproduce its figures (it assists motion in
    /// one direction).
    Published,
}

/// Buoyancy and drag of a planar sub-model in water (`hydrodynamics:` in the
/// description), in the sub-model's own coordinates.
pub trait Hydrodynamics<const N: usize>: Plant {
    /// Generalised force of buoyancy at immersion `beta_b` (0 dry, 1 fully immersed).
    fn buoyancy(&self, q: &[Self::Real; N], beta_b: Self::Real) -> [Self::Real; N];
    /// Generalised force of drag under `mode`.
    fn drag(&self, q: &[Self::Real; N], qd: &[Self::Real; N], mode: DragMode) -> [Self::Real; N];
    /// The largest Reynolds number of the drag lines (zero without lines).
    fn reynolds_max(&self, q: &[Self::Real; N], qd: &[Self::Real; N]) -> Self::Real;
    /// For each coordinate, the full model's coordinate it is (same value and sign), or
    /// `None` for a virtual base coordinate.
    fn full_coordinates(&self) -> &'static [Option<usize>];
    /// A planar-base sub-model's virtual base axes in the world: forward (`base_x`), up
    /// (`base_z`) and the normal `base_pitch` turns about; `None` for a fixed base.
    fn base_axes(&self) -> Option<[[f64; 3]; 3]>;
}
