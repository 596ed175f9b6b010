//! The safety layer between the sensors, a controller and the actuators: per-joint torque
//! saturation and rate limits, Cass's authority cut-off when the patient opposes the
//! exoskeleton (Cass 2008, Ch. 6: "the exoskeleton should have a cutoff point at which
//! it cedes all authority to the patient"), and sensor supervision (non-finite or
//! out-of-range channels, contact-force dropout, stale, repeated or backwards
//! timestamps, missed ticks), each answered in the tick it occurs by a configurable
//! [`SafeCommand`] and a [`FaultCode`] the firmware can read.
//!
//! One [`Supervisor::step`] per control period wraps any controller (the balance
//! controller, the aquatic emulator, the PDRAMA filter's support force): it checks the
//! [`Frame`], calls the controller only with channels that are valid and have been for
//! [`SafetyConfig::recovery_ticks`] ticks, and limits whatever is commanded.
//!
//! # Design decisions
//!
//! - **Order of one tick.** Timestamp, then channels; the controller (only when no
//!   sensor or timing fault is latched); its result checked for finiteness; the safe
//!   command if any fault other than [`FaultCode::OPPOSITION`] is latched; the
//!   opposition test; the authority cut-off; saturation to `±torque_limit`; the rate
//!   limit. The output is therefore always finite, within `torque_limit`, and moves by
//!   at most `rate_limit · period` per tick, including into and out of the safe command
//!   and the cut-off.
//! - **"Answered within one tick"** means: the fault code is set, and the command starts
//!   moving towards the safe value, in the tick the fault occurs. The safe value is
//!   reached through the rate limiter (`|command| / (rate_limit · period)` ticks at
//!   most); a configuration that must drop the torque at once sets a large `rate_limit`.
//! - **The first frame** has no previous timestamp: it is checked for its channels only,
//!   and becomes the reference of the next one. The command starts at zero, so the first
//!   controlled commands ramp up through the rate limiter.
//! - **Timestamps** are [`Timestamp`]s, `u32` microseconds that wrap. The gap to the
//!   previous frame is [`Timestamp::since`]: `None` for a repeated frame or a jump
//!   *backwards* (a wrapped gap of `2^31` µs or more), both
//!   [`FaultCode::STALE_TIMESTAMP`]; a gap in `(period_us + tick_tolerance_us, 2^31)`
//!   is [`FaultCode::MISSED_TICK`]; anything from 1 µs to `period_us +
//!   tick_tolerance_us` is on time (early frames are not a fault). So the wrap from
//!   `u32::MAX` to `0` is an ordinary gap, and `period_us + tick_tolerance_us` must be
//!   below `2^31`. A frame is on time if its gap to the previous frame, faulty or
//!   not, is on time — so a sensor clock that restarts costs one stale tick, not a
//!   fault until it catches up — or if its gap to the last frame that was not stale is
//!   at most `(k + 1) · period_us + tick_tolerance_us` after `k` stale frames, each of
//!   which still stood for a period that passed — so a repeated stamp, or one glitch
//!   backwards, is not followed by a false missed tick. A frame repeating the last good
//!   stamp after stale frames is stale too.
//! - **The watchdog.** A gap longer than the deadline is found when the late frame
//!   arrives; a firmware timer that fires with no frame at all calls
//!   [`Supervisor::step_without_frame`], which flags [`FaultCode::MISSED_TICK`] at
//!   once.
//! - **Channels.** A channel whose HAL flag ([`Frame::valid`]) is cleared is not
//!   examined further: [`FaultCode::CONTACT_DROPOUT`] for a contact channel,
//!   [`FaultCode::SENSOR_INVALID`] for the others. A non-finite value is
//!   [`FaultCode::NON_FINITE_SENSOR`] (and, on a contact channel, also
//!   `CONTACT_DROPOUT`); a finite value outside `[min, max]` is
//!   [`FaultCode::OUT_OF_RANGE`] on encoder, rate and load channels and
//!   `CONTACT_DROPOUT` on contact channels. [`Supervised::channels`] says which.
//! - **Latching and recovery.** Every cause is latched on its own and counts its own
//!   consecutive clean ticks (ticks where it was checked and absent): it stays latched
//!   through `recovery_ticks` clean ticks and clears on the next one, which is therefore
//!   the first tick under control again (with `recovery_ticks = 0`, the first clean
//!   tick). A cause that could not be checked in a tick (the controller's result while
//!   it is not called, the opposition without a patient estimate, the channels in
//!   [`Supervisor::step_without_frame`]) neither advances nor resets its count.
//! - **The controller** is called when no sensor or timing cause is latched, so it only
//!   ever sees channels that are valid and have been for `recovery_ticks` ticks. While
//!   [`FaultCode::NON_FINITE_COMMAND`] is latched it is still called (its input is
//!   valid) but its result is only checked, not used, until it has been finite for
//!   `recovery_ticks` ticks. While only [`FaultCode::OPPOSITION`] is latched it is also
//!   called, so the opposition can be judged against what it asks for.
//! - **Safe commands.** [`SafeCommand::ZeroTorque`]: zero.
//!   [`SafeCommand::GravityOnly`]: the `gravity` closure evaluated on the channels of the
//!   last frame that had no sensor or timing fault (zero if there was none yet).
//!   [`SafeCommand::Hold`]: the command issued in the tick before the fault latched (the
//!   rate-limited output, so holding it is a constant output; a fault arriving while
//!   another is latched keeps the value held). A non-finite safe command (`gravity`
//!   returning NaN) falls back to zero ([`CommandSource::ZeroFallback`]).
//! - **The authority cut-off** (Cass Ch. 6): on joint `i` the patient's torque
//!   *opposes* when its sign is opposite to the command the supervisor would issue
//!   without the cut-off (the controller's, or the safe command) and its magnitude
//!   exceeds `threshold_i`. When some joint opposes in [`Opposition::ticks`] consecutive
//!   ticks, [`FaultCode::OPPOSITION`] is detected and every joint's command goes to zero
//!   (all authority ceded, through the rate limiter, so the cut ramps). It recovers when
//!   no joint has opposed for `recovery_ticks` ticks, after which the command ramps back
//!   to the controller's. A patient estimate that is `None` or has a non-finite entry is
//!   ignored for the tick: no fault is raised (it is not a sensor channel) and the
//!   opposition counts neither advance nor reset, so a cut stays cut until a usable
//!   estimate shows the opposition gone.
//!
//! **Invariant:** no heap, no panic (no unchecked index, no overflowing arithmetic:
//! timestamps wrap, counters saturate), deterministic; every output command is finite,
//! within its limit and within its rate limit of the previous one.

mod supervisor;
#[cfg(test)]
mod tests;

use core::fmt;

pub use supervisor::Supervisor;

/// What a sensor channel measures. Encoder, rate and load channels are checked alike (a
/// finite value in `[min, max]`); a contact channel's faults are contact dropouts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// A joint angle (rad).
    Encoder,
    /// A joint rate (rad/s) or another rate (a gyroscope).
    Rate,
    /// A contact force (N): invalid, non-finite or out of range is a
    /// [`FaultCode::CONTACT_DROPOUT`].
    Contact,
    /// A force, moment or other measured load (N, N·m; also accelerations).
    Load,
}

/// The command issued while a fault is latched.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SafeCommand {
    /// Zero on every output.
    #[default]
    ZeroTorque,
    /// The `gravity` closure on the last valid frame's channels.
    GravityOnly,
    /// The command issued in the tick before the fault.
    Hold,
}

bitflags::bitflags! {
    /// A set of fault causes, one bit each, as the firmware reads it (`bits()`).
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
    pub struct FaultCode: u32 {
        /// A channel is NaN or infinite.
        const NON_FINITE_SENSOR = 1 << 0;
        /// An encoder, rate or load channel is outside its configured range.
        const OUT_OF_RANGE = 1 << 1;
        /// A contact channel is invalid (HAL flag cleared, non-finite or out of range).
        const CONTACT_DROPOUT = 1 << 2;
        /// The timestamp repeated the previous one or went backwards.
        const STALE_TIMESTAMP = 1 << 3;
        /// The gap since the previous frame exceeded the period plus the tolerance, or a
        /// period passed with no frame ([`Supervisor::step_without_frame`]).
        const MISSED_TICK = 1 << 4;
        /// The patient's torque opposed the command beyond the threshold for long enough.
        const OPPOSITION = 1 << 5;
        /// The controller returned a non-finite command.
        const NON_FINITE_COMMAND = 1 << 6;
        /// The HAL flagged an encoder, rate or load channel invalid.
        const SENSOR_INVALID = 1 << 7;

        /// The causes found in the frame's channels.
        const CHANNELS = Self::NON_FINITE_SENSOR.bits()
            | Self::OUT_OF_RANGE.bits()
            | Self::CONTACT_DROPOUT.bits()
            | Self::SENSOR_INVALID.bits();
        /// The causes found in the frame's timing.
        const TIMING = Self::STALE_TIMESTAMP.bits() | Self::MISSED_TICK.bits();
    }
}

impl FaultCode {
    /// No fault.
    pub const NONE: FaultCode = FaultCode::empty();
    /// Every cause.
    pub const ALL: FaultCode = FaultCode::all();

    /// `self` without the causes of `other`.
    #[inline]
    pub const fn without(self, other: FaultCode) -> FaultCode {
        self.difference(other)
    }
}

/// The authority cut-off: on joint `i` the patient's torque opposes the command when its
/// sign is opposite and its magnitude exceeds `threshold[i]`; some joint opposing in
/// `ticks` consecutive ticks cuts every command to zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opposition<T, const N: usize> {
    /// Per joint, the opposing torque tolerated (N·m, or N; finite, not negative).
    pub threshold: [T; N],
    /// Consecutive opposing ticks before the cut (at least 1).
    pub ticks: u32,
}

/// How the supervisor of `N` outputs and `S` sensor channels is configured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyConfig<T, const N: usize, const S: usize> {
    /// `|command_i| <= torque_limit_i` (N·m, or N for force actuators; finite, not
    /// negative).
    pub torque_limit: [T; N],
    /// `|command_i(k) − command_i(k−1)| <= rate_limit_i · period` (units per second;
    /// finite, not negative).
    pub rate_limit: [T; N],
    /// The control period (s, above zero).
    pub period: T,
    /// The same period in microseconds (timestamps are `u32` µs, wrapping; within 1 % of
    /// `period`).
    pub period_us: u32,
    /// The lateness tolerated before [`FaultCode::MISSED_TICK`] (µs; `period_us +
    /// tick_tolerance_us < 2^31`).
    pub tick_tolerance_us: u32,
    /// What each channel measures.
    pub channels: [Channel; S],
    /// Smallest valid value per channel (finite).
    pub min: [T; S],
    /// Largest valid value per channel (finite, at least `min`).
    pub max: [T; S],
    /// The command while a fault is latched.
    pub safe: SafeCommand,
    /// Consecutive clean ticks a latched cause waits before it clears (it clears on the
    /// next clean tick).
    pub recovery_ticks: u32,
    /// The authority cut-off, if the patient's torque is estimated.
    pub opposition: Option<Opposition<T, N>>,
}

/// When a frame was sampled: microseconds of a free-running `u32` clock, which wraps every
/// `2^32` µs (71.6 minutes). Two instants are ordered by [`Timestamp::since`], which is
/// right across the wrap for instants less than `2^31` µs (35.8 minutes) apart; the
/// type has no `<`, so the wrap cannot be forgotten.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[repr(transparent)]
pub struct Timestamp(u32);

impl Timestamp {
    /// The instant `us` µs on the clock.
    #[inline]
    pub const fn from_micros(us: u32) -> Self {
        Timestamp(us)
    }

    /// The clock's reading (µs).
    #[inline]
    pub const fn micros(self) -> u32 {
        self.0
    }

    /// How many µs after `earlier` this is, or `None` when it is not after it: the same
    /// instant, or before it (a wrapped gap of `2^31` µs or more).
    #[inline]
    pub const fn since(self, earlier: Timestamp) -> Option<u32> {
        let gap = self.0.wrapping_sub(earlier.0);
        if gap == 0 || gap >= 1 << 31 {
            None
        } else {
            Some(gap)
        }
    }

    /// The instant `us` µs later (wrapping).
    #[inline]
    #[must_use]
    pub const fn plus(self, us: u32) -> Self {
        Timestamp(self.0.wrapping_add(us))
    }
}

/// One tick's sensor readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<T, const S: usize> {
    /// When the frame was sampled.
    pub timestamp: Timestamp,
    /// The channels' values.
    pub channels: [T; S],
    /// Bit `i`: the HAL says channel `i` is valid.
    pub valid: u32,
}

impl<T, const S: usize> Frame<T, S> {
    /// The `valid` mask with the bits of all `S` channels set.
    pub const ALL_VALID: u32 = if S >= 32 {
        u32::MAX
    } else {
        (1u32 << (S % 32)).wrapping_sub(1)
    };

    /// A frame whose channels the HAL all reports valid.
    pub fn new(timestamp: Timestamp, channels: [T; S]) -> Self {
        Frame {
            timestamp,
            channels,
            valid: Self::ALL_VALID,
        }
    }
}

/// Where a tick's command came from (before saturation and the rate limit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandSource {
    /// The controller's command.
    Controller,
    /// The configured safe command.
    Safe,
    /// Zero, because the safe command was not available (`GravityOnly` without a valid
    /// frame yet) or not finite.
    ZeroFallback,
    /// Zero, because the authority is cut off.
    CutOff,
}

/// What one tick commanded and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Supervised<T, const N: usize> {
    /// The command to apply: finite, within the torque limits and the rate limits.
    pub command: [T; N],
    /// The causes detected this tick.
    pub fault: FaultCode,
    /// The causes latched after this tick (held until they recover).
    pub latched: FaultCode,
    /// Bit `i`: command `i` was clipped by its torque or rate limit.
    pub limited: u32,
    /// Bit `i`: command `i` was clipped by its torque limit.
    pub saturated: u32,
    /// Bit `i`: command `i` was clipped by its rate limit.
    pub rate_limited: u32,
    /// Bit `i`: channel `i` was faulty this tick.
    pub channels: u32,
    /// Where the command came from.
    pub source: CommandSource,
}

/// Why a [`SafetyConfig`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// More than 32 outputs (the masks are `u32`).
    TooManyOutputs,
    /// More than 32 channels.
    TooManyChannels,
    /// A torque limit is not finite or negative.
    TorqueLimit {
        /// The output.
        output: usize,
    },
    /// A rate limit is not finite or negative, or its step per period is not finite.
    RateLimit {
        /// The output.
        output: usize,
    },
    /// The period is not finite or not above zero.
    Period,
    /// `period_us` is zero, or `period_us + tick_tolerance_us` is `2^31` or more (a late
    /// frame could not be told from a backwards one).
    PeriodUs,
    /// `period` and `period_us` differ by more than 1 %.
    PeriodMismatch,
    /// A channel's `min` or `max` is not finite, or `min > max`.
    Range {
        /// The channel.
        channel: usize,
    },
    /// An opposition threshold is not finite or negative.
    OppositionThreshold {
        /// The output.
        output: usize,
    },
    /// `Opposition::ticks` is zero.
    OppositionTicks,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::TooManyOutputs => write!(f, "more than 32 outputs"),
            ConfigError::TooManyChannels => write!(f, "more than 32 channels"),
            ConfigError::TorqueLimit { output } => {
                write!(f, "torque limit {output} is not finite or negative")
            }
            ConfigError::RateLimit { output } => {
                write!(f, "rate limit {output} is not finite or negative")
            }
            ConfigError::Period => write!(f, "the period is not finite and above zero"),
            ConfigError::PeriodUs => write!(
                f,
                "period_us is zero or period_us + tick_tolerance_us is not below 2^31"
            ),
            ConfigError::PeriodMismatch => {
                write!(f, "period and period_us differ by more than 1 %")
            }
            ConfigError::Range { channel } => {
                write!(f, "the range of channel {channel} is not finite or empty")
            }
            ConfigError::OppositionThreshold { output } => {
                write!(f, "opposition threshold {output} is not finite or negative")
            }
            ConfigError::OppositionTicks => write!(f, "opposition ticks is zero"),
        }
    }
}
