//! The checker of a scenario file: every value ranged, every name resolved against the
//! model, every problem a positioned diagnostic; the scenario's size bounded.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::file::{BalanceDesc, ScenarioFile};
use super::{
    Balance, Direction, SaturationSpec, Scenario, ScenarioKind, Sweep, FIGURE_KINDS,
    MAX_PLANT_STEPS, MAX_RUNS, MAX_SAMPLES,
};
use crate::description::diagnostic::{closest, Diagnostic};
use crate::description::schema::Angle;
use crate::description::Model;

pub(super) struct ScenarioChecker<'a> {
    /// A diagnostic at the value of a path.
    pub(super) at: &'a dyn Fn(&str, String) -> Diagnostic,
    /// A diagnostic at the key of a path (for mappings, whose values span lines).
    pub(super) at_key: &'a dyn Fn(&str, String) -> Diagnostic,
    pub(super) diags: Vec<Diagnostic>,
    pub(super) model: &'a Model,
    /// The scenario file's directory (other files are named relative to it).
    pub(super) base: &'a std::path::Path,
}

impl ScenarioChecker<'_> {
    pub(super) fn error(
        &mut self,
        path: &str,
        message: impl Into<String>,
        label: impl Into<String>,
    ) {
        let d = (self.at)(path, message.into()).with_label(label);
        self.diags.push(d);
    }

    /// An error at the key of `path`.
    pub(super) fn error_at_key(
        &mut self,
        path: &str,
        message: impl Into<String>,
        label: impl Into<String>,
    ) {
        let d = (self.at_key)(path, message.into()).with_label(label);
        self.diags.push(d);
    }

    /// A number in `[lo, hi]` (`lo` excluded when `open`), else an error.
    pub(super) fn range(
        &mut self,
        path: &str,
        v: f64,
        (lo, hi, open): (f64, f64, bool),
        what: &str,
        unit: &str,
    ) -> Option<f64> {
        let ok = v.is_finite() && v <= hi && if open { v > lo } else { v >= lo };
        if ok {
            return Some(v);
        }
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        let bounds = if open {
            format!("above {lo} and at most {hi}{unit}")
        } else {
            format!("from {lo} to {hi}{unit}")
        };
        self.error(
            path,
            format!("{what} is out of range"),
            format!("expected {what} {bounds}, found {v}"),
        );
        None
    }

    /// A non-negative angle (a lean, a limit beyond straight), at most π.
    pub(super) fn angle(&mut self, path: &str, a: &Angle) -> Option<f64> {
        let v = self.any_angle(path, a)?;
        self.range(path, v, (0.0, std::f64::consts::PI, false), "angle", "rad")
    }

    /// A signed angle (the end of a joint's range), from −π to π.
    pub(super) fn signed_angle(&mut self, path: &str, a: &Angle) -> Option<f64> {
        let v = self.any_angle(path, a)?;
        let pi = std::f64::consts::PI;
        self.range(path, v, (-pi, pi, false), "angle", "rad")
    }

    /// Radians, or a number with `deg` or `rad`.
    fn any_angle(&mut self, path: &str, a: &Angle) -> Option<f64> {
        let v = match a {
            Angle::Radians(v) => *v,
            Angle::Text(t) => {
                let t = t.trim();
                let parsed = t
                    .strip_suffix("deg")
                    .map(|n| (n, std::f64::consts::PI / 180.0))
                    .or_else(|| t.strip_suffix("rad").map(|n| (n, 1.0)))
                    .and_then(|(n, f)| n.trim().parse::<f64>().ok().map(|v| v * f));
                match parsed {
                    Some(v) => v,
                    None => {
                        self.error(
                            path,
                            "invalid angle",
                            format!(
                                "expected radians or a number with `deg` or `rad`, found `{}`",
                                crate::text::bounded(t, 40)
                            ),
                        );
                        return None;
                    }
                }
            }
        };
        Some(v)
    }

    pub(super) fn joint(&mut self, path: &str, name: &str) -> Option<usize> {
        let names = self.model.joint_names();
        if let Some(i) = names.iter().position(|n| *n == name) {
            return Some(i);
        }
        let near = closest(name, names.iter().copied()).map_or_else(
            || format!("the moving joints are {}", names.join(", ")),
            |n| format!("did you mean `{n}`?"),
        );
        let d = (self.at)(
            path,
            format!("unknown joint `{}`", crate::text::bounded(name, 64)),
        )
        .with_label("expected a moving joint of the model")
        .with_help(near);
        self.diags.push(d);
        None
    }

    pub(super) fn direction(&mut self, path: &str, s: &str) -> Option<Direction> {
        match s {
            "anterior" => Some(Direction::Anterior),
            "posterior" => Some(Direction::Posterior),
            "lateral" => Some(Direction::Lateral),
            other => {
                self.error(
                    path,
                    format!(
                        "unknown push direction `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `anterior`, `posterior` or `lateral`",
                );
                None
            }
        }
    }

    pub(super) fn scenario(
        &mut self,
        f: &ScenarioFile,
        source: &str,
        model_path: PathBuf,
        patient_path: Option<PathBuf>,
    ) -> Option<Scenario> {
        if !crate::text::is_identifier(&f.name) {
            self.error(
                "name",
                "scenario name is not an identifier",
                "expected ASCII letters, digits and `_`, not starting with a digit",
            );
        }
        let duration = self.range("duration", f.duration, (0.0, 600.0, true), "duration", "s");
        let control_rate = self.range(
            "control_rate",
            f.control_rate.unwrap_or(1000.0),
            (10.0, 100_000.0, false),
            "control rate",
            "Hz",
        );
        let substeps = self.range(
            "substeps",
            f64::from(f.substeps.unwrap_or(1)),
            (1.0, 100.0, false),
            "substeps",
            "per period",
        );
        let output_rate = self.range(
            "output_rate",
            f.output_rate.unwrap_or(100.0),
            (0.1, control_rate.unwrap_or(1000.0), false),
            "output rate",
            "Hz",
        );
        let sections = [
            ("balance", f.balance.is_some()),
            ("aquatic", f.aquatic.is_some()),
            ("standing", f.standing.is_some()),
        ];
        let given: Vec<&str> = sections.iter().filter(|s| s.1).map(|s| s.0).collect();
        let kind = if !sections.iter().any(|s| s.0 == f.kind) {
            self.error(
                "kind",
                format!(
                    "unknown scenario kind `{}`",
                    crate::text::bounded(&f.kind, 40)
                ),
                "expected `balance`, `aquatic` or `standing`",
            );
            None
        } else if given != [f.kind.as_str()] {
            if given.contains(&f.kind.as_str()) {
                self.error(
                    "kind",
                    format!("a {} scenario has one section", f.kind),
                    format!("expected only the `{}:` section", f.kind),
                );
            } else {
                let what = match f.kind.as_str() {
                    "balance" => "the controller, push and sweep",
                    "aquatic" => "the motion, immersion and drag laws",
                    _ => "the supports, postures, rise and arm gains",
                };
                let article = if f.kind == "aquatic" { "an" } else { "a" };
                self.error(
                    "kind",
                    format!(
                        "{article} {} scenario needs a `{}:` section",
                        f.kind, f.kind
                    ),
                    format!("expected `{}:` with {what}", f.kind),
                );
            }
            None
        } else if let Some(b) = &f.balance {
            self.balance(b).map(ScenarioKind::Balance)
        } else if let Some(a) = &f.aquatic {
            self.aquatic(a, duration.unwrap_or(0.0))
                .map(ScenarioKind::Aquatic)
        } else if let Some(s) = &f.standing {
            let base = self.base;
            self.standing(
                s,
                duration.unwrap_or(0.0),
                control_rate.unwrap_or(1000.0),
                base,
            )
            .map(ScenarioKind::Standing)
        } else {
            None
        };
        if let (Some(ScenarioKind::Balance(b)), Some(d), Some(c), Some(s), Some(o)) =
            (&kind, duration, control_rate, substeps, output_rate)
        {
            self.size(b, d, c * s, o);
        }
        if let (Some(ScenarioKind::Aquatic(a)), Some(d), Some(c), Some(o)) =
            (&kind, duration, control_rate, output_rate)
        {
            let runs = a.drag.len() as f64;
            if runs * d * c > MAX_PLANT_STEPS || runs * d * o > MAX_SAMPLES {
                self.error_at_key("duration", "the scenario asks for too much simulation", format!("expected at most {MAX_PLANT_STEPS:.0e} ticks and {MAX_SAMPLES:.0e} samples over its runs"));
            }
        }
        if let (Some(ScenarioKind::Standing(st)), Some(d), Some(c), Some(s), Some(o)) =
            (&kind, duration, control_rate, substeps, output_rate)
        {
            let runs = st.runs().len() as f64;
            if runs * d * c * s > MAX_PLANT_STEPS || runs * d * o > MAX_SAMPLES {
                self.error_at_key("duration", "the scenario asks for too much simulation", format!("expected at most {MAX_PLANT_STEPS:.0e} plant steps and {MAX_SAMPLES:.0e} samples over its runs"));
            }
        }
        let allowed: &[&str] = match f.kind.as_str() {
            "aquatic" => &super::AQUATIC_FIGURE_KINDS,
            "standing" => &super::STANDING_FIGURE_KINDS,
            _ => &FIGURE_KINDS,
        };
        let mut figures = BTreeMap::new();
        for (k, v) in f.figures.iter().flatten() {
            if allowed.contains(&k.as_str()) {
                figures.insert(k.clone(), crate::text::bounded(v, 120));
            } else {
                let d = (self.at)(
                    &format!("figures.{k}"),
                    format!("unknown figure `{}`", crate::text::bounded(k, 40)),
                )
                .with_label(format!("expected one of {}", allowed.join(", ")));
                self.diags.push(d);
            }
        }
        Some(Scenario {
            figures,
            name: f.name.clone(),
            title: f.title.clone().unwrap_or_else(|| f.name.clone()),
            source: source.to_string(),
            model_path,
            patient_path,
            duration: duration?,
            control_rate: control_rate?,
            substeps: substeps? as usize,
            output_rate: output_rate?,
            kind: kind?,
        })
    }

    /// The work a scenario asks for, bounded: runs, plant steps and recorded samples.
    pub(super) fn size(&mut self, b: &Balance, duration: f64, steps_per_s: f64, output_rate: f64) {
        let runs: f64 = b
            .sweep
            .iter()
            .map(|(_, w)| {
                [
                    w.authority.len(),
                    w.direction.len(),
                    w.plant.len(),
                    w.saturation.len(),
                    w.saturation_variant.len(),
                ]
                .iter()
                .map(|&n| n.max(1) as f64)
                .product::<f64>()
            })
            .sum();
        let path = if b.sweep.iter().any(|(_, w)| *w != Sweep::default()) {
            "balance.sweep"
        } else {
            "duration"
        };
        let (steps, samples) = (runs * duration * steps_per_s, runs * duration * output_rate);
        let problem = if runs > MAX_RUNS as f64 {
            Some(format!("expected at most {MAX_RUNS} runs, found {runs}"))
        } else if steps > MAX_PLANT_STEPS {
            Some(format!("{runs} runs × {duration} s × {steps_per_s} plant steps/s is {steps:.3e} steps; expected at most {MAX_PLANT_STEPS:.0e} (about ten minutes on two cores)"))
        } else if samples > MAX_SAMPLES {
            Some(format!("{runs} runs × {duration} s × {output_rate} samples/s is {samples:.3e} recorded samples; expected at most {MAX_SAMPLES:.0e} (lower `output_rate`)"))
        } else {
            None
        };
        if let Some(label) = problem {
            self.error_at_key(path, "the scenario asks for too much simulation", label);
        }
    }

    pub(super) fn balance(&mut self, b: &BalanceDesc) -> Option<Balance> {
        let n = self.model.dof();
        let mut ok = true;
        let alpha = match (&b.alpha, b.authority) {
            (Some(_), Some(_)) => {
                self.error(
                    "balance.alpha",
                    "give `authority` or `alpha`, not both",
                    "`authority: a` is `alpha` = a on every joint",
                );
                None
            }
            (Some(v), None) => {
                if v.len() != n {
                    self.error(
                        "balance.alpha",
                        "`alpha` has the wrong length",
                        format!("expected {n} values, one per joint"),
                    );
                    None
                } else {
                    let vals: Vec<Option<f64>> = v
                        .iter()
                        .enumerate()
                        .map(|(i, &x)| {
                            self.range(
                                &format!("balance.alpha[{i}]"),
                                x,
                                (0.0, 1.0, false),
                                "authority",
                                "",
                            )
                        })
                        .collect();
                    vals.into_iter().collect()
                }
            }
            (None, a) => self
                .range(
                    "balance.authority",
                    a.unwrap_or(1.0),
                    (0.0, 1.0, false),
                    "authority",
                    "",
                )
                .map(|a| vec![a; n]),
        };
        let beta = self
            .range(
                "balance.beta",
                b.beta.unwrap_or(1.0),
                (0.0, 1.0, false),
                "gravity authority",
                "",
            )
            .map(|v| vec![v; n]);
        let learning = self.range(
            "balance.learning",
            b.learning.unwrap_or(1.0),
            (0.0, 1.0, false),
            "learning parameter",
            "",
        );
        let learning_total = match b.learning_scope.as_deref() {
            None | Some("feedback") => Some(false),
            Some("total") => Some(true),
            Some(other) => {
                self.error(
                    "balance.learning_scope",
                    format!(
                        "unknown learning scope `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `feedback` or `total`",
                );
                None
            }
        };
        let reaction_delay = self.range(
            "balance.reaction_delay",
            b.reaction_delay.unwrap_or(0.0),
            (0.0, 10.0, false),
            "reaction delay",
            "s",
        );
        let legs = match &b.legs {
            None => Some(vec![1; n]),
            Some(v) if v.len() != n => {
                self.error(
                    "balance.legs",
                    "`legs` has the wrong length",
                    format!("expected {n} counts, one per joint"),
                );
                None
            }
            Some(v) => {
                let bad = v.iter().position(|&x| !(1..=2).contains(&x));
                if let Some(i) = bad {
                    self.error(
                        &format!("balance.legs[{i}]"),
                        "actuator count out of range",
                        "expected 1 (one actuator) or 2 (a joint that merges both legs)",
                    );
                    None
                } else {
                    Some(v.iter().map(|&x| x as u8).collect())
                }
            }
        };
        let saturation = match &b.saturation {
            None => Some(None),
            Some(s) => {
                let limit = self.range(
                    "balance.saturation.limit",
                    s.limit,
                    (0.0, 10_000.0, true),
                    "actuator limit",
                    "N·m",
                );
                let total = self.scope("balance.saturation.scope", s.scope.as_deref());
                let per_leg = self.per("balance.saturation.per", s.per.as_deref());
                match (limit, total, per_leg) {
                    (Some(limit), Some(total), Some(per_leg)) => Some(Some(SaturationSpec {
                        limit,
                        total,
                        per_leg,
                    })),
                    _ => None,
                }
            }
        };
        let push = match &b.push {
            None => Some(None),
            Some(p) => self.push(p).map(Some),
        };
        let plant = match &b.plant {
            None => Some([1.0; 3]),
            Some(p) => {
                let m = self.range(
                    "balance.plant.mass",
                    p.mass.unwrap_or(1.0),
                    (0.0, 10.0, true),
                    "mass factor",
                    "",
                );
                let i = self.range(
                    "balance.plant.inertia",
                    p.inertia.unwrap_or(1.0),
                    (0.0, 10.0, true),
                    "inertia factor",
                    "",
                );
                let c = self.range(
                    "balance.plant.com",
                    p.com.unwrap_or(1.0),
                    (0.0, 10.0, true),
                    "COM factor",
                    "",
                );
                match (m, i, c) {
                    (Some(m), Some(i), Some(c)) => Some([m, i, c]),
                    _ => None,
                }
            }
        };
        let limits = self.limits(b.limits.as_ref());
        let sweep = match &b.sweep {
            None => Some(vec![("all".to_string(), Sweep::default())]),
            Some(s) => match &s.families {
                None => self
                    .sweep("balance.sweep", s)
                    .map(|w| vec![("all".to_string(), w)]),
                Some(families) => {
                    let direct = s.authority.is_some()
                        || s.direction.is_some()
                        || s.plant.is_some()
                        || s.saturation.is_some()
                        || s.saturation_variant.is_some();
                    if direct {
                        self.error_at_key(
                            "balance.sweep.families",
                            "give sweep axes or `families`, not both",
                            "each family has its own axes",
                        );
                        None
                    } else {
                        let mut out = Vec::new();
                        let mut good = true;
                        for (name, f) in families {
                            if !crate::text::is_identifier(name) {
                                self.error(
                                    &format!("balance.sweep.families.{name}"),
                                    format!(
                                        "family name `{}` is not an identifier",
                                        crate::text::bounded(name, 40)
                                    ),
                                    "expected ASCII letters, digits and `_`, not starting with a digit (runs and files are named after it)",
                                );
                                good = false;
                                continue;
                            }
                            if f.families.is_some() {
                                self.error(
                                    &format!("balance.sweep.families.{name}"),
                                    "families do not nest",
                                    "expected the axes of one family",
                                );
                                good = false;
                                continue;
                            }
                            match self.sweep(&format!("balance.sweep.families.{name}"), f) {
                                Some(w) => out.push((name.clone(), w)),
                                None => good = false,
                            }
                        }
                        good.then_some(out)
                    }
                }
            },
        };
        let slot = match &b.slot {
            None => Some(None),
            Some(s) => {
                let period = self.range(
                    "balance.slot.period",
                    s.period,
                    (0.5, 120.0, false),
                    "slot period",
                    "s",
                );
                let mut amplitude = vec![0.0; n];
                for (joint, a) in &s.amplitude {
                    let path = format!("balance.slot.amplitude.{joint}");
                    match (self.joint(&path, joint), self.angle(&path, a)) {
                        (Some(j), Some(v)) => amplitude[j] = v,
                        _ => ok = false,
                    }
                }
                period.map(|p| Some((p, amplitude)))
            }
        };
        let report = b.report.as_ref();
        Some(Balance {
            alpha: alpha?,
            beta: beta?,
            learning: learning?,
            learning_total: learning_total?,
            reaction_delay: reaction_delay?,
            legs: legs?,
            saturation: saturation?,
            push: push?,
            plant: plant?,
            limits: limits?,
            sweep: sweep?,
            thesis_tables: report.and_then(|r| r.thesis_tables).unwrap_or(false),
            return_time: report.and_then(|r| r.return_time).unwrap_or(false),
            slot: if ok { slot? } else { None },
        })
        .filter(|_| ok)
    }

    pub(super) fn scope(&mut self, path: &str, s: Option<&str>) -> Option<bool> {
        match s {
            None | Some("total") => Some(true),
            Some("feedback") => Some(false),
            Some(other) => {
                self.error(
                    path,
                    format!(
                        "unknown saturation scope `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `total` or `feedback` (E60)",
                );
                None
            }
        }
    }

    pub(super) fn per(&mut self, path: &str, s: Option<&str>) -> Option<bool> {
        match s {
            None | Some("leg") => Some(true),
            Some("joint") => Some(false),
            Some(other) => {
                self.error(
                    path,
                    format!(
                        "unknown saturation unit `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `leg` (a merged joint has `legs` actuators) or `joint` (E60)",
                );
                None
            }
        }
    }
}
