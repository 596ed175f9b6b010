//! Scripted sensor sequences, one per loop, computed in `f32` (the runtime's own sine
//! and cosine) so that the image and the host checker see bit-identical frames, with
//! faults injected at fixed periods ([`Injection`]).

use exodyn_generated::pdrama;
use exodyn_runtime::safety::{FaultCode, Frame, Timestamp};
use exodyn_runtime::Real;

/// A fault the script injects: from period `at`, for `periods` periods.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Injection {
    /// First period with the fault.
    pub at: u32,
    /// How many periods it lasts.
    pub periods: u32,
    /// The cause the supervisor must name.
    pub cause: FaultCode,
}

/// A loop's sensor sequence.
pub trait Script<const S: usize> {
    /// Periods in the sequence.
    const PERIODS: u32;
    /// The faults it injects, in order.
    const INJECTIONS: &'static [Injection];
    /// The frame of period `k` (called with `k = 0, 1, …` in order).
    fn frame(&mut self, k: u32) -> Frame<f32, S>;
}

/// A deterministic noise source: xorshift32, uniform in `[-1, 1)`.
#[derive(Clone, Copy, Debug)]
pub struct Noise(u32);

impl Noise {
    /// Seeded (a zero seed is replaced).
    pub fn new(seed: u32) -> Self {
        Self(if seed == 0 { 0x9e37_79b9 } else { seed })
    }

    /// The next sample.
    pub fn sample(&mut self) -> f32 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        // 24 bits: exact in f32.
        (x >> 8) as f32 * (1.0 / 8_388_608.0) - 1.0
    }
}

const TWO_PI: f32 = core::f32::consts::TAU;

/// All channels valid.
const ALL_VALID: u32 = u32::MAX;

/// The balance loop's sequence: 1 s of sway of every joint (a few degrees at
/// 0.5–1.3 Hz) with a push between 0.3 and 0.5 s that leans both ankle joints (coronal
/// and sagittal) and saturates the torques, encoder and gyro noise, and three faults.
#[derive(Clone, Copy, Debug)]
pub struct BalanceScript {
    noise: Noise,
}

impl Default for BalanceScript {
    fn default() -> Self {
        Self {
            noise: Noise::new(0x00ba_1a4c),
        }
    }
}

impl Script<10> for BalanceScript {
    const PERIODS: u32 = 1000;
    const INJECTIONS: &'static [Injection] = &[
        // A knee encoder reads NaN for one period.
        Injection {
            at: 400,
            periods: 1,
            cause: FaultCode::NON_FINITE_SENSOR,
        },
        // The knee's rate reads 9 rad/s (its range is ±5) for five periods.
        Injection {
            at: 600,
            periods: 5,
            cause: FaultCode::OUT_OF_RANGE,
        },
        // The frame of period 800 repeats the previous timestamp.
        Injection {
            at: 800,
            periods: 1,
            cause: FaultCode::STALE_TIMESTAMP,
        },
    ];

    fn frame(&mut self, k: u32) -> Frame<f32, 10> {
        let t = k as f32 * 1e-3;
        let amplitude = [0.03, 0.05, -0.04, 0.02, 0.03];
        let hertz = [0.7, 0.9, 1.3, 1.1, 0.5];
        let phase = [0.0, 0.4, 1.1, 2.0, 2.7];
        let mut channels = [0.0f32; 10];
        for j in 0..5 {
            let w = TWO_PI * hertz[j];
            let (s, c) = Real::sin_cos(w * t + phase[j]);
            channels[j] = amplitude[j] * s + 1e-4 * self.noise.sample();
            channels[j + 5] = amplitude[j] * w * c + 1e-3 * self.noise.sample();
        }
        // The push: a lean of both ankle joints rising and falling over 0.2 s.
        if (0.3..0.5).contains(&t) {
            let (s, c) = Real::sin_cos(TWO_PI * 2.5 * (t - 0.3));
            let lean = 0.5 * (1.0 - c);
            channels[0] += 0.06 * lean;
            channels[1] += 0.08 * lean;
            channels[5] += 0.06 * 0.5 * TWO_PI * 2.5 * s;
            channels[6] += 0.08 * 0.5 * TWO_PI * 2.5 * s;
        }
        let mut timestamp_us = k.wrapping_mul(1000);
        match k {
            400 => channels[2] = f32::NAN,
            600..=604 => channels[7] = 9.0,
            800 => timestamp_us = 799_000,
            _ => {}
        }
        Frame {
            timestamp: Timestamp::from_micros(timestamp_us),
            channels,
            valid: ALL_VALID,
        }
    }
}

/// The aquatic loop's sequence: 2 s of walking (a 1.2 s gait cycle, the legs half a
/// cycle apart; hip ±20°, knee 0–65°, ankle ±9°), contact forces of a stance foot up to
/// 70 % of the body weight, and two faults.
#[derive(Clone, Copy, Debug)]
pub struct AquaticScript {
    noise: Noise,
}

impl Default for AquaticScript {
    fn default() -> Self {
        Self {
            noise: Noise::new(0x0a9a_71c5),
        }
    }
}

impl Script<14> for AquaticScript {
    const PERIODS: u32 = 2000;
    const INJECTIONS: &'static [Injection] = &[
        // The left foot's contact sensor drops out (its HAL flag cleared) for 20 periods.
        Injection {
            at: 700,
            periods: 20,
            cause: FaultCode::CONTACT_DROPOUT,
        },
        // Three periods are missed: the frame of period 1500 comes 3 ms after 1499's.
        Injection {
            at: 1500,
            periods: 1,
            cause: FaultCode::MISSED_TICK,
        },
    ];

    fn frame(&mut self, k: u32) -> Frame<f32, 14> {
        let t = k as f32 * 1e-3;
        let w = TWO_PI / 1.2;
        let weight = 75.0 * 9.81;
        let mut channels = [0.0f32; 14];
        for (leg, shift) in [(0usize, 0.0f32), (1, core::f32::consts::PI)] {
            let p = w * t + shift;
            let (sh, ch) = Real::sin_cos(p);
            let (sk, ck) = Real::sin_cos(p + 0.5);
            let (sa, ca) = Real::sin_cos(p - 0.8);
            let base = 6 * leg;
            channels[base] = 0.35 * sh + 1e-4 * self.noise.sample();
            channels[base + 1] = 0.57 * (1.0 - ck) + 1e-4 * self.noise.sample();
            channels[base + 2] = 0.15 * sa + 1e-4 * self.noise.sample();
            channels[base + 3] = 0.35 * w * ch + 1e-3 * self.noise.sample();
            channels[base + 4] = 0.57 * w * sk + 1e-3 * self.noise.sample();
            channels[base + 5] = 0.15 * w * ca + 1e-3 * self.noise.sample();
            // Stance while the hip extends (cos of the hip phase negative… positive).
            channels[12 + leg] = 0.7 * weight * ch.max(0.0) + 2.0 * self.noise.sample();
        }
        let mut valid = ALL_VALID;
        if (700..720).contains(&k) {
            valid &= !(1 << 12);
        }
        // From period 1500 on the frames are 2 ms later than the count says.
        let late = if k >= 1500 { 2000 } else { 0 };
        Frame {
            timestamp: Timestamp::from_micros(k.wrapping_mul(1000).wrapping_add(late)),
            channels,
            valid,
        }
    }
}

/// The PDRAMA loop's sequence: the filter's own model driven through a rise of the
/// trunk from 0.5 rad of forward lean to upright over 1 s (a minimum-jerk reference, a
/// PD moment at the hip, slowly varying loads), its measurements with noise, and two
/// faults.
#[derive(Clone, Copy, Debug)]
pub struct PdramaScript {
    noise: Noise,
    x: [f32; 7],
}

impl Default for PdramaScript {
    fn default() -> Self {
        Self {
            noise: Noise::new(0x0bd2_a3a1),
            x: [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 200.0],
        }
    }
}

impl Script<15> for PdramaScript {
    const PERIODS: u32 = 2000;
    const INJECTIONS: &'static [Injection] = &[
        // The frame of period 1200 is stamped 1 ms before the previous one.
        Injection {
            at: 1200,
            periods: 1,
            cause: FaultCode::STALE_TIMESTAMP,
        },
        // The hip's vertical load reads +inf for 10 periods.
        Injection {
            at: 1600,
            periods: 10,
            cause: FaultCode::NON_FINITE_SENSOR,
        },
    ];

    fn frame(&mut self, k: u32) -> Frame<f32, 15> {
        let t = k as f32 * 5e-4;
        // Minimum-jerk s(t) over the first second.
        let tau = (t / 1.0).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let reference = 0.5 * (1.0 - s);
        let [phi, phi_d, ..] = self.x;
        let (sy, _) = Real::sin_cos(TWO_PI * 0.8 * t);
        // u: f_y_hip, f_z_hip, f_y_sh, f_z_sh, m_x_hip, m_x_sh.
        let u = [
            15.0 * sy,
            250.0 + 150.0 * s,
            -10.0 * sy,
            60.0 * (1.0 - s),
            -(300.0 * (phi - reference) + 60.0 * phi_d),
            5.0,
        ];
        let parameters = [1.0, 1.0];
        let mut z = pdrama::h(&self.x, &u, &parameters);
        let sigma = [0.01, 0.05, 0.05, 2.0, 2.0, 2.0, 2.0, 0.5, 0.5];
        for (z, sigma) in z.iter_mut().zip(sigma) {
            *z += sigma * self.noise.sample();
        }
        self.x = pdrama::f(&self.x, &u, &parameters);
        let mut channels = [0.0f32; 15];
        channels[..9].copy_from_slice(&z);
        channels[9..].copy_from_slice(&u);
        let mut timestamp_us = k.wrapping_mul(500);
        if k == 1200 {
            timestamp_us = 1199 * 500 - 1000;
        }
        if (1600..1610).contains(&k) {
            channels[10] = f32::INFINITY;
        }
        Frame {
            timestamp: Timestamp::from_micros(timestamp_us),
            channels,
            valid: ALL_VALID,
        }
    }
}
