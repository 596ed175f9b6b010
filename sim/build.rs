//! Generates the plants the shipped scenarios simulate: for every (model, patient) pair
//! that a file of `descriptions/scenarios/` names, the model for that patient with every
//! inertial value kept as a runtime parameter (so that a run can scale masses, inertias
//! and centre-of-mass distances, SEEDS E57) and Jacobians of its push points; and
//! `plants.rs`, which declares the modules and the table the simulator dispatches on.

use std::collections::BTreeMap;
use std::path::Path;

use exodyn_codegen::description::{
    self, ParameterField, QuantityKind, ScenarioKind, SymbolicParameter,
};

fn main() {
    let scenarios = Path::new("../descriptions/scenarios");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed={}", scenarios.display());
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let mut files: Vec<_> = std::fs::read_dir(scenarios)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p: &std::path::PathBuf| p.extension().is_some_and(|x| x == "yaml"));
    files.sort();
    // (module name) → (model label, patient label, model, push points)
    let mut plants: BTreeMap<String, (String, String, description::Model, Vec<String>)> =
        BTreeMap::new();
    // (module name) → (model label, patient label, model): models with sub-models for
    // the aquatic scenarios, generated as they are (a sub-model keeps no parameters).
    let mut aquatic: BTreeMap<String, (String, String, description::Model)> = BTreeMap::new();
    // (plant module) → (model label, patient label, model); (filter module) → system;
    // the (plant, filter) pairs the standing scenarios run.
    let mut standing: BTreeMap<String, (String, String, description::Model)> = BTreeMap::new();
    let mut filters: BTreeMap<String, description::SystemModel> = BTreeMap::new();
    let mut pairs: std::collections::BTreeSet<(String, Option<String>)> = Default::default();
    for file in &files {
        println!("cargo:rerun-if-changed={}", file.display());
        let loaded = match description::load_scenario(file) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        if let Some(p) = &loaded.loaded.patient_file {
            println!("cargo:rerun-if-changed={}", p.display());
        }
        println!(
            "cargo:rerun-if-changed={}",
            loaded.scenario.model_path.display()
        );
        let model = loaded.loaded.model;
        let patient_label = model
            .patient
            .as_ref()
            .map_or(String::new(), |p| p.source.clone());
        let patient_name = model
            .patient
            .as_ref()
            .map_or("none".to_string(), |p| p.name.clone());
        let module = format!("{}_for_{}", model.name, patient_name);
        let push_points: Vec<String> = match &loaded.scenario.kind {
            ScenarioKind::Balance(b) => b.push.iter().filter_map(|p| p.at.clone()).collect(),
            ScenarioKind::Aquatic(_) => {
                aquatic
                    .entry(format!("{module}_aquatic"))
                    .or_insert_with(|| (model.source.clone(), patient_label, model));
                continue;
            }
            ScenarioKind::Standing(st) => {
                let filter = match &st.filter {
                    None => None,
                    Some(path) => {
                        println!("cargo:rerun-if-changed={}", path.display());
                        let system = match description::load_system(path) {
                            Ok(s) => s,
                            Err(e) => {
                                eprintln!("{e}");
                                std::process::exit(1);
                            }
                        };
                        let name = format!("{}_filter", system.name);
                        if let Some(other) = filters.get(&name) {
                            if other.source != system.source {
                                eprintln!(
                                    "{}: system name `{}` is also the name of {}: each filter needs its own name",
                                    system.source, system.name, other.source
                                );
                                std::process::exit(1);
                            }
                        }
                        filters.insert(name.clone(), system);
                        Some(name)
                    }
                };
                let plant = format!("{module}_standing");
                pairs.insert((plant.clone(), filter));
                standing
                    .entry(plant)
                    .or_insert_with(|| (model.source.clone(), patient_label, model));
                continue;
            }
        };
        let entry = plants
            .entry(module)
            .or_insert_with(|| (model.source.clone(), patient_label, model, Vec::new()));
        for p in push_points {
            if !entry.3.contains(&p) {
                entry.3.push(p);
            }
        }
    }
    let mut index = String::from(
        "// @generated by exodyn-sim's build script: one parametric plant per (model, patient) of the scenarios.\n",
    );
    let mut table = Vec::new();
    for (module, (model_label, patient_label, mut model, push_points)) in plants {
        parametric(&mut model, &push_points);
        model.name = module.clone();
        emit(&out_dir, &module, &model);
        index.push_str(&format!(
            "/// The parametric plant of `{model_label}` for `{patient_label}`.\n#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::too_many_arguments, clippy::unreadable_literal, missing_docs, reason = \"generated code\")]\npub mod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{module}.rs\"));\n}}\n"
        ));
        table.push((module, model_label, patient_label, model.dof()));
    }
    index.push_str("/// Every plant: (module, model label, patient label, degrees of freedom).\npub const PLANTS: &[(&str, &str, &str, usize)] = &[\n");
    for (m, ml, pl, n) in &table {
        index.push_str(&format!("    ({m:?}, {ml:?}, {pl:?}, {n}),\n"));
    }
    index.push_str("];\n\n/// Calls `$f::<Model<f64>, N>($args…)` for the plant module named `$module`.\n#[macro_export]\nmacro_rules! with_plant {\n    ($module:expr, $f:ident ( $($arg:expr),* )) => {\n        match $module {\n");
    for (m, _, _, n) in &table {
        index.push_str(&format!(
            "            {m:?} => Some($f::<$crate::plants::{m}::Model<f64>, {n}>($($arg),*)),\n"
        ));
    }
    index.push_str("            _ => None,\n        }\n    };\n}\n");
    aquatic_plants(&out_dir, &mut index, aquatic);
    standing_plants(&out_dir, &mut index, standing, filters, pairs);
    let index_path = Path::new(&out_dir).join("plants.rs");
    if let Err(e) = exodyn_codegen::generate::write_if_changed(&index_path, &index) {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

/// Generates `model` into `OUT_DIR/<module>.rs` (rewritten only if it changed); a
/// failure ends the build with the generator's message.
fn emit(out_dir: &str, module: &str, model: &description::Model) {
    let generated = match exodyn_codegen::generate(model, &Default::default()) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let path = Path::new(out_dir).join(format!("{module}.rs"));
    if let Err(e) = exodyn_codegen::generate::write_if_changed(&path, &generated.code) {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

/// The aquatic models: each generated with its sub-models, the table `AQUATIC` (module,
/// model label, patient label, source and patient digests) and `with_aquatic!`, which
/// builds the two legs of a module and calls `$f::<L, R, F, N>(left, right, full, …)`.
fn aquatic_plants(
    out_dir: &str,
    index: &mut String,
    models: BTreeMap<String, (String, String, description::Model)>,
) {
    let mut table = String::from("/// The aquatic models: (module, model label, patient label, source sha256, patient sha256).\npub const AQUATIC: &[(&str, &str, &str, &str, &str)] = &[\n");
    let mut arms = String::new();
    for (module, (model_label, patient_label, mut model)) in models {
        let sub = |name: &str| {
            model
                .hydro
                .as_ref()
                .and_then(|h| h.sub_models.iter().find(|s| s.name == name))
                .and_then(|s| {
                    model
                        .sub_model(s)
                        .ok()
                        .map(|m| (m.dof(), model.links[s.tip].name.clone()))
                })
        };
        let (Some((sw_l, _)), Some((st_l, tip_l)), Some((sw_r, _)), Some((st_r, tip_r))) = (
            sub("swing_left"),
            sub("stance_left"),
            sub("swing_right"),
            sub("stance_right"),
        ) else {
            eprintln!("{model_label}: an aquatic scenario's model needs the sub-models swing_left, stance_left, swing_right, stance_right");
            std::process::exit(1);
        };
        let n = model.dof();
        let source_sha = exodyn_codegen::text::sha256_hex(model.source_text.as_bytes());
        let patient_sha = model
            .patient
            .as_ref()
            .map_or(String::new(), |p| p.sha256.clone());
        model.name = module.clone();
        emit(out_dir, &module, &model);
        index.push_str(&format!(
            "/// `{model_label}` for `{patient_label}`, with its sub-models.\n#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::too_many_arguments, clippy::unreadable_literal, missing_docs, reason = \"generated code\")]\npub mod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{module}.rs\"));\n}}\n"
        ));
        table.push_str(&format!("    ({module:?}, {model_label:?}, {patient_label:?}, {source_sha:?}, {patient_sha:?}),\n"));
        arms.push_str(&format!(
            "            {module:?} => {{\n                use $crate::plants::{module} as m;\n                let left = exodyn_runtime::aquatic::Leg::<_, _, {sw_l}, {st_l}>::new(m::swing_left::Model::<f64>::new(), m::stance_left::Model::<f64>::new(), {tip_l:?});\n                let right = exodyn_runtime::aquatic::Leg::<_, _, {sw_r}, {st_r}>::new(m::swing_right::Model::<f64>::new(), m::stance_right::Model::<f64>::new(), {tip_r:?});\n                match (left, right) {{\n                    (Ok(l), Ok(r)) => Some($f::<_, _, m::Model<f64>, {n}>(&l, &r, m::Model::<f64>::new(), $($arg),*)),\n                    _ => None,\n                }}\n            }}\n"
        ));
    }
    table.push_str("];\n\n");
    index.push_str(&table);
    index.push_str("/// Builds the legs of the aquatic module `$module` and calls `$f::<L, R, F, N>(&left, &right, full, $args…)`.\n#[macro_export]\nmacro_rules! with_aquatic {\n    ($module:expr, $f:ident ( $($arg:expr),* )) => {\n        match $module {\n");
    index.push_str(&arms);
    index.push_str("            _ => None,\n        }\n    };\n}\n");
}

/// Every inertial value of every link with mass a runtime parameter (the values the
/// loader produced, in link frames), Jacobians of the push points, and the quantities a
/// simulation needs.
/// The standing-up plants (each model as it is) and filters, the table `STANDING`
/// (module, model label, patient label, source and patient digests, filter module or
/// ""), `FILTERS` (module, digest), and `with_standing!`, which calls `$f::<P, S>(plant,
/// filter, …)` for a pair (a scenario without a filter gets `S = NoFilter`).
fn standing_plants(
    out_dir: &str,
    index: &mut String,
    plants: BTreeMap<String, (String, String, description::Model)>,
    filters: BTreeMap<String, description::SystemModel>,
    pairs: std::collections::BTreeSet<(String, Option<String>)>,
) {
    let allow = "#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::too_many_arguments, clippy::unreadable_literal, missing_docs, reason = \"generated code\")]";
    for (module, (model_label, patient_label, mut model)) in plants.clone() {
        model.name = module.clone();
        emit(out_dir, &module, &model);
        index.push_str(&format!(
            "/// `{model_label}` for `{patient_label}`, the standing-up plant.\n{allow}\npub mod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{module}.rs\"));\n}}\n"
        ));
    }
    for (module, system) in &filters {
        let generated = match exodyn_codegen::generate::generate_system(system, &Default::default())
        {
            Ok(g) => g,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        let path = Path::new(out_dir).join(format!("{module}.rs"));
        if let Err(e) = exodyn_codegen::generate::write_if_changed(&path, &generated.code) {
            eprintln!("{e}");
            std::process::exit(1);
        }
        index.push_str(&format!(
            "/// The filter `{}` ({}).\n{allow}\npub mod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{module}.rs\"));\n}}\nimpl crate::FilterSystem for {module}::System<f64> {{\n    fn period(&self) -> f64 {{\n        {module}::PERIOD\n    }}\n    fn set(&mut self, name: &str, value: f64) -> bool {{\n        match {module}::PARAMETER_NAMES.iter().position(|n| *n == name) {{\n            Some(i) => {{\n                self.p[i] = value;\n                true\n            }}\n            None => false,\n        }}\n    }}\n}}\n",
            system.name, system.source
        ));
    }
    index.push_str("/// The standing-up filters: (module, sha256 of the system file's text).\npub const FILTERS: &[(&str, &str)] = &[\n");
    for (module, system) in &filters {
        let sha = exodyn_codegen::text::sha256_hex(system.source_text.as_bytes());
        index.push_str(&format!("    ({module:?}, {sha:?}),\n"));
    }
    index.push_str("];\n\n");
    index.push_str("/// The standing-up plants: (module, model label, patient label, source sha256, patient sha256).\npub const STANDING: &[(&str, &str, &str, &str, &str)] = &[\n");
    for (module, (model_label, patient_label, model)) in &plants {
        let source_sha = exodyn_codegen::text::sha256_hex(model.source_text.as_bytes());
        let patient_sha = model
            .patient
            .as_ref()
            .map_or(String::new(), |p| p.sha256.clone());
        index.push_str(&format!("    ({module:?}, {model_label:?}, {patient_label:?}, {source_sha:?}, {patient_sha:?}),\n"));
    }
    index.push_str("];\n\n/// Calls `$f::<P, S>(P::new(), S::new(), $args…)` for the plant module `$plant` and the filter module `$filter` (`\"\"`: none, `S = ()`).\n#[macro_export]\nmacro_rules! with_standing {\n    ($plant:expr, $filter:expr, $f:ident ( $($arg:expr),* )) => {\n        match ($plant, $filter) {\n");
    for (plant, filter) in &pairs {
        let (name, ty, value) = match filter {
            Some(f) => (
                f.as_str(),
                format!("$crate::plants::{f}::System<f64>"),
                format!("$crate::plants::{f}::System::<f64>::new()"),
            ),
            None => (
                "",
                "$crate::standing::NoFilter".to_string(),
                "$crate::standing::NoFilter".to_string(),
            ),
        };
        index.push_str(&format!(
            "            ({plant:?}, {name:?}) => Some($f::<$crate::plants::{plant}::Model<f64>, {ty}>($crate::plants::{plant}::Model::<f64>::new(), {value}, $($arg),*)),\n"
        ));
    }
    index.push_str("            _ => None,\n        }\n    };\n}\n");
}

fn parametric(model: &mut description::Model, push_points: &[String]) {
    let mut symbolic = Vec::new();
    for (i, link) in model.links.iter().enumerate() {
        if link.inertial.mass <= 0.0 {
            continue;
        }
        symbolic.push(SymbolicParameter {
            link: i,
            field: ParameterField::Mass,
        });
        for k in 0..3 {
            symbolic.push(SymbolicParameter {
                link: i,
                field: ParameterField::Com(k),
            });
        }
        for (a, b) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
            symbolic.push(SymbolicParameter {
                link: i,
                field: ParameterField::Inertia(a, b),
            });
        }
    }
    model.symbolic = symbolic;
    for p in push_points {
        if !model.jacobian_frames.contains(p) {
            model.jacobian_frames.push(p.clone());
        }
    }
    model.quantities = vec![
        QuantityKind::Kinematics,
        QuantityKind::CentreOfMass,
        QuantityKind::CentreOfMassJacobian,
        QuantityKind::Jacobians,
        QuantityKind::MassMatrix,
        QuantityKind::Coriolis,
        QuantityKind::Gravity,
        QuantityKind::InverseDynamics,
        QuantityKind::ForwardDynamics,
        QuantityKind::Linearisation,
    ];
}
