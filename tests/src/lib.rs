//! Workspace integration tests of exodyn: cross-checks, properties and snapshots live in
//! `tests/tests/`; this library holds what they share.
//!
//! - [`families`]: expression families that `build.rs` compiles and the tests evaluate
//!   again with the interpreter.
//! - [`compiled`]: the code emitted for them.
#![forbid(unsafe_code)]

pub mod families;

// `pub mod compiled`: the code emitted by `build.rs` for every family in [`families`].
include!(concat!(env!("OUT_DIR"), "/compiled.rs"));

/// SplitMix64: a small deterministic generator for reproducible random test points.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator with a fixed seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// A uniform number in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform number in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}
