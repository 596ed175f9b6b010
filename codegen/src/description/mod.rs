//! Model descriptions: the YAML schema (serde types mirroring the file one-to-one),
//! loading, and validation into a [`Model`].
//!
//! **Invariant:** the only module that knows YAML exists; nothing outside it sees a
//! serde_yaml type.
//!
//! # The file format
//!
//! SI units throughout; angles are radians when written as numbers, or strings with a
//! unit (`90 deg`, `"1.5 rad"`). Unknown fields are errors everywhere.
//!
//! ```yaml
//! name: cass5_fixed                 # required; ASCII letters, digits, `_`; no leading digit
//! gravity: [0, 0, -9.81]            # optional (m/s², world frame); this is the default
//! links:                            # required, at least one moving joint; any order
//!   - name: shank                   # unique among links and frames
//!     parent: ankle_link            # optional; omitted or `world`: attached to the world
//!     joint:
//!       name: knee                  # unique among joints
//!       type: revolute              # revolute | prismatic | fixed
//!       # exactly one placement:
//!       origin: { xyz: [0, 0, 0.42], rpy: [0, 0, 0] }   # URDF; rpy optional
//!       axis: [0, 1, 0]             # with `origin`, for a moving joint; normalised
//!       # dh:  { a: 0.3, alpha: 90 deg, d: 0, theta: 0 }   classic DH
//!       # mdh: { a: 0.3, alpha: 0, d: 0, theta: 0 }        modified DH
//!     inertial:                     # optional; omitted: massless
//!       mass: 5.58                  # kg, >= 0
//!       com: [0, 0, 0.23814]        # m, link frame (the declared DH frame for `dh`)
//!       inertia: { ixx: 0.0855, iyy: 0.0855, izz: 0.007 }   # kg·m², about the COM;
//!                                   # ixy, ixz, iyz optional (0)
//! frames:                           # optional named frames on links
//!   - { name: toe, link: foot, xyz: [0.1, 0, -0.05], rpy: [0, 0, 0] }
//! generate: [mass_matrix, gravity]  # optional; QuantityKind names; default: all, less
//!                                   # coriolis_matrix and cass_form above 16 DOF
//! jacobians: [shank, toe]           # optional; links or frames
//! linearisation_pose: [0, 0]        # optional; one value per moving joint; default 0
//! symbolic: [shank.mass, shank.com.z, shank.ixx]   # optional runtime parameters
//! ```
//!
//! # Segments from a patient
//!
//! A link may carry anatomical segments sized for a patient instead of (or besides) its
//! `inertial` block, and any length (`origin.xyz`, frame `xyz`, segment `proximal`,
//! `separation`) may be an expression of the patient's quantities: `height`,
//! `<segment>.length`, `hip_width`, `shoulder_width`, `hip_to_shoulder`, `ankle_height`,
//! `heel_to_ankle`, with numbers, `+ - * /` and parentheses (see [`parse_patient`] for the
//! patient file, [`crate::anthropometry::body`] for the estimates and methods).
//!
//! ```yaml
//! patient: ../patients/cass_thesis.yaml   # default patient, relative to this file
//! anthropometry: { table: winter_2009, method: hanavan }   # defaults: de_leva_1996, hanavan
//! links:
//!   - name: thigh
//!     parent: shank
//!     joint: { name: knee, type: revolute, origin: { xyz: [0, 0, shank.length] }, axis: [0, 1, 0] }
//!     segments:
//!       - name: thigh               # head | trunk | hat | upper_arm | forearm | hand |
//!                                   # thigh | shank | foot
//!         side: both                # left | right | both (limbs only); both: two sides lumped
//!         method: hanavan           # optional: regression | geometry | hanavan
//!         proximal: [0, 0, thigh.length]   # the proximal end in the link frame; default origin
//!         axis: [0, 0, -1]          # from the proximal towards the distal end
//!         lateral: [0, 1, 0]        # optional medio-lateral direction, ⟂ axis (default y)
//!         separation: 0             # optional, `both`: the sides ± separation/2 along lateral
//! ```
//!
//! The segment's mass, centre of mass and inertia (in its frame: `z` = `axis`, `y` =
//! `lateral`, `x = y × z`) are moved into the link frame and joined with the link's own
//! `inertial` data and its other segments by the parallel-axis theorem. `side: both`
//! places the two sides on one axis by default: the legs of a model that lumps them turn
//! each about its own ankle (Cass's parallelogram, SEEDS E52), so no hip-width term.
//!
//! Names of the model, links, joints and frames become parts of Rust identifiers in the
//! generated code, so they are ASCII letters, digits and `_`, not starting with a digit
//! ([`crate::text::is_identifier`]); `world` is reserved, and the model name may be
//! neither a Rust keyword nor one the generated crate uses
//! ([`crate::text::RESERVED_MODEL_NAMES`]).
//!
//! # Size
//!
//! Above [`CUBIC_DOF_LIMIT`] (16) degrees of freedom the default quantities leave out the
//! Coriolis matrix, the Cass form and the LDLᵀ forward dynamics, whose generated size
//! grows as the cube of the degrees of freedom (a warning says so; list them in
//! `generate:` to have them), and forward dynamics comes from the articulated-body
//! algorithm. Above 60 a warning says generation will be slow. A model whose quantities
//! would need more than [`crate::mechanics::DEFAULT_NODE_LIMIT`] expression nodes fails
//! before tracing with a size error. [`Model::links`] is ordered
//! parents first, in file order otherwise; coordinates are numbered in the order the
//! moving joints appear in the file. [`Model::frames`] holds the file's `frames`, then the
//! `<link>_dh` frames of classic-DH links (below), in link order.
//!
//! # Geometry conventions
//!
//! The [`Model`] convention is `parent_from_link = origin · motion(axis, q)`. The three
//! placements of a joint map onto it as follows (`Rx`, `Rz` rotations, `Tx`, `Tz`
//! translations along the axes of the frame they follow):
//!
//! - `origin` + `axis` (URDF): `origin = Pose::from_xyz_rpy(xyz, rpy)`, that is
//!   `T(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)`; `axis` is normalised.
//! - Modified DH (Khalil and Kleinfinger, 1986; Craig, 2005, §3.4):
//!   `parent_from_link = Rx(alpha) · Tx(a) · Rz(theta + q) · Tz(d)` for a revolute joint,
//!   `Rx(alpha) · Tx(a) · Rz(theta) · Tz(d + q)` for a prismatic one. As `Rz(q)` and
//!   `Tz(q)` commute with `Rz(theta) · Tz(d)`, `origin = Rx(alpha) · Tx(a) · Rz(theta) · Tz(d)`
//!   and `axis = z`; the link frame is the declared frame, inertial data stay as written.
//! - Classic DH (Denavit and Hartenberg, 1955; Spong et al., 2006, §3.2), whose frame `i`
//!   sits at the distal end of link `i`:
//!   `parent_from_link = Rz(theta + q) · Tz(d) · Tx(a) · Rx(alpha)` (revolute) or
//!   `Rz(theta) · Tz(d + q) · Tx(a) · Rx(alpha)` (prismatic). The model's link frame is
//!   the joint frame, `origin = Rz(theta)` (revolute) or `Rz(theta) · Tz(d)` (prismatic),
//!   `axis = z`, followed by the constant distal transform `D = Tz(d) · Tx(a) · Rx(alpha)`
//!   (revolute) or `Tx(a) · Rx(alpha)` (prismatic) to the declared frame. So the loader
//!   moves the link's inertial data into the joint frame (`com' = D · com`,
//!   `I' = R_D · I · R_Dᵀ`), prepends `D` to every child's origin and to the offset of
//!   every frame attached to the link, and adds the frame `<link>_dh` (offset `D`), so the
//!   declared frame stays reachable. A fixed classic-DH joint is treated like a revolute
//!   one at `q = 0`.
//!
//! A link named in `jacobians` means its model frame, which for a classic-DH link is the
//! joint frame; name `<link>_dh` for its declared frame. For the same reason only the
//! `mass` of a classic-DH link can be `symbolic` (its centre of mass and inertia are
//! re-expressed), which the loader reports as an error otherwise.
//!
//! # Inertia checks
//!
//! With the principal moments `λ1 ≤ λ2 ≤ λ3` of the tensor about the centre of mass:
//! a link with mass `> 0` needs `λ1 > 1e-12 · λ3` (positive definite); a massless link
//! needs `λ1 ≥ -1e-12 · λ3` (positive semi-definite; all zero is the normal case, anything
//! else draws a warning). Both need the triangle inequality `λ3 ≤ λ1 + λ2` to a relative
//! tolerance of `1e-9`: the moments of any real body satisfy it.
//!
//! # Example
//!
//! ```
//! use exodyn_codegen::description::parse;
//!
//! let text = "name: pendulum\n\
//!             links:\n\
//!             - name: rod\n\
//!             \x20 joint: { name: pivot, type: revolute, origin: { xyz: [0, 0, 0] }, axis: [0, 2, 0] }\n\
//!             \x20 inertial: { mass: 1, com: [0, 0, -0.5], inertia: { ixx: 0.02, iyy: 0.02, izz: 0.001 } }\n";
//! let model = parse("pendulum.yaml", text).unwrap();
//! assert_eq!(model.links[0].joint.axis, [0.0, 1.0, 0.0]);
//!
//! let bad = text.replace("mass: 1", "mass: -1");
//! let err = parse("pendulum.yaml", &bad).unwrap_err();
//! assert!(err.to_string().starts_with("error: link mass is negative\n --> pendulum.yaml:5:"));
//! ```

mod chain;
mod diagnostic;
mod expr;
mod locate;
mod model;
mod patient;
mod scenario;
mod schema;
mod submodel;
pub mod system;
mod validate;

#[cfg(test)]
mod tests;

use std::path::Path;

pub use chain::{chain_yaml, ChainAxes};
pub use diagnostic::{Diagnostic, Diagnostics, Severity};
pub use model::{
    BaseMotion, BuoyantBody, DragLine, Frame, Hydrodynamics, Joint, JointKind, Link, LqrSpec,
    Model, ParameterField, PatientRef, Pose, QuantityKind, SubModelOf, SubModelSpec,
    SymbolicParameter, VolumeSource, CUBIC_DOF_LIMIT, SEGMENT_DRAG_COEFFICIENT, WATER_DENSITY,
    WATER_KINEMATIC_VISCOSITY,
};
pub use patient::{load_patient, parse_patient, PatientSource};
pub use scenario::{
    load_scenario, parse_scenario, ActuatorSpec, Aquatic, Balance, Direction, DragLaw, Limits,
    LoadedScenario, Motion, Noise, Passive, PelvisSpec, Push, SaturationSpec, Scenario,
    ScenarioKind, Standing, Support, Sweep, AQUATIC_FIGURE_KINDS, AQUATIC_SUB_MODELS, DEFAULT_Q,
    FIGURE_KINDS, PDRAMA_LAYOUT, STANDING_FIGURE_KINDS,
};
pub use system::{
    load_system, parse_system, parse_system_in, Discretisation, LinkModelRef, SystemModel,
};
pub use validate::{SegmentUse, Side};

pub use crate::anthropometry::MassDistribution;
use crate::anthropometry::{Body, Sourced};

/// A model loaded for a patient, with what the anthropometry step did.
#[derive(Debug)]
pub struct Loaded {
    /// The model, with the patient's numbers folded in.
    pub model: Model,
    /// Warnings of the model file and of the patient file, in that order.
    pub warnings: Vec<Diagnostic>,
    /// The patient's contribution, when the model takes one.
    pub anthropometry: Option<Anthropometry>,
    /// The patient file read, as a path to open (for `cargo:rerun-if-changed`).
    pub patient_file: Option<std::path::PathBuf>,
}

/// The patient-specific part of a model: who, which table, which segments.
#[derive(Clone, Debug)]
pub struct Anthropometry {
    /// The patient's body (dimensions with their sources).
    pub body: Body,
    /// The patient file.
    pub patient: PatientRef,
    /// The segments the links carry, in file order.
    pub uses: Vec<SegmentUse>,
}

impl Anthropometry {
    /// Every estimated measurement as `(field, value, rule)`.
    pub fn estimates(&self) -> Vec<(String, f64, String)> {
        self.body.estimates()
    }

    /// The body distances with their sources.
    pub fn distances(&self) -> Vec<(&'static str, Sourced)> {
        self.body
            .distances()
            .iter()
            .map(|(k, v)| (*k, v.clone()))
            .collect()
    }
}

/// Reads the model file at `path` for a patient: `patient` if given, else the file's own
/// `patient:` (relative to the model file), else none (fine for a model that takes
/// nothing from a patient). The one way to load a model from disk.
///
/// Messages name the files as given; [`Model::source`] and the patient's
/// [`PatientRef::source`], which generated headers print, name them relative to the
/// project (see [`project_label`]), so the output is the same whether the path was given
/// absolute or relative, from any working directory.
///
/// # Errors
///
/// Every problem of the model file and of the patient file.
pub fn load(path: &Path, patient: Option<&Path>) -> Result<Loaded, Diagnostics> {
    let label = path.display().to_string();
    let text = read(path, "model")?;
    let base = path.parent().unwrap_or(Path::new(""));
    let mut loaded = parse_for_patient(&label, &text, base, patient)?;
    loaded.model.source = project_label(path);
    if let Some(p) = &mut loaded.model.patient {
        p.source = project_label(Path::new(&p.source));
    }
    if let Some(a) = &mut loaded.anthropometry {
        a.patient.source = project_label(Path::new(&a.patient.source));
    }
    Ok(loaded)
}

/// The name generated headers give a file: its path relative to the project root, which
/// is the nearest enclosing directory with a `.git`, else the outermost one with a
/// `Cargo.toml`; the file name alone outside any project. Separators are `/`.
pub fn project_label(path: &Path) -> String {
    let Ok(full) = path.canonicalize() else {
        return path.display().to_string().replace('\\', "/");
    };
    let mut root = None;
    for dir in full.ancestors().skip(1) {
        if dir.join(".git").exists() {
            root = Some(dir);
            break;
        }
        if dir.join("Cargo.toml").is_file() {
            root = Some(dir);
        }
    }
    let relative = match root {
        Some(r) => full.strip_prefix(r).map(Path::to_path_buf).ok(),
        None => full.file_name().map(std::path::PathBuf::from),
    };
    let relative = relative.unwrap_or(full);
    let parts: Vec<String> = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    parts.join("/")
}

/// Largest description or patient file read (a real one is a few kilobytes).
pub(crate) const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a description or patient file: at most [`MAX_FILE_BYTES`] (a device such as
/// `/dev/zero` never ends), within 3 s for a pipe or device (a FIFO nobody writes to
/// would block forever), in UTF-8 (the first invalid byte is an error at its line and
/// column). `what` names the kind of file in messages.
pub(crate) fn read(path: &Path, what: &str) -> Result<String, Diagnostics> {
    let label = path.display().to_string();
    let fail = |reason: String| {
        Diagnostics(vec![Diagnostic {
            file: label.clone(),
            line: 0,
            column: 0,
            path: String::new(),
            message: format!("cannot read {what} file"),
            help: None,
            severity: Severity::Error,
            label: Some(reason),
            source_line: None,
        }])
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if meta.is_dir() {
        return Err(fail("it is a directory".into()));
    }
    if meta.is_file() && meta.len() > MAX_FILE_BYTES {
        return Err(fail(format!(
            "it holds {} bytes, more than the {MAX_FILE_BYTES} a description may have",
            meta.len()
        )));
    }
    let bytes = if meta.is_file() {
        read_capped(path).map_err(|e| fail(e.to_string()))?
    } else {
        // A pipe (`<(…)`) or a device: read in a thread, so that one nobody writes to
        // gives an error after a while instead of a hang.
        let (tx, rx) = std::sync::mpsc::channel();
        let owned = path.to_path_buf();
        std::thread::spawn(move || {
            let _ = tx.send(read_capped(&owned));
        });
        match rx.recv_timeout(std::time::Duration::from_secs(3)) {
            Ok(result) => result.map_err(|e| fail(e.to_string()))?,
            Err(_) => {
                return Err(fail(
                    "it is a pipe or device that delivered nothing within 3 s".into(),
                ))
            }
        }
    };
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(fail(format!(
            "it holds more than the {MAX_FILE_BYTES} bytes a description may have"
        )));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(text),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let text = String::from_utf8_lossy(&bytes);
            let good = String::from_utf8_lossy(&bytes[..valid]);
            let (line, column) = diagnostic::line_column_of(&good, good.len());
            let d = Diagnostic::error(
                &label,
                &text,
                line,
                column,
                "",
                format!("{what} file is not valid UTF-8"),
            )
            .with_label(format!(
                "byte {valid} (0x{:02x}) does not start a UTF-8 character",
                bytes[valid]
            ))
            .with_help("descriptions are UTF-8 text; re-save the file as UTF-8");
            Err(Diagnostics(vec![d]))
        }
    }
}

/// At most [`MAX_FILE_BYTES`] + 1 bytes of a file (one more tells that it is too long).
fn read_capped(path: &Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// The text without a leading UTF-8 byte-order mark (positions then count from the
/// first visible character).
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// `a/b/../c` → `a/c`, lexically (for labels in messages and headers).
fn tidy(path: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out.iter().collect()
}

/// [`load`] on text already read; `base` resolves the file's `patient:`, `source`
/// labels the file in messages and in [`Model::source`].
///
/// # Errors
///
/// As [`load`].
pub fn parse_for_patient(
    source: &str,
    text: &str,
    base: &Path,
    patient: Option<&Path>,
) -> Result<Loaded, Diagnostics> {
    let original = text;
    let text = without_bom(text);
    let file = deserialise(source, text)?;
    let patient_path = match (patient, &file.patient) {
        (Some(p), _) => Some(p.to_path_buf()),
        (None, Some(rel)) => Some(tidy(&base.join(rel))),
        (None, None) => None,
    };
    let mut patient_diags = Vec::new();
    let mut loaded_patient = None;
    if let Some(pp) = &patient_path {
        match load_patient(pp) {
            Ok((p, warnings)) => {
                patient_diags.extend(warnings);
                loaded_patient = Some(p);
            }
            Err(Diagnostics(mut errors)) => {
                // A default patient that cannot be read is the model file's error.
                if patient.is_none() {
                    let pos = locate::Locations::index(text).value("patient");
                    for d in errors.iter_mut().filter(|d| d.line == 0) {
                        let reason = d.label.take().unwrap_or_default();
                        *d = Diagnostic::error(
                            source,
                            text,
                            pos.line,
                            pos.column,
                            "patient",
                            d.message.clone(),
                        )
                        .with_label(format!("{}: {reason}", pp.display()))
                        .with_help("`patient:` is relative to the model file's directory");
                    }
                }
                patient_diags.extend(errors);
            }
        }
    }
    let table = validate::table_choice(&file);
    let body = match (&loaded_patient, table) {
        (Some(p), Some(table)) => {
            let (body, issues) = Body::new(&p.patient, table);
            patient_diags.extend(p.diagnose(&issues));
            body
        }
        _ => None,
    };
    let context = validate::PatientContext {
        body: body.as_ref(),
        given: patient_path.is_some(),
    };
    let (model, mut diagnostics, uses) = validate::build(source, text, &file, context);
    let needs = validate::needs_patient(&file);
    if patient.is_some() && !needs {
        let mut d = Diagnostic::error(
            source,
            text,
            1,
            1,
            "",
            "the model takes nothing from a patient; the patient given is not used",
        )
        .with_help("only links with `segments:` and lengths such as `shank.length` use the patient")
        .warning();
        d.source_line = None;
        diagnostics.push(d);
    }
    diagnostics.extend(patient_diags);
    let errors = diagnostics.iter().any(Diagnostic::is_error);
    match model {
        Some(mut model) if !errors => {
            // The header's digest is of the file's bytes, byte-order mark included.
            model.source_text = original.to_string();
            let anthropometry = match (needs, loaded_patient, body) {
                (true, Some(p), Some(body)) => {
                    let patient = PatientRef {
                        name: p.patient.name.clone(),
                        source: p.source.clone(),
                        sha256: p.sha256.clone(),
                    };
                    model.patient = Some(patient.clone());
                    Some(Anthropometry {
                        body,
                        patient,
                        uses,
                    })
                }
                _ => None,
            };
            Ok(Loaded {
                model,
                warnings: diagnostics,
                anthropometry,
                patient_file: patient_path,
            })
        }
        _ if errors => Err(Diagnostics(diagnostics)),
        _ => Err(Diagnostics(vec![Diagnostic::error(
            source,
            text,
            1,
            1,
            "",
            "internal error: the model was rejected without a reason, please report",
        )])),
    }
}

/// Checks the model file contents `text` (no patient; for models that take nothing
/// from one); `source` labels it in messages and becomes [`Model::source`].
///
/// # Errors
///
/// Every problem found, warnings included, in file order. A YAML syntax error or a
/// field of the wrong shape or type stops checking at that point (only that error is
/// reported); every other check reports all of its findings.
pub fn parse(source: &str, text: &str) -> Result<Model, Diagnostics> {
    parse_for_patient(source, text, Path::new(""), None).map(|l| l.model)
}

/// The file as serde types, or its syntax or schema error.
fn deserialise(source: &str, text: &str) -> Result<schema::ModelFile, Diagnostics> {
    nesting_guard(source, text)?;
    // First as plain YAML, so that syntax errors are told apart from schema errors.
    if let Err(e) = serde_yaml::from_str::<serde::de::IgnoredAny>(text) {
        return Err(Diagnostics(vec![diagnostic::from_serde(
            source, text, &e, true, "model",
        )]));
    }
    if is_blank(text) {
        let mut d = Diagnostic::error(source, text, 1, 1, "", "model file is empty")
            .with_label("expected a model description, found an empty document")
            .with_help("a model file is a mapping with at least `name` and `links`");
        d.source_line = None;
        return Err(Diagnostics(vec![d]));
    }
    serde_yaml::from_str(text).map_err(|e| {
        Diagnostics(vec![diagnostic::from_serde(
            source, text, &e, false, "model",
        )])
    })
}

/// An error for flow collections nested deeper than any description needs, checked
/// before the YAML parser sees the text (its time grows as the square of the depth).
fn nesting_guard(source: &str, text: &str) -> Result<(), Diagnostics> {
    let Some(pos) = locate::too_deep(text) else {
        return Ok(());
    };
    let d = Diagnostic::error(
        source,
        text,
        pos.line,
        pos.column,
        "",
        "YAML nested too deeply",
    )
    .with_label(format!(
        "expected at most {} levels of `[` and `{{`",
        locate::MAX_FLOW_DEPTH
    ))
    .with_help("a description nests a few levels deep; this file is not one");
    Err(Diagnostics(vec![d]))
}

/// Whether `text` holds no YAML content (only blank lines, comments and document
/// markers).
fn is_blank(text: &str) -> bool {
    text.lines().all(|l| {
        let t = l.trim();
        t.is_empty() || t.starts_with('#') || t == "---" || t == "..."
    })
}
