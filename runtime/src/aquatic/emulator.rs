//! The 1 kHz pipeline of Kong et al. (2010, §IV-C, S22) for both legs: read the joint
//! angles, rates and contact forces; evaluate the swing and stance sub-models of each
//! leg whatever the phase; weight them by the phase likelihoods; compensate the
//! actuators; command the motors. One [`AquaticEmulator::step`] per tick, no heap, no
//! panic; a sensor value that is not finite or leaves its range gets zero commands and
//! a [`AquaticFault`].

use crate::{DragMode, Real};

use super::actuator::{Actuator, RateDerivative};
use super::leg::{LegModels, LegTorques, Pelvis, LEG_JOINTS};
use super::phase::{LegPhase, PhaseParams, Phases};

/// Where the swing sub-model's pelvis comes from (E7, E18).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PelvisSource {
    /// Upright and at rest: the paper's "pinned at the hip".
    Upright,
    /// Posed and moving as the stance legs carry it, weighted by their stance (and, while
    /// seated, sitting) likelihoods: the recommended reading (the default).
    #[default]
    StanceLegs,
    /// Posed by the stance legs but at rest (E18's "selectable zero" hip velocity).
    StanceLegsAtRest,
}

/// A leg: `Left` or `Right`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The left leg.
    Left,
    /// The right leg.
    Right,
}

/// Why a tick was answered with zero commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AquaticFault {
    /// A sensor value is NaN or infinite.
    NonFiniteInput,
    /// A joint angle is outside its range (`joint`: 0 hip, 1 knee, 2 ankle).
    AngleOutOfRange {
        /// The leg.
        side: Side,
        /// The joint.
        joint: usize,
    },
    /// A joint rate exceeds its bound.
    RateOutOfRange {
        /// The leg.
        side: Side,
        /// The joint.
        joint: usize,
    },
    /// A contact force is outside its range.
    ContactOutOfRange {
        /// The leg.
        side: Side,
    },
    /// The torques came out non-finite (a model evaluated outside its domain).
    NonFiniteOutput,
    /// A setting is not usable: a command limit or sensor bound not finite, a negative
    /// command limit, a period not above zero, a negative filter time constant.
    InvalidSettings,
}

/// The ranges beyond which a sensor is taken to be faulty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorLimits<T> {
    /// `[min, max]` angle per joint (rad), hip, knee, ankle.
    pub angle: [[T; 2]; LEG_JOINTS],
    /// Largest joint rate magnitude (rad/s).
    pub rate: T,
    /// `[min, max]` summed contact force of one foot (N).
    pub contact: [T; 2],
}

impl<T: Real> SensorLimits<T> {
    /// Generous bounds for an adult of weight `weight` (N): joint ranges a little wider
    /// than the AAOS active ranges (hip −40°…140°, knee −15°…160°, ankle −60°…45°),
    /// 30 rad/s, contact forces from −10 % to 300 % of the weight.
    pub fn for_body_weight(weight: T) -> Self {
        let deg = |d: f64| T::lit(d.to_radians());
        Self {
            angle: [
                [deg(-40.0), deg(140.0)],
                [deg(-15.0), deg(160.0)],
                [deg(-60.0), deg(45.0)],
            ],
            rate: T::lit(30.0),
            contact: [T::lit(-0.1) * weight, T::lit(3.0) * weight],
        }
    }
}

/// Everything the emulator is configured with; [`AquaticEmulator::settings_mut`] changes
/// it between ticks (immersion and drag mode at run time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AquaticSettings<T> {
    /// Buoyancy gain `β_b` in `[0, 1]` (Kong: 0.5 computation only, 0.3 actuated).
    pub immersion: T,
    /// Drag law.
    pub drag: DragMode,
    /// Phase likelihood parameters.
    pub phase: PhaseParams<T>,
    /// The sitting torque `T_sat` per joint (N·m; the paper's zero, eq. 19).
    pub sitting_torque: [T; LEG_JOINTS],
    /// Actuators, left leg then right, hip, knee, ankle.
    pub actuators: [[Actuator<T>; LEG_JOINTS]; 2],
    /// Largest command magnitude per joint (units of `u`).
    pub command_limit: [T; LEG_JOINTS],
    /// Where the swing legs' pelvis comes from.
    pub pelvis: PelvisSource,
    /// Sensor ranges.
    pub limits: SensorLimits<T>,
    /// Tick period (s).
    pub period: T,
    /// Time constant of the filtered rate derivative (s).
    pub derivative_time_constant: T,
}

impl<T: Real> AquaticSettings<T> {
    /// Kong's actuated setting for a body of weight `weight` (N): `β_b = 0.3`, exact
    /// drag, our placeholder phase parameters and limits, ideal actuators limited to
    /// 150 N·m, pelvis from the stance legs, 1 kHz, a 10 ms derivative filter.
    pub fn for_body_weight(weight: T) -> Self {
        Self {
            immersion: T::lit(0.3),
            drag: DragMode::Exact,
            phase: PhaseParams::for_body_weight(weight),
            sitting_torque: [T::zero(); LEG_JOINTS],
            actuators: [[Actuator::ideal(); LEG_JOINTS]; 2],
            command_limit: [T::lit(150.0); LEG_JOINTS],
            pelvis: PelvisSource::StanceLegs,
            limits: SensorLimits::for_body_weight(weight),
            period: T::lit(1e-3),
            derivative_time_constant: T::lit(0.01),
        }
    }
}

/// One leg's sensors (angles and rates hip, knee, ankle; relative, the exoskeleton's
/// convention).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegSensors<T> {
    /// Joint angles (rad).
    pub angle: [T; LEG_JOINTS],
    /// Joint rates (rad/s).
    pub rate: [T; LEG_JOINTS],
    /// The foot's summed contact force, heel and metatarsal sensors (N).
    pub contact: T,
}

/// One tick's sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AquaticInput<T> {
    /// Left leg.
    pub left: LegSensors<T>,
    /// Right leg.
    pub right: LegSensors<T>,
}

/// One leg's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegOutput<T> {
    /// Motor commands `U` (eq. 24), hip, knee, ankle.
    pub command: [T; LEG_JOINTS],
    /// Blended desired torque `T_a = J F` (eqs. 21–22, N·m).
    pub torque: [T; LEG_JOINTS],
    /// The stance sub-model's torques.
    pub stance: LegTorques<T>,
    /// The swing sub-model's torques.
    pub swing: LegTorques<T>,
    /// The weights `F` (eqs. 17–18).
    pub phase: LegPhase<T>,
    /// The estimated joint accelerations the compensator used (rad/s²).
    pub acceleration: [T; LEG_JOINTS],
}

impl<T: Real> LegOutput<T> {
    /// The blended buoyancy torque `f_st τ_b,st + f_sw τ_b,sw` (N·m).
    pub fn buoyancy(&self) -> [T; LEG_JOINTS] {
        core::array::from_fn(|j| {
            self.phase.stance * self.stance.buoyancy[j] + self.phase.swing * self.swing.buoyancy[j]
        })
    }
    /// The blended drag torque (N·m).
    pub fn drag(&self) -> [T; LEG_JOINTS] {
        core::array::from_fn(|j| {
            self.phase.stance * self.stance.drag[j] + self.phase.swing * self.swing.drag[j]
        })
    }
}

/// One tick's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AquaticOutput<T> {
    /// Left leg.
    pub left: LegOutput<T>,
    /// Right leg.
    pub right: LegOutput<T>,
    /// The likelihoods.
    pub phases: Phases<T>,
    /// The pelvis the swing sub-models hung from.
    pub pelvis: Pelvis<T>,
    /// Whether a command was clipped to its limit.
    pub saturated: bool,
    /// Set when the tick was answered with zero commands.
    pub fault: Option<AquaticFault>,
}

/// Aquatic-therapy emulation for two legs (`L`, `R`: their generated sub-models).
#[derive(Clone, Debug)]
pub struct AquaticEmulator<L: LegModels, R: LegModels<Real = L::Real>> {
    left: L,
    right: R,
    settings: AquaticSettings<L::Real>,
    derivative: [RateDerivative<L::Real, LEG_JOINTS>; 2],
}

impl<T: Real, L: LegModels<Real = T>, R: LegModels<Real = T>> AquaticEmulator<L, R> {
    /// An emulator of the legs `left` and `right` under `settings`.
    pub fn new(left: L, right: R, settings: AquaticSettings<T>) -> Self {
        Self {
            left,
            right,
            settings,
            derivative: [RateDerivative::default(); 2],
        }
    }

    /// The settings.
    pub fn settings(&self) -> &AquaticSettings<T> {
        &self.settings
    }

    /// The settings, to change between ticks (immersion, drag mode, …).
    pub fn settings_mut(&mut self) -> &mut AquaticSettings<T> {
        &mut self.settings
    }

    /// Sets the buoyancy gain `β_b`, clamped to `[0, 1]` (a non-finite value leaves it).
    pub fn set_immersion(&mut self, immersion: T) {
        if immersion.is_finite() {
            self.settings.immersion = immersion.clamp_to(T::zero(), T::one());
        }
    }

    /// Sets the drag law.
    pub fn set_drag_mode(&mut self, mode: DragMode) {
        self.settings.drag = mode;
    }

    /// The first fault of the settings or of `input`, if any.
    fn check(&self, input: &AquaticInput<T>) -> Option<AquaticFault> {
        let s = &self.settings;
        let lim = &s.limits;
        let settings_ok = s
            .command_limit
            .iter()
            .all(|l| l.is_finite() && *l >= T::zero())
            && s.period.is_finite()
            && s.period > T::zero()
            && s.derivative_time_constant.is_finite()
            && s.derivative_time_constant >= T::zero()
            && s.immersion.is_finite()
            && lim.rate.is_finite()
            && lim.contact.iter().all(|v| v.is_finite())
            && lim.angle.iter().flatten().all(|v| v.is_finite());
        if !settings_ok {
            return Some(AquaticFault::InvalidSettings);
        }
        for (side, s) in [(Side::Left, &input.left), (Side::Right, &input.right)] {
            let finite = s.contact.is_finite()
                && s.angle.iter().all(|v| v.is_finite())
                && s.rate.iter().all(|v| v.is_finite());
            if !finite {
                return Some(AquaticFault::NonFiniteInput);
            }
            for joint in 0..LEG_JOINTS {
                if s.angle[joint] < lim.angle[joint][0] || s.angle[joint] > lim.angle[joint][1] {
                    return Some(AquaticFault::AngleOutOfRange { side, joint });
                }
                if s.rate[joint].abs() > lim.rate {
                    return Some(AquaticFault::RateOutOfRange { side, joint });
                }
            }
            if s.contact < lim.contact[0] || s.contact > lim.contact[1] {
                return Some(AquaticFault::ContactOutOfRange { side });
            }
        }
        None
    }

    /// Zero commands with the fault flagged; the derivative filters start afresh.
    fn safe(&mut self, fault: AquaticFault) -> AquaticOutput<T> {
        self.derivative = [RateDerivative::default(); 2];
        AquaticOutput {
            fault: Some(fault),
            ..AquaticOutput::default()
        }
    }

    /// The pelvis for the swing sub-models.
    fn pelvis(&self, input: &AquaticInput<T>, phases: &Phases<T>) -> Pelvis<T> {
        let at_rest = match self.settings.pelvis {
            PelvisSource::Upright => return Pelvis::default(),
            PelvisSource::StanceLegs => false,
            PelvisSource::StanceLegsAtRest => true,
        };
        let l = self.left.pelvis(&input.left.angle, &input.left.rate);
        let r = self.right.pelvis(&input.right.angle, &input.right.rate);
        // A foot flat on the ground places the pelvis: a stance foot, or either while
        // seated; with both feet off (both swinging), upright. The weights sum to at
        // least 3/4 (f_sat + f_st + f_sw = 1 per leg).
        let half = T::lit(0.5);
        let wl = phases.left.stance + half * phases.sitting;
        let wr = phases.right.stance + half * phases.sitting;
        let wu = phases.left.swing * phases.right.swing;
        let total = wl + wr + wu;
        let mix = |a: T, b: T| (wl * a + wr * b) / total;
        let mut p = Pelvis {
            position: [
                mix(l.position[0], r.position[0]),
                mix(l.position[1], r.position[1]),
            ],
            pitch: mix(l.pitch, r.pitch),
            velocity: [
                mix(l.velocity[0], r.velocity[0]),
                mix(l.velocity[1], r.velocity[1]),
            ],
            pitch_rate: mix(l.pitch_rate, r.pitch_rate),
        };
        if at_rest {
            p.velocity = [T::zero(); 2];
            p.pitch_rate = T::zero();
        }
        p
    }

    /// One tick: sensors in, motor commands out.
    pub fn step(&mut self, input: &AquaticInput<T>) -> AquaticOutput<T> {
        if let Some(fault) = self.check(input) {
            return self.safe(fault);
        }
        let s = self.settings;
        let phases = s.phase.phases(input.left.contact, input.right.contact);
        let pelvis = self.pelvis(input, &phases);
        let mut saturated = false;
        let mut leg = |actuators: &[Actuator<T>; LEG_JOINTS],
                       sensors: &LegSensors<T>,
                       phase: LegPhase<T>,
                       stance: LegTorques<T>,
                       swing: LegTorques<T>,
                       derivative: &mut RateDerivative<T, LEG_JOINTS>| {
            let acceleration =
                derivative.update(&sensors.rate, s.period, s.derivative_time_constant);
            let (st, sw) = (stance.total(), swing.total());
            let mut out = LegOutput {
                stance,
                swing,
                phase,
                acceleration,
                ..LegOutput::default()
            };
            for j in 0..LEG_JOINTS {
                // T_a = J F (eqs. 19–22).
                out.torque[j] = phase.stance * st[j]
                    + phase.swing * sw[j]
                    + phase.sitting * s.sitting_torque[j];
                let u = actuators[j].command(out.torque[j], sensors.rate[j], acceleration[j]);
                let limit = s.command_limit[j];
                if u.abs() > limit {
                    saturated = true;
                }
                out.command[j] = u.clamp_to(-limit, limit);
            }
            out
        };
        let (il, ir) = (&input.left, &input.right);
        let (mut dl, mut dr) = (self.derivative[0], self.derivative[1]);
        let left = leg(
            &s.actuators[0],
            il,
            phases.left,
            self.left.stance(&il.angle, &il.rate, s.immersion, s.drag),
            self.left
                .swing(&il.angle, &il.rate, &pelvis, s.immersion, s.drag),
            &mut dl,
        );
        let right = leg(
            &s.actuators[1],
            ir,
            phases.right,
            self.right.stance(&ir.angle, &ir.rate, s.immersion, s.drag),
            self.right
                .swing(&ir.angle, &ir.rate, &pelvis, s.immersion, s.drag),
            &mut dr,
        );
        self.derivative = [dl, dr];
        let finite = left
            .command
            .iter()
            .chain(&right.command)
            .chain(&left.torque)
            .chain(&right.torque)
            .all(|v| v.is_finite());
        if !finite {
            return self.safe(AquaticFault::NonFiniteOutput);
        }
        AquaticOutput {
            left,
            right,
            phases,
            pelvis,
            saturated,
            fault: None,
        }
    }
}
