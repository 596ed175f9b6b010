//! Controller synthesis at build time: LQR balance gains designed on the linearised
//! generated model (Cass 2008, §4.3.1; SEEDS S48–S50), with the gravity split.
//!
//! With `x = [q − q*; qd]` and the project's convention `M q̈ + C q̇ + g = τ` (`g` the
//! holding torque), the linearisation about `q*` is `ẋ = A x + B δτ` with
//! `A = [[0, I], [−M₀⁻¹ ∂g/∂q, 0]]`, `B = [[0], [M₀⁻¹]]`. The gain `K` (N×2N, `u = −K x`)
//! comes from the stabilising solution of the CARE ([`care`]). Cass's split law
//! `T_a = [(K_p − G_L) K_d] e − G_o(θ)` reads, in this convention (`G_L = −∂g/∂q`,
//! `G_o = −g`), `τ = [(K_p + ∂g/∂q) K_d] e + g(θ)`: [`Lqr::split_stiffness`] is
//! `K_p + ∂g/∂q`.
//!
//! **Invariant:** plain numbers: no YAML, no tokens; `generate` writes what [`design`]
//! returns, and `exodyn lqr` prints the same values.

pub mod care;

use nalgebra::DMatrix;

use crate::description::{LqrSpec, Model, QuantityKind};
use crate::mechanics::{Derivation, DerivationError, FunctionId};
use crate::symbolic::{Bindings, EvalOptions, Tape};
pub use care::{Care, CareError, Mode};

/// A designed LQR balance controller and the data it was designed on.
#[derive(Clone, Debug)]
pub struct Lqr {
    /// Joint names in coordinate order (the order of every vector and matrix here).
    pub joints: Vec<String>,
    /// The linearisation pose `q*` (rad or m).
    pub pose: Vec<f64>,
    /// `M(q*)` (N×N).
    pub mass_matrix: DMatrix<f64>,
    /// `(∂g/∂q)(q*)` (N×N), the gravity stiffness (Cass's `G_L` is its negative).
    pub gravity_stiffness: DMatrix<f64>,
    /// The design model `A` (2N×2N).
    pub a: DMatrix<f64>,
    /// The design model `B` (2N×N).
    pub b: DMatrix<f64>,
    /// State weight (2N×2N).
    pub q: DMatrix<f64>,
    /// Input weight (N×N).
    pub r: DMatrix<f64>,
    /// The Riccati solution, gain and checks.
    pub care: Care,
}

impl Lqr {
    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The eigenvalues of the design model `A` (rad/s), the upright pose's own modes:
    /// each unstable real pair `±√(stiffness / inertia)` is a mode the controller must
    /// hold; sorted by real part, largest first.
    pub fn open_loop(&self) -> Vec<nalgebra::Complex<f64>> {
        let mut e: Vec<_> = self.a.complex_eigenvalues().iter().copied().collect();
        e.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
        e
    }

    /// `K_p`: the first N columns of `K`.
    pub fn kp(&self) -> DMatrix<f64> {
        self.care.k.columns(0, self.dof()).into_owned()
    }

    /// `K_d`: the last N columns of `K`.
    pub fn kd(&self) -> DMatrix<f64> {
        self.care.k.columns(self.dof(), self.dof()).into_owned()
    }

    /// `K_p + ∂g/∂q` (Cass's `K_p − G_L`): the reference-feedback stiffness of the split
    /// law, whose gravity compensation is `g(θ)` itself.
    pub fn split_stiffness(&self) -> DMatrix<f64> {
        self.kp() + &self.gravity_stiffness
    }
}

/// Why no LQR gain was designed.
#[derive(Clone, Debug, PartialEq)]
pub enum LqrError {
    /// The model could not be linearised.
    Derivation(DerivationError),
    /// `M(q*)` is singular (a moving joint without mass beyond it).
    SingularMassMatrix,
    /// Weights of the wrong size.
    Weights(String),
    /// The Riccati equation has no checked stabilising solution; the modes are named by
    /// state (`q_<joint>`, `qd_<joint>`).
    Care {
        /// The solver's finding.
        error: CareError,
        /// The states of each mode it names, in words.
        states: Vec<String>,
    },
}

impl std::fmt::Display for LqrError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LqrError::Derivation(e) => write!(f, "{e}"),
            LqrError::SingularMassMatrix => write!(
                f,
                "the mass matrix at the linearisation pose is singular: a moving joint carries no mass"
            ),
            LqrError::Weights(m) => write!(f, "{m}"),
            LqrError::Care { error, states } => {
                write!(f, "{error}")?;
                if !states.is_empty() {
                    write!(f, " (modes made of {})", states.join("; "))?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for LqrError {}

/// `M(q*)` and `(∂g/∂q)(q*)` of `model` at `pose`, symbolic parameters at their
/// description values.
///
/// # Errors
/// When the model cannot be derived.
pub fn linearise(model: &Model, pose: &[f64]) -> Result<(DMatrix<f64>, DMatrix<f64>), LqrError> {
    let n = model.dof();
    let mut m = model.clone();
    m.quantities = vec![QuantityKind::Linearisation];
    m.linearisation_pose = pose.to_vec();
    let d = Derivation::new(&m).map_err(LqrError::Derivation)?;
    let f = d
        .function(&FunctionId::Linearisation)
        .ok_or(LqrError::Derivation(DerivationError::InvalidModel(
            "no linearisation was derived".into(),
        )))?;
    let tape = Tape::new(&d.graph, &f.roots())
        .map_err(|e| LqrError::Derivation(DerivationError::Symbolic(e)))?;
    let defaults = model.parameter_values();
    let values = tape
        .eval(
            &d.graph,
            &Bindings::new().with_all(&d.params, &defaults),
            EvalOptions {
                require_finite: true,
            },
        )
        .map_err(|e| LqrError::Derivation(DerivationError::Symbolic(e)))?;
    let mass = DMatrix::from_row_slice(n, n, &values[..n * n]);
    let stiffness = DMatrix::from_row_slice(n, n, &values[n * n..2 * n * n]);
    Ok((mass, stiffness))
}

/// Designs the LQR of `model` for `spec` (weights in coordinate order).
///
/// # Errors
/// [`LqrError`] when the model cannot be linearised, `M(q*)` is singular, or the Riccati
/// equation has no checked stabilising solution.
pub fn design(model: &Model, spec: &LqrSpec) -> Result<Lqr, LqrError> {
    let n = model.dof();
    let q = rows(&spec.q, 2 * n, "Q")?;
    let r = rows(&spec.r, n, "R")?;
    if spec.pose.len() != n {
        return Err(LqrError::Weights(format!(
            "the linearisation pose needs {n} values, found {}",
            spec.pose.len()
        )));
    }
    let (mass, stiffness) = linearise(model, &spec.pose)?;
    let m_inv = mass
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(LqrError::SingularMassMatrix)?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n))
        .copy_from(&(-(&m_inv * &stiffness)));
    let mut b = DMatrix::zeros(2 * n, n);
    b.view_mut((n, 0), (n, n)).copy_from(&m_inv);
    let joints: Vec<String> = model.joint_names().iter().map(|s| s.to_string()).collect();
    let care = care::solve(&a, &b, &q, &r).map_err(|error| {
        let states = match &error {
            CareError::NotStabilisable(modes) | CareError::NotDetectable(modes) => modes
                .iter()
                .map(|m| {
                    let names: Vec<String> = m
                        .states
                        .iter()
                        .map(|&(i, share)| {
                            let what = if i < n { "q" } else { "qd" };
                            let joint = joints.get(i % n.max(1)).map_or("?", String::as_str);
                            format!("{what}_{joint} {:.0} %", 100.0 * share)
                        })
                        .collect();
                    names.join(", ")
                })
                .collect(),
            _ => Vec::new(),
        };
        LqrError::Care { error, states }
    })?;
    Ok(Lqr {
        joints,
        pose: spec.pose.clone(),
        mass_matrix: mass,
        gravity_stiffness: stiffness,
        a,
        b,
        q,
        r,
        care,
    })
}

/// A square matrix from rows, checked for size.
fn rows(rows: &[Vec<f64>], n: usize, what: &str) -> Result<DMatrix<f64>, LqrError> {
    if rows.len() != n || rows.iter().any(|r| r.len() != n) {
        return Err(LqrError::Weights(format!("{what} must be {n}×{n}")));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}
