//! Kong et al. (2010) experiments: a prescribed motion ([`motion`]) fed tick by tick
//! through the runtime's aquatic emulator on the generated sub-models of the scenario's
//! model, one run per drag law; the findings the paper states measured over every tick
//! ([`Findings`]); CSV, summary and figures like its Figs. 9–11 ([`output`]).

pub mod motion;
pub mod output;

use exodyn_codegen::description::{self, Aquatic, DragLaw, PelvisSpec, Scenario};
use exodyn_runtime::aquatic::{
    Actuator, AquaticEmulator, AquaticInput, AquaticSettings, LegModels, LegSensors, LegTorques,
    PelvisSource, PhaseParams,
};
use exodyn_runtime::DragMode;

use motion::LegMotion;

/// One leg at one recorded sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct LegSample {
    /// The prescribed state and contact forces.
    pub motion: LegMotion,
    /// `f_st`.
    pub stance: f64,
    /// `f_sw`.
    pub swing: f64,
    /// Blended buoyancy torque (N·m), hip, knee, ankle.
    pub buoyancy: [f64; 3],
    /// Blended drag torque (N·m).
    pub drag: [f64; 3],
    /// Desired torque `T_a` (N·m).
    pub torque: [f64; 3],
    /// Control input as torque, `a u` (N·m).
    pub applied: [f64; 3],
    /// Torque the modelled actuator delivers (N·m), with the true acceleration.
    pub delivered: [f64; 3],
    /// The stance sub-model's torques.
    pub stance_torques: LegTorques<f64>,
    /// The swing sub-model's torques.
    pub swing_torques: LegTorques<f64>,
}

/// One recorded sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Left and right leg.
    pub legs: [LegSample; 2],
    /// `f_sat`.
    pub sitting: f64,
    /// `f_STS/Gait`.
    pub moving: f64,
    /// Pelvis pitch (rad).
    pub pelvis_pitch: f64,
    /// Largest Reynolds number of the sub-models the legs are mostly in (zero seated).
    pub reynolds_max: f64,
    /// Whether the tick faulted.
    pub fault: bool,
}

/// The paper's findings, measured over every tick of a run.
#[derive(Clone, Debug, Default)]
pub struct Findings {
    /// Ticks simulated.
    pub ticks: usize,
    /// Ticks answered with a fault.
    pub faults: usize,
    /// Largest change of the desired torque between ticks, per joint over both legs
    /// (N·m).
    pub largest_jump: [f64; 3],
    /// Largest |desired torque| per joint (N·m).
    pub largest_torque: [f64; 3],
    /// Largest |desired torque| while seated (`f_sat` > 0.99; N·m).
    pub seated_torque: f64,
    /// Largest blended |buoyancy| and |drag| torque over all joints (N·m).
    pub largest_buoyancy: f64,
    /// See `largest_buoyancy`.
    pub largest_drag: f64,
    /// Sub-model drag evaluations (ticks × legs × 2), and those whose drag power
    /// `q̇ · τ_drag` is positive (adds energy).
    pub drag_evaluations: usize,
    /// See `drag_evaluations`.
    pub drag_power_positive: usize,
    /// Evaluations of the sub-model each leg is mostly in (not seated), and those with
    /// positive drag power: what the blended torque mostly carries.
    pub active_evaluations: usize,
    /// See `active_evaluations`.
    pub active_power_positive: usize,
    /// The largest drag power of an active sub-model (W).
    pub largest_drag_power: f64,
    /// Ticks with the shown leg in stance (`f_st` > 0.9), the knee torque's mean and the
    /// share of them that extends the knee (negative).
    pub stance_ticks: usize,
    /// See `stance_ticks`.
    pub stance_knee_mean: f64,
    /// See `stance_ticks`.
    pub stance_knee_extending: f64,
    /// Ticks of the shown leg in stance with the knee flexed more than 10°, and the share
    /// of them whose buoyant knee torque extends it.
    pub flexed_stance_ticks: usize,
    /// See `flexed_stance_ticks`.
    pub flexed_stance_extending: f64,
    /// Mean |blended knee buoyancy| in stance and in swing (`f_sw` > 0.9) of the shown leg.
    pub stance_knee_buoyancy: f64,
    /// See `stance_knee_buoyancy`.
    pub swing_knee_buoyancy: f64,
    /// Ticks of the shown leg in swing.
    pub swing_ticks: usize,
    /// The largest stance contribution `|f_st T_st|` to a joint of the shown leg in
    /// swing (N·m): the residue of a weight that never vanishes.
    pub swing_leak: f64,
    /// Knee moving into flexion (sitting down, > 0.05 rad/s) under an extension assist
    /// (T < −0.1 N·m): ticks, and the share with |a u| < |T|.
    pub flexing_ticks: usize,
    /// See `flexing_ticks`.
    pub flexing_smaller: f64,
    /// Knee extending (standing up): ticks, and the share with |a u| > |T|.
    pub extending_ticks: usize,
    /// See `extending_ticks`.
    pub extending_larger: f64,
    /// Largest |delivered − desired| torque (N·m).
    pub largest_delivery_error: f64,
    /// Largest Reynolds number.
    pub reynolds_max: f64,
}

/// One run: a drag law's pass through the motion.
#[derive(Clone, Debug)]
pub struct AquaticRun {
    /// The drag law.
    pub law: DragLaw,
    /// Samples at the output rate.
    pub samples: Vec<Sample>,
    /// Stick figures: time and the segments' end points `(x, z)` (m).
    pub sticks: Vec<crate::figures::Snapshot>,
    /// The findings.
    pub findings: Findings,
}

/// The full model's view for stick figures: its frames' poses, the drag lines (link,
/// start, direction, length in link frames) and each leg's full coordinates.
pub struct Body<'a> {
    /// The full model, compiled.
    pub model: std::sync::Arc<exodyn_jit::plant::JitModel>,
    /// Its description.
    pub description: &'a description::Model,
    /// Full coordinates of the left and right leg's hip, knee, ankle.
    pub legs: [[usize; 3]; 2],
    /// Body weight (N).
    pub weight: f64,
}

/// The leg shown in the paper's figures: the right for walking (Fig. 11), else left.
pub fn shown_leg(a: &Aquatic) -> usize {
    match a.motion {
        description::Motion::Walking { .. } => 1,
        description::Motion::SitStandSit { .. } => 0,
    }
}

fn settings(a: &Aquatic, weight: f64, rate: f64, law: DragLaw) -> AquaticSettings<f64> {
    let mut s = AquaticSettings::for_body_weight(weight);
    s.immersion = a.immersion;
    s.drag = match law {
        DragLaw::Exact => DragMode::Exact,
        DragLaw::Published => DragMode::Published,
    };
    s.pelvis = match a.pelvis {
        PelvisSpec::Upright => PelvisSource::Upright,
        PelvisSpec::StanceLegs => PelvisSource::StanceLegs,
        PelvisSpec::StanceLegsAtRest => PelvisSource::StanceLegsAtRest,
    };
    if let Some([s_both, s_each, x0_both, x0_left, x0_right]) = a.phase {
        s.phase = PhaseParams {
            s_both,
            s_each,
            x0_both,
            x0_left,
            x0_right,
        };
    }
    if let Some(act) = a.actuator {
        let one = Actuator {
            torque_constant: act.torque_constant,
            coulomb: act.coulomb,
            viscous: act.viscous,
            inertia: act.inertia,
            sign_width: act.sign_width,
        };
        s.actuators = [[one; 3]; 2];
    }
    s.command_limit = [1e6; 3];
    s.period = 1.0 / rate;
    s
}

/// Runs every drag law of `a` through the emulator of legs `left`, `right`.
pub fn run_all<L, R>(
    scenario: &Scenario,
    a: &Aquatic,
    left: &L,
    right: &R,
    body: &Body<'_>,
) -> Vec<AquaticRun>
where
    L: LegModels<Real = f64> + Clone,
    R: LegModels<Real = f64> + Clone,
{
    a.drag
        .iter()
        .map(|&law| run(scenario, a, law, left.clone(), right.clone(), body))
        .collect()
}

fn run<L, R>(
    scenario: &Scenario,
    a: &Aquatic,
    law: DragLaw,
    left: L,
    right: R,
    body: &Body<'_>,
) -> AquaticRun
where
    L: LegModels<Real = f64> + Clone,
    R: LegModels<Real = f64> + Clone,
{
    let rate = scenario.control_rate;
    let settings = settings(a, body.weight, rate, law);
    let (probe_left, probe_right) = (left.clone(), right.clone());
    let mut emulator = AquaticEmulator::new(left, right, settings);
    let ticks = (scenario.duration * rate).round() as usize;
    let every = (rate / scenario.output_rate).round().max(1.0) as usize;
    let n_sticks = 12;
    let stick_every = (ticks / n_sticks).max(1);
    let shown = shown_leg(a);
    let mut f = Findings {
        ticks: ticks + 1,
        ..Findings::default()
    };
    let mut samples = Vec::with_capacity(ticks / every + 1);
    let mut sticks = Vec::new();
    let mut previous: Option<[[f64; 3]; 2]> = None;
    let (mut stance_knee, mut stance_buoy, mut swing_buoy, mut stance_ext) =
        (0.0, 0.0, 0.0, 0usize);
    let (mut flex_smaller, mut ext_larger, mut flexed_ext) = (0usize, 0usize, 0usize);
    for k in 0..=ticks {
        let t = k as f64 / rate;
        let legs = motion::sample(&a.motion, body.weight, t);
        let sensors = |m: &LegMotion| LegSensors {
            angle: m.angle,
            rate: m.rate,
            contact: m.contact(),
        };
        let out = emulator.step(&AquaticInput {
            left: sensors(&legs[0]),
            right: sensors(&legs[1]),
        });
        if out.fault.is_some() {
            f.faults += 1;
        }
        let outs = [out.left, out.right];
        let mode = settings.drag;
        let d = [
            probe_left.drag_diagnostics(&legs[0].angle, &legs[0].rate, &out.pelvis, mode),
            probe_right.drag_diagnostics(&legs[1].angle, &legs[1].rate, &out.pelvis, mode),
        ];
        let mut leg_samples = [LegSample::default(); 2];
        for side in 0..2 {
            let o = &outs[side];
            let m = &legs[side];
            let act = &settings.actuators[side];
            let applied: [f64; 3] = std::array::from_fn(|j| act[j].torque_constant * o.command[j]);
            let delivered: [f64; 3] =
                std::array::from_fn(|j| act[j].output(o.command[j], m.rate[j], m.acceleration[j]));
            let (buoyancy, drag) = (o.buoyancy(), o.drag());
            for j in 0..3 {
                f.largest_torque[j] = f.largest_torque[j].max(o.torque[j].abs());
                f.largest_buoyancy = f.largest_buoyancy.max(buoyancy[j].abs());
                f.largest_drag = f.largest_drag.max(drag[j].abs());
                if out.fault.is_none() {
                    f.largest_delivery_error = f
                        .largest_delivery_error
                        .max((delivered[j] - o.torque[j]).abs());
                }
            }
            if out.phases.sitting > 0.99 {
                f.seated_torque = o.torque.iter().fold(f.seated_torque, |s, t| s.max(t.abs()));
            }
            for p in [d[side].stance_power, d[side].swing_power] {
                f.drag_evaluations += 1;
                f.drag_power_positive += usize::from(p > 1e-9);
            }
            if out.phases.sitting < 0.5 {
                let p = if o.phase.stance >= o.phase.swing {
                    d[side].stance_power
                } else {
                    d[side].swing_power
                };
                f.active_evaluations += 1;
                f.active_power_positive += usize::from(p > 1e-9);
                f.largest_drag_power = f.largest_drag_power.max(p);
            }
            if side == shown {
                if o.phase.stance > 0.9 {
                    f.stance_ticks += 1;
                    stance_knee += o.torque[1];
                    stance_buoy += buoyancy[1].abs();
                    if o.torque[1] < 0.0 {
                        stance_ext += 1;
                    }
                    if m.angle[1] > 10f64.to_radians() {
                        f.flexed_stance_ticks += 1;
                        flexed_ext += usize::from(buoyancy[1] < 0.0);
                    }
                }
                if o.phase.swing > 0.9 {
                    f.swing_ticks += 1;
                    swing_buoy += buoyancy[1].abs();
                    f.swing_leak = o
                        .stance
                        .total()
                        .iter()
                        .fold(f.swing_leak, |m, t| m.max((o.phase.stance * t).abs()));
                }
                // Under an extension assist (Fig. 10's sitting down and standing up).
                if a.actuator.is_some() && o.torque[1] < -0.1 {
                    if m.rate[1] > 0.05 {
                        f.flexing_ticks += 1;
                        flex_smaller += usize::from(applied[1].abs() < o.torque[1].abs());
                    } else if m.rate[1] < -0.05 {
                        f.extending_ticks += 1;
                        ext_larger += usize::from(applied[1].abs() > o.torque[1].abs());
                    }
                }
            }
            leg_samples[side] = LegSample {
                motion: *m,
                stance: o.phase.stance,
                swing: o.phase.swing,
                buoyancy,
                drag,
                torque: o.torque,
                applied,
                delivered,
                stance_torques: o.stance,
                swing_torques: o.swing,
            };
        }
        let torques = [outs[0].torque, outs[1].torque];
        if let Some(p) = previous {
            for side in 0..2 {
                for j in 0..3 {
                    f.largest_jump[j] =
                        f.largest_jump[j].max((torques[side][j] - p[side][j]).abs());
                }
            }
        }
        previous = Some(torques);
        // The Reynolds number of the sub-model each leg is mostly in.
        let active = |side: usize| {
            if outs[side].phase.stance >= outs[side].phase.swing {
                d[side].stance_reynolds
            } else {
                d[side].swing_reynolds
            }
        };
        let reynolds = if out.phases.sitting > 0.5 {
            0.0
        } else {
            active(0).max(active(1))
        };
        f.reynolds_max = f.reynolds_max.max(reynolds);
        if k % every == 0 {
            samples.push(Sample {
                t,
                legs: leg_samples,
                sitting: out.phases.sitting,
                moving: out.phases.moving,
                pelvis_pitch: out.pelvis.pitch,
                reynolds_max: reynolds,
                fault: out.fault.is_some(),
            });
        }
        if k % stick_every == 0 && sticks.len() <= n_sticks {
            sticks.push((t, stick(body, &legs, &out.pelvis)));
        }
    }
    let share = |n: usize, of: usize| if of == 0 { 0.0 } else { n as f64 / of as f64 };
    f.stance_knee_mean = if f.stance_ticks > 0 {
        stance_knee / f.stance_ticks as f64
    } else {
        0.0
    };
    f.stance_knee_extending = share(stance_ext, f.stance_ticks);
    f.flexed_stance_extending = share(flexed_ext, f.flexed_stance_ticks);
    f.stance_knee_buoyancy = if f.stance_ticks > 0 {
        stance_buoy / f.stance_ticks as f64
    } else {
        0.0
    };
    f.swing_knee_buoyancy = if f.swing_ticks > 0 {
        swing_buoy / f.swing_ticks as f64
    } else {
        0.0
    };
    f.flexing_smaller = share(flex_smaller, f.flexing_ticks);
    f.extending_larger = share(ext_larger, f.extending_ticks);
    AquaticRun {
        law,
        samples,
        sticks,
        findings: f,
    }
}

/// The body's drag lines in the sagittal plane at the prescribed pose, the HAT placed by
/// the pelvis the swing legs hung from.
fn stick(
    body: &Body<'_>,
    legs: &[LegMotion; 2],
    pelvis: &exodyn_runtime::aquatic::Pelvis<f64>,
) -> Vec<[(f64, f64); 2]> {
    let mut q = vec![0.0; body.model.dof()];
    for (coordinates, leg) in body.legs.iter().zip(legs) {
        for (&i, &angle) in coordinates.iter().zip(&leg.angle) {
            if let Some(slot) = q.get_mut(i) {
                *slot = angle;
            }
        }
    }
    let (s, c) = pelvis.pitch.sin_cos();
    // Pitch θ about −y (kong7's BASE_AXES[2]; the stick figure is drawn in x–z):
    // x' = c x − s z, z' = s x + c z.
    let place = |p: [f64; 3]| {
        (
            c * p[0] - s * p[2] + pelvis.position[0],
            s * p[0] + c * p[2] + pelvis.position[1],
        )
    };
    let Some(h) = &body.description.hydro else {
        return Vec::new();
    };
    h.lines
        .iter()
        .filter_map(|line| {
            let name = &body.description.links[line.link].name;
            let pose = body.model.frame_pose(name, &q)?;
            let at = |x: f64| {
                let local: [f64; 3] =
                    std::array::from_fn(|i| line.start[i] + x * line.direction[i]);
                let world: [f64; 3] = std::array::from_fn(|r| {
                    pose[r][0] * local[0]
                        + pose[r][1] * local[1]
                        + pose[r][2] * local[2]
                        + pose[r][3]
                });
                place(world)
            };
            Some([at(0.0), at(line.length)])
        })
        .collect()
}
