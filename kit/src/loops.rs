//! The control loops, each a controller behind the safety supervisor, run on any
//! [`Board`].

use crate::{aquatic_emulator, balance_controller, pdrama_filter, PdramaEkf};
use crate::{KongLeftLeg, KongRightLeg};
use exodyn_generated::{cass5, pdrama};
use exodyn_runtime::aquatic::{AquaticEmulator, AquaticInput, LegSensors};
use exodyn_runtime::control::{BalanceController, BalanceInput};
use exodyn_runtime::linalg::{Scalar, Vector};
use exodyn_runtime::safety::{
    Channel, ConfigError, FaultCode, Frame, SafeCommand, SafetyConfig, Supervised, Supervisor,
};
use exodyn_runtime::{Real, RigidBodyDynamics};

/// The hardware a loop runs on: a sensor frame in, a command out, once per period.
pub trait Board<T, const S: usize, const N: usize> {
    /// This period's sensor frame; `None` when there is none (the script has ended).
    fn read(&mut self) -> Option<Frame<T, S>>;
    /// Applies the command, with the supervisor's latched fault code.
    fn write(&mut self, command: &[T; N], fault: FaultCode);
}

/// A controller as a loop runs it: channels in, commands out, and its safety settings.
pub trait Loop<T: Scalar, const S: usize, const N: usize> {
    /// The loop's name in the image's report.
    const NAME: &'static str;
    /// Its period (µs).
    const PERIOD_US: u32;
    /// The controller's command for valid channels.
    fn control(&mut self, channels: &[T; S]) -> [T; N];
    /// The gravity-only safe command at `channels` (zero where a loop has none).
    fn gravity(_channels: &[T; S]) -> [T; N] {
        [<T as Real>::zero(); N]
    }
    /// The supervisor's settings.
    fn safety(&self) -> SafetyConfig<T, N, S>;
    /// The loop's supervisor.
    ///
    /// # Errors
    /// [`ConfigError`] if [`Loop::safety`] is not usable (the shipped ones are).
    fn supervisor(&self) -> Result<Supervisor<T, N, S>, ConfigError> {
        Supervisor::new(self.safety())
    }
}

/// One period: the frame through the supervisor and, when it is valid, the controller.
#[inline(always)]
pub fn tick<T: Scalar, L: Loop<T, S, N>, const S: usize, const N: usize>(
    controller: &mut L,
    supervisor: &mut Supervisor<T, N, S>,
    frame: &Frame<T, S>,
) -> Supervised<T, N> {
    supervisor.step(frame, |ch| controller.control(ch), L::gravity, None)
}

/// Runs `controller` on `board` until the board has no more frames; returns the number
/// of periods run.
pub fn run<T: Scalar, B: Board<T, S, N>, L: Loop<T, S, N>, const S: usize, const N: usize>(
    board: &mut B,
    controller: &mut L,
    supervisor: &mut Supervisor<T, N, S>,
) -> u32 {
    let mut periods = 0u32;
    while let Some(frame) = board.read() {
        let out = tick(controller, supervisor, &frame);
        board.write(&out.command, out.latched);
        periods = periods.wrapping_add(1);
    }
    periods
}

/// `K` channels from `offset` on (zero past the end, which the loops never reach).
fn first<T: Real, const S: usize, const K: usize>(a: &[T; S], offset: usize) -> [T; K] {
    core::array::from_fn(|i| {
        a.get(offset.saturating_add(i))
            .copied()
            .unwrap_or(T::zero())
    })
}

/// The balance loop: Cass's controller on `cass5` (5 angles, 5 rates → 5 torques).
pub struct BalanceLoop<T: Scalar> {
    controller: BalanceController<cass5::Model<T>, 5>,
}

/// The balance actuators' torque limit per leg (N·m; two legs per merged joint).
pub const BALANCE_TAU_MAX: f64 = 13.0;

impl<T: Scalar> BalanceLoop<T> {
    /// Cass's controller with the generated gains, 13 N·m per leg.
    pub fn new() -> Self {
        Self {
            controller: balance_controller(T::lit(BALANCE_TAU_MAX)),
        }
    }
}

impl<T: Scalar> Default for BalanceLoop<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Loop<T, 10, 5> for BalanceLoop<T> {
    const NAME: &'static str = "balance";
    const PERIOD_US: u32 = 1000;

    fn control(&mut self, ch: &[T; 10]) -> [T; 5] {
        let (q, qd): ([T; 5], [T; 5]) = (first(ch, 0), first(ch, 5));
        let input = BalanceInput::upright(Vector::from(q), Vector::from(qd));
        let out = self.controller.step(&input);
        match out.fault {
            // A controller fault (its own finite checks failed) reaches the supervisor as
            // a non-finite command: `NON_FINITE_COMMAND` and the safe command.
            Some(_) => [T::lit(f64::NAN); 5],
            None => out.total.into(),
        }
    }

    fn gravity(ch: &[T; 10]) -> [T; 5] {
        cass5::Model::<T>::new().gravity(&first(ch, 0))
    }

    fn safety(&self) -> SafetyConfig<T, 5, 10> {
        let (e, r) = (Channel::Encoder, Channel::Rate);
        SafetyConfig {
            torque_limit: [T::lit(2.0 * BALANCE_TAU_MAX); 5],
            rate_limit: [T::lit(5000.0); 5],
            period: T::lit(1e-3),
            period_us: Self::PERIOD_US,
            tick_tolerance_us: 200,
            channels: core::array::from_fn(|i| if i < 5 { e } else { r }),
            min: core::array::from_fn(|i| T::lit(if i < 5 { -0.6 } else { -5.0 })),
            max: core::array::from_fn(|i| T::lit(if i < 5 { 0.6 } else { 5.0 })),
            safe: SafeCommand::GravityOnly,
            recovery_ticks: 50,
            opposition: None,
        }
    }
}

/// Kong's aquatic emulator for both legs of `kong7`.
pub type Aquatic<T> = AquaticEmulator<KongLeftLeg<T>, KongRightLeg<T>>;

/// The aquatic loop: both legs' angles, rates and contact forces → 6 motor commands
/// (left hip, knee, ankle, then right).
pub struct AquaticLoop<T: Scalar> {
    emulator: Option<Aquatic<T>>,
}

/// Body weight of `kong7`'s default patient (N), for the contact channels' range.
fn kong_weight<T: Real>() -> T {
    exodyn_generated::kong7::total_mass::<T>() * T::lit(9.81)
}

impl<T: Scalar> AquaticLoop<T> {
    /// Kong's actuated setting (see [`crate::aquatic_emulator`]); a loop whose
    /// sub-models did not fit together (they do) commands zero.
    pub fn new() -> Self {
        Self {
            emulator: aquatic_emulator().ok(),
        }
    }
}

impl<T: Scalar> Default for AquaticLoop<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Loop<T, 14, 6> for AquaticLoop<T> {
    const NAME: &'static str = "aquatic";
    const PERIOD_US: u32 = 1000;

    fn control(&mut self, ch: &[T; 14]) -> [T; 6] {
        let leg = |at: usize, contact: usize| LegSensors {
            angle: first(ch, at),
            rate: first(ch, at + 3),
            contact: ch.get(contact).copied().unwrap_or(<T as Real>::zero()),
        };
        let input = AquaticInput {
            left: leg(0, 12),
            right: leg(6, 13),
        };
        // An emulator fault (its own sensor checks), or no emulator, reaches the
        // supervisor as a non-finite command: `NON_FINITE_COMMAND` and the safe command.
        match self.emulator.as_mut().map(|e| e.step(&input)) {
            Some(out) if out.fault.is_none() => {
                let (l, r) = (out.left.command, out.right.command);
                [l[0], l[1], l[2], r[0], r[1], r[2]]
            }
            _ => [T::lit(f64::NAN); 6],
        }
    }

    fn safety(&self) -> SafetyConfig<T, 6, 14> {
        let deg = |d: f64| T::lit(d.to_radians());
        // The emulator's own sensor bounds (hip, knee, ankle), 30 rad/s, and contact
        // forces from −10 % to 300 % of the body weight.
        let angle = [[-40.0, 140.0], [-15.0, 160.0], [-60.0, 45.0]];
        let w = kong_weight::<T>();
        let range = |i: usize| match i {
            0..=11 if i % 6 < 3 => {
                let [lo, hi] = angle[i % 3];
                (deg(lo), deg(hi))
            }
            0..=11 => (T::lit(-30.0), T::lit(30.0)),
            _ => (T::lit(-0.1) * w, T::lit(3.0) * w),
        };
        SafetyConfig {
            torque_limit: [T::lit(150.0); 6],
            rate_limit: [T::lit(20_000.0); 6],
            period: T::lit(1e-3),
            period_us: Self::PERIOD_US,
            tick_tolerance_us: 200,
            channels: core::array::from_fn(|i| match i {
                0..=11 if i % 6 < 3 => Channel::Encoder,
                0..=11 => Channel::Rate,
                _ => Channel::Contact,
            }),
            min: core::array::from_fn(|i| range(i).0),
            max: core::array::from_fn(|i| range(i).1),
            safe: SafeCommand::ZeroTorque,
            recovery_ticks: 100,
            opposition: None,
        }
    }
}

/// The PDRAMA loop: Kamnik's filter (9 measurements, then the 6 loads it takes as
/// inputs; the sequential update, as [`crate::exodyn_pdrama_step_f32`]) → the
/// support force `(f_y, f_z)` the robot applies (N).
pub struct PdramaLoop<T: Scalar> {
    filter: PdramaEkf<T>,
    system: pdrama::System<T>,
}

impl<T: Scalar> PdramaLoop<T> {
    /// The filter at rest with the examples' placeholder tuning.
    pub fn new() -> Self {
        Self {
            filter: pdrama_filter(),
            system: pdrama::System::new(),
        }
    }

    /// The filter (its state, covariance and counters).
    pub fn filter(&self) -> &PdramaEkf<T> {
        &self.filter
    }
}

impl<T: Scalar> Default for PdramaLoop<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Loop<T, 15, 2> for PdramaLoop<T> {
    const NAME: &'static str = "pdrama";
    const PERIOD_US: u32 = 500;

    fn control(&mut self, ch: &[T; 15]) -> [T; 2] {
        let (z, u): ([T; 9], [T; 6]) = (first(ch, 0), first(ch, 9));
        // A refused time update keeps the estimate; the filter's stats count it.
        let _ = self.filter.predict(&self.system, &u);
        self.filter
            .update_sequential(&self.system, &z, &u, &[true; 9]);
        let x = self.filter.state();
        [x[5], x[6]]
    }

    fn safety(&self) -> SafetyConfig<T, 2, 15> {
        // gyro; the accelerometers; the shoulder and hip forces; their moments; then
        // the loads u (forces, then moments).
        let range = |i: usize| match i {
            0 => (Channel::Rate, 10.0),
            1 | 2 => (Channel::Load, 50.0),
            3..=6 | 9..=12 => (Channel::Load, 2000.0),
            _ => (Channel::Load, 500.0),
        };
        SafetyConfig {
            torque_limit: [T::lit(1500.0); 2],
            rate_limit: [T::lit(200_000.0); 2],
            period: T::lit(5e-4),
            period_us: Self::PERIOD_US,
            tick_tolerance_us: 100,
            channels: core::array::from_fn(|i| range(i).0),
            min: core::array::from_fn(|i| T::lit(-range(i).1)),
            max: core::array::from_fn(|i| T::lit(range(i).1)),
            safe: SafeCommand::Hold,
            recovery_ticks: 200,
            opposition: None,
        }
    }
}
