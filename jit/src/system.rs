//! State-space systems (`description::system`) loaded at run time as the runtime's
//! [`EkfModel`]: `f`, `F`, `h`, `H` and the chains of equal rows of `H` compiled from the
//! generator's own functions. The covariance arithmetic is the trait's dense default
//! (equal to the generated kernels up to rounding: `tests/tests/ekf_kernels.rs`); the
//! straight-line kernels are what a firmware build needs, not a host simulation.

use std::sync::Arc;

use exodyn_codegen::description::SystemModel;
use exodyn_codegen::generate::{self, GenerateError};
use exodyn_runtime::estimate::EkfModel;

use super::{JitError, JitFunction};

/// Why a system could not be prepared.
#[derive(Debug)]
pub enum SystemError {
    /// The generator could not build its functions.
    Generate(GenerateError),
    /// Compiling failed.
    Jit(JitError),
    /// It has other sizes than the caller's filter.
    Sizes {
        /// (states, measurements, inputs) of the system.
        found: (usize, usize, usize),
        /// What the caller needs.
        expected: (usize, usize, usize),
    },
}

impl std::fmt::Display for SystemError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SystemError::Generate(e) => write!(f, "{e}"),
            SystemError::Jit(e) => write!(f, "{e}"),
            SystemError::Sizes { found, expected } => write!(
                f,
                "the system has {} states, {} measurements and {} inputs; this filter needs {}, {} and {}",
                found.0, found.1, found.2, expected.0, expected.1, expected.2
            ),
        }
    }
}

impl std::error::Error for SystemError {}

struct Code {
    f: JitFunction,
    f_jacobian: JitFunction,
    h: JitFunction,
    h_jacobian: JitFunction,
    next_with_row: Vec<Option<usize>>,
    parameter_names: Vec<String>,
    period: f64,
}

/// A system compiled in this process, as an [`EkfModel`] of `N` states, `M`
/// measurements and `U` inputs, with its own runtime parameter values.
#[derive(Clone)]
pub struct JitSystem<const N: usize, const M: usize, const U: usize> {
    code: Arc<Code>,
    params: Vec<f64>,
}

impl<const N: usize, const M: usize, const U: usize> std::fmt::Debug for JitSystem<N, M, U> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JitSystem")
            .field("sizes", &(N, M, U))
            .field("parameters", &self.code.parameter_names)
            .finish()
    }
}

impl<const N: usize, const M: usize, const U: usize> JitSystem<N, M, U> {
    /// Builds and compiles `system`.
    ///
    /// # Errors
    /// [`SystemError`] when it cannot be built or compiled, or has other sizes.
    pub fn new(system: &SystemModel) -> Result<Self, SystemError> {
        let found = (
            system.states.len(),
            system.measurements.len(),
            system.inputs.len(),
        );
        if found != (N, M, U) {
            return Err(SystemError::Sizes {
                found,
                expected: (N, M, U),
            });
        }
        let generated = generate::generate_system(system, &generate::Options::default())
            .map_err(SystemError::Generate)?;
        let wanted = ["f", "f_jacobian", "h", "h_jacobian"];
        let functions: Vec<_> = generated
            .emitted
            .iter()
            .filter(|f| wanted.contains(&f.name.as_str()))
            .cloned()
            .collect();
        let compiled = super::compile(&generated.graph, &functions).map_err(SystemError::Jit)?;
        let get = |name: &str| {
            compiled.function(name).ok_or_else(|| {
                SystemError::Jit(JitError::InvalidFunction {
                    function: name.into(),
                    reason: "the generator did not build it".into(),
                })
            })
        };
        let first = &generated.first_with_row;
        let next_with_row = (0..first.len())
            .map(|j| (j + 1..first.len()).find(|&k| first[k] == first[j]))
            .collect();
        let runtime: Vec<(String, f64)> = system
            .parameters
            .iter()
            .filter(|p| p.2)
            .map(|p| (p.0.clone(), p.1))
            .collect();
        Ok(JitSystem {
            code: Arc::new(Code {
                f: get("f")?,
                f_jacobian: get("f_jacobian")?,
                h: get("h")?,
                h_jacobian: get("h_jacobian")?,
                next_with_row,
                parameter_names: runtime.iter().map(|p| p.0.clone()).collect(),
                period: system.period,
            }),
            params: runtime.iter().map(|p| p.1).collect(),
        })
    }

    /// The filter period the formulas were written for (s).
    pub fn period(&self) -> f64 {
        self.code.period
    }

    /// The runtime parameters' names, in order.
    pub fn parameter_names(&self) -> &[String] {
        &self.code.parameter_names
    }

    /// Sets the runtime parameter `name`; false when there is none of that name.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match self.code.parameter_names.iter().position(|n| n == name) {
            Some(i) => {
                self.params[i] = value;
                true
            }
            None => false,
        }
    }

    fn eval(&self, f: &JitFunction, x: &[f64; N], u: &[f64; U], out: &mut [f64]) {
        let ok = if self.params.is_empty() {
            f.call(&[x, u], &mut [&mut *out])
        } else {
            f.call(&[x, u, &self.params], &mut [&mut *out])
        };
        if ok.is_err() {
            out.fill(f64::NAN);
        }
    }
}

impl<const N: usize, const M: usize, const U: usize> EkfModel<N, M, U> for JitSystem<N, M, U> {
    type Real = f64;
    fn f(&self, x: &[f64; N], u: &[f64; U]) -> [f64; N] {
        let mut out = [0.0; N];
        self.eval(&self.code.f, x, u, &mut out);
        out
    }
    fn f_jacobian(&self, x: &[f64; N], u: &[f64; U]) -> [[f64; N]; N] {
        let mut out = [[0.0; N]; N];
        self.eval(&self.code.f_jacobian, x, u, out.as_flattened_mut());
        out
    }
    fn h(&self, x: &[f64; N], u: &[f64; U]) -> [f64; M] {
        let mut out = [0.0; M];
        self.eval(&self.code.h, x, u, &mut out);
        out
    }
    fn h_jacobian(&self, x: &[f64; N], u: &[f64; U]) -> [[f64; N]; M] {
        let mut out = [[0.0; N]; M];
        self.eval(&self.code.h_jacobian, x, u, out.as_flattened_mut());
        out
    }
    fn next_with_row(&self, j: usize) -> Option<usize> {
        self.code.next_with_row.get(j).copied().flatten()
    }
}
