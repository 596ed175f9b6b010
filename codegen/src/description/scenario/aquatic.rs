//! `kind: aquatic` (Kong et al. 2010): a prescribed, synthetic motion — sit-to-stand-to-sit
//! or walking — fed sample by sample through the aquatic-therapy emulator, in one run
//! per drag law.
//!
//! ```yaml
//! aquatic:
//!   motion: { kind: sit_stand_sit, rise: [0.5, 2.3], sit: [3.5, 5.5] }   # s
//!   # or    { kind: walking, start: 1, cycles: 5, cycle: 1.2 }          # s
//!   immersion: 0.5                  # β_b
//!   drag: [exact, published]        # one run per law (default both)
//!   pelvis: stance_legs             # upright | stance_legs | stance_legs_at_rest
//!   actuator: { torque_constant: 1, coulomb: 1.5, viscous: 0.8, inertia: 0.05, sign_width: 0.05 }
//!   phase: { s_both: 0.027, s_each: 0.027, x0_both: 370, x0_left: 150, x0_right: 150 }
//! ```
//!
//! The model needs the sub-models `swing_left`, `stance_left`, `swing_right`,
//! `stance_right` (`hydrodynamics.sub_models`), swing ones with a planar base. Without
//! `actuator:` the torques are computed but not applied (Kong's Fig. 9).

use serde::Deserialize;

use super::check::ScenarioChecker;
use crate::description::BaseMotion;

/// The sub-models an aquatic scenario runs on: (name, role), left then right.
pub const AQUATIC_SUB_MODELS: [&str; 4] =
    ["swing_left", "stance_left", "swing_right", "stance_right"];

/// The figures an aquatic scenario may name in `figures:`.
pub const AQUATIC_FIGURE_KINDS: [&str; 7] = [
    "stick",
    "joints",
    "contacts",
    "likelihoods",
    "torques",
    "knee",
    "control",
];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AquaticDesc {
    pub(super) motion: MotionDesc,
    pub(super) immersion: Option<f64>,
    pub(super) drag: Option<Vec<String>>,
    pub(super) pelvis: Option<String>,
    pub(super) actuator: Option<ActuatorDesc>,
    pub(super) phase: Option<PhaseDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MotionDesc {
    pub(super) kind: String,
    pub(super) rise: Option<Vec<f64>>,
    pub(super) sit: Option<Vec<f64>>,
    pub(super) start: Option<f64>,
    pub(super) cycles: Option<u32>,
    pub(super) cycle: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ActuatorDesc {
    pub(super) torque_constant: f64,
    pub(super) coulomb: f64,
    pub(super) viscous: f64,
    pub(super) inertia: f64,
    pub(super) sign_width: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PhaseDesc {
    pub(super) s_both: f64,
    pub(super) s_each: Option<f64>,
    pub(super) x0_both: f64,
    pub(super) x0_left: f64,
    pub(super) x0_right: f64,
}

/// An aquatic-therapy experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Aquatic {
    /// The prescribed motion.
    pub motion: Motion,
    /// Buoyancy gain `β_b`.
    pub immersion: f64,
    /// The drag laws, one run each.
    pub drag: Vec<DragLaw>,
    /// Where the swing legs' pelvis comes from.
    pub pelvis: PelvisSpec,
    /// The actuator of every joint, when the torques are applied.
    pub actuator: Option<ActuatorSpec>,
    /// Phase parameters (N); `None`: placeholders from the body weight.
    pub phase: Option<[f64; 5]>,
}

/// A synthetic motion (ours: the paper publishes only plots).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Seated, rising over `rise` (s), standing, sitting down over `sit`, seated.
    SitStandSit {
        /// Start and end of the rise (s).
        rise: [f64; 2],
        /// Start and end of the sitting down (s).
        sit: [f64; 2],
    },
    /// Standing, then walking from `start` for `cycles × cycle` s, the cycle rate easing
    /// in and out over half a cycle each (so `cycles − ½` cycles are walked), then
    /// standing.
    Walking {
        /// Onset (s).
        start: f64,
        /// Number of cycles.
        cycles: u32,
        /// Cycle duration (s).
        cycle: f64,
    },
}

/// A drag law (SEEDS E2, E4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragLaw {
    /// The exact generalised force.
    Exact,
    /// The paper's printed recursion.
    Published,
}

impl DragLaw {
    /// The name scenario files use.
    pub fn as_str(self) -> &'static str {
        match self {
            DragLaw::Exact => "exact",
            DragLaw::Published => "published",
        }
    }
}

/// The swing legs' pelvis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PelvisSpec {
    /// Upright and at rest.
    Upright,
    /// Placed and moved by the stance legs.
    StanceLegs,
    /// Placed by the stance legs, at rest.
    StanceLegsAtRest,
}

/// An actuator referred to its joint (E19's positive resistances).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorSpec {
    /// Torque constant (N·m per unit of command).
    pub torque_constant: f64,
    /// Coulomb friction (N·m).
    pub coulomb: f64,
    /// Viscous damping (N·m·s/rad).
    pub viscous: f64,
    /// Rotor inertia (kg·m²).
    pub inertia: f64,
    /// Smooth-sign width (rad/s).
    pub sign_width: f64,
}

impl ScenarioChecker<'_> {
    fn window(&mut self, path: &str, v: Option<&Vec<f64>>, duration: f64) -> Option<[f64; 2]> {
        let Some(v) = v else {
            self.error_at_key(
                path.rsplit_once('.').map_or(path, |p| p.0),
                format!(
                    "a sit-to-stand-to-sit needs `{}`",
                    path.rsplit('.').next().unwrap_or(path)
                ),
                "expected `rise: [start, end]` and `sit: [start, end]` in seconds",
            );
            return None;
        };
        if v.len() != 2
            || !(v[0].is_finite()
                && v[1].is_finite()
                && 0.0 <= v[0]
                && v[0] < v[1]
                && v[1] <= duration)
        {
            self.error(
                path,
                "not a time window of the scenario",
                format!("expected [start, end] with 0 ≤ start < end ≤ {duration} s"),
            );
            return None;
        }
        Some([v[0], v[1]])
    }

    pub(super) fn aquatic(&mut self, a: &AquaticDesc, duration: f64) -> Option<Aquatic> {
        let p = "aquatic";
        let mut ok = true;
        // The model's sub-models.
        let subs = self
            .model
            .hydro
            .as_ref()
            .map(|h| h.sub_models.clone())
            .unwrap_or_default();
        let missing: Vec<&str> = AQUATIC_SUB_MODELS
            .into_iter()
            .filter(|n| !subs.iter().any(|s| s.name == *n))
            .collect();
        if !missing.is_empty() {
            self.error(
                "model",
                format!("the model has no sub-model{} {}", if missing.len() > 1 { "s" } else { "" }, missing.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")),
                "expected `hydrodynamics.sub_models` with swing_left, stance_left, swing_right and stance_right",
            );
            ok = false;
        }
        for s in subs.iter().filter(|s| {
            s.name.starts_with("swing_") && AQUATIC_SUB_MODELS.contains(&s.name.as_str())
        }) {
            if s.base_motion != BaseMotion::Planar {
                self.error(
                    "model",
                    format!("sub-model `{}` has a fixed base", s.name),
                    "expected `base_motion: planar` for a swing leg hanging from a moving pelvis",
                );
                ok = false;
            }
        }
        let mp = format!("{p}.motion");
        let motion = match a.motion.kind.as_str() {
            "sit_stand_sit" => {
                let rise = self.window(&format!("{mp}.rise"), a.motion.rise.as_ref(), duration);
                let sit = self.window(&format!("{mp}.sit"), a.motion.sit.as_ref(), duration);
                match (rise, sit) {
                    (Some(r), Some(s)) if r[1] <= s[0] => {
                        Some(Motion::SitStandSit { rise: r, sit: s })
                    }
                    (Some(_), Some(_)) => {
                        self.error(
                            &format!("{mp}.sit"),
                            "sitting down starts before the rise ends",
                            "expected `sit` after `rise`",
                        );
                        None
                    }
                    _ => None,
                }
            }
            "walking" => {
                let start = self.range(
                    &format!("{mp}.start"),
                    a.motion.start.unwrap_or(1.0),
                    (0.0, duration, false),
                    "onset",
                    "s",
                );
                let cycles = self.range(
                    &format!("{mp}.cycles"),
                    f64::from(a.motion.cycles.unwrap_or(4)),
                    (1.0, 1000.0, false),
                    "cycle count",
                    "",
                );
                let cycle = self.range(
                    &format!("{mp}.cycle"),
                    a.motion.cycle.unwrap_or(1.2),
                    (0.4, 10.0, false),
                    "cycle duration",
                    "s",
                );
                match (start, cycles, cycle) {
                    (Some(s), Some(n), Some(c)) if s + n * c <= duration + 1e-9 => {
                        Some(Motion::Walking {
                            start: s,
                            cycles: n as u32,
                            cycle: c,
                        })
                    }
                    (Some(s), Some(n), Some(c)) => {
                        self.error(
                            &format!("{mp}.cycles"),
                            "the walk outlasts the scenario",
                            format!(
                                "expected start + cycles × cycle ≤ {duration} s, found {}",
                                s + n * c
                            ),
                        );
                        None
                    }
                    _ => None,
                }
            }
            other => {
                self.error(
                    &format!("{mp}.kind"),
                    format!("unknown motion `{}`", crate::text::bounded(other, 40)),
                    "expected `sit_stand_sit` or `walking`",
                );
                None
            }
        };
        let immersion = self.range(
            &format!("{p}.immersion"),
            a.immersion.unwrap_or(0.3),
            (0.0, 1.0, false),
            "immersion",
            "",
        );
        let mut drag = Vec::new();
        let laws = a
            .drag
            .clone()
            .unwrap_or_else(|| vec!["exact".into(), "published".into()]);
        if laws.is_empty() {
            self.error(
                &format!("{p}.drag"),
                "no drag law",
                "expected `exact`, `published` or both",
            );
            ok = false;
        }
        for (i, l) in laws.iter().enumerate() {
            let law = match l.as_str() {
                "exact" => DragLaw::Exact,
                "published" => DragLaw::Published,
                other => {
                    self.error(
                        &format!("{p}.drag[{i}]"),
                        format!("unknown drag law `{}`", crate::text::bounded(other, 40)),
                        "expected `exact` or `published`",
                    );
                    ok = false;
                    continue;
                }
            };
            if drag.contains(&law) {
                self.error(
                    &format!("{p}.drag[{i}]"),
                    format!("drag law `{l}` repeated"),
                    "expected each law once (a run each)",
                );
                ok = false;
            }
            drag.push(law);
        }
        let pelvis = match a.pelvis.as_deref() {
            None | Some("stance_legs") => Some(PelvisSpec::StanceLegs),
            Some("upright") => Some(PelvisSpec::Upright),
            Some("stance_legs_at_rest") => Some(PelvisSpec::StanceLegsAtRest),
            Some(other) => {
                self.error(
                    &format!("{p}.pelvis"),
                    format!(
                        "unknown pelvis source `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `upright`, `stance_legs` or `stance_legs_at_rest`",
                );
                None
            }
        };
        let actuator = match &a.actuator {
            None => Some(None),
            Some(d) => {
                let ap = format!("{p}.actuator");
                let a_ = self.range(
                    &format!("{ap}.torque_constant"),
                    d.torque_constant,
                    (0.0, 1e4, true),
                    "torque constant",
                    "N·m per unit",
                );
                let b = self.range(
                    &format!("{ap}.coulomb"),
                    d.coulomb,
                    (0.0, 1e3, false),
                    "Coulomb friction",
                    "N·m",
                );
                let c = self.range(
                    &format!("{ap}.viscous"),
                    d.viscous,
                    (0.0, 1e3, false),
                    "viscous damping",
                    "N·m·s/rad",
                );
                let i = self.range(
                    &format!("{ap}.inertia"),
                    d.inertia,
                    (0.0, 100.0, false),
                    "rotor inertia",
                    "kg·m²",
                );
                let e = self.range(
                    &format!("{ap}.sign_width"),
                    d.sign_width.unwrap_or(0.05),
                    (0.0, 10.0, false),
                    "sign width",
                    "rad/s",
                );
                match (a_, b, c, i, e) {
                    (
                        Some(torque_constant),
                        Some(coulomb),
                        Some(viscous),
                        Some(inertia),
                        Some(sign_width),
                    ) => Some(Some(ActuatorSpec {
                        torque_constant,
                        coulomb,
                        viscous,
                        inertia,
                        sign_width,
                    })),
                    _ => None,
                }
            }
        };
        let phase = match &a.phase {
            None => Some(None),
            Some(d) => {
                let pp = format!("{p}.phase");
                let s_both = self.range(
                    &format!("{pp}.s_both"),
                    d.s_both,
                    (0.0, 1e3, true),
                    "slope",
                    "1/N",
                );
                let s_each = self.range(
                    &format!("{pp}.s_each"),
                    d.s_each.unwrap_or(d.s_both),
                    (0.0, 1e3, true),
                    "slope",
                    "1/N",
                );
                let x0 = [
                    ("x0_both", d.x0_both),
                    ("x0_left", d.x0_left),
                    ("x0_right", d.x0_right),
                ]
                .map(|(k, v)| {
                    self.range(&format!("{pp}.{k}"), v, (0.0, 1e5, false), "threshold", "N")
                });
                match (s_both, s_each, x0) {
                    (Some(a), Some(b), [Some(c), Some(d), Some(e)]) => Some(Some([a, b, c, d, e])),
                    _ => None,
                }
            }
        };
        if !ok {
            return None;
        }
        Some(Aquatic {
            motion: motion?,
            immersion: immersion?,
            drag,
            pelvis: pelvis?,
            actuator: actuator?,
            phase: phase?,
        })
    }
}
