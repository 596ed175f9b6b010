//! The firmware example's board-independent half, `no_std`: the scripted sensor
//! sequences the project's three control loops run on, and the output format. The
//! loops themselves, written once against a small hardware-abstraction trait
//! ([`Board`]: a sensor frame in, a command out), are `exodyn_kit::loops`,
//! re-exported here as [`loops`] (the C ABI runs them too).
//!
//! The image (`src/bin/board.rs`) runs them in `f32` on an emulated Cortex-M4F and
//! prints every command over semihosting; the host checker (`src/bin/check.rs`) runs
//! the same loops on the same frames in `f64` and in `f32` and compares. The scripts
//! are computed in `f32` on both sides, with the runtime's own single-precision sine
//! and cosine, so host and target see bit-identical sensor frames.
//!
//! Loops ([`Loop`]): the balance controller on `cass5` (10 channels: 5 angles, 5 rates;
//! 5 torques, 1 kHz), Kong's aquatic emulator on both legs of `kong7` (14 channels: per
//! leg 3 angles and 3 rates, then the two contact forces; 6 motor commands, 1 kHz) and
//! the PDRAMA filter step (15 channels: the 9 measurements, then the 6 loads; the 2
//! support-force components, 2 kHz). Each tick goes through the runtime's safety
//! supervisor (`exodyn_runtime::safety`), which the scripts exercise with injected
//! faults.
#![forbid(unsafe_code)]
#![no_std]
#![deny(missing_docs)]

pub mod script;
pub mod wire;

/// The loops, which live in `exodyn-kit` (the C ABI runs them too).
pub use exodyn_kit::loops;
pub use loops::{Board, Loop};
