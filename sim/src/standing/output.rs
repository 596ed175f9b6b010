//! A standing scenario's outputs: one CSV per run, `summary.json`, `summary.md` (each
//! finding beside the paper's statement) and the figures of Kamnik & Bajd's Figs. 5–8.

use std::fmt::Write as _;
use std::path::Path;

use exodyn_codegen::description::{Scenario, Standing, Support};
use serde_json::json;

use super::{Sample, StandingRun};
use crate::figures::{self, Curve};

/// One run's samples as CSV (SI units; forces on the HAT, model axes forward/up; the
/// shoulder moment is Kamnik's `m_x,sh`).
pub fn csv(run: &StandingRun) -> String {
    let mut s = String::from("t_s,ankle_rad,knee_rad,hip_rad,ankle_ref_rad,knee_ref_rad,hip_ref_rad,f_sh_forward_N,f_sh_up_N,m_x_sh_Nm,f_robot_forward_N,f_robot_up_N,f_estimate_forward_N,f_estimate_up_N,error_forward_m,error_up_m,error_trunk_rad,passive_ankle_Nm,passive_knee_Nm,passive_hip_Nm,nees,nis\n");
    for x in &run.samples {
        let v = [
            x.t,
            x.q[0],
            x.q[1],
            x.q[2],
            x.q_ref[0],
            x.q_ref[1],
            x.q_ref[2],
            x.shoulder_force[0],
            x.shoulder_force[1],
            x.shoulder_moment,
            x.robot_force[0],
            x.robot_force[1],
            x.estimate[0],
            x.estimate[1],
            x.error[0],
            x.error[1],
            x.error[2],
            x.passive[0],
            x.passive[1],
            x.passive[2],
            x.nees,
            x.nis,
        ];
        let row: Vec<String> = v
            .iter()
            .map(|y| {
                if y.is_finite() {
                    format!("{y:.6e}")
                } else {
                    String::new()
                }
            })
            .collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

fn findings_json(runs: &[StandingRun]) -> serde_json::Value {
    let num = |x: f64| {
        if x.is_finite() {
            json!(x)
        } else {
            serde_json::Value::Null
        }
    };
    runs.iter()
        .map(|r| {
            let f = &r.findings;
            json!({
                "run": r.label,
                "support": r.support.as_str(),
                "scaling": r.scaling,
                "stood": f.stood,
                "final_height_error_m": num(f.final_height_error),
                "final_knee_flexion_rad": num(f.final_knee_flexion),
                "max_position_error_m": num(f.max_position_error),
                "rms_position_error_m": num(f.rms_position_error),
                "max_trunk_angle_error_rad": num(f.max_angle_error),
                "seated_support_force_N": num(f.seated_robot_force),
                "initial_interaction_peak_N": num(f.initial_peak),
                "initial_arm_peak_N": num(f.initial_arm_peak),
                "peak_arm_force_N": num(f.peak_arm_force),
                "arm_share": num(f.arm_share),
                "mean_support_vertical_N": num(f.mean_robot_vertical),
                "mean_arm_vertical_N": num(f.mean_arm_vertical),
                "mean_support_horizontal_magnitude_N": num(f.mean_robot_horizontal),
                "estimate_rms_error_N": num(f.estimate_rms_error),
                "mean_nees": num(f.mean_nees),
                "mean_nis": num(f.mean_nis),
                "refused_measurements": f.refused,
            })
        })
        .collect()
}

/// `summary.json`.
pub fn json(scenario: &Scenario, st: &Standing, runs: &[StandingRun]) -> String {
    let v = json!({
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "standing",
        "rise_s": st.rise,
        "runs": findings_json(runs),
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// `summary.md`: per run, each finding beside the paper's statement.
pub fn markdown(scenario: &Scenario, st: &Standing, runs: &[StandingRun]) -> String {
    let mut md = format!(
        "# {}\n\nScenario `{}` ({}): seated until {} s, the reference rising until {} s, {} s simulated.\n\n",
        scenario.title, scenario.name, scenario.source, st.rise[0], st.rise[1], scenario.duration
    );
    md.push_str("| finding | Kamnik & Bajd (2007) |");
    for r in runs {
        let _ = write!(md, " {} |", r.label);
    }
    md.push_str("\n|---|---|");
    for _ in runs {
        md.push_str("---|");
    }
    md.push('\n');
    let mut row = |what: &str, paper: &str, cell: &dyn Fn(&StandingRun) -> String| {
        let _ = write!(md, "| {what} | {paper} |");
        for r in runs {
            let _ = write!(md, " {} |", cell(r));
        }
        md.push('\n');
    };
    let f1 = |x: f64| {
        if x.is_finite() {
            format!("{x:.1}")
        } else {
            "–".into()
        }
    };
    row(
        "reached standing (shoulders risen to within 10 % of the reference's rise, trunk within 5°)",
        "yes, in the same time sequence as measured (Fig. 5)",
        &|r| {
            if r.findings.stood {
                "yes".into()
            } else {
                "**no**".into()
            }
        },
    );
    row(
        "at the end: shoulders below the reference (cm), knee flexion (deg)",
        "–",
        &|r| {
            format!(
                "{:.2}, {:.1} (reference {:.1})",
                100.0 * r.findings.final_height_error,
                r.findings.final_knee_flexion.to_degrees(),
                -st.standing[1].to_degrees()
            )
        },
    );
    row(
        "largest / RMS shoulder tracking error (cm)",
        "close tracking (the PD gains were tuned for it)",
        &|r| {
            format!(
                "{:.2} / {:.2}",
                100.0 * r.findings.max_position_error,
                100.0 * r.findings.rms_position_error
            )
        },
    );
    row(
        "largest trunk-angle error (deg)",
        "small difference in trunk orientation",
        &|r| format!("{:.2}", r.findings.max_angle_error.to_degrees()),
    );
    row("support force seated, before the rise (N)", "–", &|r| {
        f1(r.findings.seated_robot_force)
    });
    row(
        "initial interaction peak, first 40 % of the rise (N)",
        "large with position control, absent with PDRAMA (Fig. 7)",
        &|r| f1(r.findings.initial_peak),
    );
    row(
        "initial vertical arm-force peak (N)",
        "higher with PDRAMA at the initiation (patient-driven, Fig. 6)",
        &|r| f1(r.findings.initial_arm_peak),
    );
    row(
        "largest vertical shoulder force (N)",
        "almost identical pattern to the measured (Fig. 5)",
        &|r| f1(r.findings.peak_arm_force),
    );
    row(
        "arms' share of the vertical support over the rise",
        "moves with the scaling factor (Fig. 8)",
        &|r| {
            if r.findings.arm_share.is_finite() {
                format!("{:.1} %", 100.0 * r.findings.arm_share)
            } else {
                "–".into()
            }
        },
    );
    row(
        "mean vertical / |horizontal| support, vertical arm force over the rise (N)",
        "the robot supports mainly vertically",
        &|r| {
            format!(
                "{} / {}, {}",
                f1(r.findings.mean_robot_vertical),
                f1(r.findings.mean_robot_horizontal),
                f1(r.findings.mean_arm_vertical)
            )
        },
    );
    if st.filter.is_some() {
        row(
            "RMS error of the force estimate (N)",
            "converges (SC8)",
            &|r| f1(r.findings.estimate_rms_error),
        );
        row(
            "mean NEES (7 states) / NIS (9 measurements)",
            "7 / 9 if consistent (SC8)",
            &|r| format!("{} / {}", f1(r.findings.mean_nees), f1(r.findings.mean_nis)),
        );
        row("measurements refused", "–", &|r| {
            r.findings.refused.to_string()
        });
    }
    md.push_str("\nForces act on the HAT (forward, up; N). Interaction force: the magnitude of the support at the hip. The measured trial of the paper is not available; its statements are qualitative (SEEDS SC5–SC8, E37).\n");
    md
}

/// One run's curve of `pick` against time, labelled `label` (non-finite samples, such
/// as a missing estimate, left out).
fn curve(run: &StandingRun, label: &str, pick: &dyn Fn(&Sample) -> f64) -> Curve {
    Curve {
        label: label.to_string(),
        stable: run.findings.stood,
        points: run
            .samples
            .iter()
            .map(|s| (s.t, pick(s)))
            .filter(|p| p.1.is_finite())
            .collect(),
    }
}

/// Draws the figures the scenario asks for (all when it names none) into `dir`; returns
/// the files written.
///
/// # Errors
/// The drawing backend's error, as text.
pub fn draw(
    scenario: &Scenario,
    st: &Standing,
    body: &super::Body,
    runs: &[StandingRun],
    dir: &Path,
) -> Result<Vec<String>, String> {
    let wants = |kind: &str| scenario.figures.is_empty() || scenario.figures.contains_key(kind);
    let title = |kind: &str, what: &str| match scenario.figures.get(kind) {
        Some(fig) => format!("{fig}: {what}"),
        None => format!("{}: {what}", scenario.name),
    };
    let curves = |pick: &dyn Fn(&Sample) -> f64, only: &dyn Fn(&StandingRun) -> bool| {
        runs.iter()
            .filter(|r| only(r))
            .map(|r| curve(r, &r.label, pick))
            .collect::<Vec<Curve>>()
    };
    let all = |_: &StandingRun| true;
    let mut written = Vec::new();
    let mut figure = |kind: &str,
                      what: &str,
                      unit: &str,
                      panels: Vec<(String, Vec<Curve>)>|
     -> Result<(), String> {
        let name = format!("{kind}.svg");
        figures::panels(
            &dir.join(&name),
            &title(kind, what),
            "time (s)",
            unit,
            &panels,
        )?;
        written.push(name);
        Ok(())
    };
    let panel = |t: &str, c: Vec<Curve>| (t.to_string(), c);
    if wants("shoulder") {
        figure(
            "shoulder",
            "arm loads on the trunk",
            "N·m / N",
            vec![
                panel(
                    "shoulder sagittal moment m_x,sh (N·m)",
                    curves(&|s| s.shoulder_moment, &all),
                ),
                panel(
                    "horizontal shoulder force F_y,sh, forward + (N)",
                    curves(&|s| s.shoulder_force[0], &all),
                ),
                panel(
                    "vertical shoulder force F_z,sh, up + (N)",
                    curves(&|s| s.shoulder_force[1], &all),
                ),
            ],
        )?;
    }
    if wants("interaction") {
        figure(
            "interaction",
            "robot–subject interaction force",
            "N",
            vec![
                panel(
                    "support force magnitude at the hip (N)",
                    curves(&|s| s.robot_force[0].hypot(s.robot_force[1]), &all),
                ),
                panel(
                    "vertical support force, up + (N)",
                    curves(&|s| s.robot_force[1], &all),
                ),
                panel(
                    "horizontal support force, forward + (N)",
                    curves(&|s| s.robot_force[0], &all),
                ),
            ],
        )?;
    }
    let pdrama = |r: &StandingRun| r.support == Support::Pdrama;
    if wants("scaling") && runs.iter().filter(|r| pdrama(r)).count() > 1 {
        figure(
            "scaling",
            "one curve per arm-force scaling factor",
            "N",
            vec![
                panel(
                    "vertical shoulder force F_z,sh (voluntary activity, N)",
                    curves(&|s| s.shoulder_force[1], &pdrama),
                ),
                panel(
                    "vertical robot support F_z,robo (N)",
                    curves(&|s| s.robot_force[1], &pdrama),
                ),
            ],
        )?;
    }
    if wants("filter") && st.filter.is_some() {
        let mut panels = Vec::new();
        for r in runs {
            let series = |label: &str, pick: &dyn Fn(&Sample) -> f64| curve(r, label, pick);
            for (k, what) in [(1, "vertical f_z,robo"), (0, "horizontal f_y,robo")] {
                panels.push((
                    format!("{}: {what} (N)", r.label),
                    vec![
                        series("applied", &|s| s.robot_force[k]),
                        series("EKF estimate", &|s| s.estimate[k]),
                    ],
                ));
            }
        }
        figure(
            "filter",
            "EKF estimate against the support force applied",
            "N",
            panels,
        )?;
    }
    if wants("stick") {
        // Snapshots from seated to standing, with the shoulder (and support) force
        // arrows at 1 m per kN.
        let times: Vec<f64> = (0..6)
            .map(|i| st.rise[0] + (st.rise[1] - st.rise[0]) * f64::from(i) / 5.0)
            .collect();
        for r in runs {
            let picked: Vec<&Sample> = times
                .iter()
                .filter_map(|&t| {
                    r.samples
                        .iter()
                        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                })
                .collect();
            let frames: Vec<figures::Snapshot> =
                picked.iter().map(|s| (s.t, body.sticks(&s.q))).collect();
            let scale = 1e-3;
            let arrows: Vec<Vec<figures::Arrow>> = picked
                .iter()
                .map(|s| {
                    let z = [0.0; 3];
                    let sh = body.shoulders(&s.q, &z, &z).p;
                    let hip = body.hip(&s.q, &z, &z).p;
                    let tip = |p: (f64, f64), f: [f64; 2]| (p.0 + scale * f[0], p.1 + scale * f[1]);
                    vec![
                        (0, sh, tip(sh, s.shoulder_force)),
                        (1, hip, tip(hip, s.robot_force)),
                    ]
                })
                .collect();
            let name = format!("stick_{}.svg", r.label);
            figures::segments_with_arrows(
                &dir.join(&name),
                &title(
                    "stick",
                    &format!("{}, forces on the trunk at 1 m per kN", r.label),
                ),
                &frames,
                &arrows,
                &[
                    (
                        "shoulder force (arms)",
                        plotters::style::RGBColor(200, 30, 30),
                    ),
                    (
                        "support force at the hip",
                        plotters::style::RGBColor(30, 150, 60),
                    ),
                ],
            )?;
            written.push(name);
        }
    }
    Ok(written)
}
