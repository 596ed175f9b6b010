//! The plants a scenario runs on, prepared when it is loaded: its model for its patient,
//! derived and compiled to native code in this process (`exodyn-jit`), so any model,
//! patient and scenario runs without a rebuild of the simulator.
//!
//! The runtime's controllers take the number of degrees of freedom as a type parameter;
//! [`with_dof!`](crate::with_dof) calls a function monomorphised for the model's number,
//! from 1 to [`MAX_BALANCE_DOF`].

use std::sync::Arc;

use exodyn_codegen::description::Model;
use exodyn_codegen::mechanics::FunctionId;
pub use exodyn_jit::plant::{JitModel, JitPlant};
pub use exodyn_jit::system::JitSystem;

use super::SimError;

/// The largest model a balance scenario runs (degrees of freedom).
pub const MAX_BALANCE_DOF: usize = 16;

/// Calls `$f::<N>($args…)` with `N` the value of `$n` (1 to [`MAX_BALANCE_DOF`]);
/// `None` for any other value.
#[macro_export]
macro_rules! with_dof {
    ($n:expr, $f:ident ( $($arg:expr),* )) => {
        $crate::with_dof!(@arms $n, $f, ($($arg),*), 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
    };
    (@arms $n:expr, $f:ident, $args:tt, $($k:literal)*) => {
        match $n {
            $($k => Some($crate::with_dof!(@call $f, $k, $args)),)*
            _ => None,
        }
    };
    (@call $f:ident, $k:literal, ($($arg:expr),*)) => {
        $f::<$k>($($arg),*)
    };
}

/// The plant of a balance scenario ([`Model::balance_plant`]), compiled.
///
/// # Errors
/// [`SimError::Plant`] when the model is too large or cannot be derived or compiled.
pub fn balance(model: &Model, push_points: &[String]) -> Result<Arc<JitModel>, SimError> {
    if model.dof() > MAX_BALANCE_DOF {
        return Err(SimError::Plant(format!(
            "{}: a balance scenario runs models of at most {MAX_BALANCE_DOF} degrees of freedom; this one has {}",
            model.source,
            model.dof()
        )));
    }
    if model.lqr.is_none() {
        return Err(SimError::Plant(format!(
            "{}: a balance scenario needs the model's `control: lqr:` section",
            model.source
        )));
    }
    let model = model.balance_plant(push_points);
    let jit = compile(&model)?;
    let mut needed = vec![
        FunctionId::ForwardDynamics,
        FunctionId::MassMatrix,
        FunctionId::Gravity,
        FunctionId::CentreOfMass,
        FunctionId::ComJacobian,
        FunctionId::TotalMass,
    ];
    needed.extend(push_points.iter().map(|p| FunctionId::Jacobian(p.clone())));
    require(&jit, &needed)?;
    Ok(jit)
}

/// `model` derived and compiled as it is (the aquatic and standing plants).
///
/// # Errors
/// [`SimError::Plant`].
pub fn compile(model: &Model) -> Result<Arc<JitModel>, SimError> {
    JitModel::new(model)
        .map(Arc::new)
        .map_err(|e| SimError::Plant(format!("{}: {e}", model.source)))
}

/// Fails naming the first function of `ids` the model lacks.
///
/// # Errors
/// [`SimError::Plant`].
pub fn require(jit: &JitModel, ids: &[FunctionId]) -> Result<(), SimError> {
    jit.require(ids).map_err(|e| SimError::Plant(e.to_string()))
}
