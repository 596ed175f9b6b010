//! `exodyn eval`: the model's dynamics at given states, derived for the model and its
//! patient and compiled in the process (`exodyn-jit`, the simulator's fast path), with
//! no build.
//!
//! Input: a JSON list of objects with keys `q`, `qd` (required), `qdd`, `tau` (optional),
//! each an array of N numbers in joint order. Output: a JSON list with one object per
//! state and exactly the keys, in this order, `com`, `com_jacobian`, `coriolis`,
//! `forward_dynamics`, `gravity`, `inverse_dynamics`, `mass_matrix`, `nonlinear`,
//! `total_mass` (`inverse_dynamics` is `null` without `qdd`, `forward_dynamics` without
//! `tau`).
//!
//! Bad input writes nothing: [`Evaluator::write_to_memory`] builds the output in memory
//! in one pass, up to a bound; above it, [`Evaluator::check`] reads the list and
//! evaluates every state, then [`Evaluator::write`] reads it again and writes each
//! result as it is computed, in constant memory. Inputs up to 64 MiB are parsed from
//! memory, larger ones streamed one state at a time.

use std::fmt;
use std::io::{Read, Write};

use serde::de::{self, Deserializer as _, SeqAccess, Visitor};
use serde::Deserialize;
use serde_json::ser::{CompactFormatter, Formatter as _};

use exodyn_codegen::description::{Model, QuantityKind};
use exodyn_codegen::emit::{Function, Input};
use exodyn_codegen::mechanics::{Derivation, DerivationError, FunctionId};
use exodyn_codegen::symbolic::Quantity;
use exodyn_jit::JitFunction;

/// One input state.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
}

/// Why evaluation failed.
#[derive(Debug)]
pub enum EvalError {
    /// The states file is not valid JSON of the expected shape.
    Input {
        /// File label.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A state has the wrong number of entries.
    Length {
        /// File label.
        file: String,
        /// Index of the state.
        state: usize,
        /// The key.
        key: &'static str,
        /// Entries found.
        found: usize,
        /// Entries expected (the model's degrees of freedom).
        expected: usize,
    },
    /// The dynamics are not finite at a state (it is too large, or `M` is singular there).
    NotFinite {
        /// File label.
        file: String,
        /// Index of the state.
        state: usize,
        /// The output key.
        key: &'static str,
    },
    /// Reading the states or writing the results failed.
    Io(std::io::Error),
    /// The model's functions could not be compiled on this machine.
    Compile(String),
    /// The model cannot be derived.
    Derivation(DerivationError),
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Input {
                file,
                line,
                column,
                message,
            } => write!(
                f,
                "error: invalid states file\n  --> {}:{line}:{column}\n   = {message}\n   = help: expected a JSON list of objects with keys `q`, `qd` and optionally `qdd`, `tau`",
                exodyn_codegen::text::one_line(file)
            ),
            EvalError::Length {
                file,
                state,
                key,
                found,
                expected,
            } => write!(
                f,
                "error: state {state} of {}: `{key}` has {found} entries, expected {expected} (one per joint)",
                exodyn_codegen::text::one_line(file)
            ),
            EvalError::NotFinite { file, state, key } => write!(
                f,
                "error: state {state} of {}: `{key}` is not finite there\n   = help: the state is too large for the model (or its mass matrix is singular); JSON cannot hold infinities",
                exodyn_codegen::text::one_line(file)
            ),
            EvalError::Io(e) => write!(f, "error: {e}"),
            EvalError::Compile(e) => write!(f, "error: cannot compile the model here: {e}"),
            EvalError::Derivation(DerivationError::Symbolic(e)) => {
                write!(f, "internal error: {e}; please report it")
            }
            EvalError::Derivation(e) => write!(f, "error: {e}"),
        }
    }
}

impl std::error::Error for EvalError {}

impl From<DerivationError> for EvalError {
    fn from(e: DerivationError) -> Self {
        EvalError::Derivation(e)
    }
}

/// The error of a malformed states file, positions 1-based.
fn input_error(file: &str, e: &serde_json::Error) -> EvalError {
    let mut message = e.to_string();
    let at = format!(" at line {} column {}", e.line(), e.column());
    if let Some(i) = message.find(&at) {
        message.replace_range(i..i + at.len(), "");
    }
    EvalError::Input {
        file: file.into(),
        line: e.line().max(1),
        column: e.column().max(1),
        message,
    }
}

/// Inputs up to this size are read into memory and parsed from the slice (several times
/// faster than through `Read`); larger ones are streamed.
const IN_MEMORY: u64 = 64 * 1024 * 1024;

/// Calls `each` on every state of the JSON list read from `input`, one at a time.
fn for_each_state<R: Read>(
    file: &str,
    input: R,
    mut each: impl FnMut(usize, State) -> Result<(), EvalError>,
) -> Result<usize, EvalError> {
    let mut head = Vec::new();
    let mut input = input;
    (&mut input)
        .take(IN_MEMORY)
        .read_to_end(&mut head)
        .map_err(EvalError::Io)?;
    let result = if (head.len() as u64) < IN_MEMORY {
        drive(&mut serde_json::Deserializer::from_slice(&head), &mut each)
    } else {
        let rest = std::io::BufReader::new(head.as_slice().chain(input));
        drive(&mut serde_json::Deserializer::from_reader(rest), &mut each)
    };
    result.map_err(|e| match e {
        Stop::Each(e) => e,
        Stop::Json(e) => match e.classify() {
            serde_json::error::Category::Io => EvalError::Io(std::io::Error::other(e.to_string())),
            _ => input_error(file, &e),
        },
    })
}

/// Why reading the list stopped: the callback failed, or the JSON did.
enum Stop {
    Each(EvalError),
    Json(serde_json::Error),
}

fn drive<'de, R: serde_json::de::Read<'de>>(
    de: &mut serde_json::Deserializer<R>,
    each: &mut impl FnMut(usize, State) -> Result<(), EvalError>,
) -> Result<usize, Stop> {
    struct Each<'a, F> {
        each: &'a mut F,
        failure: &'a mut Option<EvalError>,
    }
    impl<'de, F: FnMut(usize, State) -> Result<(), EvalError>> Visitor<'de> for Each<'_, F> {
        type Value = usize;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a list of states")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<usize, A::Error> {
            let mut k = 0;
            while let Some(state) = seq.next_element::<State>()? {
                if let Err(e) = (self.each)(k, state) {
                    *self.failure = Some(e);
                    return Err(de::Error::custom("stopped"));
                }
                k += 1;
            }
            Ok(k)
        }
    }
    let mut failure = None;
    let result = de.deserialize_seq(Each {
        each,
        failure: &mut failure,
    });
    if let Some(f) = failure {
        return Err(Stop::Each(f));
    }
    result
        .and_then(|n| de.end().map(|()| n))
        .map_err(Stop::Json)
}

fn check_lengths(file: &str, n: usize, k: usize, s: &State) -> Result<(), EvalError> {
    let checks = [
        ("q", Some(&s.q)),
        ("qd", Some(&s.qd)),
        ("qdd", s.qdd.as_ref()),
        ("tau", s.tau.as_ref()),
    ];
    for (key, v) in checks {
        if let Some(v) = v.filter(|v| v.len() != n) {
            return Err(EvalError::Length {
                file: file.into(),
                state: k,
                key,
                found: v.len(),
                expected: n,
            });
        }
    }
    Ok(())
}

/// The functions `exodyn eval` reports, in the order of the output keys.
const REPORTED: [(&str, FunctionId); 9] = [
    ("mass_matrix", FunctionId::MassMatrix),
    ("coriolis", FunctionId::Coriolis),
    ("gravity", FunctionId::Gravity),
    ("nonlinear", FunctionId::NonlinearEffects),
    ("inverse_dynamics", FunctionId::InverseDynamics),
    ("forward_dynamics", FunctionId::ForwardDynamics),
    ("com", FunctionId::CentreOfMass),
    ("com_jacobian", FunctionId::ComJacobian),
    ("total_mass", FunctionId::TotalMass),
];
const INVERSE: usize = 4;
const FORWARD: usize = 5;

/// The output objects, written as `serde_json::to_string_pretty` of the whole list writes
/// them (two-space indentation, keys in alphabetical order as a JSON map prints them,
/// numbers by serde_json's own formatter), straight into a byte buffer.
struct Json(Vec<u8>);

impl Json {
    fn number(&mut self, x: f64) {
        // Writing into a Vec cannot fail.
        let _ = CompactFormatter.write_f64(&mut self.0, x);
    }

    /// `"key": ` at the object's key indentation, after a comma unless it is the first.
    fn key(&mut self, key: &str, first: bool) {
        self.0
            .extend_from_slice(if first { b"\n    \"" } else { b",\n    \"" });
        self.0.extend_from_slice(key.as_bytes());
        self.0.extend_from_slice(b"\": ");
    }

    /// A list of numbers whose items are indented by `indent` spaces.
    fn list(&mut self, values: &[f64], indent: usize) {
        const SPACES: &[u8; 16] = b"                ";
        let pad = &SPACES[..indent.min(16)];
        self.0.push(b'[');
        for (i, &v) in values.iter().enumerate() {
            self.0
                .extend_from_slice(if i == 0 { b"\n" } else { b",\n" });
            self.0.extend_from_slice(pad);
            self.number(v);
        }
        if !values.is_empty() {
            self.0.push(b'\n');
            self.0.extend_from_slice(&pad[2..]);
        }
        self.0.push(b']');
    }

    fn vector(&mut self, key: &str, values: Option<&[f64]>, first: bool) {
        self.key(key, first);
        match values {
            Some(v) => self.list(v, 6),
            None => self.0.extend_from_slice(b"null"),
        }
    }

    /// A row-major matrix of `columns` columns as a list of rows.
    fn matrix(&mut self, key: &str, values: &[f64], columns: usize) {
        self.key(key, false);
        self.0.push(b'[');
        for (i, row) in values.chunks(columns.max(1)).enumerate() {
            self.0
                .extend_from_slice(if i == 0 { b"\n      " } else { b",\n      " });
            self.list(row, 8);
        }
        if !values.is_empty() {
            self.0.extend_from_slice(b"\n    ");
        }
        self.0.push(b']');
    }
}

/// A model's reported functions, compiled once as one function (so that the sines and
/// cosines, the link poses and velocities they share are computed once per state) and
/// evaluated at any number of states.
pub struct Evaluator {
    dof: usize,
    function: JitFunction,
    /// Where each reported output lies in the function's one output, in [`REPORTED`]
    /// order.
    ranges: Vec<std::ops::Range<usize>>,
    params: Vec<f64>,
}

impl Evaluator {
    /// Derives the reported functions of `model` (with its patient's values of any
    /// symbolic parameters) and compiles them.
    ///
    /// # Errors
    /// [`EvalError::Derivation`] when the model cannot be derived, [`EvalError::Compile`]
    /// when its functions cannot be compiled on this machine.
    pub fn new(model: &Model) -> Result<Evaluator, EvalError> {
        let mut m = model.clone();
        m.quantities = vec![
            QuantityKind::CentreOfMass,
            QuantityKind::CentreOfMassJacobian,
            QuantityKind::MassMatrix,
            QuantityKind::Coriolis,
            QuantityKind::Gravity,
            QuantityKind::InverseDynamics,
            QuantityKind::ForwardDynamics,
        ];
        let d = Derivation::new(&m)?;
        let mut entries = Vec::new();
        let mut ranges = Vec::new();
        for (_, id) in &REPORTED {
            let f = match id {
                FunctionId::ForwardDynamics => d.forward_dynamics(),
                id => d.function(id),
            };
            let f = f.ok_or_else(|| {
                EvalError::Compile(format!("the derivation has no `{}`", id.name()))
            })?;
            let start = entries.len();
            entries.extend(f.roots());
            ranges.push(start..entries.len());
        }
        let mut inputs = vec![
            Input::array("q", d.q.clone()),
            Input::array("qd", d.qd.clone()),
            Input::array("qdd", d.qdd.clone()),
            Input::array("tau", d.tau.clone()),
        ];
        if !d.params.is_empty() {
            inputs.push(Input::array("p", d.params.clone()));
        }
        let combined = Function {
            name: "reported".into(),
            doc: "Every output of `exodyn eval`, one after the other.".into(),
            inputs,
            outputs: vec![Quantity::vector("all", entries)],
        };
        let compiled = exodyn_jit::compile(&d.graph, &[combined])
            .map_err(|e| EvalError::Compile(e.to_string()))?;
        let function = compiled
            .functions()
            .first()
            .cloned()
            .ok_or_else(|| EvalError::Compile("nothing was compiled".into()))?;
        Ok(Evaluator {
            dof: model.dof(),
            function,
            ranges,
            params: model.parameter_values(),
        })
    }

    /// Evaluates every state of the JSON list read from `input` (labelled `file`),
    /// writing nothing; returns how many it holds.
    ///
    /// # Errors
    /// [`EvalError::Input`] with the line and column of malformed JSON,
    /// [`EvalError::Length`] for an array of the wrong length, [`EvalError::NotFinite`]
    /// for a state where the dynamics are not finite.
    pub fn check<R: Read>(&self, file: &str, input: R) -> Result<usize, EvalError> {
        self.run(file, input, None::<&mut std::io::Sink>)
    }

    /// Evaluates every state of the JSON list read from `input` (labelled `file`),
    /// writing the output list to `out` one state at a time (pretty-printed, the same
    /// bytes as `serde_json::to_string_pretty` of the whole list, and a newline).
    ///
    /// # Errors
    /// As [`Evaluator::check`], plus write failures; results already written stay
    /// written, so call [`Evaluator::check`] first to fail before writing anything.
    pub fn write<R: Read, W: Write>(
        &self,
        file: &str,
        input: R,
        out: &mut W,
    ) -> Result<usize, EvalError> {
        self.run(file, input, Some(out))
    }

    /// Evaluates every state of the JSON list read from `input` and returns the output
    /// [`Evaluator::write`] would write, built in memory in one pass; `Ok(None)` when it
    /// would exceed `limit` bytes (then use [`Evaluator::check`] and
    /// [`Evaluator::write`], which take constant memory).
    ///
    /// # Errors
    /// As [`Evaluator::check`].
    pub fn write_to_memory<R: Read>(
        &self,
        file: &str,
        input: R,
        limit: usize,
    ) -> Result<Option<Vec<u8>>, EvalError> {
        let mut out = Bounded {
            bytes: Vec::new(),
            limit,
            full: false,
        };
        match self.run(file, input, Some(&mut out)) {
            Ok(_) => Ok(Some(out.bytes)),
            Err(_) if out.full => Ok(None),
            Err(e) => Err(e),
        }
    }

    fn run<R: Read, W: Write>(
        &self,
        file: &str,
        input: R,
        mut out: Option<&mut W>,
    ) -> Result<usize, EvalError> {
        let n = self.dof;
        let zeros = vec![0.0; n];
        let mut all = vec![0.0; self.ranges.last().map_or(0, |r| r.end)];
        let mut json = Json(Vec::new());
        let mut first = true;
        let count = for_each_state(file, input, |k, s| {
            check_lengths(file, n, k, &s)?;
            let qdd = s.qdd.as_deref().unwrap_or(&zeros);
            let tau = s.tau.as_deref().unwrap_or(&zeros);
            let args: [&[f64]; 5] = [&s.q, &s.qd, qdd, tau, &self.params];
            let k_args = if self.params.is_empty() { 4 } else { 5 };
            self.function
                .call(&args[..k_args], &mut [all.as_mut_slice()])
                .map_err(|e| EvalError::Compile(e.to_string()))?;
            for (j, ((key, _), range)) in REPORTED.iter().zip(&self.ranges).enumerate() {
                let unused = (j == INVERSE && s.qdd.is_none()) || (j == FORWARD && s.tau.is_none());
                if !unused && !all[range.clone()].iter().all(|v| v.is_finite()) {
                    return Err(EvalError::NotFinite {
                        file: file.into(),
                        state: k,
                        key,
                    });
                }
            }
            let values: [&[f64]; 9] = std::array::from_fn(|j| &all[self.ranges[j].clone()]);
            let Some(out) = out.as_deref_mut() else {
                return Ok(());
            };
            json.0.clear();
            json.0
                .extend_from_slice(if first { b"[\n  {" } else { b",\n  {" });
            first = false;
            json.vector("com", Some(values[6]), true);
            json.matrix("com_jacobian", values[7], n);
            json.vector("coriolis", Some(values[1]), false);
            json.vector(
                "forward_dynamics",
                s.tau.is_some().then_some(values[FORWARD]),
                false,
            );
            json.vector("gravity", Some(values[2]), false);
            json.vector(
                "inverse_dynamics",
                s.qdd.is_some().then_some(values[INVERSE]),
                false,
            );
            json.matrix("mass_matrix", values[0], n);
            json.vector("nonlinear", Some(values[3]), false);
            json.key("total_mass", false);
            json.number(values[8].first().copied().unwrap_or(0.0));
            json.0.extend_from_slice(b"\n  }");
            out.write_all(&json.0).map_err(EvalError::Io)?;
            Ok(())
        })?;
        if let Some(out) = out {
            out.write_all(if first { b"[]\n" } else { b"\n]\n" })
                .map_err(EvalError::Io)?;
        }
        Ok(count)
    }
}

/// A writer into memory that refuses to grow beyond `limit` bytes.
struct Bounded {
    bytes: Vec<u8>,
    limit: usize,
    full: bool,
}

impl Write for Bounded {
    fn write(&mut self, data: &[u8]) -> std::io::Result<usize> {
        if self.bytes.len() + data.len() > self.limit {
            self.full = true;
            return Err(std::io::Error::other("the output is too large to hold"));
        }
        self.bytes.extend_from_slice(data);
        Ok(data.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The output of `exodyn eval` for a whole text, as a string (nothing on any error).
///
/// # Errors
/// As [`Evaluator::new`] and [`Evaluator::check`].
pub fn evaluate(model: &Model, file: &str, states_json: &str) -> Result<String, EvalError> {
    let evaluator = Evaluator::new(model)?;
    evaluator
        .check(file, states_json.as_bytes())
        .map_err(|e| with_hint(e, states_json))?;
    let mut out = Vec::new();
    evaluator.write(file, states_json.as_bytes(), &mut out)?;
    String::from_utf8(out).map_err(|e| EvalError::Io(std::io::Error::other(e)))
}

/// Adds the NaN/Infinity hint to a syntax error, given the text it was found in.
pub fn with_hint(e: EvalError, text: &str) -> EvalError {
    let at = match &e {
        EvalError::Input { line, column, .. } => text
            .lines()
            .nth(line.saturating_sub(1))
            .map(|l| {
                l.chars()
                    .skip(column.saturating_sub(1))
                    .take(32)
                    .collect::<String>()
            })
            .unwrap_or_default(),
        _ => return e,
    };
    with_hint_at(e, &at)
}

/// Adds the NaN/Infinity hint to a syntax error, given the text at its position.
pub fn with_hint_at(e: EvalError, at: &str) -> EvalError {
    match e {
        EvalError::Input {
            file,
            line,
            column,
            message,
        } => {
            let token = at.trim_start_matches(['-', '+']);
            let hint = ["NaN", "nan", "Infinity", "inf", "Inf"]
                .iter()
                .any(|t| token.starts_with(t));
            let message = if hint && !message.contains("not JSON numbers") {
                format!("{message}: NaN and Infinity are not JSON numbers; give finite numbers")
            } else {
                message
            };
            EvalError::Input {
                file,
                line,
                column,
                message,
            }
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pendulum() -> Model {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../descriptions/models/two_link_pendulum.yaml");
        exodyn_codegen::load(&path, None)
            .unwrap_or_else(|d| panic!("{d}"))
            .model
    }

    #[test]
    fn the_output_is_the_pretty_json_of_the_whole_list() {
        let states = r#"[{"q": [0.1, -0.2], "qd": [0.3, 0.4]},
            {"q": [1, 2], "qd": [0, 0], "qdd": [1, -1], "tau": [0.5, 2]}]"#;
        let out = evaluate(&pendulum(), "s.json", states).expect("evaluates");
        let value: serde_json::Value = serde_json::from_str(&out).expect("JSON");
        let pretty = serde_json::to_string_pretty(&value).expect("prints") + "\n";
        assert_eq!(out, pretty);
        assert_eq!(value.as_array().map(Vec::len), Some(2));
        assert!(value[0]["inverse_dynamics"].is_null() && value[0]["forward_dynamics"].is_null());
        assert_eq!(value[1]["mass_matrix"].as_array().map(Vec::len), Some(2));
        assert_eq!(
            evaluate(&pendulum(), "s.json", "[]").expect("empty"),
            "[]\n"
        );
    }

    #[test]
    fn inverse_then_forward_dynamics_is_the_identity() {
        let states = r#"[{"q": [0.7, -0.4], "qd": [1.5, -2], "qdd": [0.25, 3]}]"#;
        let out = evaluate(&pendulum(), "s.json", states).expect("evaluates");
        let value: serde_json::Value = serde_json::from_str(&out).expect("JSON");
        let tau: Vec<f64> = serde_json::from_value(value[0]["inverse_dynamics"].clone()).unwrap();
        let again = format!(r#"[{{"q": [0.7, -0.4], "qd": [1.5, -2], "tau": {tau:?}}}]"#);
        let out = evaluate(&pendulum(), "s.json", &again).expect("evaluates");
        let value: serde_json::Value = serde_json::from_str(&out).expect("JSON");
        let qdd: Vec<f64> = serde_json::from_value(value[0]["forward_dynamics"].clone()).unwrap();
        assert!(
            (qdd[0] - 0.25).abs() < 1e-12 && (qdd[1] - 3.0).abs() < 1e-12,
            "{qdd:?}"
        );
    }
}
