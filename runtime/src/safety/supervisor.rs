//! [`Supervisor`]: the state of the safety layer and its tick (the design is in the
//! module docs of [`crate::safety`]).

use crate::Real;

use super::{
    Channel, CommandSource, ConfigError, FaultCode, Frame, SafeCommand, SafetyConfig, Supervised,
    Timestamp,
};

/// The causes, in the order of [`Supervisor`]'s clean-tick counters.
pub(super) const CAUSES: [FaultCode; 8] = [
    FaultCode::NON_FINITE_SENSOR,
    FaultCode::OUT_OF_RANGE,
    FaultCode::CONTACT_DROPOUT,
    FaultCode::STALE_TIMESTAMP,
    FaultCode::MISSED_TICK,
    FaultCode::OPPOSITION,
    FaultCode::NON_FINITE_COMMAND,
    FaultCode::SENSOR_INVALID,
];

/// The causes that keep the controller from being called.
pub(super) const INPUT: FaultCode = FaultCode::CHANNELS.union(FaultCode::TIMING);

/// Bit `i` of a `u32` mask (none for `i >= 32`).
#[inline]
fn bit(i: usize) -> u32 {
    u32::try_from(i)
        .ok()
        .and_then(|i| 1u32.checked_shl(i))
        .unwrap_or(0)
}

/// The safety supervisor of a controller with `N` outputs reading `S` sensor channels.
#[derive(Clone, Debug)]
pub struct Supervisor<T, const N: usize, const S: usize> {
    config: SafetyConfig<T, N, S>,
    /// `rate_limit · period`, per output.
    max_step: [T; N],
    /// `period_us + tick_tolerance_us`.
    deadline_us: u32,
    /// The command issued last tick.
    command: [T; N],
    /// What [`SafeCommand::Hold`] holds.
    hold: [T; N],
    /// The channels of the last frame without a sensor or timing fault.
    last_valid: Option<[T; S]>,
    /// The previous frame's timestamp.
    previous: Option<Timestamp>,
    /// The timestamp of the last frame that was not stale.
    reference: Option<Timestamp>,
    /// Consecutive stale frames since then: each stood for a period that passed.
    stale_run: u32,
    latched: FaultCode,
    /// Per cause (in [`CAUSES`] order), consecutive ticks it was checked and absent.
    clean: [u32; 8],
    /// Consecutive ticks in which some joint opposed.
    opposing: u32,
}

impl<T: Real, const N: usize, const S: usize> Supervisor<T, N, S> {
    /// A supervisor with nothing latched, the command at zero and no previous frame.
    ///
    /// # Errors
    /// [`ConfigError`] for more than 32 outputs or channels, a limit that is not finite
    /// or negative, a period not above zero, `period_us` zero or inconsistent with
    /// `period`, a deadline of `2^31` µs or more, an empty or non-finite channel range,
    /// an opposition threshold not finite or negative, or zero opposition ticks.
    pub fn new(config: SafetyConfig<T, N, S>) -> Result<Self, ConfigError> {
        let zero = T::zero();
        if N > 32 {
            return Err(ConfigError::TooManyOutputs);
        }
        if S > 32 {
            return Err(ConfigError::TooManyChannels);
        }
        if !(config.period.is_finite() && config.period > zero) {
            return Err(ConfigError::Period);
        }
        let deadline_us = config
            .period_us
            .checked_add(config.tick_tolerance_us)
            .filter(|d| config.period_us > 0 && *d < 1 << 31)
            .ok_or(ConfigError::PeriodUs)?;
        let from_us = T::lit(f64::from(config.period_us) * 1e-6);
        if (from_us - config.period).abs() > T::lit(0.01) * config.period {
            return Err(ConfigError::PeriodMismatch);
        }
        let limit_ok = |v: T| v.is_finite() && v >= zero;
        for (output, &l) in (0..N).zip(&config.torque_limit) {
            if !limit_ok(l) {
                return Err(ConfigError::TorqueLimit { output });
            }
        }
        let mut max_step = [zero; N];
        for (output, (step, &r)) in (0..N).zip(max_step.iter_mut().zip(&config.rate_limit)) {
            *step = r * config.period;
            if !(limit_ok(r) && step.is_finite()) {
                return Err(ConfigError::RateLimit { output });
            }
        }
        for (channel, (&lo, &hi)) in (0..S).zip(config.min.iter().zip(&config.max)) {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(ConfigError::Range { channel });
            }
        }
        if let Some(o) = &config.opposition {
            for (output, &t) in (0..N).zip(&o.threshold) {
                if !limit_ok(t) {
                    return Err(ConfigError::OppositionThreshold { output });
                }
            }
            if o.ticks == 0 {
                return Err(ConfigError::OppositionTicks);
            }
        }
        Ok(Supervisor {
            config,
            max_step,
            deadline_us,
            command: [zero; N],
            hold: [zero; N],
            last_valid: None,
            previous: None,
            reference: None,
            stale_run: 0,
            latched: FaultCode::NONE,
            clean: [0; 8],
            opposing: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SafetyConfig<T, N, S> {
        &self.config
    }

    /// The causes latched now.
    pub fn fault(&self) -> FaultCode {
        self.latched
    }

    /// The command issued last tick (zero before the first).
    pub fn last_command(&self) -> [T; N] {
        self.command
    }

    /// One tick: checks `frame`; calls `control` with its channels only when no sensor or
    /// timing fault is latched (a non-finite result is [`FaultCode::NON_FINITE_COMMAND`]);
    /// otherwise issues the safe command (`gravity` is evaluated, at most once, on the
    /// last valid frame's channels for [`SafeCommand::GravityOnly`]); then the authority
    /// cut-off judged on `patient` (the patient's torque per output, if estimated), then
    /// saturation and the rate limit.
    pub fn step(
        &mut self,
        frame: &Frame<T, S>,
        control: impl FnOnce(&[T; S]) -> [T; N],
        gravity: impl FnOnce(&[T; S]) -> [T; N],
        patient: Option<&[T; N]>,
    ) -> Supervised<T, N> {
        let before = self.latched.without(FaultCode::OPPOSITION);
        let timing = self.check_timestamp(frame.timestamp);
        let (channels, bad) = self.check_channels(frame);
        let input = timing | channels;
        self.observe(INPUT, input);
        if input.is_empty() {
            self.last_valid = Some(frame.channels);
        }
        let mut detected = input;
        let mut requested = None;
        if !self.latched.intersects(INPUT) {
            let c = control(&frame.channels);
            let code = if c.iter().all(|v| v.is_finite()) {
                requested = Some(c);
                FaultCode::NONE
            } else {
                FaultCode::NON_FINITE_COMMAND
            };
            self.observe(FaultCode::NON_FINITE_COMMAND, code);
            detected |= code;
        }
        self.finish(before, detected, bad, requested, gravity, patient)
    }

    /// A tick with no frame (the firmware's watchdog timer fired): flags
    /// [`FaultCode::MISSED_TICK`] and issues the safe command; nothing else is checked
    /// or counted, and the previous frame stays the timestamp reference.
    pub fn step_without_frame(
        &mut self,
        gravity: impl FnOnce(&[T; S]) -> [T; N],
    ) -> Supervised<T, N> {
        let before = self.latched.without(FaultCode::OPPOSITION);
        self.observe(FaultCode::MISSED_TICK, FaultCode::MISSED_TICK);
        self.finish(before, FaultCode::MISSED_TICK, 0, None, gravity, None)
    }

    /// The tick after the checks: the command source, the cut-off and the limits.
    fn finish(
        &mut self,
        before: FaultCode,
        mut detected: FaultCode,
        bad: u32,
        requested: Option<[T; N]>,
        gravity: impl FnOnce(&[T; S]) -> [T; N],
        patient: Option<&[T; N]>,
    ) -> Supervised<T, N> {
        let unsafe_now = self.latched.without(FaultCode::OPPOSITION);
        if before.is_empty() && !unsafe_now.is_empty() {
            self.hold = self.command;
        }
        let (mut target, mut source) = match requested {
            Some(c) if unsafe_now.is_empty() => (c, CommandSource::Controller),
            _ => self.safe_target(gravity),
        };
        detected |= self.check_opposition(&target, patient);
        if self.latched.contains(FaultCode::OPPOSITION) {
            target = [T::zero(); N];
            source = CommandSource::CutOff;
        }
        let (command, saturated, rate_limited) = self.limit(&target);
        self.command = command;
        Supervised {
            command,
            fault: detected,
            latched: self.latched,
            limited: saturated | rate_limited,
            saturated,
            rate_limited,
            channels: bad,
            source,
        }
    }

    /// The timing fault of a frame stamped `now` (module docs, "Timestamps").
    fn check_timestamp(&mut self, now: Timestamp) -> FaultCode {
        let code = match (self.previous, self.reference) {
            (Some(previous), Some(reference)) => match now.since(previous) {
                // Repeated (the previous stamp, or the last good one after stale
                // frames) or behind.
                None => FaultCode::STALE_TIMESTAMP,
                Some(_) if now == reference => FaultCode::STALE_TIMESTAMP,
                Some(gap) if gap <= self.deadline_us => FaultCode::NONE,
                Some(_) => {
                    // Late after the previous frame, but maybe on time after the last
                    // good one, a period later for each stale frame since.
                    let deadline = self
                        .deadline_us
                        .saturating_add(self.stale_run.saturating_mul(self.config.period_us));
                    match now.since(reference) {
                        Some(since) if since <= deadline => FaultCode::NONE,
                        _ => FaultCode::MISSED_TICK,
                    }
                }
            },
            _ => FaultCode::NONE,
        };
        if code == FaultCode::STALE_TIMESTAMP {
            self.stale_run = self.stale_run.saturating_add(1);
        } else {
            self.stale_run = 0;
            self.reference = Some(now);
        }
        self.previous = Some(now);
        code
    }

    /// The channel faults of a frame and the mask of the faulty channels.
    fn check_channels(&self, frame: &Frame<T, S>) -> (FaultCode, u32) {
        let c = &self.config;
        let mut code = FaultCode::NONE;
        let mut bad = 0u32;
        let ranges = c.min.iter().zip(&c.max);
        // `0..S`, not `enumerate`: its counter carries an overflow check in the firmware.
        for (i, ((&v, kind), (&lo, &hi))) in
            (0..S).zip(frame.channels.iter().zip(&c.channels).zip(ranges))
        {
            let flag = bit(i);
            // The common case first: flagged valid, finite and in range.
            if frame.valid & flag != 0 && v.is_finite() && v >= lo && v <= hi {
                continue;
            }
            let contact = *kind == Channel::Contact;
            let dropout = if contact {
                FaultCode::CONTACT_DROPOUT
            } else {
                FaultCode::NONE
            };
            let fault = if frame.valid & flag == 0 {
                if contact {
                    FaultCode::CONTACT_DROPOUT
                } else {
                    FaultCode::SENSOR_INVALID
                }
            } else if !v.is_finite() {
                FaultCode::NON_FINITE_SENSOR | dropout
            } else if v < lo || v > hi {
                if contact {
                    FaultCode::CONTACT_DROPOUT
                } else {
                    FaultCode::OUT_OF_RANGE
                }
            } else {
                FaultCode::NONE
            };
            if !fault.is_empty() {
                code |= fault;
                bad |= flag;
            }
        }
        (code, bad)
    }

    /// Records one tick's check of the causes `checked`, of which `present` were found:
    /// a present cause latches and restarts its count; an absent latched one counts a
    /// clean tick and clears after `recovery_ticks` of them.
    fn observe(&mut self, checked: FaultCode, present: FaultCode) {
        let recovery = self.config.recovery_ticks;
        for (&cause, clean) in CAUSES.iter().zip(self.clean.iter_mut()) {
            if !checked.contains(cause) {
                continue;
            }
            if present.contains(cause) {
                self.latched |= cause;
                *clean = 0;
            } else if self.latched.contains(cause) {
                *clean = clean.saturating_add(1);
                if *clean > recovery {
                    self.latched = self.latched.without(cause);
                }
            }
        }
    }

    /// The safe command and its source.
    fn safe_target(&self, gravity: impl FnOnce(&[T; S]) -> [T; N]) -> ([T; N], CommandSource) {
        let zero = ([T::zero(); N], CommandSource::ZeroFallback);
        match self.config.safe {
            SafeCommand::ZeroTorque => ([T::zero(); N], CommandSource::Safe),
            SafeCommand::Hold => (self.hold, CommandSource::Safe),
            SafeCommand::GravityOnly => match &self.last_valid {
                None => zero,
                Some(channels) => {
                    let g = gravity(channels);
                    if g.iter().all(|v| v.is_finite()) {
                        (g, CommandSource::Safe)
                    } else {
                        zero
                    }
                }
            },
        }
    }

    /// The opposition test of `patient` against `target`; returns
    /// [`FaultCode::OPPOSITION`] when it is detected this tick.
    fn check_opposition(&mut self, target: &[T; N], patient: Option<&[T; N]>) -> FaultCode {
        let Some(o) = &self.config.opposition else {
            return FaultCode::NONE;
        };
        let Some(p) = patient.filter(|p| p.iter().all(|v| v.is_finite())) else {
            return FaultCode::NONE;
        };
        let zero = T::zero();
        let opposes = p
            .iter()
            .zip(target)
            .zip(&o.threshold)
            .any(|((&p, &c), &thr)| {
                ((p > zero && c < zero) || (p < zero && c > zero)) && p.abs() > thr
            });
        self.opposing = if opposes {
            self.opposing.saturating_add(1)
        } else {
            0
        };
        let detected = if self.opposing >= o.ticks {
            FaultCode::OPPOSITION
        } else {
            FaultCode::NONE
        };
        // Any opposing tick restarts the recovery count; only a long enough run latches.
        let present = if opposes {
            FaultCode::OPPOSITION
        } else {
            FaultCode::NONE
        };
        let latched = self.latched.contains(FaultCode::OPPOSITION);
        if present.is_empty() || latched || !detected.is_empty() {
            self.observe(FaultCode::OPPOSITION, present);
        }
        detected
    }

    /// `target` saturated and rate-limited from the last command: the command, the mask
    /// of the saturated outputs and that of the rate-limited ones.
    fn limit(&self, target: &[T; N]) -> ([T; N], u32, u32) {
        let mut out = self.command;
        let (mut saturated, mut rate_limited) = (0u32, 0u32);
        let limits = self.config.torque_limit.iter().zip(&self.max_step);
        for (i, ((o, &t), (&lim, &step))) in (0..N).zip(out.iter_mut().zip(target).zip(limits)) {
            let previous = *o;
            // Never reached with a non-finite target; kept so that the output cannot be.
            let t = if t.is_finite() { t } else { T::zero() };
            if t > lim || t < -lim {
                saturated |= bit(i);
            }
            let t = t.clamp_to(-lim, lim);
            let d = t - previous;
            if d > step || d < -step {
                rate_limited |= bit(i);
            }
            *o = (previous + d.clamp_to(-step, step)).clamp_to(-lim, lim);
        }
        (out, saturated, rate_limited)
    }
}
