//! Standing up with arm support (Kamnik & Bajd 2007; SEEDS S37–S39, SC5–SC8): the
//! generated three-segment plant of subject MT pinned at the ankle, her paralysed legs'
//! passive moments, her arms as a PD controller tracking a trunk reference, and one of
//! three supports at the hip — none, a position-controlled seat, or the PDRAMA robot
//! applying its extended Kalman filter's estimate of the missing force.
//!
//! One control period (the robot's 2 kHz, the filter's period):
//! 1. the reference (a minimum-jerk rise of the joints, through the hand kinematics to
//!    the shoulders and the trunk angle, `body.rs`);
//! 2. the arms' PD (S38) on the shoulders' position and the trunk angle, with the true
//!    state (the subject's own senses);
//! 3. the support's force: the seat's position loop on the hip (always before the
//!    rise; `position` after it too), zero, or the filter's last estimate (ideal force
//!    control, one period late, within the seat's limits below); a seat pushes and never pulls, so its vertical force
//!    is clipped at zero and its horizontal one at the friction limit `μ F_z`;
//! 4. the accelerations from the generated forward dynamics, and from them the sensors
//!    the paper's filter reads (S28, S36) in Kamnik's frame, with noise: the gyro, the
//!    accelerometers as `Rᵀ A` (E30), the shoulder loads (× the scaling factor, SC7) and
//!    the hip loads a perfect inverse dynamics of the legs would give;
//! 5. the filter's time update with the last period's loads, and its batch update;
//! 6. RK4 over the period (the passive moments continuous, the rest held).
//!
//! Kamnik's frame: `y` forward (the model's `x`), `z` up, moments about `x = y × z` (to
//! the right, the model's `−y`), so `φ = −(ankle + knee + hip)` and `m_x = −m_y`.

pub mod body;
pub mod output;

use exodyn_codegen::description::{Noise, Scenario, Standing, Support};
use exodyn_runtime::estimate::{Ekf, EkfModel};
use exodyn_runtime::RigidBodyDynamics;

use body::Body;

/// One recorded instant of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint angles (rad): ankle, knee, hip.
    pub q: [f64; 3],
    /// Joint rates (rad/s).
    pub qd: [f64; 3],
    /// The reference joint angles (rad).
    pub q_ref: [f64; 3],
    /// Shoulder force on the HAT, (forward, up) (N).
    pub shoulder_force: [f64; 2],
    /// Shoulder moment on the HAT, Kamnik's `m_x,sh` (N·m).
    pub shoulder_moment: f64,
    /// Support force on the HAT at the hip, (forward, up) (N).
    pub robot_force: [f64; 2],
    /// The filter's estimate of it (N), when a filter runs.
    pub estimate: [f64; 2],
    /// Shoulder and trunk-angle tracking errors: forward, up (m), angle (rad).
    pub error: [f64; 3],
    /// Passive joint moments (N·m).
    pub passive: [f64; 3],
    /// Normalised estimation error squared of the filter (7 states), when it runs.
    pub nees: f64,
    /// Normalised innovation squared of the batch update (9 measurements).
    pub nis: f64,
}

/// What a run shows: the numbers the paper argues with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Findings {
    /// Whether the run ended standing: the shoulders risen to within 10 % of the
    /// reference's rise from the seated to the standing height, the trunk within 5° of
    /// its reference, the values finite throughout. (The knee is not tracked by the
    /// arms: see `final_knee_flexion`.)
    pub stood: bool,
    /// Shoulder height below the standing reference at the end (m).
    pub final_height_error: f64,
    /// Knee flexion at the end (rad; the reference's is that of `standing`).
    pub final_knee_flexion: f64,
    /// Largest shoulder-position error over the run (m).
    pub max_position_error: f64,
    /// RMS shoulder-position error over the rise (m).
    pub rms_position_error: f64,
    /// Largest trunk-angle error over the run (rad).
    pub max_angle_error: f64,
    /// Support force magnitude just before the rise (N).
    pub seated_robot_force: f64,
    /// Largest support force magnitude over the first 40 % of the rise (N): the initial
    /// interaction peak.
    pub initial_peak: f64,
    /// Largest vertical shoulder force over the first 40 % of the rise (N).
    pub initial_arm_peak: f64,
    /// Largest vertical shoulder force over the run (N).
    pub peak_arm_force: f64,
    /// The arms' share of the vertical support over the rise,
    /// `∫F_z,sh / ∫(F_z,sh + F_z,robo)`.
    pub arm_share: f64,
    /// Mean vertical support force over the rise (N).
    pub mean_robot_vertical: f64,
    /// Mean vertical shoulder force over the rise (N).
    pub mean_arm_vertical: f64,
    /// Mean magnitude of the horizontal support force over the rise (N).
    pub mean_robot_horizontal: f64,
    /// RMS error of the filter's force estimate against the force applied (N).
    pub estimate_rms_error: f64,
    /// Mean NEES (7 states; 7 for a consistent filter).
    pub mean_nees: f64,
    /// Mean NIS (9 measurements; 9 for a consistent filter).
    pub mean_nis: f64,
    /// Measurements the filter refused (non-finite or gated) and time updates it
    /// could not make.
    pub refused: u32,
}

/// A run's result.
#[derive(Clone, Debug)]
pub struct StandingRun {
    /// The run's name: `unsupported`, `position` or `pdrama_s<factor>`.
    pub label: String,
    /// The support.
    pub support: Support,
    /// The arm-force scaling factor (PDRAMA).
    pub scaling: f64,
    /// Recorded samples.
    pub samples: Vec<Sample>,
    /// Findings.
    pub findings: Findings,
}

/// The run's name.
pub fn run_label(support: Support, scaling: f64) -> String {
    match support {
        Support::Pdrama => format!("pdrama_s{scaling:.2}"),
        s => s.as_str().to_string(),
    }
}

/// A filter type for scenarios without PDRAMA: never stepped (the scenario checker
/// requires a filter for every PDRAMA run).
pub struct NoFilter;

impl EkfModel<7, 9, 6> for NoFilter {
    type Real = f64;
    fn f(&self, x: &[f64; 7], _u: &[f64; 6]) -> [f64; 7] {
        *x
    }
    fn f_jacobian(&self, _x: &[f64; 7], _u: &[f64; 6]) -> [[f64; 7]; 7] {
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))))
    }
    fn h(&self, _x: &[f64; 7], _u: &[f64; 6]) -> [f64; 9] {
        [0.0; 9]
    }
    fn h_jacobian(&self, _x: &[f64; 7], _u: &[f64; 6]) -> [[f64; 7]; 9] {
        [[0.0; 7]; 9]
    }
}

/// Normal deviates from SplitMix64 and Box–Muller: reproducible on every machine.
pub struct Gaussian(u64, Option<f64>);

impl Gaussian {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Gaussian(seed, None)
    }

    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal deviate.
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.1.take() {
            return v;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * v).sin_cos();
        self.1 = Some(r * s);
        r * c
    }
}

/// The reference: joint angles, rates and accelerations at `t` (minimum jerk from
/// seated to standing over the rise).
pub fn reference(st: &Standing, t: f64) -> [[f64; 3]; 3] {
    let [t0, t1] = st.rise;
    let span = t1 - t0;
    let tau = ((t - t0) / span).clamp(0.0, 1.0);
    let inside = t > t0 && t < t1;
    let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    let sd = if inside {
        30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / span
    } else {
        0.0
    };
    let sdd = if inside {
        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (span * span)
    } else {
        0.0
    };
    let d: [f64; 3] = std::array::from_fn(|i| st.standing[i] - st.seated[i]);
    [
        std::array::from_fn(|i| st.seated[i] + s * d[i]),
        std::array::from_fn(|i| sd * d[i]),
        std::array::from_fn(|i| sdd * d[i]),
    ]
}

/// The measurements and inputs of the PDRAMA filter at one instant, and the true state,
/// in Kamnik's frame (noise-free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensed {
    /// `[φ, φ̇, φ̈, A_y, A_z, f_y,robo, f_z,robo]`.
    pub truth: [f64; 7],
    /// `[gyro, a_y, a_z, f_y,sh, f_z,sh, f_y,hip, f_z,hip, m_x,sh, m_x,hip]`.
    pub z: [f64; 9],
}

/// The loads on the HAT at one instant (model axes: forward, up; moments about +y).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Shoulder force (N).
    pub shoulder: [f64; 2],
    /// Shoulder moment about +y (N·m).
    pub shoulder_moment: f64,
    /// Support force at the hip (N).
    pub robot: [f64; 2],
}

/// The generalised forces on the chain (ankle, knee, hip), and the passive part of
/// them: the legs' passive moments, `J_shᵀ F_sh` with the shoulder moment on every
/// coordinate (the trunk's angle is their sum), and `J_hipᵀ F_robo`.
pub fn generalised_forces(
    body: &Body,
    q: &[f64; 3],
    qd: &[f64; 3],
    loads: &Loads,
) -> ([f64; 3], [f64; 3]) {
    let passive = body.passive(q, qd);
    let js = body.jacobian(2, body.shoulders, q);
    let jh = body.jacobian(2, (0.0, 0.0), q);
    let (f, m, r) = (loads.shoulder, loads.shoulder_moment, loads.robot);
    let tau = std::array::from_fn(|i| {
        passive[i] + js[0][i] * f[0] + js[1][i] * f[1] + m + jh[0][i] * r[0] + jh[1][i] * r[1]
    });
    (tau, passive)
}

/// What the filter's sensors read (S28, S36), noise-free: the hip loads from the HAT's
/// Newton–Euler balance, which is what inverse dynamics of the legs from the ankle's
/// reaction gives (the chain's balance makes the two equal), and the hip moment the
/// passive hip moment on the HAT (a revolute joint transmits no other moment).
pub fn sense(
    body: &Body,
    q: &[f64; 3],
    qd: &[f64; 3],
    qdd: &[f64; 3],
    loads: &Loads,
    passive_hip: f64,
) -> Sensed {
    let theta: f64 = q.iter().sum();
    let phi = -theta;
    let phi_d = -qd.iter().sum::<f64>();
    let phi_dd = -qdd.iter().sum::<f64>();
    let a = body.hat_com(q, qd, qdd).a;
    let m = body.masses[2];
    let (s, c) = phi.sin_cos();
    let f_hip = [
        m * a.0 - loads.shoulder[0] - loads.robot[0],
        m * (a.1 + body.g) - loads.shoulder[1] - loads.robot[1],
    ];
    Sensed {
        truth: [phi, phi_d, phi_dd, a.0, a.1, loads.robot[0], loads.robot[1]],
        z: [
            phi_d,
            a.0 * c + a.1 * s,
            -a.0 * s + a.1 * c,
            loads.shoulder[0],
            loads.shoulder[1],
            f_hip[0],
            f_hip[1],
            -loads.shoulder_moment,
            -passive_hip,
        ],
    }
}

/// The measurements that are arm loads (`f_y,sh`, `f_z,sh`, `m_x,sh`).
const ARM_ROWS: [usize; 3] = [3, 4, 7];

/// The filter's inputs from its measurements: `[f_y,hip, f_z,hip, f_y,sh, f_z,sh,
/// m_x,hip, m_x,sh]` (E29: the same readings).
pub fn inputs(z: &[f64; 9]) -> [f64; 6] {
    [z[5], z[6], z[3], z[4], z[8], z[7]]
}

/// Runs one support of a standing scenario on `plant`, with `filter` for PDRAMA.
pub fn run<P, S>(
    scenario: &Scenario,
    st: &Standing,
    body: &Body,
    plant: &P,
    filter: &S,
    support: Support,
    scaling: f64,
) -> StandingRun
where
    P: RigidBodyDynamics<3, Real = f64>,
    S: EkfModel<7, 9, 6, Real = f64>,
{
    let dt = 1.0 / scenario.control_rate;
    let sub = scenario.substeps.max(1);
    let h = dt / sub as f64;
    let steps = (scenario.duration * scenario.control_rate).round() as usize;
    let every = ((scenario.control_rate / scenario.output_rate).round() as usize).max(1);
    // The filter runs whenever the scenario has one: PDRAMA applies its estimate, the
    // other supports are a known force for it to estimate (SC8).
    let uses_filter = st.filter.is_some();
    let noise = st.noise.unwrap_or(Noise {
        seed: 1,
        gyro: 1.0,
        acc: 1.0,
        force: 1.0,
        moment: 1.0,
    });
    let sigma = [
        noise.gyro,
        noise.acc,
        noise.acc,
        noise.force,
        noise.force,
        noise.force,
        noise.force,
        noise.moment,
        noise.moment,
    ];
    let mut rng = Gaussian::new(noise.seed);
    let (mut q, mut qd) = (st.seated, [0.0; 3]);
    let seat_at = body.hip(&st.seated, &[0.0; 3], &[0.0; 3]).p;
    let forward = |q: &[f64; 3], qd: &[f64; 3], tau: &[f64; 3]| -> Option<[f64; 3]> {
        let qdd = plant.forward_dynamics(q, qd, tau)?;
        qdd.iter().all(|x| x.is_finite()).then_some(qdd)
    };
    let mut ekf: Option<Ekf<f64, 7, 9>> = None;
    let mut last_u = [0.0; 6];
    let mut estimate = [0.0; 2];
    let mut samples = Vec::with_capacity(steps / every + 2);
    let mut failed = false;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let [qr, qdr, _] = reference(st, t);
        let zero = [0.0; 3];
        // The arms (S38): PD on the shoulders and the trunk angle.
        let sh = body.shoulders(&q, &qd, &zero);
        let shr = body.shoulders(&qr, &qdr, &zero);
        let theta: f64 = q.iter().sum();
        let theta_d: f64 = qd.iter().sum();
        let (theta_r, theta_dr): (f64, f64) = (qr.iter().sum(), qdr.iter().sum());
        let error = [shr.p.0 - sh.p.0, shr.p.1 - sh.p.1, theta_r - theta];
        let shoulder = [
            st.kp[0] * error[0] + st.kd[0] * (shr.v.0 - sh.v.0),
            st.kp[1] * error[1] + st.kd[1] * (shr.v.1 - sh.v.1),
        ];
        let shoulder_moment = st.kp[2] * error[2] + st.kd[2] * (theta_dr - theta_d);
        // The support.
        let hip = body.hip(&q, &qd, &zero);
        let seat = |target: (f64, f64), v: (f64, f64)| {
            [
                st.seat[0] * (target.0 - hip.p.0) + st.seat[1] * (v.0 - hip.v.0),
                st.seat[0] * (target.1 - hip.p.1) + st.seat[1] * (v.1 - hip.v.1),
            ]
        };
        // A seat pushes, it cannot pull: its vertical force is never negative, and its
        // horizontal force is friction, at most μ times the vertical.
        // (A non-finite command, which only a diverged filter could give, is no force.)
        let unilateral = |f: [f64; 2]| {
            let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
            let up = finite(f[1]).max(0.0);
            let limit = st.seat[2] * up;
            [finite(f[0]).clamp(-limit, limit), up]
        };
        let robot = unilateral(if t < st.rise[0] {
            seat(seat_at, (0.0, 0.0))
        } else {
            match support {
                Support::Unsupported => [0.0; 2],
                Support::Position => {
                    let r = body.hip(&qr, &qdr, &zero);
                    seat(r.p, r.v)
                }
                Support::Pdrama => estimate,
            }
        });
        let loads = Loads {
            shoulder,
            shoulder_moment,
            robot,
        };
        // Generalised forces: passive (continuous in RK4 below), arms, support.
        let (tau, passive) = generalised_forces(body, &q, &qd, &loads);
        let Some(qdd) = forward(&q, &qd, &tau) else {
            failed = true;
            break;
        };
        // The filter.
        let (mut nees, mut nis) = (f64::NAN, f64::NAN);
        if uses_filter {
            let sensed = sense(body, &q, &qd, &qdd, &loads, passive[2]);
            let mut z = sensed.z;
            for (zi, s) in z.iter_mut().zip(sigma) {
                *zi += s * rng.normal();
            }
            // The arm-load readings × the feedback factor (SC7), noise and all: the
            // filter's R for them scales with it.
            for i in ARM_ROWS {
                z[i] *= scaling;
            }
            let u = inputs(&z);
            let f = ekf.get_or_insert_with(|| {
                let mut r = sigma.map(|s| s * s);
                for i in ARM_ROWS {
                    r[i] *= scaling * scaling;
                }
                Ekf::diagonal(sensed.truth, [st.p0; 7], st.q, r)
            });
            if k > 0 {
                // A refused time update keeps the estimate; the stats count it.
                let _ = f.predict(filter, &last_u);
            }
            let report = f.update_batch(filter, &z, &u, &[true; 9]);
            nis = report.nis[0];
            last_u = u;
            let x = f.state();
            estimate = [x[5], x[6]];
            let e: [f64; 7] = std::array::from_fn(|i| x[i] - sensed.truth[i]);
            let ev = exodyn_runtime::linalg::vector(e);
            nees = f
                .covariance()
                .cholesky()
                .map_or(f64::NAN, |c| ev.dot(&c.solve(&ev)));
        }
        if k % every == 0 || k == steps {
            samples.push(Sample {
                t,
                q,
                qd,
                q_ref: qr,
                shoulder_force: shoulder,
                shoulder_moment: -shoulder_moment,
                robot_force: robot,
                estimate: if uses_filter { estimate } else { [f64::NAN; 2] },
                error,
                passive,
                nees,
                nis,
            });
        }
        if k == steps {
            break;
        }
        // RK4 over the period, the passive moments evaluated at each stage.
        for _ in 0..sub {
            let accel = |q: &[f64; 3], qd: &[f64; 3]| -> Option<[f64; 3]> {
                forward(q, qd, &generalised_forces(body, q, qd, &loads).0)
            };
            let add = |a: &[f64; 3], b: &[f64; 3], s: f64| -> [f64; 3] {
                std::array::from_fn(|i| a[i] + s * b[i])
            };
            let Some(a1) = accel(&q, &qd) else {
                failed = true;
                break;
            };
            let (q2, v2) = (add(&q, &qd, 0.5 * h), add(&qd, &a1, 0.5 * h));
            let Some(a2) = accel(&q2, &v2) else {
                failed = true;
                break;
            };
            let (q3, v3) = (add(&q, &v2, 0.5 * h), add(&qd, &a2, 0.5 * h));
            let Some(a3) = accel(&q3, &v3) else {
                failed = true;
                break;
            };
            let (q4, v4) = (add(&q, &v3, h), add(&qd, &a3, h));
            let Some(a4) = accel(&q4, &v4) else {
                failed = true;
                break;
            };
            q = std::array::from_fn(|i| {
                q[i] + h / 6.0 * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i])
            });
            qd = std::array::from_fn(|i| {
                qd[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
            });
        }
        if failed || q.iter().chain(&qd).any(|x| !x.is_finite() || x.abs() > 1e3) {
            failed = true;
            break;
        }
    }
    let refused = ekf.as_ref().map_or(0, |f| {
        let s = f.stats();
        s.non_finite
            .iter()
            .chain(&s.gated)
            .chain(&s.ill_conditioned)
            .sum::<u32>()
            + s.failed_predictions
    });
    let height = |q: &[f64; 3]| body.shoulders(q, &[0.0; 3], &[0.0; 3]).p.1;
    let rise_height = height(&st.standing) - height(&st.seated);
    let findings = findings(st, &samples, failed, refused, rise_height);
    StandingRun {
        label: run_label(support, scaling),
        support,
        scaling,
        samples,
        findings,
    }
}

fn findings(
    st: &Standing,
    samples: &[Sample],
    failed: bool,
    refused: u32,
    rise_height: f64,
) -> Findings {
    let [t0, t1] = st.rise;
    let early = t0 + 0.4 * (t1 - t0);
    let norm = |f: [f64; 2]| f[0].hypot(f[1]);
    let rise: Vec<&Sample> = samples.iter().filter(|s| s.t >= t0 && s.t <= t1).collect();
    let first: Vec<&Sample> = rise.iter().copied().filter(|s| s.t <= early).collect();
    let max = |it: &mut dyn Iterator<Item = f64>| it.fold(0.0_f64, f64::max);
    let mean = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let last = samples.last();
    let deg5 = 5f64.to_radians();
    let final_height_error = last.map_or(f64::NAN, |s| s.error[1]);
    let stood = !failed
        && last.is_some_and(|s| {
            s.error[1].abs() < 0.1 * rise_height.abs()
                && s.error[2].abs() < deg5
                && s.t >= st.rise[1]
        })
        && samples.iter().all(|s| s.q.iter().all(|x| x.is_finite()));
    let arm: f64 = rise.iter().map(|s| s.shoulder_force[1]).sum();
    let robot: f64 = rise.iter().map(|s| s.robot_force[1]).sum();
    let est: Vec<f64> = samples
        .iter()
        .filter(|s| s.estimate[0].is_finite())
        .map(|s| {
            (s.estimate[0] - s.robot_force[0]).powi(2) + (s.estimate[1] - s.robot_force[1]).powi(2)
        })
        .collect();
    let nees: Vec<f64> = samples
        .iter()
        .map(|s| s.nees)
        .filter(|x| x.is_finite())
        .collect();
    let nis: Vec<f64> = samples
        .iter()
        .map(|s| s.nis)
        .filter(|x| x.is_finite())
        .collect();
    Findings {
        stood,
        final_height_error,
        final_knee_flexion: last.map_or(f64::NAN, |s| -s.q[1]),
        max_position_error: max(&mut samples.iter().map(|s| s.error[0].hypot(s.error[1]))),
        rms_position_error: mean(
            &rise
                .iter()
                .map(|s| s.error[0].powi(2) + s.error[1].powi(2))
                .collect::<Vec<_>>(),
        )
        .sqrt(),
        max_angle_error: max(&mut samples.iter().map(|s| s.error[2].abs())),
        seated_robot_force: samples
            .iter()
            .rev()
            .find(|s| s.t < t0)
            .map_or(f64::NAN, |s| norm(s.robot_force)),
        initial_peak: max(&mut first.iter().map(|s| norm(s.robot_force))),
        initial_arm_peak: max(&mut first.iter().map(|s| s.shoulder_force[1])),
        peak_arm_force: max(&mut samples.iter().map(|s| s.shoulder_force[1])),
        arm_share: if (arm + robot).abs() > 1e-9 {
            arm / (arm + robot)
        } else {
            f64::NAN
        },
        mean_robot_vertical: mean(&rise.iter().map(|s| s.robot_force[1]).collect::<Vec<_>>()),
        mean_arm_vertical: mean(&rise.iter().map(|s| s.shoulder_force[1]).collect::<Vec<_>>()),
        mean_robot_horizontal: mean(
            &rise
                .iter()
                .map(|s| s.robot_force[0].abs())
                .collect::<Vec<_>>(),
        ),
        estimate_rms_error: mean(&est).sqrt(),
        mean_nees: mean(&nees),
        mean_nis: mean(&nis),
        refused,
    }
}
