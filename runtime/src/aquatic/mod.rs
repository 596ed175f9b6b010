//! Aquatic-therapy emulation after Kong et al. (2010): an exoskeleton that makes the
//! wearer's legs feel buoyed and resisted as in a pool.
//!
//! - [`leg`]: a leg's generated swing and stance sub-models (buoyancy and drag from
//!   `hydrodynamics:` in the body description) behind one interface, in the canonical
//!   joint order hip, knee, ankle (SEEDS E22).
//! - [`phase`]: tanh likelihoods of sitting, stance and swing from the contact forces
//!   (eqs. 13–16).
//! - [`actuator`]: the actuator model and its compensation (eqs. 23–24, E19's signs).
//! - [`emulator`]: the whole tick for both legs (S22): sub-models, likelihoods, blending
//!   (eqs. 17–22), compensation, commands, sensor faults.
//!
//! The hydrodynamic terms themselves are generated code (`exodyn-codegen`'s
//! `mechanics::hydro`); nothing here integrates or allocates.

pub mod actuator;
pub mod emulator;
pub mod leg;
pub mod phase;

pub use actuator::{Actuator, RateDerivative};
pub use emulator::{
    AquaticEmulator, AquaticFault, AquaticInput, AquaticOutput, AquaticSettings, LegOutput,
    LegSensors, PelvisSource, SensorLimits, Side,
};
pub use leg::{DragDiagnostics, Leg, LegError, LegModels, LegTorques, Pelvis, LEG_JOINTS};
pub use phase::{LegPhase, PhaseParams, Phases};
