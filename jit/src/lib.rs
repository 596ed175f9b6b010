//! Native code for exodyn's symbolic graphs, compiled in the running process.
//!
//! The generator lowers every derived quantity to [`emit::Function`]s over one
//! hash-consed [`Graph`]; at build time the emitter writes them as Rust. [`compile`] is
//! the run-time back end of the same functions: it lowers each one through the very
//! [`Schedule`](exodyn_codegen::symbolic::Schedule) the emitter writes (same named
//! intermediates, same binary trees, same evaluation order, the runtime's own `libm`
//! elementary functions) to Cranelift IR and compiles it to machine code for the host.
//! A plant loaded at run time therefore computes what the generated Rust computes, bit
//! for bit in practice, at the speed of straight-line native code.
//!
//! Calling convention of a compiled function: one pointer per input array, one per
//! output array (outputs row-major, in the order of the function's quantities), nothing
//! else; it reads and writes exactly those arrays, never allocates and never panics.
//! [`JitFunction::call`] checks every length before the call, which is the one place
//! where this crate's `unsafe` is needed (`code.rs` owns the executable memory).
//!
//! ```
//! use exodyn_codegen::emit::{Function, Input};
//! use exodyn_codegen::symbolic::{Graph, Quantity, SymbolKind};
//!
//! let mut g = Graph::new();
//! let q = g.symbol("q0", SymbolKind::JointPosition)?;
//! let s = g.sin(q);
//! let torque = g.scale(4.905, s);
//! let f = Function {
//!     name: "gravity_torque".into(),
//!     doc: String::new(),
//!     inputs: vec![Input::array("q", vec![q])],
//!     outputs: vec![Quantity::scalar("tau", torque)],
//! };
//! let compiled = exodyn_jit::compile(&g, &[f])?;
//! let gravity = compiled.function("gravity_torque").expect("compiled");
//! let mut tau = [0.0];
//! gravity.call(&[&[0.5]], &mut [&mut tau])?;
//! assert_eq!(tau[0], 4.905 * libm::sin(0.5));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(unsafe_code)]
#![warn(missing_docs)]

#[allow(unsafe_code, reason = "executable memory and the call into it")]
mod code;
#[allow(
    unsafe_code,
    reason = "`sin_cos` writes through the compiled code's pointer"
)]
mod libcalls;
mod lower;
pub mod plant;
pub mod system;

use std::fmt;

use exodyn_codegen::emit;
use exodyn_codegen::symbolic::Graph;

pub use code::{Compiled, JitFunction};

/// Most input or output arrays one compiled function takes.
pub const MAX_ARRAYS: usize = 16;

/// Why functions could not be compiled or called.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JitError {
    /// Cranelift has no back end for this host, or refused its settings.
    UnsupportedHost(String),
    /// A function reads a symbol that none of its inputs provides.
    MissingSymbol {
        /// The function.
        function: String,
        /// The symbol's name.
        symbol: String,
    },
    /// A function's inputs are not arrays of distinct symbols of the graph, or it has
    /// more than [`MAX_ARRAYS`] input or output arrays.
    InvalidFunction {
        /// The function.
        function: String,
        /// What is wrong.
        reason: String,
    },
    /// Cranelift rejected the lowered code (a defect of this crate: please report it).
    Codegen {
        /// The function.
        function: String,
        /// Cranelift's message.
        reason: String,
    },
    /// A call's arrays do not have the lengths the function was compiled for.
    Arguments {
        /// The function.
        function: String,
        /// Which arrays and lengths it expects.
        expected: String,
    },
}

impl fmt::Display for JitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JitError::UnsupportedHost(m) => {
                write!(f, "this host cannot compile plants at run time: {m}")
            }
            JitError::MissingSymbol { function, symbol } => write!(
                f,
                "function `{function}` reads `{symbol}`, which none of its inputs provides"
            ),
            JitError::InvalidFunction { function, reason } => {
                write!(f, "function `{function}`: {reason}")
            }
            JitError::Codegen { function, reason } => write!(
                f,
                "function `{function}` could not be compiled to machine code: {reason}"
            ),
            JitError::Arguments { function, expected } => {
                write!(f, "function `{function}` takes {expected}")
            }
        }
    }
}

impl std::error::Error for JitError {}

/// Compiles `functions` (of `graph`) to native code for this host, in one module.
///
/// # Errors
/// [`JitError`] when a function reads a symbol its inputs do not provide, has inputs
/// that are not distinct symbols, or when the host has no code generator.
pub fn compile(graph: &Graph, functions: &[emit::Function]) -> Result<Compiled, JitError> {
    code::compile(graph, functions)
}
