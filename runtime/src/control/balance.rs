//! Balance-training control after Cass (2008), §4.3 (SEEDS S50–S52, errata E55, E59,
//! E60, E65, E68).
//!
//! The exoskeleton torque is the split LQR law with authorities:
//!
//! `T_a = L α K_r e + β g(θ)`, `K_r = [(K_p + ∂g/∂q)  K_d]`, `e = [r − θ; ṙ − θ̇]`,
//!
//! in this project's convention (`g` the holding torque; Cass writes `− β G_o(θ)` with
//! `G_o = −g` and `K_p − G_L` with `G_L = −∂g/∂q`). `α` and `β` are diagonal (per joint),
//! `L ∈ [0, 1]` the learning parameter, applied to the feedback (E55's reading, the
//! default) or to the total torque. The feedback and the gravity compensation are
//! reported apart (Cass's Tables 5.1 and 5.2), before saturation; the applied torque
//! after it.
//!
//! **Invariant:** one [`BalanceController::step`] per control period; it allocates
//! nothing, panics on no input, and answers a non-finite input or result with the
//! configured [`FaultResponse`] and a [`Fault`].

use crate::linalg::{from_f64_rows, Matrix, Scalar, Vector};
use crate::{Real, RigidBodyDynamics};

/// The gains of the split law: `K_p + ∂g/∂q` and `K_d` (N×N each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalanceGains<T: Scalar, const N: usize> {
    /// `K_p + ∂g/∂q` (Cass's `K_p − G_L`), N·m/rad.
    pub stiffness: Matrix<T, N, N>,
    /// `K_d`, N·m·s/rad.
    pub damping: Matrix<T, N, N>,
}

impl<T: Scalar, const N: usize> BalanceGains<T, N> {
    /// The gains from a generated model's `lqr` constants (`SPLIT_STIFFNESS`, `KD`).
    pub fn from_lqr(split_stiffness: &[[f64; N]; N], kd: &[[f64; N]; N]) -> Self {
        BalanceGains {
            stiffness: from_f64_rows(split_stiffness),
            damping: from_f64_rows(kd),
        }
    }
}

/// What the learning parameter `L` scales (E55).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LearningScope {
    /// `L α K_r e` (the default reading of Cass's "scales the optimal control signals").
    #[default]
    Feedback,
    /// `L (α K_r e + β g)`: the whole exoskeleton torque.
    Total,
}

/// How much of the balance the exoskeleton supplies: `α`, `β` (per joint) and `L`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Authority<T: Scalar, const N: usize> {
    /// Authority of the feedback, per joint (1: full).
    pub alpha: Vector<T, N>,
    /// Authority of the gravity compensation, per joint (1: full).
    pub beta: Vector<T, N>,
    /// The learning parameter `L` in `[0, 1]`.
    pub learning: T,
    /// What `L` scales.
    pub scope: LearningScope,
}

impl<T: Scalar, const N: usize> Authority<T, N> {
    /// Full authority: `α = β = I`, `L = 1`.
    pub fn full() -> Self {
        Authority {
            alpha: Vector::repeat(<T as Real>::one()),
            beta: Vector::repeat(<T as Real>::one()),
            learning: <T as Real>::one(),
            scope: LearningScope::Feedback,
        }
    }

    /// Feedback authority `a` on every joint, full gravity compensation (Cass §5.4 with
    /// E56's reading: `α = a I`, `β = I`, `L = 1`).
    pub fn feedback(a: T) -> Self {
        Authority {
            alpha: Vector::repeat(a),
            ..Authority::full()
        }
    }
}

/// Which torque the actuator limit clips (E60).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SaturationScope {
    /// The total exoskeleton torque (the default).
    #[default]
    Total,
    /// The feedback alone; the gravity compensation is added after.
    Feedback,
}

/// Per-joint torque limits and what they clip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation<T: Scalar, const N: usize> {
    /// What is clipped.
    pub scope: SaturationScope,
    /// Limit of each joint's torque (N·m, positive), as the controller's joints see it:
    /// for a model whose joints merge both legs, twice one actuator's limit (per leg)
    /// or one actuator's (per merged joint, E60).
    pub limits: Vector<T, N>,
}

impl<T: Scalar, const N: usize> Saturation<T, N> {
    /// Each actuator limited to `tau_max`, `legs[i]` actuators driving joint `i` (2 for a
    /// joint that merges both legs): the joint's limit is `legs[i] · tau_max` (E60, "per
    /// leg").
    pub fn per_leg(scope: SaturationScope, tau_max: T, legs: &[u8; N]) -> Self {
        Saturation {
            scope,
            limits: Vector::from_fn(|i, _| tau_max * T::lit(f64::from(legs[i]))),
        }
    }

    /// Every joint limited to `tau_max` (E60, "per merged joint").
    pub fn per_joint(scope: SaturationScope, tau_max: T) -> Self {
        Saturation {
            scope,
            limits: Vector::repeat(tau_max),
        }
    }
}

/// The torque commanded when the input or the result is not finite.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FaultResponse {
    /// No torque at all.
    #[default]
    ZeroTorque,
    /// The gravity compensation `β g(θ)` alone (zero when `θ` itself is not finite).
    GravityOnly,
}

/// Why a step did not command the control law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// A joint angle, rate or reference was not finite.
    NonFiniteInput,
    /// The law's result was not finite (gains or model out of range).
    NonFiniteOutput,
}

/// The measurements and reference of one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalanceInput<T: Scalar, const N: usize> {
    /// Joint angles `θ` (rad).
    pub q: Vector<T, N>,
    /// Joint rates `θ̇` (rad/s).
    pub qd: Vector<T, N>,
    /// Reference `r` (rad): zero for upright balance, a slow pattern for slot training.
    pub r: Vector<T, N>,
    /// Reference rate `ṙ` (rad/s).
    pub rd: Vector<T, N>,
}

impl<T: Scalar, const N: usize> BalanceInput<T, N> {
    /// Holding the upright pose `r = 0`.
    pub fn upright(q: Vector<T, N>, qd: Vector<T, N>) -> Self {
        BalanceInput {
            q,
            qd,
            r: Vector::zeros(),
            rd: Vector::zeros(),
        }
    }
}

/// What one control period commanded, component by component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalanceOutput<T: Scalar, const N: usize> {
    /// The feedback torque `L α K_r e` (zero while suspended), before saturation (N·m).
    pub feedback: Vector<T, N>,
    /// The gravity-compensation torque `β g(θ)` (times `L` with [`LearningScope::Total`]),
    /// before saturation (N·m).
    pub gravity: Vector<T, N>,
    /// The torque to apply, after saturation (N·m).
    pub total: Vector<T, N>,
    /// Bit `i` set when joint `i` was clipped.
    pub saturated: u32,
    /// Whether the feedback was suspended (a push window or a CNS reaction delay).
    pub suspended: bool,
    /// Set when the law was not applied.
    pub fault: Option<Fault>,
}

/// The balance-training controller of a model `P` with `N` degrees of freedom: the
/// nominal model supplies `g(θ)`.
#[derive(Clone, Debug)]
pub struct BalanceController<P: RigidBodyDynamics<N>, const N: usize>
where
    P::Real: Scalar,
{
    model: P,
    gains: BalanceGains<P::Real, N>,
    authority: Authority<P::Real, N>,
    saturation: Option<Saturation<P::Real, N>>,
    fault_response: FaultResponse,
    suspended_ticks: u32,
}

impl<P: RigidBodyDynamics<N>, const N: usize> BalanceController<P, N>
where
    P::Real: Scalar,
{
    /// A controller with full authority, no saturation and [`FaultResponse::ZeroTorque`].
    pub fn new(model: P, gains: BalanceGains<P::Real, N>) -> Self {
        BalanceController {
            model,
            gains,
            authority: Authority::full(),
            saturation: None,
            fault_response: FaultResponse::ZeroTorque,
            suspended_ticks: 0,
        }
    }

    /// Sets the authority (`α`, `β`, `L`).
    pub fn set_authority(&mut self, authority: Authority<P::Real, N>) {
        self.authority = authority;
    }

    /// The authority in force.
    pub fn authority(&self) -> &Authority<P::Real, N> {
        &self.authority
    }

    /// Sets or removes the actuator limits.
    pub fn set_saturation(&mut self, saturation: Option<Saturation<P::Real, N>>) {
        self.saturation = saturation;
    }

    /// Sets the answer to a fault.
    pub fn set_fault_response(&mut self, response: FaultResponse) {
        self.fault_response = response;
    }

    /// Suspends the feedback for the next `ticks` control periods (a push and the CNS
    /// reaction delay after it, E59, E68); the gravity compensation stays on. A longer
    /// suspension already running is kept.
    pub fn suspend(&mut self, ticks: u32) {
        self.suspended_ticks = self.suspended_ticks.max(ticks);
    }

    /// The nominal model.
    pub fn model(&self) -> &P {
        &self.model
    }

    /// One control period.
    pub fn step(&mut self, input: &BalanceInput<P::Real, N>) -> BalanceOutput<P::Real, N> {
        let zero = Vector::<P::Real, N>::zeros();
        let suspended = self.suspended_ticks > 0;
        self.suspended_ticks = self.suspended_ticks.saturating_sub(1);
        let finite = |v: &Vector<P::Real, N>| v.iter().all(|x| Real::is_finite(*x));
        let inputs_ok =
            finite(&input.q) && finite(&input.qd) && finite(&input.r) && finite(&input.rd);
        if !inputs_ok {
            return self.faulted(input, Fault::NonFiniteInput, suspended);
        }
        let a = &self.authority;
        let e_q = input.r - input.q;
        let e_qd = input.rd - input.qd;
        let law = self.gains.stiffness * e_q + self.gains.damping * e_qd;
        let mut feedback = a.alpha.component_mul(&law);
        let q: [P::Real; N] = input.q.into();
        let mut gravity = a.beta.component_mul(&Vector::from(self.model.gravity(&q)));
        match a.scope {
            LearningScope::Feedback => feedback *= a.learning,
            LearningScope::Total => {
                feedback *= a.learning;
                gravity *= a.learning;
            }
        }
        if suspended {
            feedback = zero;
        }
        let (total, saturated) = match &self.saturation {
            None => (feedback + gravity, 0),
            Some(s) => match s.scope {
                SaturationScope::Total => clip(&(feedback + gravity), &s.limits),
                SaturationScope::Feedback => {
                    let (f, mask) = clip(&feedback, &s.limits);
                    (f + gravity, mask)
                }
            },
        };
        if !finite(&total) {
            return self.faulted(input, Fault::NonFiniteOutput, suspended);
        }
        BalanceOutput {
            feedback,
            gravity,
            total,
            saturated,
            suspended,
            fault: None,
        }
    }

    /// The output of a faulted step.
    fn faulted(
        &self,
        input: &BalanceInput<P::Real, N>,
        fault: Fault,
        suspended: bool,
    ) -> BalanceOutput<P::Real, N> {
        let zero = Vector::<P::Real, N>::zeros();
        let gravity = match self.fault_response {
            FaultResponse::ZeroTorque => zero,
            FaultResponse::GravityOnly => {
                let q: [P::Real; N] = input.q.into();
                let g = self
                    .authority
                    .beta
                    .component_mul(&Vector::from(self.model.gravity(&q)));
                if g.iter().all(|x| Real::is_finite(*x)) {
                    g
                } else {
                    zero
                }
            }
        };
        let (total, saturated) = match &self.saturation {
            Some(s) if s.scope == SaturationScope::Total => clip(&gravity, &s.limits),
            _ => (gravity, 0),
        };
        BalanceOutput {
            feedback: zero,
            gravity,
            total,
            saturated,
            suspended,
            fault: Some(fault),
        }
    }
}

/// Every entry of `v` limited to `±limits` (a NaN limit clips nothing), and the mask of
/// the clipped ones.
fn clip<T: Scalar, const N: usize>(v: &Vector<T, N>, limits: &Vector<T, N>) -> (Vector<T, N>, u32) {
    let mut out = *v;
    let mut mask = 0u32;
    for (i, (x, &lim)) in (0..N).zip(out.iter_mut().zip(limits.iter())) {
        let lim = Real::abs(lim);
        if *x > lim {
            *x = lim;
            mask |= 1u32.checked_shl(i as u32).unwrap_or(0);
        } else if *x < -lim {
            *x = -lim;
            mask |= 1u32.checked_shl(i as u32).unwrap_or(0);
        }
    }
    (out, mask)
}

impl<T: Scalar, const N: usize> Default for Authority<T, N> {
    fn default() -> Self {
        Authority::full()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Plant, RigidBodyDynamics};

    /// A point mass `m` at distance `l` above a pivot: `M = m l²`, `g(q) = −m g l sin q`
    /// (the holding torque of an inverted pendulum leaning by `q`).
    #[derive(Clone, Copy, Debug)]
    struct Pendulum;
    const M: f64 = 60.0;
    const L: f64 = 0.9;
    const G: f64 = 9.81;

    impl Plant for Pendulum {
        type Real = f64;
        const NAME: &'static str = "pendulum";
        fn joint_names(&self) -> &'static [&'static str] {
            &["ankle"]
        }
    }

    impl RigidBodyDynamics<1> for Pendulum {
        fn mass_matrix(&self, _q: &[f64; 1]) -> [[f64; 1]; 1] {
            [[M * L * L]]
        }
        fn coriolis(&self, _q: &[f64; 1], _qd: &[f64; 1]) -> [f64; 1] {
            [0.0]
        }
        fn gravity(&self, q: &[f64; 1]) -> [f64; 1] {
            [-M * G * L * q[0].sin()]
        }
        fn nonlinear_effects(&self, q: &[f64; 1], _qd: &[f64; 1]) -> [f64; 1] {
            self.gravity(q)
        }
        fn mass_matrix_and_bias(&self, q: &[f64; 1], qd: &[f64; 1]) -> ([[f64; 1]; 1], [f64; 1]) {
            (self.mass_matrix(q), self.nonlinear_effects(q, qd))
        }
        fn inverse_dynamics(&self, q: &[f64; 1], _qd: &[f64; 1], qdd: &[f64; 1]) -> [f64; 1] {
            [M * L * L * qdd[0] + self.gravity(q)[0]]
        }
        fn forward_dynamics_unchecked(
            &self,
            q: &[f64; 1],
            _qd: &[f64; 1],
            tau: &[f64; 1],
        ) -> [f64; 1] {
            [(tau[0] - self.gravity(q)[0]) / (M * L * L)]
        }
    }

    fn controller() -> BalanceController<Pendulum, 1> {
        // K_p = 800, K_d = 250; ∂g/∂q(0) = −m g l.
        let split = [[800.0 - M * G * L]];
        BalanceController::new(Pendulum, BalanceGains::from_lqr(&split, &[[250.0]]))
    }

    fn input(q: f64, qd: f64) -> BalanceInput<f64, 1> {
        BalanceInput::upright(Vector::from([q]), Vector::from([qd]))
    }

    #[test]
    fn the_components_are_the_split_law() {
        let mut c = controller();
        let out = c.step(&input(0.02, -0.1));
        let fb = (800.0 - M * G * L) * -0.02 + 250.0 * 0.1;
        assert!((out.feedback[0] - fb).abs() < 1e-12);
        assert!((out.gravity[0] - -M * G * L * 0.02f64.sin()).abs() < 1e-12);
        assert_eq!(out.total[0], out.feedback[0] + out.gravity[0]);
        // Linearised, the split law is the LQR law u = −K_p q − K_d qd.
        let small = c.step(&input(1e-6, 0.0));
        assert!((small.total[0] - -800.0 * 1e-6).abs() < 1e-9);
        assert_eq!(out.fault, None);
    }

    #[test]
    fn authority_and_learning_scale_their_components() {
        let mut c = controller();
        let full = c.step(&input(0.05, 0.2));
        c.set_authority(Authority {
            alpha: Vector::from([0.5]),
            beta: Vector::from([0.25]),
            learning: 0.8,
            scope: LearningScope::Feedback,
        });
        let out = c.step(&input(0.05, 0.2));
        assert!((out.feedback[0] - 0.4 * full.feedback[0]).abs() < 1e-12);
        assert!((out.gravity[0] - 0.25 * full.gravity[0]).abs() < 1e-12);
        c.set_authority(Authority {
            scope: LearningScope::Total,
            ..*c.authority()
        });
        let total = c.step(&input(0.05, 0.2));
        assert!((total.gravity[0] - 0.8 * 0.25 * full.gravity[0]).abs() < 1e-12);
        let rule = Authority::<f64, 1>::feedback(0.3);
        assert_eq!(
            (rule.alpha[0], rule.beta[0], rule.learning),
            (0.3, 1.0, 1.0)
        );
    }

    #[test]
    fn a_push_suspends_the_feedback_for_its_ticks() {
        let mut c = controller();
        c.suspend(3);
        c.suspend(1);
        for _ in 0..3 {
            let out = c.step(&input(0.05, 0.0));
            assert!(out.suspended && out.feedback[0] == 0.0 && out.gravity[0] != 0.0);
        }
        let out = c.step(&input(0.05, 0.0));
        assert!(!out.suspended && out.feedback[0] != 0.0);
    }

    #[test]
    fn the_four_saturation_variants() {
        let mut c = controller();
        let free = c.step(&input(0.1, 0.0));
        assert!(free.feedback[0] < -10.0 && free.gravity[0] < -10.0);
        c.set_saturation(Some(Saturation::per_joint(SaturationScope::Total, 10.0)));
        let out = c.step(&input(0.1, 0.0));
        assert_eq!((out.total[0], out.saturated), (-10.0, 1));
        c.set_saturation(Some(Saturation::per_leg(
            SaturationScope::Total,
            10.0,
            &[2],
        )));
        assert_eq!(
            c.step(&input(0.1, 0.0)).total[0],
            (-20.0f64).max(free.total[0])
        );
        c.set_saturation(Some(Saturation::per_joint(SaturationScope::Feedback, 10.0)));
        let out = c.step(&input(0.1, 0.0));
        assert!((out.total[0] - (-10.0 + free.gravity[0])).abs() < 1e-12);
        assert_eq!(
            out.feedback, free.feedback,
            "components are reported before clipping"
        );
        c.set_saturation(Some(Saturation::per_leg(
            SaturationScope::Feedback,
            10.0,
            &[2],
        )));
        let out = c.step(&input(0.1, 0.0));
        assert!((out.total[0] - (-20.0f64.max(free.feedback[0]) + free.gravity[0])).abs() < 1e-12);
    }

    #[test]
    fn non_finite_input_is_a_fault_with_a_defined_output() {
        let mut c = controller();
        let out = c.step(&input(0.1, f64::NAN));
        assert_eq!(
            (out.fault, out.total[0]),
            (Some(Fault::NonFiniteInput), 0.0)
        );
        c.set_fault_response(FaultResponse::GravityOnly);
        let out = c.step(&input(0.1, f64::INFINITY));
        assert_eq!(out.fault, Some(Fault::NonFiniteInput));
        assert!((out.total[0] - -M * G * L * 0.1f64.sin()).abs() < 1e-12);
        let out = c.step(&input(f64::NAN, 0.0));
        assert_eq!(
            (out.total[0], out.fault),
            (0.0, Some(Fault::NonFiniteInput))
        );
        let mut bad =
            BalanceController::new(Pendulum, BalanceGains::from_lqr(&[[f64::NAN]], &[[0.0]]));
        let out = bad.step(&input(0.1, 0.0));
        assert_eq!(
            (out.fault, out.total[0]),
            (Some(Fault::NonFiniteOutput), 0.0)
        );
    }
}
