//! What a scenario's runs are reported as: one CSV per run, `summary.json` and
//! `summary.md` (per run: peak COM, return and settling times, stable or not, flags,
//! largest torques per joint), and the reports the papers are compared by — the 40 %
//! return time beside the thesis's (SC9), the saturation threshold per E60 reading
//! (SC12), and Tables 5.1 and 5.2 beside the thesis's numbers (SC13).

use std::fmt::Write as _;

use exodyn_codegen::description::{Balance, Model, Push, Scenario};
use exodyn_codegen::text::number;
use serde_json::{json, Value};

use crate::balance::Run;

/// The thesis's Tables 5.1 (controller) and 5.2 (gravity compensation), N·m, sum of both
/// legs: rows (family, direction), columns ankle sagittal, ankle coronal, knee, hip
/// sagittal, hip coronal (SEEDS SC13).
pub const THESIS_TABLES: [(&str, &str, [f64; 5], [f64; 5]); 6] = [
    (
        "parameter_varying",
        "anterior",
        [12.0, 0.0, 7.5, 3.0, 0.0],
        [14.5, 0.0, 3.0, 5.0, 0.0],
    ),
    (
        "parameter_varying",
        "posterior",
        [12.5, 0.0, 7.5, 3.0, 0.0],
        [7.5, 0.0, 8.0, 5.0, 0.0],
    ),
    (
        "parameter_varying",
        "lateral",
        [0.0, 10.0, 0.0, 0.0, 2.5],
        [4.0, 11.5, 3.0, 0.5, 5.0],
    ),
    (
        "varying_authority",
        "anterior",
        [11.0, 0.0, 7.0, 2.5, 0.0],
        [54.5, 0.0, 19.5, 18.0, 0.0],
    ),
    (
        "varying_authority",
        "posterior",
        [11.0, 0.0, 7.0, 2.5, 0.0],
        [48.0, 0.0, 24.5, 18.0, 0.0],
    ),
    (
        "varying_authority",
        "lateral",
        [0.0, 9.0, 0.0, 0.0, 2.0],
        [4.0, 53.5, 3.0, 0.5, 19.0],
    ),
];

/// The thesis's column order, as joint names of the Cass models.
pub const THESIS_COLUMNS: [&str; 5] = [
    "ankle_sagittal",
    "ankle_coronal",
    "knee",
    "hip_sagittal",
    "hip_coronal",
];

/// The thesis's 40 % return time of the exoskeleton controller (s, §5.2), and that of Tian
/// and He's human subjects.
pub const THESIS_RETURN_TIME: (f64, f64) = (2.85, 1.5);

/// Rounds up to the nearest 0.5 (the thesis's tables).
pub fn up_to_half(x: f64) -> f64 {
    (x * 2.0 - 1e-9).ceil().max(0.0) / 2.0
}

/// One run's CSV, the unit at the end of each column name: `t_s`, then per joint
/// `q_<joint>_rad`, `qd_<joint>_rad_s`, `tau_feedback_<joint>_nm`,
/// `tau_gravity_<joint>_nm`, `tau_applied_<joint>_nm` (after saturation), then
/// `com_x_m`, `com_y_m`, `com_z_m`, `lean_sagittal_deg`, `lean_coronal_deg` (the centre
/// of mass's lean from the ankle).
pub fn csv(run: &Run, joints: &[&str]) -> String {
    let mut out = String::from("t_s");
    for (prefix, unit) in [
        ("q", "rad"),
        ("qd", "rad_s"),
        ("tau_feedback", "nm"),
        ("tau_gravity", "nm"),
        ("tau_applied", "nm"),
    ] {
        for j in joints {
            let _ = write!(out, ",{prefix}_{j}_{unit}");
        }
    }
    out.push_str(",com_x_m,com_y_m,com_z_m,lean_sagittal_deg,lean_coronal_deg\n");
    for s in &run.samples {
        let _ = write!(out, "{:.4}", s.t);
        for v in [&s.q, &s.qd, &s.feedback, &s.gravity, &s.total] {
            for x in v.iter() {
                let _ = write!(out, ",{x:.6e}");
            }
        }
        let z = s.com[2].max(1e-9);
        let _ = writeln!(
            out,
            ",{:.6e},{:.6e},{:.6e},{:.5},{:.5}",
            s.com[0],
            s.com[1],
            s.com[2],
            s.com[0].atan2(z).to_degrees(),
            s.com[1].atan2(z).to_degrees()
        );
    }
    out
}

fn opt(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |x| json!(x))
}

/// `summary.json`: the scenario and every run's outcome.
pub fn json(scenario: &Scenario, runs: &[Run], joints: &[&str], extra: Value) -> String {
    let runs: Vec<Value> = runs
        .iter()
        .map(|r| {
            let o = &r.outcome;
            let axes: serde_json::Map<String, Value> =
                r.spec.axes.iter().map(|(k, v)| (k.clone(), json!(v))).collect();
            let per_joint = |v: &[f64]| -> Value {
                joints.iter().zip(v).map(|(j, x)| ((*j).to_string(), json!(x))).collect()
            };
            json!({
                "label": r.spec.label,
                "family": r.spec.family,
                "axes": axes,
                "stable": o.stable,
                "diverged": o.diverged,
                "peak_com_m": o.peak,
                "peak_time_s": o.peak_time,
                "return40_from_onset_s": opt(o.return40_from_onset),
                "return40_from_peak_s": opt(o.return40_from_peak),
                "settling_s": opt(o.settling),
                "lean_max_deg": {
                    "anterior": o.lean[0].to_degrees(),
                    "posterior": o.lean[1].to_degrees(),
                    "lateral": o.lean[2].to_degrees(),
                },
                "flags": {
                    "lean_anterior_exceeded": o.lean_exceeded[0],
                    "lean_posterior_exceeded": o.lean_exceeded[1],
                    "lean_lateral_exceeded": o.lean_exceeded[2],
                    "hyperextension": o.hyperextension,
                    "com_outside_support": o.outside_support,
                    "out_of_range": o.out_of_range.iter().map(|&j| joints.get(j).copied().unwrap_or("?")).collect::<Vec<&str>>(),
                },
                "max_feedback_nm": per_joint(&o.max_feedback),
                "max_gravity_nm": per_joint(&o.max_gravity),
                "max_feedback_plus_gravity_nm": per_joint(&o.max_sum),
                "max_applied_nm": per_joint(&o.max_total),
                "saturated_share": o.saturated_share,
                "angle_max_deg": per_joint(&o.angle_range.iter().map(|r| r.0.to_degrees()).collect::<Vec<f64>>()),
                "angle_min_deg": per_joint(&o.angle_range.iter().map(|r| r.1.to_degrees()).collect::<Vec<f64>>()),
            })
        })
        .collect();
    let value = json!({
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "runs": runs,
        "reports": extra,
    });
    let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
    text.push('\n');
    text
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |x| format!("{x:.2}"))
}

/// `summary.md`: a table of the runs, then the reports.
pub fn markdown(scenario: &Scenario, runs: &[Run], joints: &[&str], reports: &str) -> String {
    let mut out = format!(
        "# {}\n\nScenario `{}` ({}), {} runs.\n\n",
        scenario.title,
        scenario.name,
        scenario.source,
        runs.len()
    );
    out.push_str("| run | stable | peak COM (cm) | 40 % return from push (s) | from peak (s) | settling (s) | lean ant./post./lat. (°) | flags |");
    for j in joints {
        let _ = write!(out, " max |T_c| {j} |");
    }
    out.push_str("\n| --- | --- | --- | --- | --- | --- | --- | --- |");
    for _ in joints {
        out.push_str(" --- |");
    }
    out.push('\n');
    for r in runs {
        let o = &r.outcome;
        let mut flags: Vec<String> = Vec::new();
        for (set, what) in [
            (o.diverged, "diverged"),
            (o.lean_exceeded[0], "anterior lean"),
            (o.lean_exceeded[1], "posterior lean"),
            (o.lean_exceeded[2], "lateral lean"),
            (o.hyperextension, "knee hyperextension"),
            (o.outside_support, "COM outside support"),
        ] {
            if set {
                flags.push(what.to_string());
            }
        }
        for &j in &o.out_of_range {
            flags.push(format!(
                "{} out of range",
                joints.get(j).copied().unwrap_or("?")
            ));
        }
        let _ = write!(
            out,
            "| {} | {} | {:.2} | {} | {} | {} | {:.1} / {:.1} / {:.1} | {} |",
            r.spec.label,
            if o.stable { "yes" } else { "**no**" },
            100.0 * o.peak,
            fmt_opt(o.return40_from_onset),
            fmt_opt(o.return40_from_peak),
            fmt_opt(o.settling),
            o.lean[0].to_degrees(),
            o.lean[1].to_degrees(),
            o.lean[2].to_degrees(),
            flags.join(", ")
        );
        for x in &o.max_feedback {
            let _ = write!(out, " {x:.1} |");
        }
        out.push('\n');
    }
    out.push('\n');
    out.push_str(reports);
    out
}

/// The column index of each thesis column in the model's joints.
fn columns(joints: &[&str]) -> Vec<Option<usize>> {
    THESIS_COLUMNS
        .iter()
        .map(|c| joints.iter().position(|j| j == c))
        .collect()
}

/// Tables 5.1 and 5.2 in the thesis's layout, ours beside the thesis's, and E62's largest
/// instantaneous sum; `None` when the runs have neither family.
pub fn thesis_tables(runs: &[Run], joints: &[&str]) -> (String, Value) {
    let cols = columns(joints);
    let mut md = String::from("## Tables 5.1 and 5.2 (Cass 2008): largest torques, N·m, sum of both legs, rounded up to 0.5\n\n");
    md.push_str("Each cell: ours / the thesis's. Ours are the largest |torque| over every run of the family and push direction (E67), per merged joint of the 5-link model, which is the sum of both legs (S55); per leg is half.\n\n");
    let mut json_rows = Vec::new();
    for (table, title, pick) in [
        (0usize, "Table 5.1 — controller torque `α K_r e`", 0usize),
        (1, "Table 5.2 — gravity-compensation torque `β g(θ)`", 1),
    ] {
        let _ = writeln!(md, "### {title}\n");
        md.push_str("| simulation | ankle sagittal | ankle coronal | knee | hip sagittal | hip coronal |\n| --- | --- | --- | --- | --- | --- |\n");
        for (family, direction, controller, gravity) in THESIS_TABLES {
            let family_runs: Vec<&Run> = runs
                .iter()
                .filter(|r| r.spec.family == family)
                .filter(|r| {
                    r.spec
                        .push
                        .as_ref()
                        .is_some_and(|p| p.direction.as_str() == direction)
                })
                .collect();
            if family_runs.is_empty() {
                continue;
            }
            let thesis = if table == 0 { controller } else { gravity };
            let _ = write!(md, "| {}, {direction} |", family.replace('_', " "));
            let mut ours_row = Vec::new();
            for (k, col) in cols.iter().enumerate() {
                let ours = col.map(|c| {
                    family_runs
                        .iter()
                        .map(|r| {
                            if pick == 0 {
                                r.outcome.max_feedback[c]
                            } else {
                                r.outcome.max_gravity[c]
                            }
                        })
                        .fold(0.0f64, f64::max)
                });
                let shown = ours.map_or("—".into(), |v| format!("{}", up_to_half(v)));
                let _ = write!(md, " {shown} / {} |", thesis[k]);
                ours_row.push(ours.map(up_to_half));
            }
            md.push('\n');
            json_rows.push(json!({
                "table": if table == 0 { "5.1" } else { "5.2" },
                "family": family,
                "direction": direction,
                "ours": ours_row,
                "thesis": thesis,
            }));
        }
        md.push('\n');
    }
    // E62: the largest instantaneous sum of controller and gravity torque.
    if let Some(c) = cols[0] {
        let (best, label) = runs.iter().fold((0.0f64, String::new()), |acc, r| {
            let v = r.outcome.max_sum[c];
            if v > acc.0 {
                (v, r.spec.label.clone())
            } else {
                acc
            }
        });
        let _ = writeln!(
            md,
            "Largest instantaneous controller + gravity torque at the sagittal ankles (E62): {best:.1} N·m for both legs, {:.1} N·m per ankle (run `{label}`); the thesis: 55.5 N·m, 28 N·m per ankle, the basis of its actuator sizing.\n",
            best / 2.0
        );
        json_rows.push(
            json!({ "largest_sum_sagittal_ankle_nm": best, "run": label, "thesis_nm": 55.5 }),
        );
    }
    (md, Value::Array(json_rows))
}

/// What a push is, in words: force, duration, direction, where and how it acts.
fn describe_push(p: &Push) -> String {
    let at = match &p.at {
        None => "the whole-body centre of mass".to_string(),
        Some(frame) => format!("`{frame}`"),
    };
    let how = match p.inertia_model {
        None => "through its Jacobian (E45, E58's physical reading)",
        Some(_) => "through the inertia model `F = A_o d` (E58 as printed)",
    };
    format!(
        "{} N {} for {} ms from t = {} s at {at} {how}",
        number(p.force),
        p.direction.as_str(),
        number(p.duration * 1e3),
        number(p.start)
    )
}

/// The 40 % return time beside the thesis's (SC9), with what was simulated: the
/// runs' pushes on `model` for its patient.
pub fn return_time(runs: &[Run], balance: &Balance, model: &Model) -> (String, Value) {
    let mut md = String::from("## 40 % return time (Cass 2008, §5.2)\n\n| run | from push onset (s) | from the COM peak (s) | thesis, exoskeleton (s) | Tian & He's subjects (s) |\n| --- | --- | --- | --- | --- |\n");
    let mut rows = Vec::new();
    for r in runs {
        let o = &r.outcome;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            r.spec.label,
            fmt_opt(o.return40_from_onset),
            fmt_opt(o.return40_from_peak),
            THESIS_RETURN_TIME.0,
            THESIS_RETURN_TIME.1
        );
        rows.push(json!({ "run": r.spec.label, "from_onset_s": opt(o.return40_from_onset), "from_peak_s": opt(o.return40_from_peak), "thesis_s": THESIS_RETURN_TIME.0 }));
    }
    // Each distinct push of the runs once, in run order.
    let mut pushes: Vec<String> = Vec::new();
    for r in runs {
        let p = r
            .spec
            .push
            .as_ref()
            .map_or_else(|| "no push".into(), describe_push);
        if !pushes.contains(&p) {
            pushes.push(p);
        }
    }
    let patient = model
        .patient
        .as_ref()
        .map(|p| format!(" for patient `{}`", p.name))
        .unwrap_or_default();
    let _ = write!(
        md,
        "\nThe COM is the horizontal excursion of the whole-body centre of mass of the moving segments from its upright position; the clock starts at push onset and, alternatively, at the COM's peak (E69). The push: {}; the feedback suspended while it acts and {} s after (E59); the controller the split LQR law with the weights of the `control:` section of model `{}`{patient} (E39, E66).\n\n",
        pushes.join("; "),
        number(balance.reaction_delay),
        model.name
    );
    (md, Value::Array(rows))
}

/// The saturation threshold per E60 reading and push direction (SC12): the smallest
/// limit from which every larger one in the sweep is stable.
pub fn saturation_thresholds(runs: &[Run]) -> (String, Value) {
    let mut md = String::from("## Saturation thresholds (Cass 2008, §5.7; E60)\n\nThe smallest actuator limit (N·m per actuator) from which every run with that limit or more is stable; the thesis: sagittal pushes unstable at ≤ 6 N·m and stable at ≥ 7 N·m, lateral pushes stabilised at every limit.\n\n| reading | anterior | posterior | lateral | matches the thesis |\n| --- | --- | --- | --- | --- |\n");
    let mut rows = Vec::new();
    for variant in [
        "total_per_leg",
        "total_per_joint",
        "feedback_per_leg",
        "feedback_per_joint",
    ] {
        let of = |dir: &str| -> Option<f64> {
            let mut by_limit: Vec<(f64, bool)> = runs
                .iter()
                .filter(|r| {
                    r.spec
                        .axes
                        .iter()
                        .any(|(k, v)| k == "variant" && v == variant)
                })
                .filter(|r| {
                    r.spec
                        .push
                        .as_ref()
                        .is_some_and(|p| p.direction.as_str() == dir)
                })
                .filter_map(|r| r.spec.saturation.map(|(l, _, _)| (l, r.outcome.stable)))
                .collect();
            if by_limit.is_empty() {
                return None;
            }
            by_limit.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut threshold = None;
            for (l, stable) in by_limit.iter().rev() {
                if *stable {
                    threshold = Some(*l);
                } else {
                    break;
                }
            }
            threshold.or(Some(f64::INFINITY))
        };
        let (a, p, l) = (of("anterior"), of("posterior"), of("lateral"));
        if a.is_none() && p.is_none() && l.is_none() {
            continue;
        }
        let show = |v: Option<f64>| match v {
            None => "—".to_string(),
            Some(x) if x.is_infinite() => "none stable".to_string(),
            Some(x) => format!("{x}"),
        };
        let lowest = runs
            .iter()
            .filter_map(|r| r.spec.saturation.map(|(lim, _, _)| lim))
            .fold(f64::INFINITY, f64::min);
        let matches = a == Some(7.0) && p == Some(7.0) && l == Some(lowest);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            variant.replace('_', " "),
            show(a),
            show(p),
            show(l),
            if matches { "**yes**" } else { "no" }
        );
        rows.push(json!({ "variant": variant, "anterior": a.filter(|x| x.is_finite()), "posterior": p.filter(|x| x.is_finite()), "lateral": l.filter(|x| x.is_finite()), "matches_thesis": matches }));
    }
    md.push('\n');
    (md, Value::Array(rows))
}

/// The reports a balance scenario asks for, as Markdown and JSON.
pub fn reports(balance: &Balance, runs: &[Run], joints: &[&str], model: &Model) -> (String, Value) {
    let mut md = String::new();
    let mut value = serde_json::Map::new();
    if balance.return_time {
        let (m, v) = return_time(runs, balance, model);
        md.push_str(&m);
        value.insert("return_time".into(), v);
    }
    if runs
        .iter()
        .any(|r| r.spec.axes.iter().any(|(k, _)| k == "variant"))
    {
        let (m, v) = saturation_thresholds(runs);
        md.push_str(&m);
        value.insert("saturation_thresholds".into(), v);
    }
    if balance.thesis_tables {
        let (m, v) = thesis_tables(runs, joints);
        md.push_str(&m);
        value.insert("thesis_tables".into(), v);
    }
    (md, Value::Object(value))
}
