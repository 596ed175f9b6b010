//! State estimators that run on generated models: one `predict` per filter period and one
//! `update` per measurement set, no heap, no panic, `f32` or `f64`.
//!
//! - [`ekf`]: the extended Kalman filter over any [`EkfModel`] (a discrete-time system
//!   with its Jacobians and covariance kernels, written by hand or generated): batch
//!   updates in Joseph form or sequential scalar ones, per-measurement masks, rejection of non-finite measurements
//!   and of innovations beyond a Mahalanobis gate (counted, never propagated), recovery
//!   when the covariance stops being positive definite.

pub mod ekf;

pub use ekf::{Ekf, EkfModel, EkfStats, UpdateReport};
