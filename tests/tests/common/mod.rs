//! Helpers shared by the integration tests (`mod common;`).
//!
//! - [`reference`]: the independent numeric kinematics and dynamics.
//! - [`models`]: hand-built and random models.
#![allow(dead_code)]

pub mod models;
pub mod reference;

/// A deterministic pseudo-random stream (a 64-bit LCG): the same numbers on every machine.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [-1, 1).
    pub fn next(&mut self) -> f64 {
        self.uniform() * 2.0 - 1.0
    }
    /// `n` values uniform in [-scale, scale).
    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// Asserts `|got − want| <= tol · max(1, max |want|)` entrywise, naming the quantity.
pub fn close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{k}]: got {g}, expected {w} (scale {scale})"
        );
    }
}

/// Asserts that two evaluations agree exactly (`==`, so `-0.0` equals `0.0`; NaN equals
/// NaN), naming the quantity.
pub fn exact(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            g == w || (g.is_nan() && w.is_nan()),
            "{what}[{k}]: {g:e} and {w:e} differ"
        );
    }
}
