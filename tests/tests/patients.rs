//! Per-patient regeneration: the anthropometry report of every shipped patient
//! (reviewed snapshots), and that changing the patient changes the generated code's
//! numbers and nothing else.

use std::path::Path;

use exodyn_cli::commands::anthropometry as report;
use exodyn_codegen::description::{self, Loaded};
use exodyn_codegen::generate::{generate, Options};

/// Shipped patients, workspace-relative.
const PATIENTS: [&str; 4] = [
    "descriptions/patients/cass_thesis.yaml",
    "descriptions/patients/kamnik_mt.yaml",
    "descriptions/patients/adult_male.yaml",
    "descriptions/patients/example_measured.yaml",
];

/// Models that take their segments from a patient.
const MODELS: [&str; 2] = [
    "descriptions/models/cass5.yaml",
    "descriptions/models/cass12.yaml",
];

/// Loads a model for a patient, with paths relative to the workspace root as labels.
fn load(model: &str, patient: &str) -> Loaded {
    let root = Path::new("..");
    let loaded = description::load(&root.join(model), Some(&root.join(patient)))
        .unwrap_or_else(|e| panic!("{model} for {patient}:\n{e}"));
    assert!(
        loaded.warnings.is_empty(),
        "{model} for {patient}: {:?}",
        loaded.warnings
    );
    loaded
}

/// The patient's name from its path.
fn stem(path: &str) -> &str {
    Path::new(path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap()
}

/// The anthropometry table of the 12-link model (which carries every leg segment, the
/// foot and the HAT) for each shipped patient.
#[test]
fn anthropometry_report_of_each_shipped_patient() {
    for patient in PATIENTS {
        let loaded = load(MODELS[1], patient);
        let table = report::table(&loaded).expect("cass12 takes a patient");
        insta::assert_snapshot!(format!("anthropometry_cass12_{}", stem(patient)), table);
    }
}

/// What must not change with the patient: per generated function, its operation counts
/// and its tokens with every literal masked, without `+`/`-` and sorted (a coefficient
/// whose sign flips between patients, `Ixx − Iyy` say, turns `a + c·x` into `a − c·x`,
/// and the emitter writes a positive term first; neither is a change of structure).
fn structure(generated: &exodyn_codegen::Generated) -> Vec<String> {
    let mut out: Vec<String> = generated
        .op_counts()
        .into_iter()
        .map(|(name, counts)| format!("{name}: {counts:?}"))
        .collect();
    for body in generated.code.split("\npub fn ").skip(1) {
        let mut masked = String::with_capacity(body.len());
        let mut rest = body;
        while let Some(at) = rest.find("T::lit(") {
            let (head, tail) = rest.split_at(at + "T::lit(".len());
            masked.push_str(head);
            masked.push('#');
            rest = tail.find(')').map_or("", |end| &tail[end..]);
        }
        masked.push_str(rest);
        let mut tokens: Vec<&str> = masked
            .split(|c: char| c.is_whitespace() || "()[],;+-".contains(c))
            .filter(|t| !t.is_empty())
            .collect();
        tokens.sort_unstable();
        let name = body.split('<').next().unwrap_or("").to_string();
        out.push(format!("{name}: {}", tokens.join(" ")));
    }
    out
}

/// A random adult, sometimes with a few measurements (fixed seed).
fn random_patient(i: u64) -> String {
    let mut state = 0x9e37_79b9_7f4a_7c15u64 ^ i.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    let mut uniform = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    };
    let height = uniform(1.45, 1.95);
    let mass = uniform(22.0, 34.0) * height * height;
    let sex = if uniform(0.0, 1.0) < 0.5 {
        "male"
    } else {
        "female"
    };
    let mut text = format!("name: random{i}\nsex: {sex}\nheight: {height}\nmass: {mass}\n");
    if uniform(0.0, 1.0) < 0.5 {
        let shank = 0.25 * height * uniform(0.92, 1.08);
        let knee = uniform(0.33, 0.42);
        text.push_str(&format!(
            "segments:\n  shank: {{ length: {shank}, proximal_circumference: {knee} }}\n  trunk: {{ width: {} }}\n",
            uniform(0.28, 0.38)
        ));
    }
    if uniform(0.0, 1.0) < 0.5 {
        text.push_str(&format!("body:\n  hip_width: {}\n", uniform(0.15, 0.22)));
    }
    text
}

#[test]
fn changing_the_patient_changes_the_numbers_and_nothing_else() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("random_patients");
    std::fs::create_dir_all(&dir).unwrap();
    let mut patients: Vec<String> = PATIENTS.iter().map(|p| p.to_string()).collect();
    for i in 0..12 {
        let path = dir.join(format!("random{i}.yaml"));
        std::fs::write(&path, random_patient(i)).unwrap();
        patients.push(path.display().to_string());
    }
    for model in MODELS {
        let mut reference: Option<(Vec<String>, String)> = None;
        for patient in &patients {
            let path = if patient.starts_with("descriptions/") {
                Path::new("..").join(patient)
            } else {
                Path::new(patient).to_path_buf()
            };
            let loaded = description::load(&Path::new("..").join(model), Some(&path))
                .unwrap_or_else(|e| panic!("{model} for {patient}:\n{e}"));
            let generated = generate(&loaded.model, &Options::default())
                .unwrap_or_else(|e| panic!("{model} for {patient}: {e}"));
            // The header names this patient.
            assert!(generated
                .code
                .lines()
                .nth(1)
                .unwrap()
                .contains(&description::project_label(&path)));
            let shape = structure(&generated);
            match &reference {
                None => {
                    assert!(
                        generated.code.matches("T::lit(").count() > 50,
                        "{model}: few constants"
                    );
                    reference = Some((shape, generated.code));
                }
                Some((first, code)) => {
                    assert_ne!(
                        &generated.code, code,
                        "{model}: {patient} changes no number"
                    );
                    if let Some((a, b)) = shape.iter().zip(first).find(|(a, b)| a != b) {
                        panic!(
                            "{model}: {patient} changes more than numbers:\n{}\nagainst\n{}",
                            &a[..a.len().min(300)],
                            &b[..b.len().min(300)]
                        );
                    }
                    assert_eq!(shape.len(), first.len());
                }
            }
        }
    }
}

/// The lengths the model takes from the patient land in the joint origins.
#[test]
fn joint_origins_follow_the_patient() {
    for patient in PATIENTS {
        let cass5 = load(MODELS[0], patient);
        let cass12 = load(MODELS[1], patient);
        let body = &cass5.anthropometry.as_ref().unwrap().body;
        let quantity = |name: &str| body.quantity(name).unwrap();
        let origin = |loaded: &Loaded, link: &str| {
            let m = &loaded.model;
            m.links[m.link_index(link).unwrap()]
                .joint
                .origin
                .translation
        };
        assert_eq!(
            origin(&cass5, "thigh"),
            [0.0, 0.0, quantity("shank.length")]
        );
        assert_eq!(
            origin(&cass5, "hip_link"),
            [0.0, 0.0, quantity("thigh.length")]
        );
        assert_eq!(
            origin(&cass12, "r_hip_link1"),
            [0.0, -quantity("hip_width"), 0.0]
        );
        assert_eq!(
            origin(&cass12, "r_shank"),
            [0.0, 0.0, -quantity("thigh.length")]
        );
    }
}
