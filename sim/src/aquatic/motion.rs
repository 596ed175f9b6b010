//! Synthetic, physiologically shaped inputs for Kong's experiments (ours: the paper
//! publishes only plots, SEEDS E23): joint angles of a sit-to-stand-to-sit and of gait,
//! their rates and accelerations, and the heel and metatarsal contact forces of each
//! foot. Angles are relative and positive in flexion (hip, knee) and dorsiflexion
//! (ankle), the convention of `kong7.yaml`.
//!
//! - **Sit-to-stand**: standing quietly is slightly flexed (hip 3°, knee 5°, ankle 2°,
//!   trunk upright); seated with knees at 90°, shanks 10° forward, trunk upright; the
//!   trunk leans forward by up to 35° over the first 80 % of the rise while the knees
//!   extend over its last 75 %; the seat unloads over its first 55 % (each foot from
//!   12 % to 50 % of the body weight). Sitting down is the rise played backwards over
//!   its own window.
//! - **Gait**: sums of smooth bumps through textbook sagittal curves (hip +24°…−10°,
//!   knee 15° at loading response and 60° in swing, ankle −7°, +10°, −18°), the right
//!   leg half a cycle behind the left; while the foot is loaded its ankle keeps it flat
//!   under an upright trunk (ankle = knee − hip, a flat-footed landing), since Kong's
//!   stance sub-model stands on a flat foot (E7; heel and toe pivots are not given, E17); heel loaded over 0–25 % of the cycle (to one body weight in its first 6 %),
//!   metatarsals over 10–56 %, unloading over 50–56 % as the other heel loads (the
//!   feet's sum one body weight throughout);
//!   started and stopped by easing the cycle rate in and out over half a cycle, from
//!   and to a double support frozen at 53 % of the left cycle, so that every sample is
//!   a pose of the gait.
//!
//! Rates and accelerations are central differences of the analytic curves (h = 0.1 ms).

use exodyn_codegen::description::Motion;

/// One leg's prescribed state and contact forces at a time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegMotion {
    /// Hip, knee, ankle angles (rad).
    pub angle: [f64; 3],
    /// Rates (rad/s).
    pub rate: [f64; 3],
    /// Accelerations (rad/s²).
    pub acceleration: [f64; 3],
    /// Heel sensor force (N).
    pub heel: f64,
    /// Metatarsal sensor force (N).
    pub metatarsal: f64,
}

impl LegMotion {
    /// The foot's summed contact force (N).
    pub fn contact(&self) -> f64 {
        self.heel + self.metatarsal
    }
}

/// Quiet standing: hip, knee, ankle (rad); the HAT upright (−ankle + knee − hip = 0).
const STAND: [f64; 3] = [
    0.052_359_877_559_829_89,
    0.087_266_462_599_716_48,
    0.034_906_585_039_886_59,
];

/// The left leg's gait phase while standing before and after the walk: the middle of
/// double support, each foot flat and carrying half the weight (the right half a cycle
/// on, just after its heel strike).
const DOUBLE_SUPPORT: f64 = 0.53;

/// The minimum-jerk ramp `10x³ − 15x⁴ + 6x⁵` on `[0, 1]`, clamped outside.
fn ramp(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

/// 0 before `a`, rising to 1 at `b`, 1 until `c`, falling to 0 at `d`.
fn window(x: f64, [a, b, c, d]: [f64; 4]) -> f64 {
    ramp((x - a) / (b - a)) * (1.0 - ramp((x - c) / (d - c)))
}

/// A periodic bump of height `h` centred at `c` (cycle fraction), width `w`.
fn bump(phase: f64, c: f64, w: f64, h: f64) -> f64 {
    let d = (phase - c + 0.5).rem_euclid(1.0) - 0.5;
    h * (-(d / w) * (d / w)).exp()
}

/// Angles (rad) and contact forces (heel, metatarsal; N) of one leg at `t`.
fn pose(motion: &Motion, weight: f64, left: bool, t: f64) -> ([f64; 3], [f64; 2]) {
    let deg = f64::to_radians;
    match *motion {
        Motion::SitStandSit { rise, sit } => {
            // Sitting down is the rise backwards: map t into the rise's window.
            let span = rise[1] - rise[0];
            let x = if t <= rise[1] {
                (t - rise[0]) / span
            } else if t < sit[0] {
                1.0
            } else {
                1.0 - (t - sit[0]) / (sit[1] - sit[0])
            };
            let x = x.clamp(0.0, 1.0);
            let knee_progress = ramp((x - 0.25) / 0.75);
            let lean = deg(35.0) * (std::f64::consts::PI * ramp(x / 0.8)).sin();
            let knee = deg(90.0) + (STAND[1] - deg(90.0)) * knee_progress;
            let ankle = deg(10.0)
                + (STAND[2] - deg(10.0)) * knee_progress
                + deg(8.0) * (std::f64::consts::PI * knee_progress).sin();
            // The HAT's pitch is −ankle + knee − hip (kong7's axes): a forward lean is
            // extra hip flexion.
            let hip = knee - ankle + lean;
            let unload = ramp(x / 0.55);
            let foot = weight * (0.12 + 0.38 * unload);
            ([hip, knee, ankle], [0.55 * foot, 0.45 * foot])
        }
        Motion::Walking {
            start,
            cycles,
            cycle,
        } => {
            // Cycles walked by `t`: the cycle rate eases in over the first half cycle and
            // out over the last (minimum jerk), from and to a frozen double support.
            let (ease, total) = (0.5 * cycle, f64::from(cycles) * cycle);
            let eased = |u: f64| {
                let x = (u / ease).clamp(0.0, 1.0);
                ease * x.powi(4) * (2.5 - 3.0 * x + x * x)
            };
            let u = (t - start).clamp(0.0, total);
            let walked = if u < total - ease {
                eased(u) + (u - ease).max(0.0)
            } else {
                (total - ease) - eased(total - u)
            };
            let phase =
                (DOUBLE_SUPPORT + walked / cycle + if left { 0.0 } else { 0.5 }).rem_euclid(1.0);
            let hip = deg(7.5) + deg(17.5) * (2.0 * std::f64::consts::PI * (phase - 0.95)).cos();
            let knee =
                deg(4.0) + bump(phase, 0.15, 0.08, deg(11.0)) + bump(phase, 0.72, 0.11, deg(56.0));
            let free = bump(phase, 0.07, 0.05, deg(-7.0))
                + bump(phase, 0.42, 0.12, deg(10.0))
                + bump(phase, 0.62, 0.06, deg(-18.0));
            let heel = weight * window(phase, [0.0, 0.06, 0.1, 0.25]);
            let meta = weight * window(phase, [0.1, 0.25, 0.5, 0.56]);
            // Loaded, the foot lies flat under an upright trunk (ankle = knee − hip), as
            // Kong's stance sub-model assumes (E7, E17): the foot is laid flat over the
            // last 12 % of swing and the push-off's plantarflexion waits until it is
            // unloaded, so that the stance likelihood is high only while it is flat.
            let early = if phase > 0.8 { phase - 1.0 } else { phase };
            let flat = window(early, [-0.12, 0.0, 0.56, 0.68]);
            let ankle = flat * (knee - hip) + (1.0 - flat) * free;
            ([hip, knee, ankle], [heel, meta])
        }
    }
}

/// Both legs' prescribed state at `t` for a body of weight `weight` (N).
pub fn sample(motion: &Motion, weight: f64, t: f64) -> [LegMotion; 2] {
    let h = 1e-4;
    [true, false].map(|left| {
        let (a, [heel, metatarsal]) = pose(motion, weight, left, t);
        let (p, _) = pose(motion, weight, left, t + h);
        let (m, _) = pose(motion, weight, left, t - h);
        LegMotion {
            angle: a,
            rate: std::array::from_fn(|j| (p[j] - m[j]) / (2.0 * h)),
            acceleration: std::array::from_fn(|j| (p[j] - 2.0 * a[j] + m[j]) / (h * h)),
            heel,
            metatarsal,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sit_to_stand_starts_seated_and_stands_upright() {
        let m = Motion::SitStandSit {
            rise: [0.5, 2.3],
            sit: [3.5, 5.5],
        };
        let [l, r] = sample(&m, 700.0, 0.2);
        assert_eq!(l, r);
        assert!((l.angle[1] - 90f64.to_radians()).abs() < 1e-9);
        // The trunk upright while seated: pitch −ankle + knee − hip = 0.
        assert!((-l.angle[2] + l.angle[1] - l.angle[0]).abs() < 1e-12);
        assert!((l.contact() - 0.24 * 700.0 / 2.0).abs() < 1e-9);
        let [s, _] = sample(&m, 700.0, 3.0);
        assert!(
            s.angle
                .iter()
                .zip(STAND)
                .all(|(a, b)| (a - b).abs() < 1e-12)
                && (s.contact() - 350.0).abs() < 1e-9
        );
        assert!(
            (STAND[0] - 3f64.to_radians()).abs() < 1e-15
                && (-STAND[2] + STAND[1] - STAND[0]).abs() < 1e-15
        );
        // Rates are derivatives: integrate the knee over the rise.
        let mut knee = sample(&m, 700.0, 0.5)[0].angle[1];
        for k in 0..1800 {
            knee += 1e-3 * sample(&m, 700.0, 0.5 + (k as f64 + 0.5) * 1e-3)[0].rate[1];
        }
        assert!((knee - STAND[1]).abs() < 1e-5, "{knee}");
    }

    #[test]
    fn gait_alternates_stance_between_the_feet() {
        let m = Motion::Walking {
            start: 1.0,
            cycles: 4,
            cycle: 1.2,
        };
        // Mid-walk, single support on each foot in turn, the swing knee flexed.
        let singles = |left: usize| {
            (0..1200)
                .filter(|k| {
                    let legs = sample(&m, 700.0, 2.0 + 0.002 * *k as f64);
                    legs[left].contact() > 650.0
                        && legs[1 - left].contact() < 1.0
                        && legs[1 - left].angle[1] > 45f64.to_radians()
                })
                .count()
        };
        assert!(singles(0) > 100 && singles(1) > 100);
        // Standing still in double support before and after, both feet loaded.
        let [a, b] = [sample(&m, 700.0, 0.5), sample(&m, 700.0, 0.9)];
        assert_eq!(a, b);
        assert!(a[0].rate.iter().chain(&a[1].rate).all(|r| r.abs() < 1e-9));
        assert!(a[0].contact() > 50.0 && a[1].contact() > 50.0);
        // 3.5 cycles walked (4 × 1.2 s, eased): the walk ends half a cycle on, the feet
        // swapped.
        let [l, r] = sample(&m, 700.0, 6.5);
        let [l0, r0] = sample(&m, 700.0, 0.5);
        for j in 0..3 {
            assert!(
                (l.angle[j] - r0.angle[j]).abs() < 1e-9 && (r.angle[j] - l0.angle[j]).abs() < 1e-9
            );
        }
    }
}
