//! Simulation of exodyn-generated plants under the runtime's controllers: the scenario
//! runner behind `exodyn simulate`.
//!
//! A scenario (`descriptions/scenarios/*.yaml`, read by
//! [`exodyn_codegen::description::load_scenario`]) names a model, a patient, a
//! controller, disturbances and sweeps. The plant is the scenario's model for its
//! patient, derived when the scenario is loaded and compiled to native code in this
//! process ([`plant`], `exodyn-jit`: the generator's own functions, so it computes what
//! the generated Rust computes), integrated by RK4; the controller is the runtime's,
//! sampled and held at the control rate. Runs are independent and run in parallel (rayon). Outputs: one CSV per
//! run, `summary.json`, `summary.md` and SVG figures, written all or nothing.
//!
//! **Invariant:** the plant is never the interpreter: it is native code of the functions
//! the generator emits for a firmware, in `f64` (bit for bit the generated Rust's
//! results: `tests/tests/runtime_plants.rs`).
#![forbid(unsafe_code)]

pub mod aquatic;
pub mod balance;
pub mod figures;
pub mod plant;
pub mod report;
pub mod standing;
pub mod sweep;

use std::path::{Path, PathBuf};

use exodyn_codegen::description::{self, Diagnostics, LoadedScenario, ScenarioKind};
use exodyn_codegen::mechanics::FunctionId;
use exodyn_codegen::text::one_line;
use exodyn_jit::system::JitSystem;
use exodyn_runtime::aquatic::Leg;
use exodyn_runtime::Hydrodynamics;

use balance::{Run, Support};
pub use sweep::Progress;

/// Why a scenario could not be run.
#[derive(Debug)]
pub enum SimError {
    /// The scenario, its model or its patient is invalid.
    Description(Diagnostics),
    /// The scenario's plant could not be prepared (derived and compiled).
    Plant(String),
    /// The scenario is of another kind than the call expects.
    WrongKind(&'static str),
    /// Writing the outputs failed.
    Output {
        /// The path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Description(d) => write!(f, "{d}"),
            SimError::Plant(m) => write!(f, "error: {}", one_line(m)),
            SimError::WrongKind(expected) => write!(f, "error: not a `{expected}` scenario"),
            SimError::Output { path, reason } => {
                write!(
                    f,
                    "error: {}: {reason}",
                    one_line(&path.display().to_string())
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

/// What a finished scenario produced.
#[derive(Debug)]
pub struct Finished {
    /// Number of runs.
    pub runs: usize,
    /// Number of stable runs.
    pub stable: usize,
    /// The Markdown summary (also written to `summary.md`).
    pub summary: String,
    /// The reports the scenario asks for (return time, saturation thresholds, the
    /// thesis's tables), Markdown, beside the paper's numbers; empty when none.
    pub reports: String,
    /// Files written, relative to the output directory.
    pub files: Vec<String>,
}

/// The runs of a scenario, computed but not written (for tests and benchmarks).
///
/// # Errors
/// [`SimError`] when the scenario is invalid or not compiled.
pub fn simulate(
    loaded: &LoadedScenario,
    progress: Option<Progress>,
) -> Result<(Vec<Run>, Vec<String>), SimError> {
    let ScenarioKind::Balance(b) = &loaded.scenario.kind else {
        return Err(SimError::WrongKind("balance"));
    };
    let push_points: Vec<String> = b.push.iter().filter_map(|p| p.at.clone()).collect();
    let jit = plant::balance(&loaded.loaded.model, &push_points)?;
    with_dof!(jit.dof(), simulate_jit(loaded, &jit, progress)).unwrap_or_else(|| {
        Err(SimError::Plant(format!(
            "{}: a balance scenario runs models of 1 to {} degrees of freedom",
            loaded.loaded.model.source,
            plant::MAX_BALANCE_DOF
        )))
    })
}

fn simulate_jit<const N: usize>(
    loaded: &LoadedScenario,
    jit: &std::sync::Arc<plant::JitModel>,
    progress: Option<Progress>,
) -> Result<(Vec<Run>, Vec<String>), SimError> {
    let nominal = jit
        .plant::<N>()
        .ok_or_else(|| SimError::Plant("the plant's degrees of freedom changed".into()))?;
    simulate_on(loaded, &nominal, progress)
}

/// [`simulate`] on a plant of the caller's: the scenario's model as `nominal` (with
/// its description's parameter values; for example the generated twin of the run-time
/// plant, `exodyn_generated::cass5_balance_plant`).
///
/// # Errors
/// [`SimError::WrongKind`] for another kind of scenario, [`SimError::Plant`] when
/// `nominal` has other joints than the scenario's model.
pub fn simulate_on<P: balance::BalancePlant<N>, const N: usize>(
    loaded: &LoadedScenario,
    nominal: &P,
    progress: Option<Progress>,
) -> Result<(Vec<Run>, Vec<String>), SimError> {
    let ScenarioKind::Balance(b) = &loaded.scenario.kind else {
        return Err(SimError::WrongKind("balance"));
    };
    let joints: Vec<String> = loaded
        .loaded
        .model
        .joint_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    if nominal.joint_names() != joints.as_slice() {
        return Err(SimError::Plant(format!(
            "the plant's joints {:?} are not the scenario model's {joints:?}",
            nominal.joint_names()
        )));
    }
    let specs = sweep::specs(b);
    let runs = sweep::run_all::<P, N>(
        nominal,
        &loaded.scenario,
        b,
        &specs,
        support(loaded),
        progress,
    );
    Ok((runs, joints))
}

/// The support polygon from the patient's feet: toe and heel around the ankle, half the
/// hip width plus half a foot's width at the sides.
fn support(loaded: &LoadedScenario) -> Support {
    let Some(a) = &loaded.loaded.anthropometry else {
        return Support {
            anterior: 0.2,
            posterior: 0.05,
            lateral: 0.15,
        };
    };
    let q = |name: &str| a.body.quantity(name);
    let foot = q("foot.length").unwrap_or(0.26);
    let heel = q("heel_to_ankle").unwrap_or(0.25 * foot);
    let hips = q("hip_width").unwrap_or(0.16);
    Support {
        anterior: foot - heel,
        posterior: heel,
        lateral: hips / 2.0 + 0.05,
    }
}

/// Runs a scenario and writes its outputs into `out` (all or nothing: the directory is
/// built beside `out` and moved into place; an existing `out` is replaced only if it
/// holds a previous run's `summary.json`).
///
/// # Errors
/// [`SimError`].
pub fn run_scenario(
    path: &Path,
    out: &Path,
    progress: Option<Progress>,
) -> Result<Finished, SimError> {
    let loaded = description::load_scenario(path).map_err(SimError::Description)?;
    let b = match &loaded.scenario.kind {
        ScenarioKind::Balance(b) => b,
        ScenarioKind::Aquatic(a) => return write_aquatic(&loaded, a, out),
        ScenarioKind::Standing(s) => return write_standing(&loaded, s, out),
    };
    let (runs, joints) = simulate(&loaded, progress)?;
    let joints: Vec<&str> = joints.iter().map(String::as_str).collect();
    let scenario = &loaded.scenario;
    let (reports_md, reports_json) = report::reports(b, &runs, &joints, &loaded.loaded.model);
    let summary = report::markdown(scenario, &runs, &joints, &reports_md);
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for r in &runs {
        files.push((
            format!("runs/{}.csv", r.spec.label),
            report::csv(r, &joints).into_bytes(),
        ));
    }
    files.push((
        "summary.json".into(),
        report::json(scenario, &runs, &joints, reports_json).into_bytes(),
    ));
    files.push(("summary.md".into(), summary.clone().into_bytes()));
    let written = write_all(out, &files, |dir| draw(scenario, &runs, &joints, dir))?;
    Ok(Finished {
        runs: runs.len(),
        stable: runs.iter().filter(|r| r.outcome.stable).count(),
        summary,
        reports: reports_md,
        files: written,
    })
}

/// The runs of an aquatic scenario (one per drag law), computed but not written.
///
/// # Errors
/// [`SimError`] when the scenario is not aquatic or its model is not compiled.
pub fn simulate_aquatic(loaded: &LoadedScenario) -> Result<Vec<aquatic::AquaticRun>, SimError> {
    let ScenarioKind::Aquatic(a) = &loaded.scenario.kind else {
        return Err(SimError::WrongKind("aquatic"));
    };
    let model = &loaded.loaded.model;
    let g = model.gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let weight = model.links.iter().map(|k| k.inertial.mass).sum::<f64>() * g;
    let scenario = &loaded.scenario;
    let sub = |name: &str| -> Result<SubModel, SimError> {
        let missing = || {
            SimError::Plant(format!(
                "{}: an aquatic scenario's model needs the sub-models swing_left, stance_left, swing_right and stance_right; `{name}` is missing",
                model.source
            ))
        };
        let spec = model
            .hydro
            .as_ref()
            .and_then(|h| h.sub_models.iter().find(|s| s.name == name))
            .ok_or_else(missing)?;
        let sub = model.sub_model(spec).map_err(|reason| {
            SimError::Plant(format!("{}: sub-model `{name}`: {reason}", model.source))
        })?;
        let jit = plant::compile(&sub)?;
        plant::require(
            &jit,
            &[
                FunctionId::Buoyancy,
                FunctionId::Drag,
                FunctionId::DragPublished,
                FunctionId::Reynolds,
            ],
        )?;
        Ok((jit, model.links[spec.tip].name.clone()))
    };
    let legs = [
        (sub("swing_left")?, sub("stance_left")?),
        (sub("swing_right")?, sub("stance_right")?),
    ];
    let dofs = (
        legs[0].0 .0.dof(),
        legs[0].1 .0.dof(),
        legs[1].0 .0.dof(),
        legs[1].1 .0.dof(),
    );
    let unsupported = || {
        SimError::Plant(format!(
            "{}: the aquatic emulator runs swing sub-models of 6 degrees of freedom (a planar pelvis and three joints) and stance sub-models of 3; these have {} and {} (left), {} and {} (right)",
            model.source, dofs.0, dofs.1, dofs.2, dofs.3
        ))
    };
    if dofs != (6, 3, 6, 3) {
        return Err(unsupported());
    }
    // Each leg's full coordinates (hip, knee, ankle), from its swing sub-model (after
    // its planar base).
    let leg_coordinates = |swing: &SubModel| -> Option<[usize; 3]> {
        let full: Vec<usize> = swing
            .0
            .plant::<6>()?
            .full_coordinates()
            .iter()
            .flatten()
            .copied()
            .collect();
        full.try_into().ok()
    };
    let (Some(l), Some(r)) = (leg_coordinates(&legs[0].0), leg_coordinates(&legs[1].0)) else {
        return Err(SimError::Plant(
            "the model's swing sub-models do not move three joints each".into(),
        ));
    };
    let body = aquatic::Body {
        model: plant::compile(model)?,
        description: model,
        legs: [l, r],
        weight,
    };
    let leg = |(swing, stance): &(SubModel, SubModel)| {
        let (Some(w), Some(s)) = (swing.0.plant::<6>(), stance.0.plant::<3>()) else {
            return Err(unsupported());
        };
        Leg::<_, _, 6, 3>::new(w, s, &stance.1).map_err(|e| {
            SimError::Plant(format!("{}: the legs do not assemble: {e}", model.source))
        })
    };
    let (left, right) = (leg(&legs[0])?, leg(&legs[1])?);
    Ok(aquatic::run_all(scenario, a, &left, &right, &body))
}

/// A compiled sub-model and the name of its tip link.
type SubModel = (std::sync::Arc<plant::JitModel>, String);

/// The runs of a standing scenario (one per support and scaling factor, in parallel)
/// and the body they ran on, computed but not written.
///
/// # Errors
/// [`SimError`] when the scenario is not a standing one or its plant or filter is not
/// compiled.
pub fn simulate_standing(
    loaded: &LoadedScenario,
) -> Result<(Vec<standing::StandingRun>, standing::body::Body), SimError> {
    let ScenarioKind::Standing(st) = &loaded.scenario.kind else {
        return Err(SimError::WrongKind("standing"));
    };
    let model = &loaded.loaded.model;
    let body = standing::body::Body::new(model, st.passive).ok_or_else(|| {
        SimError::Plant(
            "the model is not a three-link chain with shoulders on its last link".into(),
        )
    })?;
    let jit = plant::compile(model)?;
    plant::require(
        &jit,
        &[
            FunctionId::ForwardDynamics,
            FunctionId::MassMatrix,
            FunctionId::Gravity,
        ],
    )?;
    let plant = jit.plant::<3>().ok_or_else(|| {
        SimError::Plant(format!(
            "{}: a standing scenario's model has three degrees of freedom (ankle, knee, hip); this one has {}",
            model.source,
            jit.dof()
        ))
    })?;
    let scenario = &loaded.scenario;
    let runs = match &st.filter {
        Some(path) => {
            let system = description::load_system(path).map_err(SimError::Description)?;
            let filter = JitSystem::<7, 9, 6>::new(&system)
                .map_err(|e| SimError::Plant(format!("{}: {e}", one_line(&system.source))))?;
            run_standing(plant, filter, scenario, st, &body)?
        }
        None => run_standing(plant, standing::NoFilter, scenario, st, &body)?,
    };
    Ok((runs, body))
}

fn run_standing<P, S>(
    plant: P,
    mut filter: S,
    scenario: &description::Scenario,
    st: &description::Standing,
    body: &standing::body::Body,
) -> Result<Vec<standing::StandingRun>, SimError>
where
    P: exodyn_runtime::RigidBodyDynamics<3, Real = f64> + Sync,
    S: exodyn_runtime::estimate::EkfModel<7, 9, 6, Real = f64> + Sync + FilterSystem,
{
    if st.filter.is_some() && (filter.period() * scenario.control_rate - 1.0).abs() > 1e-9 {
        return Err(SimError::Plant(format!(
            "the filter's period is {} s but the scenario's control rate is {} Hz: the filter runs once per control period",
            filter.period(),
            scenario.control_rate
        )));
    }
    if st.filter.is_some() && !filter.set("force_rows", if st.force_rows_s34 { 1.0 } else { 0.0 }) {
        return Err(SimError::Plant(
            "the filter has no runtime parameter `force_rows`".into(),
        ));
    }
    use rayon::prelude::*;
    Ok(st
        .runs()
        .par_iter()
        .map(|&(support, scaling)| {
            standing::run(scenario, st, body, &plant, &filter, support, scaling)
        })
        .collect())
}

/// What the simulator needs of a generated filter besides its functions.
pub trait FilterSystem {
    /// The period it was generated for (s).
    fn period(&self) -> f64;
    /// Sets the runtime parameter `name`; false when it has none of that name.
    fn set(&mut self, name: &str, value: f64) -> bool;
}

impl<const N: usize, const M: usize, const U: usize> FilterSystem for JitSystem<N, M, U> {
    fn period(&self) -> f64 {
        JitSystem::period(self)
    }
    fn set(&mut self, name: &str, value: f64) -> bool {
        JitSystem::set(self, name, value)
    }
}

impl FilterSystem for standing::NoFilter {
    fn period(&self) -> f64 {
        f64::NAN
    }
    fn set(&mut self, _name: &str, _value: f64) -> bool {
        false
    }
}

/// Runs a standing scenario and writes its outputs into `out`, all or nothing.
fn write_standing(
    loaded: &LoadedScenario,
    st: &description::Standing,
    out: &Path,
) -> Result<Finished, SimError> {
    let (runs, body) = simulate_standing(loaded)?;
    let scenario = &loaded.scenario;
    let summary = standing::output::markdown(scenario, st, &runs);
    let mut files: Vec<(String, Vec<u8>)> = runs
        .iter()
        .map(|r| {
            (
                format!("runs/{}.csv", r.label),
                standing::output::csv(r).into_bytes(),
            )
        })
        .collect();
    files.push((
        "summary.json".into(),
        standing::output::json(scenario, st, &runs).into_bytes(),
    ));
    files.push(("summary.md".into(), summary.clone().into_bytes()));
    let written = write_all(out, &files, |dir| {
        in_figures_dir(dir, |d| {
            standing::output::draw(scenario, st, &body, &runs, d)
        })
    })?;
    Ok(Finished {
        runs: runs.len(),
        stable: runs.iter().filter(|r| r.findings.stood).count(),
        summary: summary.clone(),
        reports: summary,
        files: written,
    })
}

/// Runs an aquatic scenario and writes its outputs into `out`, all or nothing.
fn write_aquatic(
    loaded: &LoadedScenario,
    a: &description::Aquatic,
    out: &Path,
) -> Result<Finished, SimError> {
    let runs = simulate_aquatic(loaded)?;
    let scenario = &loaded.scenario;
    let summary = aquatic::output::markdown(scenario, a, &runs);
    let mut files: Vec<(String, Vec<u8>)> = runs
        .iter()
        .map(|r| {
            (
                format!("runs/{}.csv", aquatic::output::run_name(r.law)),
                aquatic::output::csv(r).into_bytes(),
            )
        })
        .collect();
    files.push((
        "summary.json".into(),
        aquatic::output::json(scenario, a, &runs).into_bytes(),
    ));
    files.push(("summary.md".into(), summary.clone().into_bytes()));
    let written = write_all(out, &files, |dir| {
        in_figures_dir(dir, |d| aquatic::output::draw(scenario, a, &runs, d))
    })?;
    Ok(Finished {
        runs: runs.len(),
        stable: runs.iter().filter(|r| r.findings.faults == 0).count(),
        summary: summary.clone(),
        reports: summary,
        files: written,
    })
}

/// Creates the figures directory `dir` and draws into it, the drawing's error as the
/// directory's.
fn in_figures_dir(
    dir: &Path,
    draw: impl FnOnce(&Path) -> Result<Vec<String>, String>,
) -> Result<Vec<String>, SimError> {
    let fail = |reason: String| SimError::Output {
        path: dir.to_path_buf(),
        reason,
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    draw(dir).map_err(fail)
}

/// Writes `files` and the figures `draw` makes in a `figures/` directory into a staging
/// directory beside `out`, then swaps it into place: all or nothing. Returns the files
/// written, relative to `out`.
fn write_all(
    out: &Path,
    files: &[(String, Vec<u8>)],
    draw: impl FnOnce(&Path) -> Result<Vec<String>, SimError>,
) -> Result<Vec<String>, SimError> {
    let staging = staging_dir(out)?;
    let result = (|| -> Result<Vec<String>, SimError> {
        let mut written = Vec::new();
        for (rel, bytes) in files {
            write(&staging.join(rel), bytes)?;
            written.push(rel.clone());
        }
        for rel in draw(&staging.join("figures"))? {
            written.push(format!("figures/{rel}"));
        }
        swap(out, &staging)?;
        Ok(written)
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    result
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), SimError> {
    let fail = |e: std::io::Error| SimError::Output {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    std::fs::write(path, bytes).map_err(fail)
}

/// A fresh directory beside `out`.
fn staging_dir(out: &Path) -> Result<PathBuf, SimError> {
    if out.as_os_str().is_empty() {
        return Err(SimError::Output {
            path: out.to_path_buf(),
            reason: "the output directory is empty: give a directory to write into".into(),
        });
    }
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "simulation".into());
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| SimError::Output {
        path: parent.clone(),
        reason: e.to_string(),
    })?;
    let dir = parent.join(format!(".{name}.exodyn-new-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir(&dir).map_err(|e| SimError::Output {
        path: dir.clone(),
        reason: e.to_string(),
    })?;
    Ok(dir)
}

/// Moves `staging` to `out`, replacing a previous run's output.
fn swap(out: &Path, staging: &Path) -> Result<(), SimError> {
    let fail = |path: &Path, e: std::io::Error| SimError::Output {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    if std::fs::symlink_metadata(out).is_err() {
        return std::fs::rename(staging, out).map_err(|e| fail(out, e));
    }
    let previous: Option<serde_json::Value> = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let ours = previous.is_some_and(|v| v.get("scenario").is_some() && v.get("runs").is_some());
    let empty = std::fs::read_dir(out)
        .map(|mut d| d.next().is_none())
        .unwrap_or(false);
    if !empty && !ours {
        return Err(SimError::Output {
            path: out.to_path_buf(),
            reason: "exists and holds no earlier simulation output; refusing to replace it (choose a new or empty directory)".into(),
        });
    }
    let old = out.with_file_name(format!(
        ".{}.exodyn-old-{}",
        out.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        std::process::id()
    ));
    std::fs::rename(out, &old).map_err(|e| fail(out, e))?;
    if let Err(e) = std::fs::rename(staging, out) {
        let _ = std::fs::rename(&old, out);
        return Err(fail(out, e));
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

/// The scenario's figures into `dir`; returns the file names.
fn draw(
    scenario: &description::Scenario,
    runs: &[Run],
    joints: &[&str],
    dir: &Path,
) -> Result<Vec<String>, SimError> {
    std::fs::create_dir_all(dir).map_err(|e| SimError::Output {
        path: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    let fail = |path: &Path, e: String| SimError::Output {
        path: path.to_path_buf(),
        reason: e,
    };
    let paper = |kind: &str| {
        scenario
            .figures
            .get(kind)
            .map_or(String::new(), |f| format!(" ({f})"))
    };
    // Runs grouped by family, push direction and saturation variant; the other axes vary
    // within a figure.
    let mut groups: Vec<(String, Vec<&Run>)> = Vec::new();
    for r in runs {
        let key: Vec<String> = r
            .spec
            .axes
            .iter()
            .filter(|(k, _)| k == "direction" || k == "variant")
            .map(|(_, v)| v.clone())
            .collect();
        let key = if r.spec.family == "all" {
            key.join("_")
        } else {
            std::iter::once(r.spec.family.clone())
                .chain(key)
                .collect::<Vec<_>>()
                .join("_")
        };
        let key = if key.is_empty() {
            "run".to_string()
        } else {
            key
        };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    let label = |r: &Run| -> String {
        let varying: Vec<String> = r
            .spec
            .axes
            .iter()
            .filter(|(k, _)| k != "direction" && k != "variant")
            .map(|(k, v)| match k.as_str() {
                "authority" => format!("a = {v}"),
                "saturation" => format!("{v} N·m"),
                _ => v.clone(),
            })
            .collect();
        if varying.is_empty() {
            r.spec.label.clone()
        } else {
            varying.join(", ")
        }
    };
    let mut written = Vec::new();
    let wants = |kind: &str| scenario.figures.is_empty() || scenario.figures.contains_key(kind);
    for (key, group) in &groups {
        let direction = group[0]
            .spec
            .push
            .as_ref()
            .map_or("no push".to_string(), |p| {
                format!("{} push", p.direction.as_str())
            });
        let what = key.replace('_', " ");
        if wants("com") {
            let name = format!("com_{key}.svg");
            let curves: Vec<figures::Curve> = group
                .iter()
                .map(|r| figures::Curve {
                    label: label(r),
                    stable: r.outcome.stable,
                    points: r
                        .samples
                        .iter()
                        .map(|s| {
                            let d = match r.spec.push.as_ref().map(|p| p.direction) {
                                Some(description::Direction::Lateral) => s.com[1],
                                _ => s.com[0],
                            };
                            (s.t, 100.0 * d)
                        })
                        .collect(),
                })
                .collect();
            let plane = if direction.starts_with("lateral") {
                "y (lateral)"
            } else {
                "x (forward)"
            };
            let title = format!("{}: centre of mass, {what}{}", scenario.title, paper("com"));
            figures::panels(
                &dir.join(&name),
                &title,
                "time (s)",
                &format!("COM {plane} (cm)"),
                &[(direction.clone(), curves)],
            )
            .map_err(|e| fail(&dir.join(&name), e))?;
            written.push(name);
        }
        let per_joint = |kind: &str,
                         unit: &str,
                         value: &dyn Fn(&balance::Sample, usize) -> f64|
         -> Vec<(String, Vec<figures::Curve>)> {
            joints
                .iter()
                .enumerate()
                .map(|(j, name)| {
                    let curves = group
                        .iter()
                        .map(|r| figures::Curve {
                            label: label(r),
                            stable: r.outcome.stable,
                            points: r.samples.iter().map(|s| (s.t, value(s, j))).collect(),
                        })
                        .collect();
                    (format!("{kind} {name} ({unit})"), curves)
                })
                .collect()
        };
        for (kind, y, unit, value) in [
            (
                "joints",
                "angle (°)",
                "°",
                &(|s: &balance::Sample, j: usize| s.q[j].to_degrees())
                    as &dyn Fn(&balance::Sample, usize) -> f64,
            ),
            (
                "feedback",
                "controller torque (N·m)",
                "N·m",
                &|s: &balance::Sample, j: usize| s.feedback[j],
            ),
            (
                "gravity",
                "gravity compensation (N·m)",
                "N·m",
                &|s: &balance::Sample, j: usize| s.gravity[j],
            ),
        ] {
            if !wants(kind) {
                continue;
            }
            let name = format!("{kind}_{key}.svg");
            let noun = match kind {
                "joints" => "joint angles",
                "feedback" => "controller torques α K_r e (both legs)",
                _ => "gravity-compensation torques β g(θ) (both legs)",
            };
            let title = format!("{}: {noun}, {what}{}", scenario.title, paper(kind));
            figures::panels(
                &dir.join(&name),
                &title,
                "time (s)",
                y,
                &per_joint(kind, unit, value),
            )
            .map_err(|e| fail(&dir.join(&name), e))?;
            written.push(name);
        }
        for (kind, frontal) in [("stick_sagittal", false), ("stick_frontal", true)] {
            if !wants(kind) {
                continue;
            }
            let name = format!("{kind}_{key}.svg");
            let view = if frontal {
                "frontal plane"
            } else {
                "sagittal plane"
            };
            let title = format!(
                "{}: {view}, {direction}, every 0.25 s{}",
                scenario.title,
                paper(kind)
            );
            figures::stick(&dir.join(&name), &title, group[0], frontal)
                .map_err(|e| fail(&dir.join(&name), e))?;
            written.push(name);
        }
    }
    Ok(written)
}
