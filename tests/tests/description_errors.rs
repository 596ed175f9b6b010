//! The rendered diagnostics of every bad model file in `tests/fixtures/invalid/`, one
//! reviewed snapshot per file (an error text is part of the interface, STYLE.md §4).
//! Review changes with `cargo insta review`.

use std::path::{Path, PathBuf};

use exodyn_codegen::anthropometry::{Body, TableChoice};
use exodyn_codegen::description::{
    parse, parse_for_patient, parse_patient, parse_scenario, Diagnostics, Severity,
};

/// The fixtures of `tests/fixtures/<folder>/`, sorted by file name.
fn fixtures_in(folder: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_invalid_fixture_is_rejected_with_a_reviewed_message() {
    // Workspace-relative labels, as build scripts print them; snapshots named by stem.
    snapshot_fixtures("invalid", "tests/fixtures/invalid", "", |label, text| {
        parse(label, text).map(|_| ())
    });
}

/// Each fixture of `folder`, labelled `<label_dir>/<stem>.yaml` and checked by `check`,
/// must fail with positioned errors, render the same text twice, and match its reviewed
/// snapshot `<prefix><stem>`.
fn snapshot_fixtures(
    folder: &str,
    label_dir: &str,
    prefix: &str,
    check: impl Fn(&str, &str) -> Result<(), Diagnostics>,
) {
    let files = fixtures_in(folder);
    assert!(
        files.len() >= 10,
        "only {} fixtures in {folder}",
        files.len()
    );
    for path in files {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .expect("UTF-8 file name")
            .to_string();
        let text = std::fs::read_to_string(&path).expect("readable fixture");
        let label = format!("{label_dir}/{stem}.yaml");
        let diagnostics = match check(&label, &text) {
            Ok(()) => panic!("{label} is accepted, but is meant to be invalid"),
            Err(d) => d,
        };
        assert!(
            diagnostics.0.iter().any(|d| d.severity == Severity::Error),
            "{label}: no error"
        );
        for d in &diagnostics.0 {
            assert!(d.line >= 1 && d.column >= 1, "{label}: {d}");
        }
        let rendered = diagnostics.to_string();
        let again = check(&label, &text).err().map(|d| d.to_string());
        assert_eq!(
            again.as_deref(),
            Some(rendered.as_str()),
            "{label}: not deterministic"
        );
        let mut settings = insta::Settings::clone_current();
        settings.set_input_file(&path);
        settings.set_description(text.lines().next().unwrap_or(""));
        settings.set_omit_expression(true);
        settings.bind(|| insta::assert_snapshot!(format!("{prefix}{stem}"), rendered));
    }
}

/// Bad patient files: the file's own checks, then the anthropometry step's (lengths
/// against the height, volumes), both positioned in the patient file.
#[test]
fn every_invalid_patient_is_rejected_with_a_reviewed_message() {
    snapshot_fixtures(
        "invalid_patients",
        "fixtures/invalid_patients",
        "invalid_patients__",
        |label, text| {
            let (patient, mut diagnostics) = parse_patient(label, text)?;
            let (_, issues) = Body::new(&patient.patient, TableChoice::DeLeva);
            diagnostics.extend(patient.diagnose(&issues));
            if diagnostics.iter().any(|d| d.severity == Severity::Error) {
                Err(Diagnostics(diagnostics))
            } else {
                Ok(())
            }
        },
    );
}

/// Bad uses of a patient in model files (segments, lengths, the patient file itself),
/// read from the fixture's own folder so that `patient:` resolves as it would on disk.
#[test]
fn every_invalid_anthropometry_use_is_rejected_with_a_reviewed_message() {
    let base = Path::new("fixtures/invalid_anthropometry");
    snapshot_fixtures(
        "invalid_anthropometry",
        "fixtures/invalid_anthropometry",
        "invalid_anthropometry__",
        |label, text| parse_for_patient(label, text, base, None).map(|_| ()),
    );
}

/// Bad scenario files (`exodyn simulate`), read from the fixture's own folder so that
/// `model:` resolves as it would on disk: the same positioned diagnostics as models.
#[test]
fn every_invalid_scenario_is_rejected_with_a_reviewed_message() {
    let base = Path::new("fixtures/invalid_scenarios");
    snapshot_fixtures(
        "invalid_scenarios",
        "fixtures/invalid_scenarios",
        "invalid_scenarios__",
        |label, text| parse_scenario(label, text, base).map(|_| ()),
    );
}

/// Every invalid state-space description: positioned diagnostics, a reviewed snapshot
/// each (a bad name inside a formula at its column).
#[test]
fn every_invalid_system_is_rejected_with_a_reviewed_message() {
    snapshot_fixtures(
        "invalid_systems",
        "fixtures/invalid_systems",
        "invalid_systems__",
        |label, text| {
            exodyn_codegen::description::parse_system_in(
                label,
                text,
                Path::new("fixtures/invalid_systems"),
            )
            .map(|_| ())
        },
    );
}
