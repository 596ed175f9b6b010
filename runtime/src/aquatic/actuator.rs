//! The actuator model and its compensation (Kong et al. 2010, eqs. 23–24), in the
//! physical sign convention of SEEDS E19: friction, damping and rotor inertia resist
//! the joint's motion, all referred to the joint (unit gear ratio or joint-referred
//! parameters), with a smooth sign so that the command does not chatter at rest.

use crate::Real;

/// One actuator, referred to its joint. The paper's eq. 23 adds `b sgn ω + c ω + I α`;
/// its identified values are the negatives of these resistances
/// ([`Actuator::from_paper`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator<T> {
    /// Torque constant `a` (N·m per unit of command), positive.
    pub torque_constant: T,
    /// Coulomb friction `b` (N·m), a resistance (≥ 0).
    pub coulomb: T,
    /// Viscous damping `c` (N·m·s/rad), a resistance (≥ 0).
    pub viscous: T,
    /// Rotor inertia referred to the joint `I` (kg·m²), ≥ 0.
    pub inertia: T,
    /// Width `ε` (rad/s) of the smooth sign `tanh(ω/ε)`; zero for the hard sign.
    pub sign_width: T,
}

impl<T: Real> Actuator<T> {
    /// An ideal torque source: `τ = u` (`a = 1`, `b = c = I = 0`).
    pub fn ideal() -> Self {
        Self {
            torque_constant: T::one(),
            coulomb: T::zero(),
            viscous: T::zero(),
            inertia: T::zero(),
            sign_width: T::lit(0.05),
        }
    }

    /// From eq. 23's signed values `τ = a u + b_p sgn ω + c_p ω + I_p α` (negative
    /// `b_p`, `c_p`, `I_p` for a resisting actuator, E19).
    pub fn from_paper(a: T, b_p: T, c_p: T, i_p: T, sign_width: T) -> Self {
        Self {
            torque_constant: a,
            coulomb: -b_p,
            viscous: -c_p,
            inertia: -i_p,
            sign_width,
        }
    }

    /// The smooth sign `tanh(ω/ε)` (the hard sign for `ε ≤ 0`).
    pub fn sign(&self, omega: T) -> T {
        if self.sign_width > T::zero() {
            (omega / self.sign_width).tanh()
        } else {
            omega.sgn()
        }
    }

    /// The torque delivered at the joint for command `u` at joint rate `omega` and
    /// acceleration `alpha` (E19): `τ = a u − b sgn_ε(ω) − c ω − I α`.
    pub fn output(&self, u: T, omega: T, alpha: T) -> T {
        self.torque_constant * u
            - self.coulomb * self.sign(omega)
            - self.viscous * omega
            - self.inertia * alpha
    }

    /// The command that delivers `torque` (eq. 24 with E19's signs):
    /// `u = (T + b sgn_ε(ω) + c ω + I α) / a`.
    pub fn command(&self, torque: T, omega: T, alpha: T) -> T {
        (torque + self.coulomb * self.sign(omega) + self.viscous * omega + self.inertia * alpha)
            / self.torque_constant
    }
}

/// A filtered derivative: the joint acceleration that the compensator's inertia term
/// needs, estimated from successive rates through a first-order low-pass (the paper
/// leaves `Ω̇` unspecified, E19).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateDerivative<T, const N: usize> {
    previous: [T; N],
    estimate: [T; N],
    primed: bool,
}

impl<T: Real, const N: usize> Default for RateDerivative<T, N> {
    fn default() -> Self {
        Self {
            previous: [T::zero(); N],
            estimate: [T::zero(); N],
            primed: false,
        }
    }
}

impl<T: Real, const N: usize> RateDerivative<T, N> {
    /// Feeds the rates of one period `dt` (s) through a low-pass of time constant `tau`
    /// (s) and returns the acceleration estimate (zero on the first sample).
    pub fn update(&mut self, rates: &[T; N], dt: T, tau: T) -> [T; N] {
        if !self.primed {
            self.previous = *rates;
            self.primed = true;
            return self.estimate;
        }
        let gain = dt / (tau + dt);
        for ((e, &r), &p) in self.estimate.iter_mut().zip(rates).zip(&self.previous) {
            let raw = (r - p) / dt;
            *e = *e + gain * (raw - *e);
        }
        self.previous = *rates;
        self.estimate
    }

    /// Forgets the history (after a fault): the next sample starts afresh.
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn actuator() -> Actuator<f64> {
        Actuator {
            torque_constant: 2.5,
            coulomb: 0.8,
            viscous: 0.3,
            inertia: 0.05,
            sign_width: 0.02,
        }
    }

    #[test]
    fn the_command_delivers_the_desired_torque() {
        let a = actuator();
        for (t, w, al) in [
            (10.0, 1.0, 3.0),
            (-10.0, -2.0, 0.0),
            (0.0, 0.0, 0.0),
            (5.0, -0.001, -7.0),
        ] {
            let u = a.command(t, w, al);
            assert!((a.output(u, w, al) - t).abs() < 1e-12);
        }
        // Sitting down the knee flexes (ω > 0) under an extension assist (T < 0): the
        // resistance helps, so |a u| < |T|; standing up it opposes, |a u| > |T| (Fig. 10).
        assert!((a.torque_constant * a.command(-20.0, 0.5, 0.0)).abs() < 20.0);
        assert!((a.torque_constant * a.command(-20.0, -0.5, 0.0)).abs() > 20.0);
        // The paper's signed form is the same actuator.
        let p = Actuator::from_paper(2.5, -0.8, -0.3, -0.05, 0.02);
        assert_eq!(p, a);
        let f = Actuator::<f32>::ideal();
        assert_eq!(f.command(3.0, 1.0, 1.0), 3.0);
    }

    #[test]
    fn the_derivative_follows_a_ramp() {
        let mut d = RateDerivative::<f64, 1>::default();
        let mut last = [0.0];
        for k in 0..2000 {
            last = d.update(&[2.0 * k as f64 * 1e-3], 1e-3, 0.01);
        }
        assert!((last[0] - 2.0).abs() < 1e-9);
        d.reset();
        assert_eq!(d.update(&[5.0], 1e-3, 0.01), [0.0]);
    }
}
