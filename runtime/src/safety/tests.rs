//! Unit tests of the safety layer on a small configuration: two outputs, one channel of
//! each kind.

use super::*;

const ENC: usize = 0;
const RATE: usize = 1;
const CONTACT: usize = 2;
const LOAD: usize = 3;
const PERIOD_US: u32 = 1000;

/// Two outputs limited to ±10 with a rate limit of 2 per tick; an encoder in [−1, 1], a
/// rate in [−5, 5], a contact force in [0, 800], a load in [−100, 100].
fn config(safe: SafeCommand, recovery_ticks: u32) -> SafetyConfig<f64, 2, 4> {
    SafetyConfig {
        torque_limit: [10.0, 10.0],
        rate_limit: [2000.0, 2000.0],
        period: 1e-3,
        period_us: PERIOD_US,
        tick_tolerance_us: 100,
        channels: [
            Channel::Encoder,
            Channel::Rate,
            Channel::Contact,
            Channel::Load,
        ],
        min: [-1.0, -5.0, 0.0, -100.0],
        max: [1.0, 5.0, 800.0, 100.0],
        safe,
        recovery_ticks,
        opposition: None,
    }
}

fn supervisor(safe: SafeCommand, recovery_ticks: u32) -> Supervisor<f64, 2, 4> {
    Supervisor::new(config(safe, recovery_ticks)).unwrap()
}

const CLEAN: [f64; 4] = [0.1, 0.2, 300.0, 5.0];

/// A test bench: the supervisor, its clock, and what the controller was called with.
struct Bench {
    s: Supervisor<f64, 2, 4>,
    now: u32,
    calls: u32,
}

impl Bench {
    fn new(s: Supervisor<f64, 2, 4>) -> Self {
        Bench {
            s,
            now: 0,
            calls: 0,
        }
    }

    /// One tick `PERIOD_US` after the previous one; the controller asks for `request`, the
    /// gravity closure returns `10 ·` the encoder and `−10 ·` the load / 100.
    fn tick_with(
        &mut self,
        channels: [f64; 4],
        valid: u32,
        request: [f64; 2],
        patient: Option<&[f64; 2]>,
    ) -> Supervised<f64, 2> {
        self.now = self.now.wrapping_add(PERIOD_US);
        self.frame(self.now, channels, valid, request, patient)
    }

    fn frame(
        &mut self,
        timestamp_us: u32,
        channels: [f64; 4],
        valid: u32,
        request: [f64; 2],
        patient: Option<&[f64; 2]>,
    ) -> Supervised<f64, 2> {
        let frame = Frame {
            timestamp: Timestamp::from_micros(timestamp_us),
            channels,
            valid,
        };
        let calls = &mut self.calls;
        self.s.step(
            &frame,
            |c| {
                *calls += 1;
                assert!(c.iter().all(|v| v.is_finite()), "the controller saw {c:?}");
                request
            },
            |c| [10.0 * c[ENC], -c[LOAD] / 10.0],
            patient,
        )
    }

    fn tick(&mut self, channels: [f64; 4], request: [f64; 2]) -> Supervised<f64, 2> {
        self.tick_with(channels, Frame::<f64, 4>::ALL_VALID, request, None)
    }

    fn clean(&mut self) -> Supervised<f64, 2> {
        self.tick(CLEAN, [1.0, -1.0])
    }
}

fn with(i: usize, v: f64) -> [f64; 4] {
    let mut c = CLEAN;
    c[i] = v;
    c
}

#[test]
fn a_clean_run_follows_the_controller_through_the_limits() {
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 3));
    // The first frame has no previous timestamp; the command ramps from zero.
    let o = b.tick(CLEAN, [5.0, -30.0]);
    assert_eq!(o.fault, FaultCode::NONE);
    assert_eq!(o.latched, FaultCode::NONE);
    assert_eq!(o.source, CommandSource::Controller);
    assert_eq!(o.command, [2.0, -2.0]);
    assert_eq!((o.saturated, o.rate_limited, o.limited), (0b10, 0b11, 0b11));
    let o = b.tick(CLEAN, [5.0, -30.0]);
    assert_eq!(o.command, [4.0, -4.0]);
    let o = b.tick(CLEAN, [5.0, -30.0]);
    assert_eq!(o.command, [5.0, -6.0]);
    assert_eq!((o.saturated, o.rate_limited), (0b10, 0b10));
    for _ in 0..3 {
        b.tick(CLEAN, [5.0, -30.0]);
    }
    let o = b.tick(CLEAN, [5.0, -30.0]);
    assert_eq!(o.command, [5.0, -10.0]);
    assert_eq!((o.saturated, o.rate_limited), (0b10, 0));
    assert_eq!(b.s.last_command(), [5.0, -10.0]);
    assert_eq!(b.calls, 7);
    // Values at the ends of the ranges are valid.
    let o = b.tick([1.0, -5.0, 800.0, 100.0], [0.0, 0.0]);
    assert_eq!(o.fault, FaultCode::NONE);
    let o = b.tick([-1.0, 5.0, 0.0, -100.0], [0.0, 0.0]);
    assert_eq!(o.fault, FaultCode::NONE);
}

#[test]
fn every_channel_fault_is_named_in_the_tick_it_occurs() {
    let all = Frame::<f64, 4>::ALL_VALID;
    let cases: [([f64; 4], u32, FaultCode); 14] = [
        (with(ENC, f64::NAN), all, FaultCode::NON_FINITE_SENSOR),
        (with(RATE, f64::INFINITY), all, FaultCode::NON_FINITE_SENSOR),
        (
            with(LOAD, f64::NEG_INFINITY),
            all,
            FaultCode::NON_FINITE_SENSOR,
        ),
        (with(ENC, 1.0 + 1e-9), all, FaultCode::OUT_OF_RANGE),
        (with(ENC, -1e30), all, FaultCode::OUT_OF_RANGE),
        (with(RATE, 5.5), all, FaultCode::OUT_OF_RANGE),
        (with(LOAD, -100.1), all, FaultCode::OUT_OF_RANGE),
        (CLEAN, all & !(1 << CONTACT), FaultCode::CONTACT_DROPOUT),
        (
            with(CONTACT, f64::NAN),
            all,
            FaultCode::CONTACT_DROPOUT | FaultCode::NON_FINITE_SENSOR,
        ),
        (with(CONTACT, -1.0), all, FaultCode::CONTACT_DROPOUT),
        (with(CONTACT, 801.0), all, FaultCode::CONTACT_DROPOUT),
        (CLEAN, all & !(1 << ENC), FaultCode::SENSOR_INVALID),
        // A channel the HAL flags invalid is not examined further.
        (
            with(LOAD, f64::NAN),
            all & !(1 << LOAD),
            FaultCode::SENSOR_INVALID,
        ),
        (
            [f64::NAN, 9.0, -5.0, 5.0],
            all,
            FaultCode::NON_FINITE_SENSOR | FaultCode::OUT_OF_RANGE | FaultCode::CONTACT_DROPOUT,
        ),
    ];
    for (k, (channels, valid, want)) in cases.into_iter().enumerate() {
        let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 2));
        b.clean();
        b.clean();
        let o = b.tick_with(channels, valid, [1.0, -1.0], None);
        assert_eq!(o.fault, want, "case {k}");
        assert_eq!(o.latched, want, "case {k}");
        assert_eq!(b.s.fault(), want, "case {k}");
        assert_eq!(o.source, CommandSource::Safe, "case {k}");
        // The command starts towards zero in the same tick.
        assert_eq!(o.command, [0.0, 0.0], "case {k}");
        assert_eq!(b.calls, 2, "case {k}: the controller saw the faulty frame");
        let bad = (0..4).filter(|&i| channels[i] != CLEAN[i] || valid & (1 << i) == 0);
        assert_eq!(o.channels, bad.fold(0, |m, i| m | 1 << i), "case {k}");
    }
}

#[test]
fn timestamps_repeated_backwards_or_late_are_faults_and_the_wrap_is_not() {
    let check = |start: u32, gaps: &[u32], want: &[FaultCode]| {
        let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 0));
        let mut t = start;
        let o = b.frame(t, CLEAN, 0b1111, [0.0; 2], None);
        assert_eq!(o.fault, FaultCode::NONE, "the first frame");
        for (k, (&gap, &want)) in gaps.iter().zip(want).enumerate() {
            t = t.wrapping_add(gap);
            let o = b.frame(t, CLEAN, 0b1111, [0.0; 2], None);
            assert_eq!(o.fault, want, "start {start}, gap {k} ({gap} µs)");
        }
    };
    let none = FaultCode::NONE;
    let stale = FaultCode::STALE_TIMESTAMP;
    let missed = FaultCode::MISSED_TICK;
    // On time, early, at the deadline, just after it.
    check(
        0,
        &[1000, 1, 1100, 1101, 1000],
        &[none, none, none, missed, none],
    );
    // Repeated, backwards by 1 µs, by 2^31 µs, forward by 2^31 − 1 (late).
    let back = |d: u32| d.wrapping_neg();
    check(
        5000,
        &[0, 1000, back(1), back(1 << 31), (1 << 31) - 1, 1000],
        &[stale, none, stale, stale, missed, none],
    );
    // Across u32::MAX: the wrap is an ordinary gap, in both directions of the check.
    check(u32::MAX - 1500, &[1000, 1000, 1000, 900], &[none; 4]);
    check(u32::MAX, &[1, 1000], &[none, none]);
    // (2106 µs after the stale frame: 2101 after the last good one.)
    check(u32::MAX - 10, &[back(5), 2106], &[stale, missed]);
    // A stale frame still stood for a period: after k of them the deadline is k
    // periods later (a repeated stamp is not followed by a false missed tick).
    check(0, &[1000, 0, 2000, 1000], &[none, stale, none, none]);
    check(
        0,
        &[1000, 0, 0, 3100, 1101],
        &[none, stale, stale, none, missed],
    );
    check(0, &[0, 2101], &[stale, missed]);
    // One stamp glitching 1 ms backwards, then the clock as before: on time against
    // the last good frame; a restart (the clock going on from the new value) too.
    check(
        0,
        &[1000, back(1000), 2000, 1000],
        &[none, stale, none, none],
    );
    check(
        0,
        &[1000, back(1000), 900, 1000],
        &[none, stale, none, none],
    );
    // ... but a frame back at the last good stamp (5000, 3000, 5000) is stale.
    check(5000, &[back(2000), 2000, 1000], &[stale, stale, none]);
    // A sensor clock that restarts costs one stale tick; a single glitch backwards is
    // stale, and the jump forward after it on time if it is on time after the last
    // good frame (1000 µs here), late if not (3200 µs).
    check(1 << 20, &[back(1 << 19), 1000, 1000], &[stale, none, none]);
    check(1 << 20, &[back(3000), 4000, 1000], &[stale, none, none]);
    check(1 << 20, &[back(3000), 6200, 1000], &[stale, missed, none]);
}

#[test]
fn a_latched_fault_clears_after_exactly_recovery_ticks_clean_ticks() {
    for recovery in [0, 1, 3, 7] {
        let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, recovery));
        b.clean();
        let o = b.tick(with(ENC, 2.0), [1.0, -1.0]);
        assert_eq!(o.fault, FaultCode::OUT_OF_RANGE);
        for k in 0..recovery {
            let calls = b.calls;
            let o = b.clean();
            assert_eq!(o.fault, FaultCode::NONE);
            assert_eq!(
                o.latched,
                FaultCode::OUT_OF_RANGE,
                "R = {recovery}, clean tick {k}"
            );
            assert_eq!(o.source, CommandSource::Safe);
            assert_eq!(b.calls, calls, "controller called while latched");
        }
        let calls = b.calls;
        let o = b.clean();
        assert_eq!(o.latched, FaultCode::NONE, "R = {recovery}");
        assert_eq!(o.source, CommandSource::Controller);
        assert_eq!(b.calls, calls + 1);
    }
    // A fault during recovery restarts the count; each cause recovers on its own.
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 2));
    b.clean();
    b.tick(with(ENC, f64::NAN), [0.0; 2]);
    b.clean();
    let o = b.tick(with(RATE, 99.0), [0.0; 2]);
    assert_eq!(o.fault, FaultCode::OUT_OF_RANGE);
    assert_eq!(
        o.latched,
        FaultCode::OUT_OF_RANGE | FaultCode::NON_FINITE_SENSOR
    );
    // The NaN's count went on through the range fault: it clears on its third clean tick.
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::OUT_OF_RANGE);
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::OUT_OF_RANGE);
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::NONE);
    assert_eq!(o.source, CommandSource::Controller);
    // recovery_ticks = u32::MAX never recovers, and nothing overflows.
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, u32::MAX));
    b.tick(with(ENC, 2.0), [0.0; 2]);
    for _ in 0..10 {
        assert_eq!(b.clean().latched, FaultCode::OUT_OF_RANGE);
    }
}

#[test]
fn zero_torque_ramps_down_and_back_through_the_rate_limit() {
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 1));
    for _ in 0..5 {
        b.tick(CLEAN, [7.0, -9.0]);
    }
    assert_eq!(b.s.last_command(), [7.0, -9.0]);
    let o = b.tick(with(RATE, f64::NAN), [7.0, -9.0]);
    assert_eq!(o.command, [5.0, -7.0]);
    assert_eq!(o.rate_limited, 0b11);
    let o = b.clean();
    assert_eq!(o.command, [3.0, -5.0]);
    // Recovered: back towards the controller's command, at the rate limit.
    let o = b.tick(CLEAN, [7.0, -9.0]);
    assert_eq!(o.source, CommandSource::Controller);
    assert_eq!(o.command, [5.0, -7.0]);
}

#[test]
fn gravity_only_uses_the_last_valid_frame_and_falls_back_to_zero() {
    let mut b = Bench::new(supervisor(SafeCommand::GravityOnly, 2));
    // No valid frame yet: zero.
    let o = b.tick(with(ENC, f64::NAN), [3.0, 3.0]);
    assert_eq!(o.source, CommandSource::ZeroFallback);
    assert_eq!(o.command, [0.0, 0.0]);
    for _ in 0..4 {
        b.tick([0.5, 0.0, 300.0, 20.0], [0.0, 0.0]);
    }
    // g = [10 · 0.5, −20 / 10] from the last valid frame, not the faulty one.
    let o = b.tick([f64::NAN, 0.0, 300.0, 90.0], [0.0, 0.0]);
    assert_eq!(o.source, CommandSource::Safe);
    assert_eq!(o.command, [2.0, -2.0]);
    let o = b.tick_with(CLEAN, 0, [0.0, 0.0], None);
    assert_eq!(o.command, [4.0, -2.0]);
    // A clean frame during the recovery is the new last valid one.
    let o = b.tick([0.6, 0.0, 300.0, 20.0], [0.0, 0.0]);
    assert_eq!(
        o.latched,
        FaultCode::NON_FINITE_SENSOR | FaultCode::SENSOR_INVALID | FaultCode::CONTACT_DROPOUT
    );
    assert_eq!(o.command, [6.0, -2.0]);
    // A non-finite gravity falls back to zero torque, still rate-limited.
    let mut b = Bench::new(supervisor(SafeCommand::GravityOnly, 2));
    for _ in 0..5 {
        b.tick(CLEAN, [8.0, 8.0]);
    }
    let frame = Frame::new(
        Timestamp::from_micros(b.now.wrapping_add(PERIOD_US)),
        with(ENC, f64::NAN),
    );
    let o = b.s.step(&frame, |_| [0.0; 2], |_| [f64::NAN, 1.0], None);
    assert_eq!(o.source, CommandSource::ZeroFallback);
    assert_eq!(o.command, [6.0, 6.0]);
    let o = b.s.step_without_frame(|_| [f64::INFINITY, 1.0]);
    assert_eq!(o.source, CommandSource::ZeroFallback);
    assert_eq!(o.command, [4.0, 4.0]);
}

#[test]
fn hold_keeps_the_last_command_issued_before_the_fault() {
    let mut b = Bench::new(supervisor(SafeCommand::Hold, 1));
    for _ in 0..2 {
        b.tick(CLEAN, [9.0, -3.0]);
    }
    // Mid-ramp: the command issued was [4, −3].
    assert_eq!(b.s.last_command(), [4.0, -3.0]);
    let o = b.tick(with(CONTACT, 2000.0), [9.0, -3.0]);
    assert_eq!(o.fault, FaultCode::CONTACT_DROPOUT);
    assert_eq!(o.command, [4.0, -3.0]);
    // A second fault while latched holds the same value.
    let o = b.tick(with(ENC, 5.0), [9.0, -3.0]);
    assert_eq!(o.command, [4.0, -3.0]);
    let o = b.clean();
    assert_eq!(o.command, [4.0, -3.0]);
    let o = b.tick(CLEAN, [9.0, -3.0]);
    assert_eq!(o.source, CommandSource::Controller);
    assert_eq!(o.command, [6.0, -3.0]);
}

#[test]
fn a_non_finite_command_is_a_fault_and_recovers_when_finite_again() {
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 2));
    b.tick(CLEAN, [1.0, 1.0]);
    let o = b.tick(CLEAN, [f64::NAN, 1.0]);
    assert_eq!(o.fault, FaultCode::NON_FINITE_COMMAND);
    assert_eq!(o.source, CommandSource::Safe);
    assert_eq!(o.command, [0.0, 0.0]);
    // The controller is still called (its input is valid) but not used.
    let calls = b.calls;
    let o = b.tick(CLEAN, [3.0, 3.0]);
    assert_eq!(
        (o.fault, o.latched),
        (FaultCode::NONE, FaultCode::NON_FINITE_COMMAND)
    );
    assert_eq!(o.command, [0.0, 0.0]);
    let o = b.tick(CLEAN, [3.0, f64::NEG_INFINITY]);
    assert_eq!(o.fault, FaultCode::NON_FINITE_COMMAND);
    b.tick(CLEAN, [3.0, 3.0]);
    b.tick(CLEAN, [3.0, 3.0]);
    let o = b.tick(CLEAN, [3.0, 3.0]);
    assert_eq!(o.latched, FaultCode::NONE);
    assert_eq!(o.command, [2.0, 2.0]);
    assert_eq!(b.calls, calls + 5);
    // While a sensor fault keeps the controller from being called, its count waits.
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 1));
    b.tick(CLEAN, [f64::NAN, 0.0]);
    b.tick(with(ENC, 9.0), [0.0, 0.0]);
    let o = b.clean();
    assert_eq!(
        o.latched,
        FaultCode::NON_FINITE_COMMAND | FaultCode::OUT_OF_RANGE
    );
    let o = b.clean();
    assert_eq!(
        o.latched,
        FaultCode::NON_FINITE_COMMAND,
        "first tick called"
    );
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::NONE);
}

#[test]
fn opposition_cuts_authority_and_recovers_when_absent() {
    let mut c = config(SafeCommand::GravityOnly, 2);
    c.opposition = Some(Opposition {
        threshold: [3.0, 3.0],
        ticks: 3,
    });
    let mut b = Bench::new(Supervisor::new(c).unwrap());
    let all = Frame::<f64, 4>::ALL_VALID;
    let request = [8.0, -8.0];
    for _ in 0..4 {
        b.tick_with(CLEAN, all, request, None);
    }
    assert_eq!(b.s.last_command(), [8.0, -8.0]);
    // Same sign, or below the threshold, or NaN, or no estimate: no opposition.
    for p in [
        [5.0, -5.0],
        [-3.0, 3.0],
        [f64::NAN, 9.0],
        [-50.0, f64::INFINITY],
    ] {
        for _ in 0..4 {
            let o = b.tick_with(CLEAN, all, request, Some(&p));
            assert_eq!(o.latched, FaultCode::NONE, "{p:?}");
        }
    }
    for _ in 0..4 {
        assert_eq!(
            b.tick_with(CLEAN, all, request, None).latched,
            FaultCode::NONE
        );
    }
    // Two opposing ticks, then a pause: the run restarts.
    let p = [0.0, 3.5];
    b.tick_with(CLEAN, all, request, Some(&p));
    b.tick_with(CLEAN, all, request, Some(&p));
    b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    b.tick_with(CLEAN, all, request, Some(&p));
    let o = b.tick_with(CLEAN, all, request, Some(&p));
    assert_eq!(o.latched, FaultCode::NONE);
    // The third consecutive one cuts, in that tick, towards zero at the rate limit.
    let o = b.tick_with(CLEAN, all, request, Some(&p));
    assert_eq!(o.fault, FaultCode::OPPOSITION);
    assert_eq!(o.source, CommandSource::CutOff);
    assert_eq!(o.command, [6.0, -6.0]);
    let o = b.tick_with(CLEAN, all, request, Some(&p));
    assert_eq!(o.fault, FaultCode::OPPOSITION);
    assert_eq!(o.command, [4.0, -4.0]);
    // A missing or NaN estimate neither confirms nor ends it.
    for p in [None, Some(&[f64::NAN, 0.0])] {
        let o = b.tick_with(CLEAN, all, request, p);
        assert_eq!(
            (o.fault, o.latched),
            (FaultCode::NONE, FaultCode::OPPOSITION)
        );
    }
    // Absent for two ticks: still cut; one opposing tick (below the run length) restarts
    // the count.
    b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    let o = b.tick_with(CLEAN, all, request, Some(&p));
    assert_eq!(
        (o.fault, o.latched),
        (FaultCode::NONE, FaultCode::OPPOSITION)
    );
    assert_eq!(o.command, [0.0, 0.0]);
    b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    let o = b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    assert_eq!(o.latched, FaultCode::OPPOSITION);
    let o = b.tick_with(CLEAN, all, request, Some(&[0.0, 0.0]));
    assert_eq!(o.latched, FaultCode::NONE);
    assert_eq!(o.source, CommandSource::Controller);
    assert_eq!(o.command, [2.0, -2.0]);
    // Under a sensor fault the opposition is judged against the safe command.
    let o = b.tick_with(with(ENC, 0.9), all, request, None);
    assert_eq!(o.command, [4.0, -4.0]);
    let o = b.tick_with(with(ENC, f64::NAN), all, request, Some(&[-5.0, 0.0]));
    assert_eq!(o.source, CommandSource::Safe);
    assert_eq!(o.command, [6.0, -2.0], "gravity = [9, −0.5]");
    b.tick_with(with(ENC, f64::NAN), all, request, Some(&[-5.0, 0.0]));
    let o = b.tick_with(with(ENC, f64::NAN), all, request, Some(&[-5.0, 0.0]));
    assert_eq!(
        o.fault,
        FaultCode::OPPOSITION | FaultCode::NON_FINITE_SENSOR
    );
    assert_eq!(o.source, CommandSource::CutOff);
}

#[test]
fn a_watchdog_tick_without_a_frame_is_a_missed_tick() {
    let mut b = Bench::new(supervisor(SafeCommand::ZeroTorque, 1));
    for _ in 0..3 {
        b.tick(CLEAN, [5.0, 5.0]);
    }
    let calls = b.calls;
    let o = b.s.step_without_frame(|_| [1.0, 1.0]);
    assert_eq!(
        (o.fault, o.latched),
        (FaultCode::MISSED_TICK, FaultCode::MISSED_TICK)
    );
    assert_eq!(o.command, [3.0, 3.0]);
    // The frame that arrives a period late is late too.
    b.now = b.now.wrapping_add(PERIOD_US);
    let o = b.clean();
    assert_eq!(o.fault, FaultCode::MISSED_TICK);
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::MISSED_TICK);
    let o = b.clean();
    assert_eq!(o.latched, FaultCode::NONE);
    assert_eq!(b.calls, calls + 1);
}

#[test]
fn the_supervisor_is_generic_over_the_scalar() {
    let c = SafetyConfig::<f32, 1, 1> {
        torque_limit: [1.5],
        rate_limit: [1000.0],
        period: 1e-3,
        period_us: 1000,
        tick_tolerance_us: 0,
        channels: [Channel::Encoder],
        min: [-1.0],
        max: [1.0],
        safe: SafeCommand::ZeroTorque,
        recovery_ticks: 0,
        opposition: None,
    };
    let mut s = Supervisor::new(c).unwrap();
    let mut t = 0u32;
    let mut last = 0.0f32;
    for k in 0..40 {
        t = t.wrapping_add(1000);
        let q = if k % 7 == 3 { f32::NAN } else { 0.5 };
        let o = s.step(
            &Frame::new(Timestamp::from_micros(t), [q]),
            |q| [q[0] * 1e30],
            |_| [0.0],
            None,
        );
        assert!(o.command[0].is_finite() && o.command[0].abs() <= 1.5);
        assert!((o.command[0] - last).abs() <= 1.0 + 1e-6);
        last = o.command[0];
    }
    assert_eq!(Frame::<f32, 0>::ALL_VALID, 0);
    assert_eq!(Frame::<f32, 5>::ALL_VALID, 0b11111);
    assert_eq!(Frame::<f32, 32>::ALL_VALID, u32::MAX);
}

#[test]
fn fault_codes_are_distinct_bits() {
    // The supervisor's list of causes: distinct bits that make up all of them.
    let mut seen = FaultCode::NONE;
    for c in super::supervisor::CAUSES {
        assert_eq!(c.bits().count_ones(), 1);
        assert!(!seen.contains(c) && !c.is_empty());
        seen |= c;
        assert!(seen.contains(c) && (seen & c) == c && seen.intersects(c));
    }
    assert_eq!(seen, FaultCode::ALL);
    assert_eq!(
        FaultCode::CHANNELS | FaultCode::TIMING,
        super::supervisor::INPUT
    );
    assert!(FaultCode::NONE.is_empty() && FaultCode::ALL.contains(FaultCode::NONE));
    assert_eq!(
        !FaultCode::NONE,
        FaultCode::ALL,
        "the complement holds only causes"
    );
    assert_eq!(FaultCode::ALL.without(FaultCode::ALL), FaultCode::NONE);
}

#[test]
fn bad_configurations_are_refused() {
    let refused = |f: &dyn Fn(&mut SafetyConfig<f64, 2, 4>), want: ConfigError| {
        let mut c = config(SafeCommand::ZeroTorque, 1);
        f(&mut c);
        assert_eq!(Supervisor::new(c).err(), Some(want));
    };
    refused(
        &|c| c.torque_limit[1] = -1.0,
        ConfigError::TorqueLimit { output: 1 },
    );
    refused(
        &|c| c.torque_limit[0] = f64::NAN,
        ConfigError::TorqueLimit { output: 0 },
    );
    refused(
        &|c| c.rate_limit[1] = f64::INFINITY,
        ConfigError::RateLimit { output: 1 },
    );
    refused(
        &|c| c.rate_limit[0] = -0.5,
        ConfigError::RateLimit { output: 0 },
    );
    refused(
        &|c| {
            c.rate_limit[0] = 1e308;
            c.period = 1e3;
            c.period_us = 1_000_000_000;
        },
        ConfigError::RateLimit { output: 0 },
    );
    refused(&|c| c.period = 0.0, ConfigError::Period);
    refused(&|c| c.period = f64::NAN, ConfigError::Period);
    refused(&|c| c.period = -1e-3, ConfigError::Period);
    refused(&|c| c.period_us = 0, ConfigError::PeriodUs);
    refused(&|c| c.tick_tolerance_us = u32::MAX, ConfigError::PeriodUs);
    refused(
        &|c| c.tick_tolerance_us = (1 << 31) - 1000,
        ConfigError::PeriodUs,
    );
    refused(&|c| c.period_us = 2000, ConfigError::PeriodMismatch);
    refused(&|c| c.period = 1.0, ConfigError::PeriodMismatch);
    refused(&|c| c.min[2] = 900.0, ConfigError::Range { channel: 2 });
    refused(
        &|c| c.max[3] = f64::INFINITY,
        ConfigError::Range { channel: 3 },
    );
    refused(&|c| c.min[0] = f64::NAN, ConfigError::Range { channel: 0 });
    refused(
        &|c| {
            c.opposition = Some(Opposition {
                threshold: [1.0, -1.0],
                ticks: 1,
            })
        },
        ConfigError::OppositionThreshold { output: 1 },
    );
    refused(
        &|c| {
            c.opposition = Some(Opposition {
                threshold: [1.0, 1.0],
                ticks: 0,
            })
        },
        ConfigError::OppositionTicks,
    );
    // Accepted: zero limits, an empty-width range, the largest deadline.
    let mut c = config(SafeCommand::Hold, 0);
    c.torque_limit = [0.0, 0.0];
    c.rate_limit = [0.0, 0.0];
    c.min[0] = 1.0;
    c.tick_tolerance_us = (1 << 31) - 1001;
    let mut s = Supervisor::new(c).unwrap();
    let o = s.step(
        &Frame::new(Timestamp::from_micros(0), with(ENC, 1.0)),
        |_| [5.0; 2],
        |_| [5.0; 2],
        None,
    );
    assert_eq!((o.fault, o.command), (FaultCode::NONE, [0.0, 0.0]));
    // Too many outputs or channels.
    let wide = SafetyConfig::<f64, 33, 1> {
        torque_limit: [1.0; 33],
        rate_limit: [1.0; 33],
        period: 1e-3,
        period_us: 1000,
        tick_tolerance_us: 0,
        channels: [Channel::Load],
        min: [0.0],
        max: [1.0],
        safe: SafeCommand::ZeroTorque,
        recovery_ticks: 0,
        opposition: None,
    };
    assert_eq!(
        Supervisor::new(wide).err(),
        Some(ConfigError::TooManyOutputs)
    );
    let many = SafetyConfig::<f64, 1, 33> {
        torque_limit: [1.0],
        rate_limit: [1.0],
        period: 1e-3,
        period_us: 1000,
        tick_tolerance_us: 0,
        channels: [Channel::Load; 33],
        min: [0.0; 33],
        max: [1.0; 33],
        safe: SafeCommand::ZeroTorque,
        recovery_ticks: 0,
        opposition: None,
    };
    assert_eq!(
        Supervisor::new(many).err(),
        Some(ConfigError::TooManyChannels)
    );
    // Every error displays.
    use core::fmt::Write;
    struct Sink(usize);
    impl Write for Sink {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            self.0 += s.len();
            Ok(())
        }
    }
    let mut sink = Sink(0);
    write!(sink, "{}", ConfigError::Range { channel: 3 }).unwrap();
    assert!(sink.0 > 10);
}

#[test]
fn timestamps_are_ordered_across_the_wrap() {
    let before = Timestamp::from_micros(u32::MAX - 499);
    let after = before.plus(1000);
    assert_eq!(after.micros(), 500, "the clock wrapped");
    assert_eq!(after.since(before), Some(1000));
    assert_eq!(before.since(after), None, "behind");
    assert_eq!(after.since(after), None, "the same instant");
    let half = Timestamp::from_micros(0).plus(1 << 31);
    assert_eq!(
        half.since(Timestamp::from_micros(0)),
        None,
        "2^31 µs apart is behind"
    );
    assert_eq!(
        half.plus(u32::MAX).since(Timestamp::from_micros(0)),
        Some((1 << 31) - 1)
    );
}
