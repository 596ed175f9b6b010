//! One run of a balance-training experiment (Cass 2008, chapter 5): the compiled
//! parametric plant integrated by RK4, the runtime's [`BalanceController`] sampled and
//! held at the control rate, a push mapped through the push point's Jacobian (or E58's
//! inertia reading), and what the thesis measures: the centre of mass, the joint angles,
//! the controller and gravity torques, falls and impossible poses, return and settling
//! times.

use exodyn_codegen::description::{Balance, Direction, Push, Scenario};
use exodyn_runtime::control::{
    Authority, BalanceController, BalanceGains, BalanceInput, LearningScope, Reference, Saturation,
    SaturationScope, Sinusoid,
};
use exodyn_runtime::linalg::Vector;
use exodyn_runtime::{CentreOfMass, Kinematics, LqrDesign, Parameters, RigidBodyDynamics};

/// What a plant must offer the balance experiment.
pub trait BalancePlant<const N: usize>:
    RigidBodyDynamics<N, Real = f64>
    + CentreOfMass<N>
    + Kinematics<N>
    + LqrDesign<N>
    + Parameters
    + Clone
    + Send
    + Sync
{
}

impl<P, const N: usize> BalancePlant<N> for P where
    P: RigidBodyDynamics<N, Real = f64>
        + CentreOfMass<N>
        + Kinematics<N>
        + LqrDesign<N>
        + Parameters
        + Clone
        + Send
        + Sync
{
}

/// The settings of one run, after the sweep has chosen its values.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Label: the family and the sweep values (`all_a0.5_anterior`).
    pub label: String,
    /// The sweep family.
    pub family: String,
    /// The sweep values, as `(axis, value)`, for summaries.
    pub axes: Vec<(String, String)>,
    /// Feedback authority per joint.
    pub alpha: Vec<f64>,
    /// Actuator limit (N·m per actuator), total-or-feedback, per-leg.
    pub saturation: Option<(f64, bool, bool)>,
    /// The push.
    pub push: Option<Push>,
    /// Plant factors (mass, inertia, COM distance).
    pub plant: [f64; 3],
}

/// One recorded sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: Vec<f64>,
    /// Joint rates (rad/s).
    pub qd: Vec<f64>,
    /// Controller (feedback) torque per merged joint (N·m).
    pub feedback: Vec<f64>,
    /// Gravity-compensation torque (N·m).
    pub gravity: Vec<f64>,
    /// Applied torque (N·m).
    pub total: Vec<f64>,
    /// Whole-body centre of mass (m).
    pub com: [f64; 3],
}

/// What a run showed.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Peak horizontal excursion of the centre of mass from its start, in the push's
    /// plane (m; the largest in any direction without a push).
    pub peak: f64,
    /// When it peaked (s).
    pub peak_time: f64,
    /// Time from push onset until the excursion is back to 40 % of the peak (E69).
    pub return40_from_onset: Option<f64>,
    /// The same from the peak.
    pub return40_from_peak: Option<f64>,
    /// From push onset until the excursion stays within 5 % of the peak (or 1 mm).
    pub settling: Option<f64>,
    /// Largest lean of the centre of mass from the ankle: anterior, posterior, lateral
    /// (rad, positive).
    pub lean: [f64; 3],
    /// The run left the joint-angle range (`divergence`) or stopped being finite.
    pub diverged: bool,
    /// The lean went past a limit: anterior, posterior, lateral.
    pub lean_exceeded: [bool; 3],
    /// The hyperextension joint went past its limit.
    pub hyperextension: bool,
    /// The centre of mass left the support polygon.
    pub outside_support: bool,
    /// The joints (coordinates) that left their range of motion.
    pub out_of_range: Vec<usize>,
    /// Stable: not diverged, and settled within the run.
    pub stable: bool,
    /// Largest |controller torque| per joint (N·m).
    pub max_feedback: Vec<f64>,
    /// Largest |gravity-compensation torque| per joint (N·m).
    pub max_gravity: Vec<f64>,
    /// Largest |controller + gravity| per joint, before saturation (N·m, E62).
    pub max_sum: Vec<f64>,
    /// Largest |applied torque| per joint (N·m).
    pub max_total: Vec<f64>,
    /// Share of control periods with a clipped joint.
    pub saturated_share: f64,
    /// Largest and smallest angle of each joint (rad).
    pub angle_range: Vec<(f64, f64)>,
}

/// A run's samples and outcome.
#[derive(Clone, Debug)]
pub struct Run {
    /// The settings.
    pub spec: RunSpec,
    /// Samples at the output rate.
    pub samples: Vec<Sample>,
    /// The outcome.
    pub outcome: Outcome,
    /// Frame origins at the samples of the stick figures: per sample, per link, the world
    /// position of the link origin and of its centre of mass end (m).
    pub sticks: Vec<(f64, Vec<[f64; 3]>)>,
}

/// The support polygon around the ankle, from the patient's feet (m): anterior and
/// posterior reach of the feet, and half the stance width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Toe in front of the ankle.
    pub anterior: f64,
    /// Heel behind the ankle.
    pub posterior: f64,
    /// Outer edge of the feet from the midline.
    pub lateral: f64,
}

/// Scales the parameters of `plant` by the factors (mass, inertia, COM distance): every
/// `<link>_mass` by the first, `<link>_i..` by the second, `<link>_com_.` by the third.
pub fn scale_plant<P: Parameters<Real = f64>>(plant: &mut P, factors: [f64; 3]) {
    let names = plant.parameter_names();
    for (name, value) in names.iter().zip(plant.parameters_mut()) {
        let f = if name.ends_with("_mass") {
            factors[0]
        } else if name.contains("_com_") {
            factors[2]
        } else {
            factors[1]
        };
        *value *= f;
    }
}

/// The generalised force of the push at `q` (while it acts).
fn push_force<P: BalancePlant<N>, const N: usize>(
    push: &Push,
    nominal: &P,
    plant: &P,
    q: &[f64; N],
    jacobian: Option<usize>,
    height: f64,
) -> [f64; N] {
    let mut f = [0.0; N];
    let dir = push.direction.unit();
    match push.inertia_model {
        // E58: the generalised acceleration d = F / (m h) on the ankle of the push plane,
        // applied through the nominal inertia: F_gen = A_o(θ) d e_ankle.
        Some((sagittal, coronal)) => {
            let joint = if push.direction == Direction::Lateral {
                coronal
            } else {
                sagittal
            };
            // With +q about +y tilting forward, an anterior push accelerates the sagittal
            // ankle positively; about +x, +q tilts toward −y, so a push to +y is negative.
            let sign = match push.direction {
                Direction::Anterior => 1.0,
                Direction::Posterior => -1.0,
                Direction::Lateral => -1.0,
            };
            let d = sign * push.force / (nominal.total_mass() * height.max(1e-3));
            let m = nominal.mass_matrix(q);
            for (i, fi) in f.iter_mut().enumerate() {
                *fi = m[i][joint] * d;
            }
        }
        None => {
            // Jᵀ F, J the linear rows of the point's Jacobian.
            let lin: [[f64; N]; 3] = match jacobian {
                None => plant.com_jacobian(q),
                Some(k) => match plant.frame_jacobian(k, q) {
                    Some(j) => [j[3], j[4], j[5]],
                    None => [[0.0; N]; 3],
                },
            };
            for (i, fi) in f.iter_mut().enumerate() {
                *fi = push.force * (0..3).map(|r| lin[r][i] * dir[r]).sum::<f64>();
            }
        }
    }
    f
}

/// Runs one balance experiment on `nominal`, the plant with the description's values
/// (the run scales a copy of it by `spec.plant`).
pub fn run<P: BalancePlant<N>, const N: usize>(
    nominal: &P,
    scenario: &Scenario,
    balance: &Balance,
    spec: &RunSpec,
    support: Support,
) -> Run {
    let nominal = nominal.clone();
    let mut plant = nominal.clone();
    scale_plant(&mut plant, spec.plant);
    let gains = BalanceGains::<f64, N>::from_lqr(&nominal.lqr_split_stiffness(), &nominal.lqr_kd());
    let mut controller = BalanceController::new(nominal.clone(), gains);
    let vec = |v: &[f64]| Vector::<f64, N>::from_fn(|i, _| v.get(i).copied().unwrap_or(0.0));
    controller.set_authority(Authority {
        alpha: vec(&spec.alpha),
        beta: vec(&balance.beta),
        learning: balance.learning,
        scope: if balance.learning_total {
            LearningScope::Total
        } else {
            LearningScope::Feedback
        },
    });
    let mut legs = [1u8; N];
    for (l, &x) in legs.iter_mut().zip(&balance.legs) {
        *l = x;
    }
    controller.set_saturation(spec.saturation.map(|(limit, total, per_leg)| {
        let scope = if total {
            SaturationScope::Total
        } else {
            SaturationScope::Feedback
        };
        if per_leg {
            Saturation::per_leg(scope, limit, &legs)
        } else {
            Saturation::per_joint(scope, limit)
        }
    }));
    let slot = balance
        .slot
        .as_ref()
        .map(|(period, amplitude)| Sinusoid::<f64, N> {
            amplitude: vec(amplitude),
            period: *period,
        });
    let dt = 1.0 / scenario.control_rate;
    let h = dt / scenario.substeps as f64;
    let ticks = (scenario.duration * scenario.control_rate).round() as u64;
    let record_every = (scenario.control_rate / scenario.output_rate)
        .round()
        .max(1.0) as u64;
    let stick_every = (0.25 * scenario.control_rate).round().max(1.0) as u64;
    let jacobian = spec
        .push
        .as_ref()
        .and_then(|p| p.at.as_ref())
        .and_then(|name| plant.jacobian_index(name));
    let com0 = plant.centre_of_mass(&[0.0; N]);
    let height = com0[2];
    let (mut q, mut qd) = ([0.0f64; N], [0.0f64; N]);
    // The push acts over whole control periods, [start, start + duration) rounded to
    // ticks, so that its impulse does not depend on the plant's substeps; the feedback
    // is suspended for it and the reaction delay after it.
    let push_ticks = spec.push.as_ref().map(|p| {
        let start = (p.start * scenario.control_rate).round() as u64;
        let acts = (p.duration * scenario.control_rate).round() as u64;
        let suspended =
            ((p.duration + balance.reaction_delay) * scenario.control_rate).round() as u32;
        (start, acts, suspended)
    });
    let mut samples = Vec::new();
    // The centre of mass at every control period: the outcome is measured on it, so it
    // does not depend on the output rate.
    let mut track: Vec<(f64, [f64; 3])> = Vec::with_capacity(ticks as usize + 1);
    let mut sticks = Vec::new();
    let mut diverged = false;
    let mut saturated_ticks = 0u64;
    let mut max_feedback = vec![0.0f64; N];
    let mut max_gravity = vec![0.0f64; N];
    let mut max_sum = vec![0.0f64; N];
    let mut max_total = vec![0.0f64; N];
    let mut hyperextension = false;
    let mut angle_range = vec![(0.0f64, 0.0f64); N];
    for tick in 0..=ticks {
        let t = tick as f64 * dt;
        let mut pushing = None;
        if let Some((start, acts, suspended)) = push_ticks {
            if tick == start {
                controller.suspend(suspended);
            }
            if (start..start + acts).contains(&tick) {
                pushing = spec.push.as_ref();
            }
        }
        let (r, rd) = match &slot {
            Some(s) => s.at(t),
            None => (Vector::zeros(), Vector::zeros()),
        };
        let out = controller.step(&BalanceInput {
            q: Vector::from(q),
            qd: Vector::from(qd),
            r,
            rd,
        });
        if out.saturated != 0 {
            saturated_ticks += 1;
        }
        for i in 0..N {
            max_feedback[i] = max_feedback[i].max(out.feedback[i].abs());
            max_gravity[i] = max_gravity[i].max(out.gravity[i].abs());
            max_sum[i] = max_sum[i].max((out.feedback[i] + out.gravity[i]).abs());
            max_total[i] = max_total[i].max(out.total[i].abs());
        }
        for (r, &x) in angle_range.iter_mut().zip(&q) {
            r.0 = r.0.max(x);
            r.1 = r.1.min(x);
        }
        if let Some((joint, beyond)) = balance.limits.hyperextension {
            if q[joint] > beyond {
                hyperextension = true;
            }
        }
        let com = plant.centre_of_mass(&q);
        track.push((t, com));
        if tick % record_every == 0 {
            samples.push(Sample {
                t,
                q: q.to_vec(),
                qd: qd.to_vec(),
                feedback: out.feedback.iter().copied().collect(),
                gravity: out.gravity.iter().copied().collect(),
                total: out.total.iter().copied().collect(),
                com,
            });
        }
        if tick % stick_every == 0 && t <= 4.0 {
            let origins: Vec<[f64; 3]> = (0..plant.frame_names().len())
                .filter_map(|k| plant.frame_pose(k, &q))
                .map(|p| [p[0][3], p[1][3], p[2][3]])
                .collect();
            sticks.push((t, origins));
        }
        if tick == ticks {
            break;
        }
        let tau: [f64; N] = out.total.into();
        // RK4 substeps with the torque held; the push force is a function of the state.
        for _ in 0..scenario.substeps {
            let accel = |q: &[f64; N], qd: &[f64; N]| -> [f64; N] {
                let mut total = tau;
                if let Some(p) = pushing {
                    let f = push_force(p, &nominal, &plant, q, jacobian, height);
                    for i in 0..N {
                        total[i] += f[i];
                    }
                }
                plant
                    .forward_dynamics(q, qd, &total)
                    .unwrap_or([f64::NAN; N])
            };
            let add = |a: &[f64; N], b: &[f64; N], s: f64| -> [f64; N] {
                core::array::from_fn(|i| a[i] + s * b[i])
            };
            let k1q = qd;
            let k1v = accel(&q, &qd);
            let (q2, v2) = (add(&q, &k1q, h / 2.0), add(&qd, &k1v, h / 2.0));
            let k2v = accel(&q2, &v2);
            let (q3, v3) = (add(&q, &v2, h / 2.0), add(&qd, &k2v, h / 2.0));
            let k3v = accel(&q3, &v3);
            let (q4, v4) = (add(&q, &v3, h), add(&qd, &k3v, h));
            let k4v = accel(&q4, &v4);
            for i in 0..N {
                q[i] += h / 6.0 * (k1q[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        let bad = q
            .iter()
            .chain(&qd)
            .any(|x| !x.is_finite() || x.abs() > balance.limits.divergence * 10.0)
            || q.iter().any(|x| x.abs() > balance.limits.divergence);
        if bad {
            diverged = true;
            break;
        }
    }
    let outcome = measure(
        &track,
        spec.push.as_ref(),
        balance,
        support,
        com0,
        diverged,
        hyperextension,
        [max_feedback, max_gravity, max_sum, max_total],
        saturated_ticks as f64 / (ticks.max(1)) as f64,
        angle_range,
    );
    Run {
        spec: spec.clone(),
        samples,
        outcome,
        sticks,
    }
}

/// The outcome of a run from its centre of mass at every control period, `(t, com)`.
#[allow(
    clippy::too_many_arguments,
    reason = "the run's accumulated measurements"
)]
fn measure(
    track: &[(f64, [f64; 3])],
    push: Option<&Push>,
    balance: &Balance,
    support: Support,
    com0: [f64; 3],
    diverged: bool,
    hyperextension: bool,
    maxima: [Vec<f64>; 4],
    saturated_share: f64,
    angle_range: Vec<(f64, f64)>,
) -> Outcome {
    let onset = push.map_or(0.0, |p| p.start);
    // Excursion in the push plane: signed along the push for sagittal pushes, along y for
    // lateral ones; without a push, the horizontal distance.
    let excursion = |&(_, com): &(f64, [f64; 3])| -> f64 {
        let dx = com[0] - com0[0];
        let dy = com[1] - com0[1];
        match push.map(|p| p.direction) {
            Some(Direction::Anterior) | Some(Direction::Posterior) => dx.abs(),
            Some(Direction::Lateral) => dy.abs(),
            None => (dx * dx + dy * dy).sqrt(),
        }
    };
    let mut peak = 0.0f64;
    let mut peak_time = onset;
    let mut lean = [0.0f64; 3];
    let mut outside = false;
    for s @ &(t, com) in track {
        let e = excursion(s);
        if e > peak {
            peak = e;
            peak_time = t;
        }
        let z = (com[2]).max(1e-6);
        let sag = (com[0]).atan2(z);
        let cor = (com[1]).atan2(z);
        lean[0] = lean[0].max(sag);
        lean[1] = lean[1].max(-sag);
        lean[2] = lean[2].max(cor.abs());
        if com[0] > support.anterior
            || -com[0] > support.posterior
            || com[1].abs() > support.lateral
        {
            outside = true;
        }
    }
    let after = |from: f64, level: f64| -> Option<f64> {
        track
            .iter()
            .find(|s| s.0 >= from && excursion(s) <= level)
            .map(|s| s.0)
    };
    let return40 = if peak > 0.0 {
        after(peak_time, 0.4 * peak)
    } else {
        None
    };
    let band = (0.05 * peak).max(1e-3);
    let settled_from = track
        .iter()
        .rposition(|s| excursion(s) > band)
        .map_or(Some(onset), |k| track.get(k + 1).map(|s| s.0));
    let [max_feedback, max_gravity, max_sum, max_total] = maxima;
    let lean_exceeded = [
        lean[0] > balance.limits.lean_anterior,
        lean[1] > balance.limits.lean_posterior,
        lean[2] > balance.limits.lean_lateral,
    ];
    let settling = settled_from.map(|t| (t - onset).max(0.0));
    let out_of_range = balance
        .limits
        .range
        .iter()
        .filter(|&&(j, lo, hi)| {
            angle_range
                .get(j)
                .is_some_and(|&(max, min)| max > hi || min < lo)
        })
        .map(|&(j, _, _)| j)
        .collect();
    Outcome {
        peak,
        peak_time,
        return40_from_onset: return40.map(|t| t - onset),
        return40_from_peak: return40.map(|t| t - peak_time),
        settling: if diverged { None } else { settling },
        lean,
        diverged,
        lean_exceeded,
        hyperextension,
        outside_support: outside,
        out_of_range,
        stable: !diverged && settling.is_some(),
        max_feedback,
        max_gravity,
        max_sum,
        max_total,
        saturated_share,
        angle_range,
    }
}
