//! One module per command that computes something of its own.
//!
//! - [`eval`]: `exodyn eval`, the dynamics at given states (compiled in the process).
//! - [`anthropometry`]: `exodyn anthropometry`, a patient's segments as the model takes them.
//! - [`lqr`]: `exodyn lqr`, the design of a model's `control:` section.
//! - [`urdf`]: `exodyn urdf`, a model as URDF.
//! - [`demo`]: `exodyn demo`, the symbolic layer and the emitter used alone.

pub mod anthropometry;
pub mod demo;
pub mod eval;
pub mod lqr;
pub mod urdf;
