//! State-space descriptions (`descriptions/systems/*.yaml`): a system written as
//! formulas — named states, inputs, parameters and measurements, the dynamics
//! (discrete `x_{k+1} = f(x_k, u_k, p)` or continuous `ẋ = f(x, u, p)`) and the
//! measurement `z = h(x, u, p)` — checked with the models' file:line:column diagnostics
//! (a bad name inside a formula is reported at its column). The generator derives their
//! Jacobians (`generate::system`).
//!
//! ```yaml
//! name: pdrama                 # identifier: the generated module's name
//! kind: discrete               # or continuous
//! period: 0.0005               # s: the filter period, `dt` in the formulas; for a
//!                              # continuous system also the discretisation step
//! discretisation: euler        # continuous only: euler (x + dt f) or heun (second order)
//! states: [phi, phi_d]
//! inputs: [m_x]                # optional
//! measurements: [gyro]
//! parameters: { i_x: 2.1 }     # numbers, folded into the code …
//! runtime_parameters: [i_x]    # … unless listed here (then a `p` argument, defaults kept)
//! definitions:                 # optional helper formulas, in order
//!   accel: m_x / i_x
//! dynamics:                    # one formula per state
//!   phi: phi + dt * phi_d
//!   phi_d: phi_d + dt * accel
//! measurement:                 # one formula per measurement
//!   gyro: phi_d
//! input_jacobian: false        # also emit ∂f/∂u
//! link_model:                  # optional: parameters may then name its constants,
//!   model: ../models/kamnik3.yaml   # `m_hat: hat.mass`, and with `coordinates:` the
//!   coordinates: [q_a, q_k, q_h]    # formulas its kinematics, `hat.com.acceleration.z`
//!   rates: [qd_a, qd_k, qd_h]       # (states or inputs of this system; `link.rs`)
//!   accelerations: [qdd_a, qdd_k, qdd_h]
//! ```
//!
//! Formulas (`formula.rs`): `+ - * / ^`, unary minus, parentheses, `sin cos tan atan2
//! sqrt exp tanh abs`, numbers (angles may carry `deg` or `rad`), and the names above
//! plus `dt` and `pi`.

pub mod formula;
pub mod link;

use std::collections::BTreeSet;
use std::path::Path;

use serde::Deserialize;

use super::diagnostic::{closest, Diagnostic, Diagnostics};
use super::locate::{LineIndex, Locations};
use formula::Formula;

/// How a continuous system becomes the discrete map the filter steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discretisation {
    /// Forward Euler, `x + dt f(x)`, whose Jacobian is `I + dt ∂f/∂x`.
    Euler,
    /// Heun's second-order method, `x + dt/2 (f(x) + f(x + dt f(x)))`.
    Heun,
}

/// A checked state-space system.
#[derive(Clone, Debug)]
pub struct SystemModel {
    /// Identifier.
    pub name: String,
    /// The file, as labelled.
    pub source: String,
    /// The file's text (its digest goes into the generated header).
    pub source_text: String,
    /// `None` for a discrete system; the method of a continuous one.
    pub continuous: Option<Discretisation>,
    /// Filter period `dt` (s).
    pub period: f64,
    /// State names, in order.
    pub states: Vec<String>,
    /// Input names, in order.
    pub inputs: Vec<String>,
    /// Measurement names, in order.
    pub measurements: Vec<String>,
    /// Parameters: name, value, whether it stays a runtime argument.
    pub parameters: Vec<(String, f64, bool)>,
    /// Helper formulas, in dependency order.
    pub definitions: Vec<(String, Formula)>,
    /// The dynamics, one per state, in state order.
    pub dynamics: Vec<Formula>,
    /// The measurement functions, one per measurement, in measurement order.
    pub measurement: Vec<Formula>,
    /// Whether `∂f/∂u` is generated too.
    pub input_jacobian: bool,
    /// The link model the parameters were read from, if any.
    pub link_model: Option<LinkModelRef>,
}

/// The link model (and patient) a system's parameters come from, for the generated
/// header and for build scripts' `rerun-if-changed`.
#[derive(Clone, Debug)]
pub struct LinkModelRef {
    /// The model file, as labelled.
    pub source: String,
    /// SHA-256 of the model file, hex.
    pub sha256: String,
    /// The model file, as a path to open.
    pub path: std::path::PathBuf,
    /// The patient, when the model takes one.
    pub patient: Option<super::PatientRef>,
    /// The patient file, as a path to open.
    pub patient_path: Option<std::path::PathBuf>,
    /// Each parameter read from the model: (name, reference as written).
    pub references: Vec<(String, String)>,
    /// The model, for the formulas' references to its coordinate-dependent quantities.
    pub model: super::Model,
    /// The system's names (states or inputs) of the model's joint coordinates, rates
    /// and accelerations, in the model's coordinate order (empty: not given).
    pub coordinates: [Vec<String>; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkModelDesc {
    model: String,
    patient: Option<String>,
    coordinates: Option<Vec<String>>,
    rates: Option<Vec<String>>,
    accelerations: Option<Vec<String>>,
}

/// Names a formula may use besides the system's own.
pub const BUILTIN_NAMES: [&str; 2] = ["dt", "pi"];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SystemFile {
    name: String,
    kind: String,
    period: f64,
    discretisation: Option<String>,
    states: Vec<String>,
    inputs: Option<Vec<String>>,
    measurements: Vec<String>,
    parameters: Option<serde_yaml::Mapping>,
    runtime_parameters: Option<Vec<String>>,
    definitions: Option<serde_yaml::Mapping>,
    dynamics: serde_yaml::Mapping,
    measurement: serde_yaml::Mapping,
    input_jacobian: Option<bool>,
    link_model: Option<LinkModelDesc>,
}

/// Reads the system description at `path`.
///
/// # Errors
/// Every problem of the file, positioned.
pub fn load_system(path: &Path) -> Result<SystemModel, Diagnostics> {
    let label = path.display().to_string();
    let text = super::read(path, "system")?;
    let base = path.parent().unwrap_or(Path::new(""));
    let mut system = parse_system_in(&label, &text, base)?;
    system.source = super::project_label(path);
    Ok(system)
}

/// [`load_system`] on text already read, labelled `source` (a `link_model:` is read
/// relative to the working directory).
///
/// # Errors
/// As [`load_system`].
pub fn parse_system(source: &str, text: &str) -> Result<SystemModel, Diagnostics> {
    parse_system_in(source, text, Path::new(""))
}

/// [`parse_system`] with `base` resolving the `link_model:` paths.
///
/// # Errors
/// As [`load_system`].
pub fn parse_system_in(source: &str, text: &str, base: &Path) -> Result<SystemModel, Diagnostics> {
    let text = super::without_bom(text);
    super::nesting_guard(source, text)?;
    if let Err(e) = serde_yaml::from_str::<serde::de::IgnoredAny>(text) {
        return Err(Diagnostics(vec![super::diagnostic::from_serde(
            source, text, &e, true, "system",
        )]));
    }
    let file: SystemFile = serde_yaml::from_str(text).map_err(|e| {
        Diagnostics(vec![super::diagnostic::from_serde(
            source, text, &e, false, "system",
        )])
    })?;
    let loc = Locations::index(text);
    let lines = LineIndex::new(text);
    let mut c = Checker {
        source,
        loc: &loc,
        lines: &lines,
        diags: Vec::new(),
        link: None,
    };
    // The link model first: the parameters may read it.
    let linked = match &file.link_model {
        None => None,
        Some(l) => {
            let model_path = super::tidy(&base.join(&l.model));
            let patient_path = l.patient.as_ref().map(|p| super::tidy(&base.join(p)));
            match super::load(&model_path, patient_path.as_deref()) {
                Ok(loaded) => Some((loaded, model_path)),
                Err(Diagnostics(d)) => {
                    let first = d.iter().find(|x| x.is_error()).map_or_else(
                        || "it has errors".to_string(),
                        |x| {
                            if x.line == 0 {
                                x.label.clone().unwrap_or_else(|| x.message.clone())
                            } else {
                                format!("{}:{}:{}: {}", x.file, x.line, x.column, x.message)
                            }
                        },
                    );
                    c.error(
                        "link_model.model",
                        format!("the link model cannot be read: {}", crate::text::bounded(&first, 200)),
                        format!("{}: `model:` and `patient:` are relative to the system file's directory", model_path.display()),
                    );
                    return Err(Diagnostics(c.diags));
                }
            }
        }
    };
    let system = c.system(&file, text, linked);
    let mut diags = c.diags;
    diags.sort_by_key(|d| (d.line, d.column));
    match system {
        Some(s) if !diags.iter().any(Diagnostic::is_error) => Ok(s),
        _ => Err(Diagnostics(diags)),
    }
}

struct Checker<'a> {
    source: &'a str,
    loc: &'a Locations,
    lines: &'a LineIndex<'a>,
    diags: Vec<Diagnostic>,
    /// The link model formulas may name quantities of, and whether its rates and
    /// accelerations are given.
    link: Option<(super::Model, bool, bool)>,
}

impl Checker<'_> {
    fn at(
        &self,
        line: usize,
        column: usize,
        path: &str,
        message: String,
        label: String,
    ) -> Diagnostic {
        let mut d =
            Diagnostic::error(self.source, "", line, column, path, message).with_label(label);
        d.source_line = self.lines.line(line).map(str::to_string);
        d
    }

    fn error(&mut self, path: &str, message: impl Into<String>, label: impl Into<String>) {
        let pos = self.loc.value(path);
        let d = self.at(pos.line, pos.column, path, message.into(), label.into());
        self.diags.push(d);
    }

    fn error_at_key(&mut self, path: &str, message: impl Into<String>, label: impl Into<String>) {
        let pos = self.loc.key(path);
        let d = self.at(pos.line, pos.column, path, message.into(), label.into());
        self.diags.push(d);
    }

    /// A list of distinct identifiers, none reserved or already `taken`.
    fn names(&mut self, path: &str, list: &[String], taken: &mut BTreeSet<String>) -> bool {
        let mut ok = true;
        for (i, n) in list.iter().enumerate() {
            let p = format!("{path}[{i}]");
            if !crate::text::is_identifier(n) || crate::text::is_keyword(n) {
                self.error(&p, format!("`{}` is not a name", crate::text::bounded(n, 40)), "expected ASCII letters, digits and `_`, not starting with a digit, not a Rust keyword");
                ok = false;
            } else if BUILTIN_NAMES.contains(&n.as_str())
                || formula::Func::ALL.iter().any(|(f, _)| f == n)
            {
                self.error(
                    &p,
                    format!("`{n}` is reserved"),
                    "expected a name other than `dt`, `pi` and the functions",
                );
                ok = false;
            } else if !taken.insert(n.clone()) {
                self.error(
                    &p,
                    format!("`{n}` is named twice"),
                    "expected every state, input, parameter and definition to have its own name",
                );
                ok = false;
            }
        }
        ok
    }

    /// The text of a mapping entry's formula (a string or a number).
    fn formula_text(&mut self, path: &str, v: &serde_yaml::Value) -> Option<String> {
        match v {
            serde_yaml::Value::String(s) => Some(s.clone()),
            serde_yaml::Value::Number(n) => Some(n.to_string()),
            _ => {
                self.error(
                    path,
                    "not a formula",
                    "expected a formula (text) or a number",
                );
                None
            }
        }
    }

    /// Parses the formula at `path` and checks its names against `known`.
    fn formula(
        &mut self,
        path: &str,
        text: &str,
        known: &BTreeSet<String>,
        what: &str,
    ) -> Option<Formula> {
        self.formula_with(path, text, known, what, &BTreeSet::new())
    }

    /// [`Checker::formula`], with the names of `later` definitions explained.
    fn formula_with(
        &mut self,
        path: &str,
        text: &str,
        known: &BTreeSet<String>,
        what: &str,
        later: &BTreeSet<String>,
    ) -> Option<Formula> {
        let pos = self.loc.value(path);
        // A quoted scalar starts one column before its text.
        let quoted = self
            .lines
            .line(pos.line)
            .and_then(|l| l.chars().nth(pos.column.saturating_sub(1)))
            .is_some_and(|c| c == '"' || c == '\'');
        let single_line = !text.contains('\n');
        let column = |offset: usize| {
            if single_line {
                pos.column + usize::from(quoted) + offset
            } else {
                pos.column
            }
        };
        match formula::parse(text) {
            Err(e) => {
                let d = self.at(
                    pos.line,
                    column(e.offset),
                    path,
                    "invalid formula".into(),
                    e.message,
                );
                self.diags.push(d);
                None
            }
            Ok(f) => {
                let mut ok = true;
                for (name, offset) in f.names() {
                    if known.contains(name) || BUILTIN_NAMES.contains(&name) {
                        continue;
                    }
                    if name.contains('.') {
                        let why = match &self.link {
                            None => Err("expected a name of the system: a dotted name reads a link model, and this system has no `link_model:`".to_string()),
                            Some((model, rates, accelerations)) => link::formula_quantity(model, name).and_then(|q| match q {
                                link::FormulaQuantity::Point(_, link::PointMotion::Velocity, _) if !*rates => Err("a velocity needs the link model's `rates:`".into()),
                                link::FormulaQuantity::Point(_, link::PointMotion::Acceleration, _) if !(*rates && *accelerations) => Err("an acceleration needs the link model's `rates:` and `accelerations:`".into()),
                                _ => Ok(()),
                            }),
                        };
                        if let Err(why) = why {
                            let d = self.at(
                                pos.line,
                                column(offset),
                                path,
                                format!(
                                    "`{}` is not a quantity of the link model",
                                    crate::text::bounded(name, 60)
                                ),
                                why,
                            );
                            self.diags.push(d);
                            ok = false;
                        }
                        continue;
                    }
                    let near = closest(name, known.iter().map(String::as_str).chain(BUILTIN_NAMES));
                    let mut d = self.at(
                        pos.line,
                        column(offset),
                        path,
                        format!("unknown name `{}`", crate::text::bounded(name, 40)),
                        format!("expected {what}"),
                    );
                    if later.contains(name) {
                        d = d.with_help(format!("`{name}` is defined further down: a definition sees only those above it"));
                    } else if let Some(n) = near {
                        d = d.with_help(format!("did you mean `{n}`?"));
                    }
                    self.diags.push(d);
                    ok = false;
                }
                ok.then_some(f)
            }
        }
    }

    /// Entries of a mapping whose keys must be exactly `expected`, in that order.
    fn per_name(
        &mut self,
        section: &str,
        noun: &str,
        map: &serde_yaml::Mapping,
        expected: &[String],
        known: &BTreeSet<String>,
        what: &str,
    ) -> Option<Vec<Formula>> {
        let mut out: Vec<Option<Formula>> = vec![None; expected.len()];
        let mut ok = true;
        for (k, v) in map {
            let Some(key) = k.as_str() else {
                self.error(section, "a key is not a name", "expected names as keys");
                ok = false;
                continue;
            };
            let p = format!("{section}.{key}");
            let Some(i) = expected.iter().position(|e| e == key) else {
                let near = closest(key, expected.iter().map(String::as_str));
                let pos = self.loc.key(&p);
                let mut d = self.at(
                    pos.line,
                    pos.column,
                    &p,
                    format!("`{}` is not a {noun}", crate::text::bounded(key, 40)),
                    format!("expected one of {}", expected.join(", ")),
                );
                if let Some(n) = near {
                    d = d.with_help(format!("did you mean `{n}`?"));
                }
                self.diags.push(d);
                ok = false;
                continue;
            };
            let Some(text) = self.formula_text(&p, v) else {
                ok = false;
                continue;
            };
            match self.formula(&p, &text, known, what) {
                Some(f) => out[i] = Some(f),
                None => ok = false,
            }
        }
        let missing: Vec<&str> = expected
            .iter()
            .zip(&out)
            .filter(|(_, f)| f.is_none())
            .map(|(n, _)| n.as_str())
            .filter(|n| !map.contains_key(*n))
            .collect();
        if !missing.is_empty() {
            self.error_at_key(
                section,
                format!(
                    "no formula for {}",
                    missing
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                format!("expected one formula for each of {}", expected.join(", ")),
            );
            ok = false;
        }
        if !ok {
            return None;
        }
        out.into_iter().collect()
    }

    fn system(
        &mut self,
        f: &SystemFile,
        text: &str,
        linked: Option<(super::Loaded, std::path::PathBuf)>,
    ) -> Option<SystemModel> {
        let mut ok = true;
        if !crate::text::is_identifier(&f.name)
            || crate::text::is_keyword(&f.name)
            || crate::text::RESERVED_MODEL_NAMES.contains(&f.name.as_str())
        {
            self.error("name", "system name cannot be used", "expected an identifier that is not a keyword or a reserved name (it names the generated module)");
            ok = false;
        }
        let continuous = match (f.kind.as_str(), f.discretisation.as_deref()) {
            ("discrete", None) => Some(None),
            ("discrete", Some(_)) => {
                self.error(
                    "discretisation",
                    "a discrete system is not discretised",
                    "expected no `discretisation:` with `kind: discrete`",
                );
                None
            }
            ("continuous", None | Some("euler")) => Some(Some(Discretisation::Euler)),
            ("continuous", Some("heun")) => Some(Some(Discretisation::Heun)),
            ("continuous", Some(other)) => {
                self.error(
                    "discretisation",
                    format!(
                        "unknown discretisation `{}`",
                        crate::text::bounded(other, 40)
                    ),
                    "expected `euler` (first order) or `heun` (second order)",
                );
                None
            }
            (other, _) => {
                self.error(
                    "kind",
                    format!("unknown system kind `{}`", crate::text::bounded(other, 40)),
                    "expected `discrete` or `continuous`",
                );
                None
            }
        };
        if !(f.period.is_finite() && f.period > 0.0 && f.period <= 10.0) {
            self.error(
                "period",
                "period is out of range",
                format!(
                    "expected a period above 0 and at most 10 s, found {}",
                    f.period
                ),
            );
            ok = false;
        }
        let mut taken = BTreeSet::new();
        let inputs = f.inputs.clone().unwrap_or_default();
        ok &= self.names("states", &f.states, &mut taken);
        ok &= self.names("inputs", &inputs, &mut taken);
        // The link model's coordinates, rates and accelerations: states or inputs, one
        // per joint coordinate.
        let mut coordinates: [Vec<String>; 3] = Default::default();
        if let (Some(desc), Some((loaded, _))) = (&f.link_model, &linked) {
            let dof = loaded.model.dof();
            let lists = [
                ("coordinates", &desc.coordinates),
                ("rates", &desc.rates),
                ("accelerations", &desc.accelerations),
            ];
            for (k, (key, list)) in lists.into_iter().enumerate() {
                let Some(list) = list else { continue };
                let path = format!("link_model.{key}");
                if list.len() != dof {
                    self.error(
                        &path,
                        format!("not one name per coordinate of `{}`", loaded.model.name),
                        format!(
                            "expected {dof} names (states or inputs), in the order {}",
                            loaded.model.joint_names().join(", ")
                        ),
                    );
                    ok = false;
                    continue;
                }
                for (i, n) in list.iter().enumerate() {
                    if !f.states.contains(n) && !inputs.contains(n) {
                        self.error(
                            &format!("{path}[{i}]"),
                            format!(
                                "`{}` is not a state or an input",
                                crate::text::bounded(n, 40)
                            ),
                            "expected the name of a state or an input of this system",
                        );
                        ok = false;
                    }
                }
                coordinates[k] = list.clone();
            }
            if !coordinates[0].is_empty() {
                self.link = Some((
                    loaded.model.clone(),
                    !coordinates[1].is_empty(),
                    !coordinates[2].is_empty(),
                ));
            } else if desc.rates.is_some() || desc.accelerations.is_some() {
                self.error_at_key(
                    "link_model",
                    "rates without coordinates",
                    "expected `coordinates:` too",
                );
                ok = false;
            }
        }
        if f.states.is_empty() {
            self.error("states", "no states", "expected at least one state");
            ok = false;
        }
        if f.measurements.is_empty() {
            self.error(
                "measurements",
                "no measurements",
                "expected at least one measurement",
            );
            ok = false;
        }
        let mut labels = BTreeSet::new();
        ok &= self.names("measurements", &f.measurements, &mut labels);
        // Parameters: numbers; some kept as runtime arguments.
        let runtime: Vec<String> = f.runtime_parameters.clone().unwrap_or_default();
        let mut parameters = Vec::new();
        let mut names = Vec::new();
        let mut references = Vec::new();
        for (k, v) in f.parameters.iter().flatten() {
            let Some(key) = k.as_str() else {
                self.error(
                    "parameters",
                    "a key is not a name",
                    "expected names as keys",
                );
                ok = false;
                continue;
            };
            names.push(key.to_string());
            let path = format!("parameters.{key}");
            let value = match (v, &linked) {
                (serde_yaml::Value::String(r), Some((l, _))) => match link::resolve(&l.model, r) {
                    Ok((_, x)) => {
                        references.push((key.to_string(), r.trim().to_string()));
                        Some(x)
                    }
                    Err(why) => {
                        self.error(&path, "not a quantity of the link model", why);
                        ok = false;
                        continue;
                    }
                },
                (serde_yaml::Value::String(_), None) => {
                    self.error(
                        &path,
                        "a reference without a link model",
                        "expected a number, or `link_model:` naming the model this reference reads",
                    );
                    ok = false;
                    continue;
                }
                _ => v.as_f64(),
            };
            match value.filter(|x| x.is_finite() && x.abs() <= 1e9) {
                Some(x) => {
                    parameters.push((key.to_string(), x, runtime.contains(&key.to_string())))
                }
                None => {
                    self.error(
                        &path,
                        "not a number",
                        "expected a finite number of at most 1e9 in size",
                    );
                    ok = false;
                }
            }
        }
        // Names first as a list (positions of keys), then duplicates.
        for n in &names {
            if !crate::text::is_identifier(n)
                || crate::text::is_keyword(n)
                || BUILTIN_NAMES.contains(&n.as_str())
                || formula::Func::ALL.iter().any(|(f, _)| f == n)
            {
                self.error_at_key(
                    &format!("parameters.{n}"),
                    format!(
                        "`{}` cannot be a parameter's name",
                        crate::text::bounded(n, 40)
                    ),
                    "expected an identifier other than `dt`, `pi`, the functions and Rust keywords",
                );
                ok = false;
            } else if !taken.insert(n.clone()) {
                self.error_at_key(
                    &format!("parameters.{n}"),
                    format!("`{n}` is named twice"),
                    "expected every state, input, parameter and definition to have its own name",
                );
                ok = false;
            }
        }
        for (i, r) in runtime.iter().enumerate() {
            if !names.contains(r) {
                self.error(
                    &format!("runtime_parameters[{i}]"),
                    format!("`{}` is not a parameter", crate::text::bounded(r, 40)),
                    "expected a name of `parameters:`",
                );
                ok = false;
            }
        }
        // Definitions, each seeing the ones before it.
        let mut definitions = Vec::new();
        let mut later: BTreeSet<String> = f
            .definitions
            .iter()
            .flatten()
            .filter_map(|(k, _)| k.as_str().map(str::to_string))
            .collect();
        for (k, v) in f.definitions.iter().flatten() {
            let Some(key) = k.as_str() else {
                self.error(
                    "definitions",
                    "a key is not a name",
                    "expected names as keys",
                );
                ok = false;
                continue;
            };
            let p = format!("definitions.{key}");
            if !crate::text::is_identifier(key)
                || crate::text::is_keyword(key)
                || BUILTIN_NAMES.contains(&key)
                || formula::Func::ALL.iter().any(|(f, _)| *f == key)
            {
                self.error_at_key(
                    &p,
                    format!(
                        "`{}` cannot be a definition's name",
                        crate::text::bounded(key, 40)
                    ),
                    "expected an identifier other than `dt`, `pi`, the functions and Rust keywords",
                );
                ok = false;
                continue;
            }
            if taken.contains(key) {
                self.error_at_key(
                    &p,
                    format!("`{key}` is named twice"),
                    "expected every state, input, parameter and definition to have its own name",
                );
                ok = false;
                continue;
            }
            later.remove(key);
            let Some(t) = self.formula_text(&p, v) else {
                ok = false;
                continue;
            };
            match self.formula_with(
                &p,
                &t,
                &taken,
                "a state, an input, a parameter, an earlier definition, `dt` or `pi`",
                &later,
            ) {
                Some(formula) => definitions.push((key.to_string(), formula)),
                None => ok = false,
            }
            taken.insert(key.to_string());
        }
        let what = "a state, an input, a parameter, a definition, `dt` or `pi`";
        let dynamics = self.per_name("dynamics", "state", &f.dynamics, &f.states, &taken, what);
        let measurement = self.per_name(
            "measurement",
            "measurement",
            &f.measurement,
            &f.measurements,
            &taken,
            what,
        );
        let (Some(continuous), Some(dynamics), Some(measurement), true) =
            (continuous, dynamics, measurement, ok)
        else {
            return None;
        };
        Some(SystemModel {
            name: f.name.clone(),
            source: self.source.to_string(),
            source_text: text.to_string(),
            continuous,
            period: f.period,
            states: f.states.clone(),
            inputs,
            measurements: f.measurements.clone(),
            parameters,
            definitions,
            dynamics,
            measurement,
            input_jacobian: f.input_jacobian.unwrap_or(false),
            link_model: linked.map(|(l, path)| LinkModelRef {
                coordinates: coordinates.clone(),
                model: l.model.clone(),
                source: l.model.source.clone(),
                sha256: crate::text::sha256_hex(l.model.source_text.as_bytes()),
                path,
                patient: l.model.patient.clone(),
                patient_path: l.patient_file.clone(),
                references,
            }),
        })
    }
}
