//! A lab's own files, outside the project, run by the `exodyn` binary with nothing
//! rebuilt: every scenario kind on a patient the project does not ship, and a balance
//! scenario on a model it does not ship (an ankle–hip sway model written here, pushed
//! at a frame of its own).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel)
        .canonicalize()
        .expect("a shipped file")
        .display()
        .to_string()
}

/// A fresh folder under the target directory (no temp-dir crate needed).
fn folder(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("user-scenarios-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("folder");
    dir
}

/// A shipped scenario's text on `model` for `patient` (its `model:` line replaced, its
/// `patient:` line dropped) with the `key: value` lines of `replace` replaced.
fn scenario_from(shipped: &str, model: &str, patient: &str, replace: &[(&str, String)]) -> String {
    let text = std::fs::read_to_string(repo(shipped)).expect("scenario");
    let mut lines = Vec::new();
    for line in text.lines() {
        let trimmed = line.trim_start();
        let indent = &line[..line.len() - trimmed.len()];
        if trimmed.starts_with("patient:") && indent.is_empty() {
            continue;
        }
        if trimmed.starts_with("model:") && indent.is_empty() {
            lines.push(format!("model: {model}"));
            lines.push(format!("patient: {patient}"));
            continue;
        }
        match replace
            .iter()
            .find(|(k, _)| trimmed.starts_with(&format!("{k}:")))
        {
            Some((key, value)) => lines.push(format!("{indent}{key}: {value}")),
            None => lines.push(line.to_string()),
        }
    }
    lines.join("\n") + "\n"
}

/// A patient no file of the project describes: a tall, heavy adult.
const LAB_PATIENT: &str = "\
name: lab_patient_07
sex: male
height: 1.88
mass: 96.0
";

/// `summary.runs[0][key]`, a number.
fn first_run(summary: &serde_json::Value, key: &str) -> f64 {
    let v = &summary["runs"][0][key];
    v.as_f64().unwrap_or_else(|| panic!("{key}: {v}"))
}

fn simulate(dir: &Path, scenario: &str) -> serde_json::Value {
    let out = dir.join("out");
    let result = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .args(["simulate", scenario, "--out"])
        .arg(&out)
        .current_dir(dir)
        .output()
        .expect("exodyn runs");
    assert!(
        result.status.success(),
        "exit {:?}\n{}",
        result.status.code(),
        String::from_utf8_lossy(&result.stderr)
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    serde_json::from_str(&summary).expect("JSON")
}

#[test]
fn a_balance_scenario_for_a_patient_the_project_does_not_ship() {
    let dir = folder("balance-patient");
    std::fs::write(dir.join("lab_patient.yaml"), LAB_PATIENT).expect("write");
    let shipped = "descriptions/scenarios/cass_sc09_ideal_push.yaml";
    let text = scenario_from(
        shipped,
        &repo("descriptions/models/cass5.yaml"),
        "lab_patient.yaml",
        &[("name", "lab_sc09".into())],
    );
    std::fs::write(dir.join("push.yaml"), text).expect("write");
    let lab = simulate(&dir, "push.yaml");
    let thesis = simulate(&folder("balance-thesis"), &repo(shipped));
    assert_eq!(lab["scenario"], "lab_sc09");
    assert_eq!(lab["runs"][0]["stable"], true, "{lab}");
    // The plant is this patient's: 96 kg and 1.88 m against the thesis patient's 58 kg,
    // so the same 72 N push moves the centre of mass clearly less.
    let peak = |s: &serde_json::Value| first_run(s, "peak_com_m");
    assert!(
        peak(&lab) < 0.8 * peak(&thesis),
        "{} vs {}",
        peak(&lab),
        peak(&thesis)
    );
}

/// An ankle–hip sway model of a standing adult (sagittal), pushed at the shoulders.
const SWAY_MODEL: &str = "\
name: lab_sway
gravity: [0, 0, -9.81]
links:
  - name: legs
    joint: { name: ankle, type: revolute, origin: { xyz: [0, 0, 0] }, axis: [0, 1, 0] }
    inertial:
      mass: 22.0
      com: [0, 0, 0.45]
      inertia: { ixx: 1.6, iyy: 1.6, izz: 0.1 }
  - name: trunk
    parent: legs
    joint: { name: hip, type: revolute, origin: { xyz: [0, 0, 0.9] }, axis: [0, 1, 0] }
    inertial:
      mass: 40.0
      com: [0, 0, 0.35]
      inertia: { ixx: 2.2, iyy: 2.2, izz: 0.3 }
frames:
  - { name: shoulders, link: trunk, xyz: [0, 0, 0.55] }
control:
  lqr:
    joints: [ankle, hip]
    q: [1, 1, 0, 0]
    r: [2, 2]
";

const SWAY_SCENARIO: &str = "\
name: lab_sway_push
title: An ankle-hip sway model, pushed at the shoulders
kind: balance
model: sway.yaml
duration: 4
balance:
  push: { start: 0.5, duration: 0.1, force: 30, direction: anterior, at: shoulders }
  report: { return_time: true }
";

#[test]
fn a_balance_scenario_on_a_model_the_project_does_not_ship() {
    let dir = folder("balance-model");
    std::fs::write(dir.join("sway.yaml"), SWAY_MODEL).expect("write");
    std::fs::write(dir.join("scenario.yaml"), SWAY_SCENARIO).expect("write");
    let summary = simulate(&dir, "scenario.yaml");
    assert_eq!(summary["scenario"], "lab_sway_push");
    assert_eq!(summary["runs"][0]["stable"], true, "{summary}");
    let peak = first_run(&summary, "peak_com_m");
    assert!(peak > 1e-3 && peak < 0.1, "peak {peak} m");
    let csvs: Vec<_> = std::fs::read_dir(dir.join("out/runs"))
        .expect("runs folder")
        .collect();
    assert_eq!(csvs.len(), 1);
}

#[test]
fn an_aquatic_scenario_for_a_patient_the_project_does_not_ship() {
    let dir = folder("aquatic-patient");
    std::fs::write(dir.join("lab_patient.yaml"), LAB_PATIENT).expect("write");
    let shipped = "descriptions/scenarios/kong_sc03_walking.yaml";
    let text = scenario_from(
        shipped,
        &repo("descriptions/models/kong7.yaml"),
        "lab_patient.yaml",
        &[],
    );
    std::fs::write(dir.join("walk.yaml"), text).expect("write");
    let lab = simulate(&dir, "walk.yaml");
    let default = simulate(&folder("aquatic-default"), &repo(shipped));
    // 96 kg and 1.88 m against the default 75 kg and 1.75 m: more volume, more buoyancy.
    let buoyancy = |s: &serde_json::Value| first_run(s, "largest_buoyancy_nm");
    assert!(
        buoyancy(&lab) > 1.1 * buoyancy(&default),
        "{} vs {}",
        buoyancy(&lab),
        buoyancy(&default)
    );
    assert_eq!(lab["runs"][0]["faults"], 0);
}

#[test]
fn a_standing_scenario_and_its_filter_for_a_patient_the_project_does_not_ship() {
    let dir = folder("standing-patient");
    std::fs::write(dir.join("lab_patient.yaml"), LAB_PATIENT).expect("write");
    let system = std::fs::read_to_string(repo("descriptions/systems/pdrama.yaml"))
        .expect("system")
        .lines()
        .map(|l| {
            if l.starts_with("link_model:") {
                format!(
                    "link_model: {{ model: {}, patient: lab_patient.yaml }}",
                    repo("descriptions/models/kamnik3.yaml")
                )
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.join("lab_pdrama.yaml"), system + "\n").expect("write");
    let shipped = "descriptions/scenarios/kamnik_sc08_ekf.yaml";
    let text = scenario_from(
        shipped,
        &repo("descriptions/models/kamnik3.yaml"),
        "lab_patient.yaml",
        &[("filter", "lab_pdrama.yaml".into())],
    );
    std::fs::write(dir.join("rise.yaml"), text).expect("write");
    let lab = simulate(&dir, "rise.yaml");
    let shipped = simulate(&folder("standing-shipped"), &repo(shipped));
    assert_eq!(lab["runs"][0]["stood"], true, "{lab}");
    // A heavier patient loads the seat and the arms more.
    let support = |s: &serde_json::Value| first_run(s, "mean_support_vertical_N");
    assert!(
        support(&lab) > 1.1 * support(&shipped),
        "{} vs {}",
        support(&lab),
        support(&shipped)
    );
    let error = first_run(&lab, "estimate_rms_error_N");
    assert!(
        error.is_finite() && error < 50.0,
        "estimate error {error} N"
    );
}
