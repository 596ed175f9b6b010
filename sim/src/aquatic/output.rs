//! What an aquatic scenario writes: one CSV per drag law, the findings beside the
//! paper's statements (`summary.json`, `summary.md`), and figures like Kong's Figs. 9–11.

use std::fmt::Write as _;
use std::path::Path;

use exodyn_codegen::description::{Aquatic, DragLaw, Motion, Scenario};
use serde_json::{json, Value};

use super::{shown_leg, AquaticRun};
use crate::figures::{self, Curve};

const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];
const SIDES: [&str; 2] = ["left", "right"];

/// One run's CSV, units at the end of the column names: `t_s`, `f_sat`, `f_moving`,
/// `pelvis_pitch_rad`, `reynolds_max`; per leg `contact_heel_<leg>_n`,
/// `contact_meta_<leg>_n`, `f_st_<leg>`, `f_sw_<leg>`; per leg and joint `q_…_rad`,
/// `qd_…_rad_s`, `tau_buoyancy_…_nm`, `tau_drag_…_nm`, `tau_desired_…_nm`,
/// `tau_command_…_nm` (`a u`), `tau_delivered_…_nm`, and the sub-models' own
/// `tau_stance_…_nm`, `tau_swing_…_nm`.
pub fn csv(run: &AquaticRun) -> String {
    let mut out = String::from("t_s,f_sat,f_moving,pelvis_pitch_rad,reynolds_max");
    for s in SIDES {
        let _ = write!(
            out,
            ",contact_heel_{s}_n,contact_meta_{s}_n,f_st_{s},f_sw_{s}"
        );
    }
    let columns = [
        ("q", "rad"),
        ("qd", "rad_s"),
        ("tau_buoyancy", "nm"),
        ("tau_drag", "nm"),
        ("tau_desired", "nm"),
        ("tau_command", "nm"),
        ("tau_delivered", "nm"),
        ("tau_stance", "nm"),
        ("tau_swing", "nm"),
    ];
    for s in SIDES {
        for (c, unit) in columns {
            for j in JOINTS {
                let _ = write!(out, ",{c}_{j}_{s}_{unit}");
            }
        }
    }
    out.push('\n');
    for x in &run.samples {
        let _ = write!(
            out,
            "{:.4},{:.6},{:.6},{:.6e},{:.4e}",
            x.t, x.sitting, x.moving, x.pelvis_pitch, x.reynolds_max
        );
        for l in &x.legs {
            let _ = write!(
                out,
                ",{:.4},{:.4},{:.6},{:.6}",
                l.motion.heel, l.motion.metatarsal, l.stance, l.swing
            );
        }
        for l in &x.legs {
            let rows = [
                l.motion.angle,
                l.motion.rate,
                l.buoyancy,
                l.drag,
                l.torque,
                l.applied,
                l.delivered,
                l.stance_torques.total(),
                l.swing_torques.total(),
            ];
            for r in rows {
                for v in r {
                    let _ = write!(out, ",{v:.6e}");
                }
            }
        }
        out.push('\n');
    }
    out
}

/// The findings of every run as JSON values.
fn findings_json(runs: &[AquaticRun]) -> Vec<Value> {
    runs.iter()
        .map(|r| {
            let f = &r.findings;
            json!({
                "drag": r.law.as_str(),
                "ticks": f.ticks,
                "faults": f.faults,
                "largest_jump_per_tick_nm": {"hip": f.largest_jump[0], "knee": f.largest_jump[1], "ankle": f.largest_jump[2]},
                "largest_torque_nm": {"hip": f.largest_torque[0], "knee": f.largest_torque[1], "ankle": f.largest_torque[2]},
                "seated_torque_max_nm": f.seated_torque,
                "largest_buoyancy_nm": f.largest_buoyancy,
                "largest_drag_nm": f.largest_drag,
                "drag_power_positive_share": share(f.drag_power_positive, f.drag_evaluations),
                "active_drag_power_positive_share": share(f.active_power_positive, f.active_evaluations),
                "largest_drag_power_w": f.largest_drag_power,
                "stance_knee_mean_nm": f.stance_knee_mean,
                "stance_knee_extending_share": f.stance_knee_extending,
                "flexed_stance_knee_extending_share": f.flexed_stance_extending,
                "stance_knee_buoyancy_nm": f.stance_knee_buoyancy,
                "swing_knee_buoyancy_nm": f.swing_knee_buoyancy,
                "swing_stance_leak_nm": f.swing_leak,
                "flexing_command_smaller_share": f.flexing_smaller,
                "extending_command_larger_share": f.extending_larger,
                "largest_delivery_error_nm": f.largest_delivery_error,
                "reynolds_max": f.reynolds_max,
            })
        })
        .collect()
}

fn share(n: usize, of: usize) -> f64 {
    if of == 0 {
        0.0
    } else {
        n as f64 / of as f64
    }
}

/// `summary.json`.
pub fn json(scenario: &Scenario, a: &Aquatic, runs: &[AquaticRun]) -> String {
    let v = json!({
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "aquatic",
        "immersion": a.immersion,
        "actuated": a.actuator.is_some(),
        "runs": findings_json(runs),
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// `summary.md`: per drag law, each finding beside the paper's statement.
pub fn markdown(scenario: &Scenario, a: &Aquatic, runs: &[AquaticRun]) -> String {
    let leg = SIDES[shown_leg(a)];
    let mut md = format!(
        "# {}\n\nScenario `{}` ({}), β_b = {}, {}.\n\n",
        scenario.title,
        scenario.name,
        scenario.source,
        a.immersion,
        if a.actuator.is_some() {
            "actuators compensated (eq. 24)"
        } else {
            "torques computed, not applied"
        }
    );
    md.push_str("| finding | Kong et al. (2010) |");
    for r in runs {
        let _ = write!(md, " {} drag |", r.law.as_str());
    }
    md.push_str("\n|---|---|");
    for _ in runs {
        md.push_str("---|");
    }
    md.push('\n');
    let walking = matches!(a.motion, Motion::Walking { .. });
    let mut row = |what: String, paper: &str, cell: &dyn Fn(&AquaticRun) -> String| {
        let _ = write!(md, "| {what} | {paper} |");
        for r in runs {
            let _ = write!(md, " {} |", cell(r));
        }
        md.push('\n');
    };
    row(
        "largest torque change per tick, hip / knee / ankle (N·m)".into(),
        "continuous, no jumps",
        &|r| {
            let f = &r.findings;
            format!(
                "{:.3} / {:.3} / {:.3} (of {:.1} / {:.1} / {:.1})",
                f.largest_jump[0],
                f.largest_jump[1],
                f.largest_jump[2],
                f.largest_torque[0],
                f.largest_torque[1],
                f.largest_torque[2]
            )
        },
    );
    if !walking {
        row(
            "largest torque while seated, f_sat > 0.99 (N·m)".into(),
            "≈ 0 (T_sat = 0)",
            &|r| format!("{:.3}", r.findings.seated_torque),
        );
        row(
            "largest blended buoyancy / drag torque (N·m)".into(),
            "drag small against buoyancy (slow motion)",
            &|r| {
                format!(
                    "{:.1} / {:.2}",
                    r.findings.largest_buoyancy, r.findings.largest_drag
                )
            },
        );
    }
    row(
        format!("{leg} knee in stance, f_st > 0.9: mean torque (N·m), share extending"),
        "extension assist (negative)",
        &|r| {
            format!(
                "{:.1}, {:.0} %",
                r.findings.stance_knee_mean,
                100.0 * r.findings.stance_knee_extending
            )
        },
    );
    row(
        format!("{leg} knee in stance and flexed > 10°: share of buoyant torque extending"),
        "buoyancy extends the stance knee",
        &|r| {
            format!(
                "{:.0} % of {} ticks",
                100.0 * r.findings.flexed_stance_extending,
                r.findings.flexed_stance_ticks
            )
        },
    );
    if walking {
        row(
            format!("{leg} knee buoyancy, mean |τ| in stance / in swing (N·m)"),
            "larger in stance",
            &|r| {
                format!(
                    "{:.1} / {:.1}",
                    r.findings.stance_knee_buoyancy, r.findings.swing_knee_buoyancy
                )
            },
        );
    }
    if walking {
        row(
            format!("{leg} leg in swing: largest stance residue |f_st T_st| (N·m)"),
            "(weights never vanish)",
            &|r| format!("{:.2}", r.findings.swing_leak),
        );
    }
    row(
        "drag power q̇·τ_drag > 0: share of all sub-model evaluations; of the active sub-model's"
            .into(),
        "(E2: never, for a physical drag)",
        &|r| {
            let f = &r.findings;
            format!(
                "{:.1} %; {:.1} % (largest {:.2} W)",
                100.0 * share(f.drag_power_positive, f.drag_evaluations),
                100.0 * share(f.active_power_positive, f.active_evaluations),
                f.largest_drag_power
            )
        },
    );
    if a.actuator.is_some() && !walking {
        row(
            format!("{leg} knee flexing (sitting down): share with |a u| < |T|"),
            "|a u| < |T| (Fig. 10(e))",
            &|r| {
                format!(
                    "{:.0} % of {} ticks",
                    100.0 * r.findings.flexing_smaller,
                    r.findings.flexing_ticks
                )
            },
        );
        row(
            format!("{leg} knee extending (standing up): share with |a u| > |T|"),
            "|a u| > |T|",
            &|r| {
                format!(
                    "{:.0} % of {} ticks",
                    100.0 * r.findings.extending_larger,
                    r.findings.extending_ticks
                )
            },
        );
    }
    if a.actuator.is_some() {
        row(
            "largest |delivered − desired| torque (N·m)".into(),
            "eq. 24 exact; ours lags by the filtered acceleration",
            &|r| format!("{:.3}", r.findings.largest_delivery_error),
        );
    }
    row(
        "largest Reynolds number".into(),
        "2.5e5–7.5e5 walking; lower for STS (E21)",
        &|r| format!("{:.2e}", r.findings.reynolds_max),
    );
    row("faulted ticks".into(), "—", &|r| {
        format!("{} of {}", r.findings.faults, r.findings.ticks)
    });
    md.push_str("\nThe motion and contact forces are synthetic (ours, `exodyn_sim::aquatic::motion`), the body is the scenario's patient sized by Winter's table with Hanavan's solids, and the phase and actuator parameters are placeholders (the paper gives none, SEEDS E23): only the qualitative findings are comparable.\n");
    md
}

/// Draws the figures the scenario asks for (all when it names none) into `dir`; returns
/// the files written.
///
/// # Errors
/// The drawing backend's error, as text.
pub fn draw(
    scenario: &Scenario,
    a: &Aquatic,
    runs: &[AquaticRun],
    dir: &Path,
) -> Result<Vec<String>, String> {
    let wants = |kind: &str| scenario.figures.is_empty() || scenario.figures.contains_key(kind);
    let leg = shown_leg(a);
    let side = SIDES[leg];
    let mut written = Vec::new();
    for r in runs {
        let law = r.law.as_str();
        // The paper's figure first (the title must fit the figure's width).
        let title = |kind: &str, what: &str| match scenario.figures.get(kind) {
            Some(fig) => format!("{fig}: {what} ({law} drag)"),
            None => format!("{}: {what} ({law} drag)", scenario.name),
        };
        let series = |label: &str, pick: &dyn Fn(&super::Sample) -> f64| Curve {
            label: label.to_string(),
            stable: true,
            points: r.samples.iter().map(|s| (s.t, pick(s))).collect(),
        };
        let mut emit = |name: String, res: Result<(), String>| -> Result<(), String> {
            res?;
            written.push(name);
            Ok(())
        };
        if wants("stick") {
            let name = format!("stick_{law}.svg");
            emit(
                name.clone(),
                figures::segments(
                    &dir.join(&name),
                    &title("stick", "stick figures, sagittal plane"),
                    &r.sticks,
                ),
            )?;
        }
        if wants("joints") {
            let panels: Vec<(String, Vec<Curve>)> = (0..3)
                .map(|j| {
                    (
                        format!("{} angle (flexion / dorsiflexion +)", JOINTS[j]),
                        (0..2)
                            .map(|s| {
                                series(&format!("{} {}", SIDES[s], JOINTS[j]), &|x| {
                                    x.legs[s].motion.angle[j].to_degrees()
                                })
                            })
                            .collect(),
                    )
                })
                .collect();
            let name = format!("joints_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("joints", "relative joint angles"),
                    "time (s)",
                    "angle (deg)",
                    &panels,
                ),
            )?;
        }
        if wants("contacts") {
            let panels: Vec<(String, Vec<Curve>)> = (0..2)
                .map(|s| {
                    (
                        format!("{} foot", SIDES[s]),
                        vec![
                            series("heel", &|x| x.legs[s].motion.heel),
                            series("metatarsal", &|x| x.legs[s].motion.metatarsal),
                            series("sum", &|x| x.legs[s].motion.contact()),
                        ],
                    )
                })
                .collect();
            let name = format!("contacts_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("contacts", "ground-contact forces (synthetic)"),
                    "time (s)",
                    "force (N)",
                    &panels,
                ),
            )?;
        }
        if wants("likelihoods") {
            let panels = vec![
                (
                    "sitting and STS/gait (eqs. 13–14)".to_string(),
                    vec![
                        series("f_sat", &|x| x.sitting),
                        series("f_STS/Gait", &|x| x.moving),
                    ],
                ),
                (
                    format!("{side} leg (eqs. 15–16)"),
                    vec![
                        series(&format!("f_st {side}"), &|x| x.legs[leg].stance),
                        series(&format!("f_sw {side}"), &|x| x.legs[leg].swing),
                    ],
                ),
            ];
            let name = format!("likelihoods_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("likelihoods", "phase likelihoods"),
                    "time (s)",
                    "likelihood (–)",
                    &panels,
                ),
            )?;
        }
        if wants("torques") {
            type Pick<'a> = &'a dyn Fn(&super::LegSample) -> [f64; 3];
            let kinds: [(&str, Pick); 3] = [
                ("buoyant", &|l| l.buoyancy),
                ("drag", &|l| l.drag),
                ("total assistive", &|l| l.torque),
            ];
            let panels: Vec<(String, Vec<Curve>)> = kinds
                .iter()
                .map(|(what, pick)| {
                    (
                        format!("{what} torque, {side} leg"),
                        (0..3)
                            .map(|j| series(JOINTS[j], &|x| pick(&x.legs[leg])[j]))
                            .collect(),
                    )
                })
                .collect();
            let name = format!("torques_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("torques", "joint torques, knee extension negative"),
                    "time (s)",
                    "torque (N·m)",
                    &panels,
                ),
            )?;
        }
        if wants("knee") {
            let panels = vec![(
                format!("{side} knee"),
                vec![
                    series("buoyant", &|x| x.legs[leg].buoyancy[1]),
                    series("drag", &|x| x.legs[leg].drag[1]),
                    series("total assistive T", &|x| x.legs[leg].torque[1]),
                ],
            )];
            let name = format!("knee_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("knee", "knee torques"),
                    "time (s)",
                    "torque (N·m)",
                    &panels,
                ),
            )?;
        }
        if wants("control") && a.actuator.is_some() {
            let panels = vec![(
                format!("{side} knee"),
                vec![
                    series("desired T", &|x| x.legs[leg].torque[1]),
                    series("control input a·u", &|x| x.legs[leg].applied[1]),
                    series("delivered (actuator model)", &|x| x.legs[leg].delivered[1]),
                ],
            )];
            let name = format!("control_{law}.svg");
            emit(
                name.clone(),
                figures::panels(
                    &dir.join(&name),
                    &title("control", "knee control input"),
                    "time (s)",
                    "torque (N·m)",
                    &panels,
                ),
            )?;
        }
    }
    Ok(written)
}

/// The file stem of a run.
pub fn run_name(law: DragLaw) -> String {
    format!("drag_{}", law.as_str())
}
