//! `exodyn eval`: the model's dynamics at given states, derived for the model and its
//! patient and compiled in the process (`exodyn-jit`, the simulator's fast path), with
//! no build.
//!
//! Input: a JSON list of objects with keys `q`, `qd` (required), `qdd`, `tau` (optional),
//! each an array of N numbers in joint order. Output: a JSON list with one object per
//! state and exactly the keys `mass_matrix`, `coriolis`, `gravity`, `nonlinear`,
//! `inverse_dynamics`, `forward_dynamics`, `com`, `com_jacobian`, `total_mass`
//! (`inverse_dynamics` is `null` without `qdd`, `forward_dynamics` without `tau`).
//!
//! Both directions stream: [`Evaluator::check`] reads the list once, evaluating every
//! state and holding one at a time, [`Evaluator::write`] reads it again and writes each
//! result as it is computed, so hundreds of thousands of states take constant memory and
//! bad input writes nothing.

use std::fmt;
use std::io::{Read, Write};

use serde::de::{self, Deserializer as _, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use exodyn_codegen::description::{Model, QuantityKind};
use exodyn_codegen::mechanics::{Argument, DerivationError, FunctionId};
use exodyn_jit::plant::{JitModel, PlantError};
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

/// Calls `each` on every state of the JSON list read from `input`, one at a time.
fn for_each_state<R: Read>(
    file: &str,
    input: R,
    mut each: impl FnMut(usize, State) -> Result<(), EvalError>,
) -> Result<usize, EvalError> {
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
    let mut de = serde_json::Deserializer::from_reader(std::io::BufReader::new(input));
    let result = de.deserialize_seq(Each {
        each: &mut each,
        failure: &mut failure,
    });
    if let Some(f) = failure {
        return Err(f);
    }
    let count = result.and_then(|n| de.end().map(|()| n));
    count.map_err(|e| match e.classify() {
        serde_json::error::Category::Io => EvalError::Io(std::io::Error::other(e.to_string())),
        _ => input_error(file, &e),
    })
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

/// One output object, serialised with the keys in [`REPORTED`] order.
#[derive(Serialize)]
struct Output<'a> {
    mass_matrix: Rows<'a>,
    coriolis: &'a [f64],
    gravity: &'a [f64],
    nonlinear: &'a [f64],
    inverse_dynamics: Option<&'a [f64]>,
    forward_dynamics: Option<&'a [f64]>,
    com: &'a [f64],
    com_jacobian: Rows<'a>,
    total_mass: f64,
}

/// A row-major matrix serialised as a list of rows.
struct Rows<'a>(&'a [f64], usize);

impl Serialize for Rows<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.chunks(self.1.max(1)))
    }
}

/// A model's reported functions, compiled once and evaluated at any number of states.
pub struct Evaluator {
    dof: usize,
    functions: Vec<JitFunction>,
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
        m.lqr = None;
        let compiled = JitModel::new(&m).map_err(|e| match e {
            PlantError::Derivation(e) => EvalError::Derivation(e),
            other => EvalError::Compile(other.to_string()),
        })?;
        let functions = REPORTED
            .iter()
            .map(|(_, id)| {
                let f = match id {
                    FunctionId::ForwardDynamics => compiled.forward_dynamics(),
                    id => compiled.function(id),
                };
                f.cloned().ok_or_else(|| {
                    EvalError::Compile(format!("the derivation has no `{}`", id.name()))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Evaluator {
            dof: model.dof(),
            functions,
            params: compiled.parameter_defaults().to_vec(),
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
        self.run(file, input, None)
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

    fn run<R: Read>(
        &self,
        file: &str,
        input: R,
        mut out: Option<&mut dyn Write>,
    ) -> Result<usize, EvalError> {
        let n = self.dof;
        let zeros = vec![0.0; n];
        // One buffer per output, reused for every state.
        let mut values: Vec<Vec<f64>> = self
            .functions
            .iter()
            .map(|f| vec![0.0; f.output_lengths().iter().sum()])
            .collect();
        let mut object = Vec::new();
        let mut first = true;
        let count = for_each_state(file, input, |k, s| {
            check_lengths(file, n, k, &s)?;
            let qdd = s.qdd.as_deref().unwrap_or(&zeros);
            let tau = s.tau.as_deref().unwrap_or(&zeros);
            for (j, ((key, id), f)) in REPORTED.iter().zip(&self.functions).enumerate() {
                if (j == INVERSE && s.qdd.is_none()) || (j == FORWARD && s.tau.is_none()) {
                    continue;
                }
                let mut args: Vec<&[f64]> = id
                    .arguments()
                    .iter()
                    .map(|a| match a {
                        Argument::Q => s.q.as_slice(),
                        Argument::Qd => s.qd.as_slice(),
                        Argument::Qdd => qdd,
                        Argument::Tau => tau,
                        Argument::Immersion => &[],
                    })
                    .collect();
                if !self.params.is_empty() {
                    args.push(&self.params);
                }
                f.call(&args, &mut [values[j].as_mut_slice()])
                    .map_err(|e| EvalError::Compile(e.to_string()))?;
                if !values[j].iter().all(|v| v.is_finite()) {
                    return Err(EvalError::NotFinite {
                        file: file.into(),
                        state: k,
                        key,
                    });
                }
            }
            let Some(out) = out.as_deref_mut() else {
                return Ok(());
            };
            let output = Output {
                mass_matrix: Rows(&values[0], n),
                coriolis: &values[1],
                gravity: &values[2],
                nonlinear: &values[3],
                inverse_dynamics: s.qdd.is_some().then_some(values[INVERSE].as_slice()),
                forward_dynamics: s.tau.is_some().then_some(values[FORWARD].as_slice()),
                com: &values[6],
                com_jacobian: Rows(&values[7], n),
                total_mass: values[8].first().copied().unwrap_or(0.0),
            };
            object.clear();
            serde_json::to_writer_pretty(&mut object, &output)
                .map_err(|e| EvalError::Io(std::io::Error::other(e)))?;
            out.write_all(if first { b"[\n  " } else { b",\n  " })
                .map_err(EvalError::Io)?;
            first = false;
            // The object one level in: every line after its first indented by two.
            for (i, line) in object.split(|&b| b == b'\n').enumerate() {
                if i > 0 {
                    out.write_all(b"\n  ").map_err(EvalError::Io)?;
                }
                out.write_all(line).map_err(EvalError::Io)?;
            }
            Ok(())
        })?;
        if let Some(out) = out {
            out.write_all(if first { b"[]\n" } else { b"\n]\n" })
                .map_err(EvalError::Io)?;
        }
        Ok(count)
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
