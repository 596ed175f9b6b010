//! Phase likelihoods from the ground-contact forces (Kong et al. 2010, eqs. 13–16):
//! smooth `tanh` replacements of the crisp rules "both feet light: sitting; one foot
//! loaded: its leg in stance; else swing" (S14–S16), so that the sub-model mix never
//! jumps.

use crate::Real;

/// Slopes and thresholds of the likelihoods (SEEDS E14: one slope per function, one
/// threshold per foot). Forces in any unit, the same for all of them (newtons here).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseParams<T> {
    /// Slope `s_both` of the sitting likelihood (1/N).
    pub s_both: T,
    /// Slope `s_each` of the stance likelihood (1/N).
    pub s_each: T,
    /// Threshold `x_{0,both}` of both feet's summed force (N): below it, sitting.
    pub x0_both: T,
    /// Threshold `x_{0,left}` of the left foot's force (N): above it, stance.
    pub x0_left: T,
    /// Threshold `x_{0,right}` of the right foot's force (N).
    pub x0_right: T,
}

impl<T: Real> PhaseParams<T> {
    /// Our placeholders for a body of weight `weight` (N), since the paper gives no
    /// values (SEEDS E23): sitting below 55 % of the weight on both feet (seated, the
    /// feet carry about a quarter), 90 % decided within ±15 % of the weight
    /// (`s_both = 10 / weight`); stance above 30 % of the weight on one foot, 90 %
    /// decided within ±12 % (`s_each = 12 / weight`). A heel strike loading the foot in
    /// 120 ms then changes the mix over about 20 ms rather than at once, and a foot in
    /// the air keeps a stance weight of `(1 − tanh 3.6) / 2 = 7.5e-4`: the tanh weights
    /// never vanish, and the stance sub-model of a swinging leg (the body turning about
    /// an airborne foot) gives hundreds of N·m, so this residue is kept small.
    pub fn for_body_weight(weight: T) -> Self {
        Self {
            s_both: T::lit(10.0) / weight,
            s_each: T::lit(12.0) / weight,
            x0_both: T::lit(0.55) * weight,
            x0_left: T::lit(0.3) * weight,
            x0_right: T::lit(0.3) * weight,
        }
    }
}

/// One leg's likelihoods; `stance + swing + sitting = 1` (E13's corrected identity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegPhase<T> {
    /// `f_st` (eq. 15).
    pub stance: T,
    /// `f_sw` (eq. 16).
    pub swing: T,
    /// `f_sat` (eq. 13), shared by both legs.
    pub sitting: T,
}

/// The likelihoods of both legs for one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Phases<T> {
    /// `f_sat` (eq. 13).
    pub sitting: T,
    /// `f_STS/Gait = 1 − f_sat` (eq. 14).
    pub moving: T,
    /// The left leg's weights `F_left` (eq. 17).
    pub left: LegPhase<T>,
    /// The right leg's weights `F_right` (eq. 18).
    pub right: LegPhase<T>,
}

impl<T: Real> PhaseParams<T> {
    /// The likelihoods for the summed contact forces of the left and the right foot (N).
    pub fn phases(&self, left: T, right: T) -> Phases<T> {
        let half = T::lit(0.5);
        let sitting = half * (T::one() - (self.s_both * (left + right - self.x0_both)).tanh());
        let moving = T::one() - sitting;
        let leg = |x: T, x0: T| {
            let t = (self.s_each * (x - x0)).tanh();
            LegPhase {
                stance: half * moving * (T::one() + t),
                swing: half * moving * (T::one() - t),
                sitting,
            }
        };
        Phases {
            sitting,
            moving,
            left: leg(left, self.x0_left),
            right: leg(right, self.x0_right),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn likelihoods_partition_unity_and_are_monotone() {
        let p = PhaseParams::<f64>::for_body_weight(736.0);
        let mut previous: Option<Phases<f64>> = None;
        for k in 0..=2000 {
            let x = k as f64;
            let ph = p.phases(x, 0.5 * x);
            for leg in [ph.left, ph.right] {
                assert!((leg.stance + leg.swing + leg.sitting - 1.0).abs() < 1e-12);
                assert!(leg.stance >= 0.0 && leg.swing >= 0.0);
            }
            assert!((ph.sitting + ph.moving - 1.0).abs() < 1e-15);
            if let Some(q) = previous {
                assert!(ph.sitting <= q.sitting, "f_sat falls as the feet load");
                assert!(ph.left.stance >= q.left.stance - 1e-15);
            }
            previous = Some(ph);
        }
        // At the threshold, one half (eq. 13); far below, sitting; far above, moving.
        assert!((p.phases(202.4, 202.4).sitting - 0.5).abs() < 1e-12);
        assert!(p.phases(20.0, 20.0).sitting > 0.999);
        assert!(p.phases(700.0, 20.0).left.stance > 0.999);
        assert!(p.phases(700.0, 20.0).right.swing > 0.95);
        let f = PhaseParams::<f32>::for_body_weight(736.0).phases(300.0, 100.0);
        assert!((f.left.stance + f.left.swing + f.sitting - 1.0).abs() < 1e-6);
    }
}
