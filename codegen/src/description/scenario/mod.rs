//! Scenario files (`descriptions/scenarios/*.yaml`): an experiment on a model for a
//! patient — its controller, disturbances, sweeps, limits and reports — read with the
//! same file:line:column diagnostics as models.
//!
//! ```yaml
//! name: cass_sc09_ideal_push        # identifier; the output directory's runs are named after it
//! title: Cass (2008) Figs. 5.1–5.3, ideal system, anterior push   # figure titles
//! kind: balance                     # which section below the experiment reads
//! model: ../models/cass5.yaml       # relative to this file
//! patient: ../patients/cass_thesis.yaml   # optional; default the model's own
//! duration: 10                      # s
//! control_rate: 1000                # Hz (default 1000)
//! substeps: 1                       # RK4 steps of the plant per control period (default 1)
//! output_rate: 100                  # Hz of the CSV rows and figure samples (default 100)
//! balance:
//!   authority: 1.0                  # α = a I (E56); `alpha: [..]` per joint instead
//!   beta: 1.0                       # gravity-compensation authority
//!   learning: 1.0                   # L (E55), on the feedback or `learning_scope: total`
//!   reaction_delay: 0               # s of suspension after a push ends (E59)
//!   legs: [2, 2, 2, 2, 2]           # actuators per joint (per-leg limits, E60); default 1
//!   saturation: { limit: 7, scope: total, per: leg }   # optional (E60)
//!   push: { start: 0.5, duration: 0.1, force: 72, direction: anterior, at: com, model: jacobian }
//!   plant: { mass: 1, inertia: 1, com: 1 }   # factors of the simulated plant (E57)
//!   limits: { lean_anterior: 12 deg, lean_posterior: 4 deg, lean_lateral: 8 deg,
//!             hyperextension: { joint: knee, beyond: 0 deg }, divergence: 1.5,
//!             range: { hip_sagittal: [-20 deg, 120 deg] } }   # anatomical ranges of motion
//!   sweep:                          # every combination of the axes given; or
//!                                   # `families: { name: { axes }, .. }`, one set each
//!     authority: [1.0, 0.5, 0.1]
//!     direction: [anterior, posterior, lateral]
//!     plant: permutations           # the 8 ±10 % combinations (E57), or [[m, I, c], ..]
//!     saturation: [1, 2, 3]         # N·m per actuator
//!     saturation_variant: [total_per_leg, feedback_per_joint]
//!   report: { thesis_tables: true, return_time: true }
//! ```
//!
//! Push directions: `anterior` (+x), `posterior` (−x), `lateral` (+y, to the left). The
//! push is a force at `at` (`com`, a link or a frame) mapped through that point's
//! Jacobian, `Jᵀ F` (`model: jacobian`, the physical default), or the thesis's
//! `F = A_o(θ) d` reading of E58 (`model: inertia`): a generalised acceleration `d` on
//! the ankle joint of the push plane (`ankle: { sagittal: .., coronal: .. }`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod aquatic;
mod check;
mod file;
mod push;
mod standing;
mod sweep;

use super::diagnostic::{Diagnostic, Diagnostics};
use super::locate::{LineIndex, Locations};
use super::Loaded;
pub use aquatic::{
    ActuatorSpec, Aquatic, DragLaw, Motion, PelvisSpec, AQUATIC_FIGURE_KINDS, AQUATIC_SUB_MODELS,
};
use check::ScenarioChecker;
use file::ScenarioFile;
pub use standing::{
    Noise, Passive, Standing, Support, DEFAULT_Q, PDRAMA_LAYOUT, STANDING_FIGURE_KINDS,
};

/// Most runs a scenario may sweep.
pub const MAX_RUNS: usize = 10_000;
/// Most RK4 plant steps a scenario may take over all its runs.
pub const MAX_PLANT_STEPS: f64 = 1e9;
/// Most samples a scenario may record over all its runs (they are held in memory).
pub const MAX_SAMPLES: f64 = 5e6;

/// A checked scenario and the model it runs on.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Identifier.
    pub name: String,
    /// Title for figures and reports.
    pub title: String,
    /// The scenario file, as labelled.
    pub source: String,
    /// The model file (resolved against the scenario's directory).
    pub model_path: PathBuf,
    /// The patient file, when the scenario names one.
    pub patient_path: Option<PathBuf>,
    /// Simulated time (s).
    pub duration: f64,
    /// Control rate (Hz).
    pub control_rate: f64,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// Rate of recorded samples (Hz).
    pub output_rate: f64,
    /// Figure kind → the paper's figure it reproduces (for titles), e.g.
    /// `com: Cass (2008) Fig. 5.1`.
    pub figures: BTreeMap<String, String>,
    /// The experiment.
    pub kind: ScenarioKind,
}

/// The figures a scenario may name in `figures:`.
pub const FIGURE_KINDS: [&str; 7] = [
    "com",
    "joints",
    "feedback",
    "gravity",
    "stick_sagittal",
    "stick_frontal",
    "summary",
];

/// What a scenario runs.
#[derive(Clone, Debug)]
pub enum ScenarioKind {
    /// Balance-training control (Cass 2008).
    Balance(Balance),
    /// Aquatic-therapy emulation (Kong et al. 2010).
    Aquatic(Aquatic),
    /// Patient-driven standing-up (Kamnik & Bajd 2007).
    Standing(Standing),
}

/// A balance-control experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Balance {
    /// Feedback authority per joint (`α`).
    pub alpha: Vec<f64>,
    /// Gravity-compensation authority per joint (`β`).
    pub beta: Vec<f64>,
    /// Learning parameter `L`.
    pub learning: f64,
    /// Whether `L` scales the total torque (else the feedback).
    pub learning_total: bool,
    /// Suspension after a push ends (s).
    pub reaction_delay: f64,
    /// Actuators per joint.
    pub legs: Vec<u8>,
    /// Actuator limit, if any.
    pub saturation: Option<SaturationSpec>,
    /// The push, if any.
    pub push: Option<Push>,
    /// Plant factors (mass, inertia, COM distance).
    pub plant: [f64; 3],
    /// Fall and impossible-pose limits.
    pub limits: Limits,
    /// Sweep families, each its own set of axes (one family `all` when the file gives
    /// axes directly).
    pub sweep: Vec<(String, Sweep)>,
    /// Reports to print.
    pub thesis_tables: bool,
    /// Whether to report the 40 % return time beside the thesis's.
    pub return_time: bool,
    /// Slot training: a sinusoidal reference (period s, amplitude per joint rad).
    pub slot: Option<(f64, Vec<f64>)>,
}

/// An actuator limit and what it clips (E60).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SaturationSpec {
    /// N·m per actuator.
    pub limit: f64,
    /// Clips the total torque (else the feedback).
    pub total: bool,
    /// Per leg (a merged joint's limit is `legs · limit`), else per merged joint.
    pub per_leg: bool,
}

/// A push direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Direction {
    /// +x.
    Anterior,
    /// −x.
    Posterior,
    /// +y (to the left).
    Lateral,
}

impl Direction {
    /// The name scenario files use.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Anterior => "anterior",
            Direction::Posterior => "posterior",
            Direction::Lateral => "lateral",
        }
    }

    /// The unit force direction in the world.
    pub fn unit(self) -> [f64; 3] {
        match self {
            Direction::Anterior => [1.0, 0.0, 0.0],
            Direction::Posterior => [-1.0, 0.0, 0.0],
            Direction::Lateral => [0.0, 1.0, 0.0],
        }
    }
}

/// Where and how a push acts.
#[derive(Clone, Debug, PartialEq)]
pub struct Push {
    /// Onset (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Force (N).
    pub force: f64,
    /// Direction.
    pub direction: Direction,
    /// The point: `None` for the whole-body centre of mass, else a link or frame.
    pub at: Option<String>,
    /// `Some((sagittal ankle coordinate, coronal ankle coordinate))` for E58's
    /// `F = A_o d` reading; `None` for `Jᵀ F`.
    pub inertia_model: Option<(usize, usize)>,
}

/// Fall and impossible-pose limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Anterior lean of the centre of mass from the ankle (rad).
    pub lean_anterior: f64,
    /// Posterior lean (rad, positive).
    pub lean_posterior: f64,
    /// Lateral lean (rad, positive).
    pub lean_lateral: f64,
    /// `(coordinate, angle)`: the joint whose angle above `angle` is hyperextension.
    pub hyperextension: Option<(usize, f64)>,
    /// A joint angle beyond this (rad) ends the run as diverged.
    pub divergence: f64,
    /// Anatomical ranges of motion: `(coordinate, lowest, highest)` (rad); a run that
    /// leaves one reached an impossible pose.
    pub range: Vec<(usize, f64, f64)>,
}

/// Sweep axes; an empty axis is the scenario's own value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// Feedback authorities `a` (`α = a I`).
    pub authority: Vec<f64>,
    /// Push directions.
    pub direction: Vec<Direction>,
    /// Plant factors `[mass, inertia, com]`.
    pub plant: Vec<[f64; 3]>,
    /// Actuator limits (N·m per actuator).
    pub saturation: Vec<f64>,
    /// Saturation variants `(total, per_leg)`.
    pub saturation_variant: Vec<(bool, bool)>,
}

/// A scenario with its model loaded.
#[derive(Debug)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The model, for the scenario's patient.
    pub loaded: Loaded,
}

// ----- loading --------------------------------------------------------------------------

/// Reads the scenario at `path` and loads its model for its patient.
///
/// # Errors
/// Every problem of the scenario file (positioned), then those of the model and patient.
pub fn load_scenario(path: &Path) -> Result<LoadedScenario, Diagnostics> {
    let label = path.display().to_string();
    let text = super::read(path, "scenario")?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse_scenario(&label, &text, base)
}

/// [`load_scenario`] on text already read; `base` resolves the model and patient paths.
///
/// # Errors
/// As [`load_scenario`].
pub fn parse_scenario(
    source: &str,
    text: &str,
    base: &Path,
) -> Result<LoadedScenario, Diagnostics> {
    let text = super::without_bom(text);
    super::nesting_guard(source, text)?;
    if let Err(e) = serde_yaml::from_str::<serde::de::IgnoredAny>(text) {
        return Err(Diagnostics(vec![super::diagnostic::from_serde(
            source, text, &e, true, "scenario",
        )]));
    }
    let file: ScenarioFile = serde_yaml::from_str(text).map_err(|e| {
        Diagnostics(vec![super::diagnostic::from_serde(
            source, text, &e, false, "scenario",
        )])
    })?;
    let loc = Locations::index(text);
    let lines = LineIndex::new(text);
    let at = |path: &str, message: String| -> Diagnostic {
        let pos = loc.value(path);
        let mut d = Diagnostic::error(source, "", pos.line, pos.column, path, message);
        d.source_line = lines.line(pos.line).map(str::to_string);
        d
    };
    let model_path = super::tidy(&base.join(&file.model));
    let patient_path = file.patient.as_ref().map(|p| super::tidy(&base.join(p)));
    let loaded = match super::load(&model_path, patient_path.as_deref()) {
        Ok(l) => l,
        Err(Diagnostics(mut d)) => {
            // A model that cannot be read is the scenario's error, at its `model:`.
            for x in d.iter_mut().filter(|x| x.line == 0) {
                let reason = x.label.take().unwrap_or_default();
                *x = at("model", x.message.clone())
                    .with_label(format!("{}: {reason}", model_path.display()))
                    .with_help(
                        "`model:` and `patient:` are relative to the scenario file's directory",
                    );
            }
            return Err(Diagnostics(d));
        }
    };
    let at_key = |path: &str, message: String| -> Diagnostic {
        let pos = loc.key(path);
        let mut d = Diagnostic::error(source, "", pos.line, pos.column, path, message);
        d.source_line = lines.line(pos.line).map(str::to_string);
        d
    };
    let mut c = ScenarioChecker {
        at: &at,
        at_key: &at_key,
        diags: Vec::new(),
        model: &loaded.model,
        base,
    };
    let scenario = c.scenario(&file, source, model_path, patient_path);
    let mut diags = c.diags;
    diags.sort_by_key(|d| (d.line, d.column));
    match scenario {
        Some(scenario) if !diags.iter().any(Diagnostic::is_error) => {
            Ok(LoadedScenario { scenario, loaded })
        }
        _ => Err(Diagnostics(diags)),
    }
}
