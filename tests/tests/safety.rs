//! Fault injection: the runtime's safety supervisor (`exodyn_runtime::safety`) in front of
//! every controller of `exodyn-kit` — the balance controller on `cass5`, the aquatic
//! emulator of `kong7` (both legs) and the PDRAMA filter's support force — in `f32` (as
//! the firmware runs them) and `f64`, against every fault class, on thousands of random
//! sequences.
//!
//! Each sequence draws its limits, safe command, recovery time, tolerance and starting
//! timestamp (sometimes just before `u32::MAX`, so the clock wraps inside it), clean
//! channel values within range, and bursts of one fault class with a random onset,
//! duration, channel and value (NaN, ±∞, huge, just outside the range, the HAL flag
//! cleared; repeated, backwards or late timestamps; opposing patient torques; a
//! non-finite controller result). An oracle written from the rules of the module docs
//! predicts every tick from the injection plan alone; on every tick the test asserts:
//! the command is finite, within its torque limit, within its rate limit of the previous
//! one, and equal to the oracle's (controller, safe command, hold or cut-off through the
//! limits); the fault code is exactly the injected cause (nothing on clean ticks); the
//! latched code clears exactly after `recovery_ticks` clean ticks; and the controller is
//! called exactly when no input fault is latched, never with an invalid channel.
#![allow(
    clippy::needless_range_loop,
    reason = "channels and outputs are indexed as the plan names them"
)]

use exodyn_generated::{cass5, kong7, pdrama};
use exodyn_kit::{
    aquatic_emulator, balance_controller, balance_controller_f32, exodyn_aquatic_tick_f32,
    exodyn_balance_step_f32, exodyn_pdrama_step_f32, pdrama_filter, KongLeftLeg, KongRightLeg,
    PdramaEkf,
};
use exodyn_runtime::aquatic::{
    AquaticEmulator, AquaticInput, AquaticOutput, Leg, LegModels, LegSensors,
};
use exodyn_runtime::control::{BalanceController, BalanceInput, BalanceOutput};
use exodyn_runtime::linalg::{Scalar, Vector};
use exodyn_runtime::safety::{
    Channel, CommandSource, FaultCode, Frame, Opposition, SafeCommand, SafetyConfig, Supervisor,
    Timestamp,
};
use exodyn_runtime::{DragMode, Real, RigidBodyDynamics};

/// xorshift64*, seeded per case.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        // splitmix64 of the seed, never zero.
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Rng((z ^ (z >> 31)) | 1)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }
    /// Uniform in `[0, n)` (`n > 0`).
    fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
    /// Uniform in `[lo, hi]`.
    fn range(&mut self, lo: u64, hi: u64) -> u64 {
        lo + self.below(hi - lo + 1)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len() as u64) as usize]
    }
}

/// One channel of a controller: what it measures, its valid range, and the range clean
/// values are drawn from.
#[derive(Clone, Copy)]
struct ChannelSpec {
    kind: Channel,
    min: f64,
    max: f64,
    clean: (f64, f64),
}

const fn spec(kind: Channel, min: f64, max: f64, lo: f64, hi: f64) -> ChannelSpec {
    ChannelSpec {
        kind,
        min,
        max,
        clean: (lo, hi),
    }
}

/// A controller as the firmware wires it behind the supervisor.
trait Plant<T: Scalar, const N: usize, const S: usize>: Clone {
    const NAME: &'static str;
    const PERIOD_US: u32;
    /// The largest torque limit drawn (N·m or N).
    const TORQUE_LIMIT: f64;
    fn channels() -> [ChannelSpec; S];
    /// The controller's command for valid channels (NaN when it reports a fault).
    fn control(&mut self, channels: &[T; S]) -> [T; N];
    /// The gravity-only safe command at `channels`.
    fn gravity(channels: &[T; S]) -> [T; N];
}

fn nan_if<T: Real, const N: usize>(fault: bool, command: [T; N]) -> [T; N] {
    if fault {
        [T::lit(f64::NAN); N]
    } else {
        command
    }
}

/// One control period of the balance controller (the firmware's exported function).
type BalanceStep<T> =
    fn(&mut BalanceController<cass5::Model<T>, 5>, &[T; 5], &[T; 5]) -> BalanceOutput<T, 5>;

/// The balance controller on `cass5`: 5 angles (Encoder) and 5 rates (Rate) → 5 torques.
#[derive(Clone)]
struct Balance<T: Scalar> {
    controller: BalanceController<cass5::Model<T>, 5>,
    step: BalanceStep<T>,
}

impl Balance<f32> {
    /// The firmware's controller and its exported period function.
    fn new() -> Self {
        Balance {
            controller: balance_controller_f32(13.0),
            step: exodyn_balance_step_f32,
        }
    }
}

impl Balance<f64> {
    /// The same controller in `f64`.
    fn new() -> Self {
        Balance {
            controller: balance_controller(13.0),
            step: |c, q, qd| c.step(&BalanceInput::upright(Vector::from(*q), Vector::from(*qd))),
        }
    }
}

fn split<T: Copy, const S: usize, const K: usize>(a: &[T; S], at: usize) -> [T; K] {
    core::array::from_fn(|i| a[at + i])
}

impl<T: Scalar> Plant<T, 5, 10> for Balance<T> {
    const NAME: &'static str = "balance";
    const PERIOD_US: u32 = 1000;
    const TORQUE_LIMIT: f64 = 26.0;
    fn channels() -> [ChannelSpec; 10] {
        core::array::from_fn(|i| {
            if i < 5 {
                spec(Channel::Encoder, -0.6, 0.6, -0.25, 0.25)
            } else {
                spec(Channel::Rate, -5.0, 5.0, -1.5, 1.5)
            }
        })
    }
    fn control(&mut self, ch: &[T; 10]) -> [T; 5] {
        let out = (self.step)(&mut self.controller, &split(ch, 0), &split(ch, 5));
        nan_if(out.fault.is_some(), out.total.into())
    }
    fn gravity(ch: &[T; 10]) -> [T; 5] {
        cass5::Model::<T>::new().gravity(&split(ch, 0))
    }
}

/// One tick of the aquatic emulator.
type AquaticStep<T> =
    fn(&mut AquaticEmulator<KongLeftLeg<T>, KongRightLeg<T>>, &AquaticInput<T>) -> AquaticOutput<T>;

/// Kong's emulator of both legs of `kong7`: 6 angles, 6 rates (left hip, knee, ankle,
/// then right) and the 2 feet's contact forces → 6 motor commands.
#[derive(Clone)]
struct Aquatic<T: Scalar> {
    emulator: AquaticEmulator<KongLeftLeg<T>, KongRightLeg<T>>,
    step: AquaticStep<T>,
}

impl Aquatic<f32> {
    fn new() -> Self {
        Aquatic {
            emulator: aquatic_emulator().unwrap(),
            step: exodyn_aquatic_tick_f32,
        }
    }
}

impl Aquatic<f64> {
    fn new() -> Self {
        Aquatic {
            emulator: aquatic_emulator().unwrap(),
            step: |e, input| e.step(input),
        }
    }
}

/// `kong7`'s body weight (N).
fn kong_weight() -> f64 {
    kong7::total_mass::<f64>() * 9.81
}

impl<T: Scalar> Plant<T, 6, 14> for Aquatic<T> {
    const NAME: &'static str = "aquatic";
    const PERIOD_US: u32 = 1000;
    const TORQUE_LIMIT: f64 = 150.0;
    fn channels() -> [ChannelSpec; 14] {
        // The emulator's own sensor bounds (`SensorLimits::for_body_weight`), so that
        // what the supervisor passes the emulator accepts; clean values from a sit-to-
        // stand and gait range.
        let deg = f64::to_radians;
        let angle = [
            (deg(-40.0), deg(140.0), -0.3, 1.5),
            (deg(-15.0), deg(160.0), 0.0, 1.8),
            (deg(-60.0), deg(45.0), -0.5, 0.5),
        ];
        let w = kong_weight();
        core::array::from_fn(|i| match i {
            0..=11 if i % 6 < 3 => {
                let (min, max, lo, hi) = angle[i % 3];
                spec(Channel::Encoder, min, max, lo, hi)
            }
            0..=11 => spec(Channel::Rate, -30.0, 30.0, -3.0, 3.0),
            _ => spec(Channel::Contact, -0.1 * w, 3.0 * w, 0.0, 1.2 * w),
        })
    }
    fn control(&mut self, ch: &[T; 14]) -> [T; 6] {
        let leg = |at: usize, contact: usize| LegSensors {
            angle: split(ch, at),
            rate: split(ch, at + 3),
            contact: ch[contact],
        };
        let input = AquaticInput {
            left: leg(0, 12),
            right: leg(6, 13),
        };
        let out = (self.step)(&mut self.emulator, &input);
        let (l, r) = (out.left.command, out.right.command);
        nan_if(out.fault.is_some(), [l[0], l[1], l[2], r[0], r[1], r[2]])
    }
    /// In the pool "gravity only" is the static part of the emulated load: both stance
    /// sub-models' buoyancy at the posture, at rest (no drag), Kong's `β_b = 0.3`.
    fn gravity(ch: &[T; 14]) -> [T; 6] {
        let zero = [T::lit(0.0); 3];
        let (Ok(left), Ok(right)) = (
            Leg::<_, _, 6, 3>::new(
                kong7::swing_left::Model::<T>::new(),
                kong7::stance_left::Model::new(),
                "hat",
            ),
            Leg::<_, _, 6, 3>::new(
                kong7::swing_right::Model::<T>::new(),
                kong7::stance_right::Model::new(),
                "hat",
            ),
        ) else {
            return [T::lit(f64::NAN); 6];
        };
        let beta = T::lit(0.3);
        let l = left
            .stance(&split(ch, 0), &zero, beta, DragMode::Exact)
            .buoyancy;
        let r = right
            .stance(&split(ch, 6), &zero, beta, DragMode::Exact)
            .buoyancy;
        [l[0], l[1], l[2], r[0], r[1], r[2]]
    }
}

/// One step of the PDRAMA filter: `z`, `u` in, the support force out.
type PdramaStep<T> = fn(&mut PdramaEkf<T>, &[T; 9], &[T; 6]) -> [T; 2];

/// Kamnik's PDRAMA filter: the 9 measurements `z` and the 6 loads `u` → the support
/// force `(f_y, f_z)`. No contact channel.
#[derive(Clone)]
struct Pdrama<T: Scalar> {
    filter: PdramaEkf<T>,
    step: PdramaStep<T>,
}

impl Pdrama<f32> {
    fn new() -> Self {
        Pdrama {
            filter: pdrama_filter(),
            step: exodyn_pdrama_step_f32,
        }
    }
}

impl Pdrama<f64> {
    fn new() -> Self {
        Pdrama {
            filter: pdrama_filter(),
            step: |filter, z, u| {
                let system = pdrama::System::<f64>::new();
                let _ = filter.predict(&system, u);
                filter.update_batch(&system, z, u, &[true; 9]);
                let x = filter.state();
                [x[5], x[6]]
            },
        }
    }
}

impl<T: Scalar> Plant<T, 2, 15> for Pdrama<T> {
    const NAME: &'static str = "pdrama";
    const PERIOD_US: u32 = 500;
    const TORQUE_LIMIT: f64 = 1500.0;
    fn channels() -> [ChannelSpec; 15] {
        // z: gyro, accelerometers, shoulder and hip forces, their moments; then u: hip
        // and shoulder forces, then moments (the firmware's ranges).
        core::array::from_fn(|i| match i {
            0 => spec(Channel::Rate, -10.0, 10.0, -1.0, 1.0),
            1 | 2 => spec(Channel::Load, -50.0, 50.0, -5.0, 5.0),
            3..=6 | 9..=12 => spec(Channel::Load, -2000.0, 2000.0, -500.0, 500.0),
            _ => spec(Channel::Load, -500.0, 500.0, -50.0, 50.0),
        })
    }
    fn control(&mut self, ch: &[T; 15]) -> [T; 2] {
        (self.step)(&mut self.filter, &split(ch, 0), &split(ch, 9))
    }
    /// The support force that holds the HAT at rest under the measured loads: rows 6–7
    /// of the generated `f` with no acceleration.
    fn gravity(ch: &[T; 15]) -> [T; 2] {
        let x = pdrama::f(
            &[T::lit(0.0); 7],
            &split(ch, 9),
            &pdrama::DEFAULT_PARAMETERS.map(T::lit),
        );
        [x[5], x[6]]
    }
}

/// The fault classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    /// No fault at all (patient torques below the threshold).
    Clean,
    /// NaN or ±∞ on random channels.
    NonFiniteSensor,
    /// Encoder, rate or load channels just outside their range, or far outside.
    OutOfRange,
    /// A contact channel with its HAL flag cleared, non-finite or out of range (only
    /// where a contact channel exists: the aquatic emulator).
    ContactDropout,
    /// The HAL flag cleared on an encoder, rate or load channel: the class of a dropout
    /// that applies to the controllers without a contact channel (and to the emulator's
    /// other channels).
    SensorFlagged,
    /// The previous timestamp repeated.
    RepeatedTimestamp,
    /// A timestamp behind the previous one, by 1 µs to 2^31 µs.
    BackwardsTimestamp,
    /// A gap longer than the period plus the tolerance.
    MissedTick,
    /// The patient's torque opposing the command beyond its threshold.
    Opposition,
    /// The controller returning NaN or ±∞.
    NonFiniteCommand,
    /// All of the sensor, timing and command faults at random, overlapping.
    Mixed,
}

const CLASSES: [Class; 11] = [
    Class::Clean,
    Class::NonFiniteSensor,
    Class::OutOfRange,
    Class::ContactDropout,
    Class::SensorFlagged,
    Class::RepeatedTimestamp,
    Class::BackwardsTimestamp,
    Class::MissedTick,
    Class::Opposition,
    Class::NonFiniteCommand,
    Class::Mixed,
];

/// What is done to one channel in one tick.
#[derive(Clone, Copy, Debug)]
enum Injection {
    /// The HAL flag cleared (the value may be anything).
    Flagged(f64),
    /// A non-finite value.
    NonFinite(f64),
    /// A finite value outside `[min, max]`.
    Outside(f64),
}

/// The timestamp of one tick, relative to the previous one.
#[derive(Clone, Copy, Debug)]
enum Gap {
    OnTime(u32),
    Repeated,
    Backwards(u32),
    Late(u32),
}

/// The plan of one tick.
#[derive(Clone, Debug)]
struct Tick {
    gap: Gap,
    channels: Vec<(usize, Injection)>,
    /// The controller's result replaced by a non-finite one: (output, value).
    command: Option<(usize, f64)>,
    /// Opposing joints (the patient's torque beyond the threshold, against the command).
    opposing: Vec<usize>,
    /// The patient estimate: none, one non-finite entry, or given.
    patient: PatientEstimate,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PatientEstimate {
    Given,
    Missing,
    NonFinite,
}

/// One random sequence: its configuration and plan.
struct Case<T, const N: usize, const S: usize> {
    config: SafetyConfig<T, N, S>,
    amplitude: f64,
    start_us: u32,
    ticks: Vec<Tick>,
}

/// Ticks from `onset` for `duration` ticks, clipped to the sequence.
fn bursts(rng: &mut Rng, len: usize, first: usize, max_duration: u64) -> Vec<usize> {
    let mut at = Vec::new();
    for _ in 0..rng.range(1, 3) {
        let onset = rng.range(first as u64, len as u64 - 1) as usize;
        let duration = rng.range(1, max_duration) as usize;
        at.extend(onset..(onset + duration).min(len));
    }
    at.sort_unstable();
    at.dedup();
    at
}

fn draw_case<T: Scalar, P: Plant<T, N, S>, const N: usize, const S: usize>(
    rng: &mut Rng,
    class: Class,
) -> Case<T, N, S> {
    let specs = P::channels();
    let period_us = P::PERIOD_US;
    let period = f64::from(period_us) * 1e-6;
    let torque_limit: [f64; N] = core::array::from_fn(|_| P::TORQUE_LIMIT * rng.uniform(0.1, 1.0));
    // A step per tick from 1 % of the limit (commands always rate-limited) to all of it.
    let rate_limit: [f64; N] =
        core::array::from_fn(|i| torque_limit[i] * rng.uniform(0.01, 1.0) / period);
    let opposition = (class == Class::Opposition || class == Class::Clean).then(|| Opposition {
        threshold: core::array::from_fn(|i| T::lit(torque_limit[i] * rng.uniform(0.05, 0.5))),
        ticks: rng.range(1, 4) as u32,
    });
    let config = SafetyConfig {
        torque_limit: torque_limit.map(T::lit),
        rate_limit: rate_limit.map(T::lit),
        period: T::lit(period),
        period_us,
        tick_tolerance_us: rng.range(0, u64::from(period_us / 2)) as u32,
        channels: specs.map(|s| s.kind),
        min: specs.map(|s| T::lit(s.min)),
        max: specs.map(|s| T::lit(s.max)),
        safe: rng.pick(&[
            SafeCommand::ZeroTorque,
            SafeCommand::GravityOnly,
            SafeCommand::Hold,
        ]),
        recovery_ticks: rng.pick(&[0, 1, 2, 3, 5, 8]),
        opposition,
    };
    let start_us = if rng.chance(0.3) {
        // Wraps inside the sequence.
        u32::MAX - rng.range(0, 40 * u64::from(period_us)) as u32
    } else {
        rng.u32()
    };
    let len = rng.range(24, 64) as usize;
    // How far from the middle of their clean range the clean values go: small ones keep
    // the commands inside the limits, large ones saturate them.
    let amplitude = rng.pick(&[0.02, 0.2, 1.0]);
    let deadline = period_us + config.tick_tolerance_us;
    let on_time = |rng: &mut Rng| {
        Gap::OnTime(rng.range(u64::from(period_us / 2), u64::from(deadline)) as u32)
    };
    let mut ticks: Vec<Tick> = (0..len)
        .map(|_| Tick {
            gap: on_time(rng),
            channels: Vec::new(),
            command: None,
            opposing: Vec::new(),
            patient: PatientEstimate::Given,
        })
        .collect();
    let contact: Vec<usize> = (0..S)
        .filter(|&i| specs[i].kind == Channel::Contact)
        .collect();
    let other: Vec<usize> = (0..S)
        .filter(|&i| specs[i].kind != Channel::Contact)
        .collect();
    let non_finite = |rng: &mut Rng| rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
    let outside = |rng: &mut Rng, s: &ChannelSpec| {
        let width = s.max - s.min;
        let by = match rng.below(3) {
            // Just outside (far enough to stay outside in f32).
            0 => 1e-5 * width + 1e-4 * s.max.abs().max(s.min.abs()),
            1 => width * rng.uniform(0.01, 10.0),
            _ => 1e30,
        };
        if rng.chance(0.5) {
            s.max + by
        } else {
            s.min - by
        }
    };
    let pick_some = |rng: &mut Rng, from: &[usize]| -> Vec<usize> {
        if from.is_empty() {
            return Vec::new();
        }
        let mut v: Vec<usize> = (0..rng.range(1, 3)).map(|_| rng.pick(from)).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let timing_gap = |rng: &mut Rng, c: Class| match c {
        Class::RepeatedTimestamp => Gap::Repeated,
        Class::BackwardsTimestamp => Gap::Backwards(match rng.below(3) {
            0 => 1,
            1 => rng.range(1, 20 * u64::from(period_us)) as u32,
            _ => rng.range(1, 1 << 31) as u32,
        }),
        _ => Gap::Late(match rng.below(3) {
            0 => deadline + 1,
            1 => deadline + rng.range(1, 20 * u64::from(period_us)) as u32,
            _ => rng.range(u64::from(deadline) + 1, (1 << 31) - 1) as u32,
        }),
    };
    // One injection per channel and tick (a flagged channel is not examined further, so
    // a second one on it would not be detected).
    let free = |tick: &Tick, from: &[usize]| -> Vec<usize> {
        from.iter()
            .copied()
            .filter(|i| tick.channels.iter().all(|(j, _)| j != i))
            .collect()
    };
    let channel_fault = |rng: &mut Rng, c: Class, tick: &mut Tick| match c {
        Class::NonFiniteSensor => {
            for i in pick_some(rng, &free(tick, &(0..S).collect::<Vec<_>>())) {
                tick.channels
                    .push((i, Injection::NonFinite(non_finite(rng))));
            }
        }
        Class::OutOfRange => {
            for i in pick_some(rng, &free(tick, &other)) {
                tick.channels
                    .push((i, Injection::Outside(outside(rng, &specs[i]))));
            }
        }
        Class::ContactDropout => {
            for i in pick_some(rng, &free(tick, &contact)) {
                let injection = match rng.below(3) {
                    0 => Injection::Flagged(rng.pick(&[0.0, f64::NAN, -1e30])),
                    1 => Injection::NonFinite(non_finite(rng)),
                    _ => Injection::Outside(outside(rng, &specs[i])),
                };
                tick.channels.push((i, injection));
            }
        }
        Class::SensorFlagged => {
            for i in pick_some(rng, &free(tick, &other)) {
                let v = rng.pick(&[0.0, f64::NAN, f64::INFINITY, 1e30]);
                tick.channels.push((i, Injection::Flagged(v)));
            }
        }
        _ => unreachable!(),
    };
    let command_fault = |rng: &mut Rng| Some((rng.below(N as u64) as usize, non_finite(rng)));
    match class {
        Class::Clean => {}
        Class::NonFiniteSensor
        | Class::OutOfRange
        | Class::ContactDropout
        | Class::SensorFlagged => {
            for k in bursts(rng, len, 0, 8) {
                channel_fault(rng, class, &mut ticks[k]);
            }
        }
        Class::RepeatedTimestamp | Class::BackwardsTimestamp | Class::MissedTick => {
            // The first frame has no previous timestamp to repeat or precede.
            for k in bursts(rng, len, 1, 6) {
                ticks[k].gap = timing_gap(rng, class);
            }
        }
        Class::NonFiniteCommand => {
            for k in bursts(rng, len, 0, 6) {
                ticks[k].command = command_fault(rng);
            }
        }
        Class::Opposition => {
            for k in bursts(rng, len, 0, 10) {
                ticks[k].opposing = pick_some(rng, &(0..N).collect::<Vec<_>>());
            }
            for t in &mut ticks {
                if rng.chance(0.08) {
                    t.patient = rng.pick(&[PatientEstimate::Missing, PatientEstimate::NonFinite]);
                }
            }
        }
        Class::Mixed => {
            let sensor = [
                Class::NonFiniteSensor,
                Class::OutOfRange,
                Class::ContactDropout,
                Class::SensorFlagged,
            ];
            for k in 0..len {
                let t = &mut ticks[k];
                for c in sensor {
                    if rng.chance(0.04) && (c != Class::ContactDropout || !contact.is_empty()) {
                        channel_fault(rng, c, t);
                    }
                }
                if k > 0 && rng.chance(0.08) {
                    let c = rng.pick(&[
                        Class::RepeatedTimestamp,
                        Class::BackwardsTimestamp,
                        Class::MissedTick,
                    ]);
                    t.gap = timing_gap(rng, c);
                }
                if rng.chance(0.06) {
                    t.command = command_fault(rng);
                }
            }
        }
    }
    Case {
        config,
        amplitude,
        start_us,
        ticks,
    }
}

/// The fault code the supervisor must detect for one channel injection.
fn channel_code(kind: Channel, injection: Injection) -> FaultCode {
    let contact = kind == Channel::Contact;
    match injection {
        Injection::Flagged(_) if contact => FaultCode::CONTACT_DROPOUT,
        Injection::Flagged(_) => FaultCode::SENSOR_INVALID,
        Injection::NonFinite(_) if contact => {
            FaultCode::NON_FINITE_SENSOR | FaultCode::CONTACT_DROPOUT
        }
        Injection::NonFinite(_) => FaultCode::NON_FINITE_SENSOR,
        Injection::Outside(_) if contact => FaultCode::CONTACT_DROPOUT,
        Injection::Outside(_) => FaultCode::OUT_OF_RANGE,
    }
}

/// The fault code of a frame stamped `now` after frames stamped `previous` and, the
/// last not stale, `reference`, with `stale_run` stale frames since (module docs,
/// "Timestamps"); `None` before the first frame.
fn timing_code(
    now: u32,
    before: Option<(u32, u32, u64)>,
    period_us: u32,
    deadline: u32,
) -> FaultCode {
    let Some((previous, reference, stale_run)) = before else {
        return FaultCode::NONE;
    };
    let gap = now.wrapping_sub(previous);
    if gap == 0 || gap >= 1 << 31 || now == reference {
        return FaultCode::STALE_TIMESTAMP;
    }
    if gap <= deadline {
        return FaultCode::NONE;
    }
    let since = now.wrapping_sub(reference);
    if since < 1 << 31 && u64::from(since) <= u64::from(deadline) + stale_run * u64::from(period_us)
    {
        FaultCode::NONE
    } else {
        FaultCode::MISSED_TICK
    }
}

/// The rules of the module docs, tracked from the plan: one latch and one clean-tick
/// count per cause bit.
struct Oracle<T, const N: usize, const S: usize> {
    recovery: u32,
    latched: u32,
    clean: [u32; 32],
    opposing: u32,
    hold: [T; N],
    last_valid: Option<[T; S]>,
}

const INPUT: u32 = FaultCode::CHANNELS.bits() | FaultCode::TIMING.bits();
const OPP: u32 = FaultCode::OPPOSITION.bits();

impl<T: Scalar, const N: usize, const S: usize> Oracle<T, N, S> {
    fn observe(&mut self, checked: u32, present: u32) {
        for b in 0..32 {
            let cause = 1u32 << b;
            if checked & cause == 0 {
                continue;
            }
            if present & cause != 0 {
                self.latched |= cause;
                self.clean[b] = 0;
            } else if self.latched & cause != 0 {
                self.clean[b] += 1;
                if self.clean[b] > self.recovery {
                    self.latched &= !cause;
                }
            }
        }
    }
}

/// What the injection suite counted, to prove every class was exercised.
#[derive(Default, Debug)]
struct Tally {
    ticks: u64,
    injected: u64,
    detected: [u64; 32],
    recoveries: u64,
    cut_offs: u64,
    rate_limited: u64,
    saturated: u64,
}

fn tolerance<T: Real>() -> f64 {
    if core::mem::size_of::<T>() == 4 {
        f64::from(f32::EPSILON)
    } else {
        f64::EPSILON
    }
}

/// Runs one case and checks every tick.
fn run_case<T: Scalar, P: Plant<T, N, S>, const N: usize, const S: usize>(
    plant: &P,
    case: &Case<T, N, S>,
    rng: &mut Rng,
    what: &str,
    tally: &mut Tally,
) {
    let c = &case.config;
    let specs = P::channels();
    let mut supervisor = Supervisor::new(*c).unwrap_or_else(|e| panic!("{what}: {e}"));
    let mut plant = plant.clone();
    let mut oracle = Oracle::<T, N, S> {
        recovery: c.recovery_ticks,
        latched: 0,
        clean: [0; 32],
        opposing: 0,
        hold: [T::lit(0.0); N],
        last_valid: None,
    };
    let eps = tolerance::<T>();
    let limit = c.torque_limit.map(|v| v.to_f64());
    let step = core::array::from_fn::<f64, N, _>(|i| c.rate_limit[i].to_f64() * c.period.to_f64());
    let mut previous = [T::lit(0.0); N];
    let mut now = case.start_us;
    // The previous stamp, the last one not stale, and the stale frames since.
    let mut clock: Option<(u32, u32, u64)> = None;
    for (k, plan) in case.ticks.iter().enumerate() {
        let at = format!("{what}, tick {k}");
        // The frame: clean values (sometimes exactly at the range's ends), then the plan.
        let mut channels: [f64; S] = core::array::from_fn(|i| {
            let s = &specs[i];
            match rng.below(50) {
                0 => s.min,
                1 => s.max,
                _ => {
                    let mid = 0.5 * (s.clean.0 + s.clean.1);
                    let half = 0.5 * (s.clean.1 - s.clean.0) * case.amplitude;
                    rng.uniform(mid - half, mid + half)
                }
            }
        });
        let mut valid = Frame::<T, S>::ALL_VALID;
        let mut expected = 0u32;
        for &(i, injection) in &plan.channels {
            match injection {
                Injection::Flagged(v) => {
                    valid &= !(1 << i);
                    channels[i] = v;
                }
                Injection::NonFinite(v) | Injection::Outside(v) => channels[i] = v,
            }
            expected |= channel_code(specs[i].kind, injection).bits();
        }
        now = match plan.gap {
            Gap::OnTime(g) | Gap::Late(g) => now.wrapping_add(g),
            Gap::Repeated => now,
            Gap::Backwards(d) => now.wrapping_sub(d),
        };
        let frame = Frame {
            timestamp: Timestamp::from_micros(now),
            channels: channels.map(T::lit),
            valid,
        };
        let timing = timing_code(now, clock, c.period_us, c.period_us + c.tick_tolerance_us);
        clock = Some(match clock {
            Some((_, reference, stale_run)) if timing == FaultCode::STALE_TIMESTAMP => {
                (now, reference, stale_run + 1)
            }
            _ => (now, now, 0),
        });
        expected |= timing.bits();
        // The oracle, up to the controller.
        let input = expected;
        let before = oracle.latched & !OPP;
        oracle.observe(INPUT, input);
        if input == 0 {
            oracle.last_valid = Some(frame.channels);
        }
        let expect_called = oracle.latched & INPUT == 0;
        // The patient: opposing the command the controller will ask for (previewed on a
        // copy), or below the threshold.
        let preview = (expect_called && !plan.opposing.is_empty())
            .then(|| plant.clone().control(&frame.channels));
        let patient: Option<[T; N]> = c.opposition.as_ref().and_then(|o| {
            let mut p: [T; N] = core::array::from_fn(|i| {
                T::lit(o.threshold[i].to_f64() * rng.uniform(-0.95, 0.95))
            });
            for &i in &plan.opposing {
                let against = preview.map_or(1.0, |c| -c[i].to_f64().signum());
                p[i] = T::lit(against * o.threshold[i].to_f64() * rng.uniform(1.05, 3.0));
            }
            match plan.patient {
                PatientEstimate::Given => Some(p),
                PatientEstimate::Missing => None,
                PatientEstimate::NonFinite => {
                    p[rng.below(N as u64) as usize] = T::lit(f64::NAN);
                    Some(p)
                }
            }
        });
        // The controller, wrapped: it must only ever see valid channels.
        let mut requested = None;
        let out = supervisor.step(
            &frame,
            |ch| {
                for i in 0..S {
                    let v = ch[i].to_f64();
                    assert!(
                        valid & (1 << i) != 0
                            && v.is_finite()
                            && v >= c.min[i].to_f64()
                            && v <= c.max[i].to_f64(),
                        "{at}: the controller saw channel {i} = {v}"
                    );
                }
                let mut command = plant.control(ch);
                if let Some((i, v)) = plan.command {
                    command[i] = T::lit(v);
                }
                requested = Some(command);
                command
            },
            P::gravity,
            patient.as_ref(),
        );
        assert_eq!(
            requested.is_some(),
            expect_called,
            "{at}: controller called"
        );
        // The oracle, from the controller on.
        let mut present = 0u32;
        if let Some(r) = requested {
            if r.iter().any(|v| !v.is_finite()) {
                present = FaultCode::NON_FINITE_COMMAND.bits();
            }
            oracle.observe(FaultCode::NON_FINITE_COMMAND.bits(), present);
        }
        expected |= present;
        let unsafe_now = oracle.latched & !OPP;
        if before == 0 && unsafe_now != 0 {
            oracle.hold = previous;
        }
        let (mut target, mut source) = match requested {
            Some(r) if unsafe_now == 0 => (r, CommandSource::Controller),
            _ => match c.safe {
                SafeCommand::ZeroTorque => ([T::lit(0.0); N], CommandSource::Safe),
                SafeCommand::Hold => (oracle.hold, CommandSource::Safe),
                SafeCommand::GravityOnly => match oracle.last_valid.map(|ch| P::gravity(&ch)) {
                    Some(g) if g.iter().all(|v| v.is_finite()) => (g, CommandSource::Safe),
                    _ => ([T::lit(0.0); N], CommandSource::ZeroFallback),
                },
            },
        };
        if let (Some(o), Some(p)) = (
            &c.opposition,
            patient.filter(|p| p.iter().all(|v| v.is_finite())),
        ) {
            let opposes = (0..N).any(|i| {
                let (p, t) = (p[i].to_f64(), target[i].to_f64());
                ((p > 0.0 && t < 0.0) || (p < 0.0 && t > 0.0)) && p.abs() > o.threshold[i].to_f64()
            });
            oracle.opposing = if opposes { oracle.opposing + 1 } else { 0 };
            let detected = oracle.opposing >= o.ticks;
            if detected {
                expected |= OPP;
            }
            if !opposes || detected || oracle.latched & OPP != 0 {
                oracle.observe(OPP, if opposes { OPP } else { 0 });
            }
        }
        if oracle.latched & OPP != 0 {
            target = [T::lit(0.0); N];
            source = CommandSource::CutOff;
            tally.cut_offs += 1;
        }
        // Every tick: the fault code names exactly the injected causes, the latch holds
        // them for exactly `recovery_ticks` clean ticks.
        assert_eq!(out.fault.bits(), expected, "{at}: fault detected");
        assert_eq!(out.latched.bits(), oracle.latched, "{at}: fault latched");
        assert_eq!(supervisor.fault(), out.latched, "{at}");
        assert_eq!(out.source, source, "{at}: command source");
        if plan.channels.is_empty()
            && plan.command.is_none()
            && matches!(plan.gap, Gap::OnTime(_))
            && plan.opposing.is_empty()
        {
            assert!(out.fault.is_empty(), "{at}: spurious {:?}", out.fault);
        } else {
            tally.injected += 1;
        }
        if before != 0 && oracle.latched & !OPP == 0 {
            tally.recoveries += 1;
        }
        for b in 0..32 {
            tally.detected[b] += u64::from(expected & (1 << b) != 0);
        }
        // Every tick: finite, within the limit, within the rate limit, and where the
        // source and the limits put it.
        for i in 0..N {
            let (now_i, before_i) = (out.command[i].to_f64(), previous[i].to_f64());
            assert!(now_i.is_finite(), "{at}: command {i} = {now_i}");
            assert!(
                now_i.abs() <= limit[i] * (1.0 + eps),
                "{at}: |command {i}| = {now_i} > {}",
                limit[i]
            );
            let slack = 4.0 * eps * (limit[i] + step[i]);
            assert!(
                (now_i - before_i).abs() <= step[i] + slack,
                "{at}: command {i} moved {} > {}",
                now_i - before_i,
                step[i]
            );
            let t = target[i].to_f64().clamp(-limit[i], limit[i]);
            let want =
                (before_i + (t - before_i).clamp(-step[i], step[i])).clamp(-limit[i], limit[i]);
            assert!(
                (now_i - want).abs() <= slack,
                "{at}: command {i} = {now_i}, expected {want} ({source:?} {t})"
            );
        }
        tally.saturated += u64::from(out.saturated != 0);
        tally.rate_limited += u64::from(out.rate_limited != 0);
        assert_eq!(supervisor.last_command(), out.command);
        previous = out.command;
        tally.ticks += 1;
    }
}

/// Every class, `cases` sequences each, against one controller.
fn campaign<T: Scalar, P: Plant<T, N, S>, const N: usize, const S: usize>(
    plant: &P,
    seed: u64,
    cases: u64,
) -> Tally {
    let has_contact = P::channels().iter().any(|s| s.kind == Channel::Contact);
    let mut tally = Tally::default();
    for (c, &class) in CLASSES.iter().enumerate() {
        if class == Class::ContactDropout && !has_contact {
            // No contact channel on this controller: its dropout is `SensorFlagged`.
            continue;
        }
        let before = tally.detected;
        for case in 0..cases {
            let mut rng = Rng::new(seed ^ ((c as u64) << 32) ^ case);
            let plan = draw_case::<T, P, N, S>(&mut rng, class);
            let what = format!(
                "{} ({}), {class:?} case {case}",
                P::NAME,
                core::any::type_name::<T>()
            );
            run_case(plant, &plan, &mut rng, &what, &mut tally);
        }
        // The class was detected (a clean class detects nothing).
        let cause = match class {
            Class::Clean => None,
            Class::NonFiniteSensor => Some(FaultCode::NON_FINITE_SENSOR),
            Class::OutOfRange => Some(FaultCode::OUT_OF_RANGE),
            Class::ContactDropout => Some(FaultCode::CONTACT_DROPOUT),
            Class::SensorFlagged => Some(FaultCode::SENSOR_INVALID),
            Class::RepeatedTimestamp | Class::BackwardsTimestamp => {
                Some(FaultCode::STALE_TIMESTAMP)
            }
            Class::MissedTick => Some(FaultCode::MISSED_TICK),
            Class::Opposition => Some(FaultCode::OPPOSITION),
            Class::NonFiniteCommand | Class::Mixed => Some(FaultCode::NON_FINITE_COMMAND),
        };
        let counts: Vec<u64> = (0..32).map(|b| tally.detected[b] - before[b]).collect();
        match cause {
            None => assert!(
                counts.iter().all(|&n| n == 0),
                "{} {class:?}: {counts:?}",
                P::NAME
            ),
            Some(code) => {
                let b = code.bits().trailing_zeros() as usize;
                assert!(counts[b] > 0, "{} {class:?}: never detected", P::NAME);
            }
        }
    }
    assert!(
        tally.recoveries > 0 && tally.cut_offs > 0,
        "{}: {tally:?}",
        P::NAME
    );
    assert!(
        tally.rate_limited > 0 && tally.saturated > 0,
        "{}: {tally:?}",
        P::NAME
    );
    tally
}

/// Sequences per class and controller in `f32` (the firmware's precision), and in
/// `f64` (fewer: the same code, monomorphised again).
const CASES_F32: u64 = 300;
const CASES_F64: u64 = 100;
/// The filter's step costs most in a debug build (a batch update with a 9×9 `L D Lᵀ`).
const CASES_PDRAMA_F64: u64 = 40;

#[test]
fn balance_controller_f32_under_fault_injection() {
    campaign(&Balance::<f32>::new(), 0xBA1A, CASES_F32);
}

#[test]
fn balance_controller_f64_under_fault_injection() {
    campaign(&Balance::<f64>::new(), 0xBA1A_0064, CASES_F64);
}

#[test]
fn aquatic_emulator_f32_under_fault_injection() {
    campaign(&Aquatic::<f32>::new(), 0xA0A7, CASES_F32);
}

#[test]
fn aquatic_emulator_f64_under_fault_injection() {
    campaign(&Aquatic::<f64>::new(), 0xA0A7_0064, CASES_F64);
}

#[test]
fn pdrama_filter_f32_under_fault_injection() {
    campaign(&Pdrama::<f32>::new(), 0x9D7A, CASES_F32);
}

#[test]
fn pdrama_filter_f64_under_fault_injection() {
    campaign(&Pdrama::<f64>::new(), 0x9D7A_0064, CASES_PDRAMA_F64);
}
