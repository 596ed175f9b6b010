//! `no_std` runtime of exodyn: the scalar trait that generated dynamics code is written
//! against, the model traits it implements, and what consumes them: the balance
//! controller ([`control`]), the aquatic-therapy emulator ([`aquatic`]) and the
//! extended Kalman filter ([`estimate`]). [`safety`] stands between them and the actuators.
//!
//! Nothing here allocates or panics; the crate builds for `thumbv7em-none-eabihf`.
//!
//! ```
//! use exodyn_runtime::Real;
//!
//! fn pendulum_gravity<T: Real>(m: T, l: T, q: T) -> T {
//!     m * T::lit(9.81) * l * q.sin()
//! }
//! assert!((pendulum_gravity(1.0_f64, 0.5, 0.3) - 1.449_4).abs() < 1e-3);
//! assert!((pendulum_gravity(1.0_f32, 0.5, 0.3) - 1.449_4).abs() < 1e-3);
//! ```
#![deny(unsafe_code)]
#![no_std]
#![deny(missing_docs)]

pub mod aquatic;
pub mod control;
pub mod estimate;
pub mod linalg;
mod model;
mod real;
pub mod safety;
mod trig32;

pub use model::{
    CentreOfMass, DragMode, Energy, Hydrodynamics, Kinematics, Linearisation, LqrDesign,
    Parameters, Plant, Pose, RigidBodyDynamics,
};
pub use real::Real;
