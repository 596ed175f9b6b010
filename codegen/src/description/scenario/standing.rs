//! `kind: standing` (Kamnik & Bajd 2007): a paraplegic subject standing up on her arms,
//! alone, on a position-controlled seat or with the PDRAMA robot (SEEDS S37–S39), in one
//! run per support and arm-force scaling factor.
//!
//! ```yaml
//! standing:
//!   support: [unsupported, position, pdrama]   # a run each
//!   scaling: [0.5, 1.0, 1.5]        # PDRAMA: arm loads × factor before the filter (SC7)
//!   filter: ../systems/pdrama.yaml  # the EKF system (its link model must be ours): PDRAMA
//!                                   # applies its estimate; other supports are a known
//!                                   # force for it to estimate (SC8)
//!   seated: [12 deg, -95 deg, 100 deg]   # joint angles at seat-off, the model's order
//!   standing: [3 deg, -5 deg, 2 deg]     # … when standing
//!   rise: [1.0, 3.5]                # s: the reference rises between these (minimum jerk)
//!   arms: { kp: [20000, 20000, 1500], kd: [1500, 1500, 150] }   # y, z (N/m, N·s/m); φ
//!   passive: { model: riener_edrich, damping: 1.0 }   # or `none`; N·m·s/rad per leg
//!   seat: { stiffness: 100000, damping: 3000, friction: 0.6 }   # N/m, N·s/m; |F_y| ≤ μ F_z
//!   noise: { seed: 1, gyro: 0.01, acc: 0.05, force: 2, moment: 0.5 }   # σ, also R
//!   ekf: { p0: 1000, q: [1e-8, 1e-6, 1, 0.5, 0.5, 100, 100], force_rows: s34 }   # or random_walk
//! ```
//!
//! The model is a planar chain (ankle, knee, hip about one axis) with a frame
//! `shoulders` on its last link. Until `rise[0]` the seat holds the hip where the seated
//! posture puts it, whatever the support; then the unsupported subject leaves it, the
//! position-controlled seat follows the hip's reference path and the PDRAMA robot
//! applies its filter's estimate.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::check::ScenarioChecker;
use crate::description::schema::Angle;

/// The figures a standing scenario may name in `figures:`.
pub const STANDING_FIGURE_KINDS: [&str; 5] =
    ["shoulder", "stick", "interaction", "scaling", "filter"];

/// The states, inputs and measurements a PDRAMA filter must have, in order.
pub const PDRAMA_LAYOUT: ([&str; 7], [&str; 6], [&str; 9]) = (
    [
        "phi", "phi_d", "phi_dd", "a_y", "a_z", "f_y_robo", "f_z_robo",
    ],
    [
        "f_y_hip", "f_z_hip", "f_y_sh", "f_z_sh", "m_x_hip", "m_x_sh",
    ],
    [
        "gyro", "acc_y", "acc_z", "f_y_sh", "f_z_sh", "f_y_hip", "f_z_hip", "m_x_sh", "m_x_hip",
    ],
);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StandingDesc {
    support: Vec<String>,
    scaling: Option<Vec<f64>>,
    filter: Option<String>,
    seated: Vec<Angle>,
    standing: Vec<Angle>,
    rise: [f64; 2],
    arms: ArmsDesc,
    passive: Option<PassiveDesc>,
    seat: Option<SeatDesc>,
    noise: Option<NoiseDesc>,
    ekf: Option<EkfDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmsDesc {
    kp: [f64; 3],
    kd: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PassiveDesc {
    model: String,
    damping: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeatDesc {
    stiffness: f64,
    damping: f64,
    friction: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoiseDesc {
    seed: Option<u64>,
    gyro: f64,
    acc: f64,
    force: f64,
    moment: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EkfDesc {
    p0: Option<f64>,
    q: Option<Vec<f64>>,
    force_rows: Option<String>,
}

/// What holds the subject up besides her arms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Support {
    /// Nothing once she leaves the seat (SC5).
    Unsupported,
    /// A seat that follows the hip's recorded path (S23's position control, SC6).
    Position,
    /// The PDRAMA robot: the filter's estimate applied at the hip (S39).
    Pdrama,
}

impl Support {
    /// The name scenario files use.
    pub fn as_str(self) -> &'static str {
        match self {
            Support::Unsupported => "unsupported",
            Support::Position => "position",
            Support::Pdrama => "pdrama",
        }
    }
}

/// Passive joint moments of the (paralysed) legs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Passive {
    /// None.
    None,
    /// Riener & Edrich's (1999) double exponentials, plus linear damping (N·m·s/rad per
    /// leg).
    RienerEdrich {
        /// Damping per leg (N·m·s/rad).
        damping: f64,
    },
}

/// Sensor noise (standard deviations), also the filter's measurement covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Seed of the generator.
    pub seed: u64,
    /// Gyroscope (rad/s).
    pub gyro: f64,
    /// Accelerometers (m/s²).
    pub acc: f64,
    /// Load forces (N).
    pub force: f64,
    /// Load moments (N·m).
    pub moment: f64,
}

/// A standing-up experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Standing {
    /// Supports, a run each.
    pub support: Vec<Support>,
    /// Arm-force scaling factors, a PDRAMA run each.
    pub scaling: Vec<f64>,
    /// The filter's system file (PDRAMA).
    pub filter: Option<PathBuf>,
    /// The filter system's name (its generated module).
    pub filter_name: Option<String>,
    /// Joint angles at seat-off (rad).
    pub seated: [f64; 3],
    /// Joint angles standing (rad).
    pub standing: [f64; 3],
    /// Start and end of the reference's rise (s).
    pub rise: [f64; 2],
    /// Arm PD stiffness: y, z (N/m), φ (N·m/rad).
    pub kp: [f64; 3],
    /// Arm PD damping: y, z (N·s/m), φ (N·m·s/rad).
    pub kd: [f64; 3],
    /// Passive joint moments.
    pub passive: Passive,
    /// Position-held seat: stiffness (N/m), damping (N·s/m), and the friction
    /// coefficient that bounds every support's horizontal force by its vertical one.
    pub seat: [f64; 3],
    /// Sensor noise, if any.
    pub noise: Option<Noise>,
    /// Filter: initial covariance (a multiple of I) and process noise per state.
    pub p0: f64,
    /// Process-noise variances, per state.
    pub q: [f64; 7],
    /// The filter's robot-force rows: S34's (the force from this period's loads) or a
    /// random walk (the filter's `force_rows` parameter 1 or 0).
    pub force_rows_s34: bool,
}

/// Our placeholder process noise (E33): the kinematic rows nearly exact, the
/// acceleration and force rows free to move.
pub const DEFAULT_Q: [f64; 7] = [1e-8, 1e-6, 1.0, 0.5, 0.5, 100.0, 100.0];

impl ScenarioChecker<'_> {
    fn posture(&mut self, path: &str, v: &[Angle]) -> Option<[f64; 3]> {
        if v.len() != 3 {
            self.error(
                path,
                "not a posture of the model",
                "expected three joint angles: ankle, knee, hip",
            );
            return None;
        }
        let a: Vec<Option<f64>> = v
            .iter()
            .enumerate()
            .map(|(i, a)| self.signed_angle(&format!("{path}[{i}]"), a))
            .collect();
        Some([a[0]?, a[1]?, a[2]?])
    }

    pub(super) fn standing(
        &mut self,
        s: &StandingDesc,
        duration: f64,
        control_rate: f64,
        base: &Path,
    ) -> Option<Standing> {
        let p = "standing";
        let mut ok = true;
        // The model: what `sim::standing::body` assumes, all of it.
        let m = self.model;
        let links = &m.links;
        let chain = links.len() == 3
            && m.dof() == 3
            && links.iter().enumerate().all(|(i, l)| {
                l.parent == i.checked_sub(1)
                    && l.joint.kind == crate::description::JointKind::Revolute
                    && l.joint.dof == Some(i)
                    && l.joint.axis == [0.0, 1.0, 0.0]
                    && l.joint.origin.rotation == crate::description::Pose::IDENTITY.rotation
                    && l.joint.origin.translation[1] == 0.0
            });
        let gravity_down = m.gravity[0] == 0.0 && m.gravity[1] == 0.0 && m.gravity[2] < 0.0;
        let shoulders = m
            .frames
            .iter()
            .any(|f| f.name == "shoulders" && f.link == 2);
        if !(chain && gravity_down && shoulders) {
            self.error(
                "model",
                format!("`{}` is not a sagittal three-segment chain with shoulders", m.name),
                "expected three revolute joints about +y in a chain (ankle, knee, hip; unrotated origins in the x–z plane), gravity along −z, and a frame `shoulders` on the last link",
            );
            return None;
        }
        let mut support = Vec::new();
        for (i, name) in s.support.iter().enumerate() {
            let x = match name.as_str() {
                "unsupported" => Support::Unsupported,
                "position" => Support::Position,
                "pdrama" => Support::Pdrama,
                other => {
                    self.error(
                        &format!("{p}.support[{i}]"),
                        format!("unknown support `{}`", crate::text::bounded(other, 40)),
                        "expected `unsupported`, `position` or `pdrama`",
                    );
                    ok = false;
                    continue;
                }
            };
            if support.contains(&x) {
                self.error(
                    &format!("{p}.support[{i}]"),
                    format!("support `{name}` repeated"),
                    "expected each support once (a run each)",
                );
                ok = false;
            }
            support.push(x);
        }
        if s.support.is_empty() {
            self.error(
                &format!("{p}.support"),
                "no support",
                "expected one or more of `unsupported`, `position`, `pdrama`",
            );
            ok = false;
        }
        let scaling = s.scaling.clone().unwrap_or_else(|| vec![1.0]);
        if scaling.is_empty() || scaling.len() > 10 {
            self.error(
                &format!("{p}.scaling"),
                "not a list of scaling factors",
                "expected one to ten factors",
            );
            ok = false;
        }
        for (i, k) in scaling.iter().enumerate() {
            ok &= self
                .range(
                    &format!("{p}.scaling[{i}]"),
                    *k,
                    (0.0, 5.0, false),
                    "scaling factor",
                    "",
                )
                .is_some();
            if scaling[..i]
                .iter()
                .any(|x| format!("{x:.2}") == format!("{k:.2}"))
            {
                self.error(
                    &format!("{p}.scaling[{i}]"),
                    "scaling factor repeated",
                    "expected factors distinct to two decimals (a run each)",
                );
                ok = false;
            }
        }
        // The filter, with PDRAMA.
        let needs_filter = support.contains(&Support::Pdrama);
        let (filter, filter_name) = match (&s.filter, needs_filter) {
            (None, true) => {
                self.error_at_key(
                    p,
                    "PDRAMA needs its filter",
                    "expected `filter:` naming the PDRAMA system file",
                );
                ok = false;
                (None, None)
            }
            (None, false) => (None, None),
            (Some(f), _) => {
                let path = crate::description::tidy(&base.join(f));
                match crate::description::load_system(&path) {
                    Err(e) => {
                        let first =
                            e.0.iter()
                                .find(|d| d.is_error())
                                .map_or_else(String::new, |d| {
                                    format!("{}:{}:{}: {}", d.file, d.line, d.column, d.message)
                                });
                        self.error(
                            &format!("{p}.filter"),
                            "the filter cannot be read",
                            format!("{}: {}", path.display(), crate::text::bounded(&first, 200)),
                        );
                        ok = false;
                        (None, None)
                    }
                    Ok(sys) => {
                        let (xs, us, zs) = PDRAMA_LAYOUT;
                        if sys.states != xs || sys.inputs != us || sys.measurements != zs {
                            self.error(
                                &format!("{p}.filter"),
                                format!("`{}` is not laid out as the PDRAMA filter", sys.name),
                                format!(
                                    "expected states {}, inputs {} and measurements {}",
                                    xs.join(", "),
                                    us.join(", "),
                                    zs.join(", ")
                                ),
                            );
                            ok = false;
                        }
                        if (sys.period * control_rate - 1.0).abs() > 1e-9 {
                            self.error(&format!("{p}.filter"), format!("`{}` runs every {} s, the scenario every {} s", sys.name, sys.period, 1.0 / control_rate), "expected the filter's period to be the control period: it runs once per period");
                            ok = false;
                        }
                        if !sys
                            .parameters
                            .iter()
                            .any(|(n, _, runtime)| n == "force_rows" && *runtime)
                        {
                            self.error(&format!("{p}.filter"), format!("`{}` has no runtime parameter `force_rows`", sys.name), "expected `force_rows` among its runtime parameters (1: S34's force rows, 0: a random walk)");
                            ok = false;
                        }
                        let same_body = sys.link_model.as_ref().is_some_and(|l| {
                            l.source == self.model.source
                                && l.patient.as_ref().map(|p| &p.sha256)
                                    == self.model.patient.as_ref().map(|p| &p.sha256)
                        });
                        if !same_body {
                            self.error(
                                &format!("{p}.filter"),
                                format!("`{}` is not built for this scenario's model and patient", sys.name),
                                format!("expected `link_model:` naming {} (and the same patient), so the filter's HAT is the plant's", self.model.source),
                            );
                            ok = false;
                        }
                        (Some(path), Some(sys.name))
                    }
                }
            }
        };
        let seated = self.posture(&format!("{p}.seated"), &s.seated);
        let standing = self.posture(&format!("{p}.standing"), &s.standing);
        let rise = if s.rise.iter().all(|t| t.is_finite())
            && 0.0 < s.rise[0]
            && s.rise[0] < s.rise[1]
            && s.rise[1] <= duration
        {
            Some(s.rise)
        } else {
            self.error(&format!("{p}.rise"), "not a time window of the scenario", format!("expected [start, end] with 0 < start < end ≤ {duration} s (the seat holds the subject before the start)"));
            None
        };
        let mut gains = |name: &str, v: &[f64; 3]| -> Option<[f64; 3]> {
            let r: Vec<Option<f64>> = v
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    self.range(
                        &format!("{p}.arms.{name}[{i}]"),
                        *x,
                        (0.0, 1e7, false),
                        "gain",
                        "",
                    )
                })
                .collect();
            Some([r[0]?, r[1]?, r[2]?])
        };
        let kp = gains("kp", &s.arms.kp);
        let kd = gains("kd", &s.arms.kd);
        let passive = match &s.passive {
            None => Some(Passive::RienerEdrich { damping: 1.0 }),
            Some(d) => match d.model.as_str() {
                "none" => Some(Passive::None),
                "riener_edrich" => self
                    .range(
                        &format!("{p}.passive.damping"),
                        d.damping.unwrap_or(1.0),
                        (0.0, 1e3, false),
                        "damping",
                        "N·m·s/rad",
                    )
                    .map(|damping| Passive::RienerEdrich { damping }),
                other => {
                    self.error(
                        &format!("{p}.passive.model"),
                        format!(
                            "unknown passive model `{}`",
                            crate::text::bounded(other, 40)
                        ),
                        "expected `riener_edrich` or `none`",
                    );
                    None
                }
            },
        };
        let seat = match &s.seat {
            None => Some([1e5, 3e3, 0.6]),
            Some(d) => {
                let k = self.range(
                    &format!("{p}.seat.stiffness"),
                    d.stiffness,
                    (0.0, 1e8, true),
                    "stiffness",
                    "N/m",
                );
                let c = self.range(
                    &format!("{p}.seat.damping"),
                    d.damping,
                    (0.0, 1e6, false),
                    "damping",
                    "N·s/m",
                );
                let mu = self.range(
                    &format!("{p}.seat.friction"),
                    d.friction.unwrap_or(0.6),
                    (0.0, 10.0, false),
                    "friction coefficient",
                    "",
                );
                match (k, c, mu) {
                    (Some(k), Some(c), Some(mu)) => Some([k, c, mu]),
                    _ => None,
                }
            }
        };
        let noise = match &s.noise {
            None => Some(None),
            Some(n) => {
                let np = format!("{p}.noise");
                let v = [
                    ("gyro", n.gyro, "rad/s"),
                    ("acc", n.acc, "m/s²"),
                    ("force", n.force, "N"),
                    ("moment", n.moment, "N·m"),
                ]
                .map(|(k, x, u)| {
                    self.range(
                        &format!("{np}.{k}"),
                        x,
                        (0.0, 1e4, true),
                        "standard deviation",
                        u,
                    )
                });
                match v {
                    [Some(gyro), Some(acc), Some(force), Some(moment)] => Some(Some(Noise {
                        seed: n.seed.unwrap_or(1),
                        gyro,
                        acc,
                        force,
                        moment,
                    })),
                    _ => None,
                }
            }
        };
        let force_rows = match s.ekf.as_ref().and_then(|e| e.force_rows.as_deref()) {
            None | Some("s34") => Some(true),
            Some("random_walk") => Some(false),
            Some(other) => {
                self.error(
                    &format!("{p}.ekf.force_rows"),
                    format!("unknown force rows `{}`", crate::text::bounded(other, 40)),
                    "expected `s34` (the force from eqs. 12–13 each period) or `random_walk`",
                );
                None
            }
        };
        let (p0, q) = match &s.ekf {
            None => (Some(1e3), Some(DEFAULT_Q)),
            Some(e) => {
                let p0 = self.range(
                    &format!("{p}.ekf.p0"),
                    e.p0.unwrap_or(1e3),
                    (0.0, 1e9, true),
                    "initial variance",
                    "",
                );
                let q = match &e.q {
                    None => Some(DEFAULT_Q),
                    Some(v) if v.len() == 7 => {
                        let r: Vec<Option<f64>> = v
                            .iter()
                            .enumerate()
                            .map(|(i, x)| {
                                self.range(
                                    &format!("{p}.ekf.q[{i}]"),
                                    *x,
                                    (0.0, 1e9, false),
                                    "process-noise variance",
                                    "",
                                )
                            })
                            .collect();
                        r.into_iter()
                            .collect::<Option<Vec<f64>>>()
                            .and_then(|v| v.try_into().ok())
                    }
                    Some(_) => {
                        self.error(
                            &format!("{p}.ekf.q"),
                            "not one variance per state",
                            "expected seven process-noise variances, in the filter's state order",
                        );
                        None
                    }
                };
                (p0, q)
            }
        };
        if s.filter.is_some() && noise == Some(None) {
            self.error_at_key(
                p,
                "the filter needs its sensors' noise",
                "expected `noise:` (the standard deviations are also the filter's R)",
            );
            ok = false;
        }
        if !ok {
            return None;
        }
        Some(Standing {
            support,
            scaling,
            filter,
            filter_name,
            seated: seated?,
            standing: standing?,
            rise: rise?,
            kp: kp?,
            kd: kd?,
            passive: passive?,
            seat: seat?,
            noise: noise?,
            p0: p0?,
            q: q?,
            force_rows_s34: force_rows?,
        })
    }
}

impl Standing {
    /// The runs: (support, scaling factor), the factors only for PDRAMA.
    pub fn runs(&self) -> Vec<(Support, f64)> {
        let mut v = Vec::new();
        for &s in &self.support {
            if s == Support::Pdrama {
                v.extend(self.scaling.iter().map(|&k| (s, k)));
            } else {
                v.push((s, 1.0));
            }
        }
        v
    }
}
