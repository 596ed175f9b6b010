//! The symbolic core: a hash-consed expression DAG with simplifying constructors,
//! differentiation, substitution, an f64 interpreter, lowering with operation counts,
//! and a deterministic infix printer.
//!
//! **Invariant:** it knows nothing about robots or Rust syntax; it could be published
//! alone. Expressions are never expanded into trees: every algorithm walks the shared
//! graph once in topological order.
//!
//! ```
//! use exodyn_codegen::symbolic::{Bindings, EvalOptions, Graph, SymbolKind};
//!
//! let mut g = Graph::new();
//! let q = g.symbol("q", SymbolKind::JointPosition)?;
//! let m = g.symbol("m", SymbolKind::Parameter)?;
//! let s = g.sin(q);
//! let weight = g.scale(9.81, m);
//! let torque = g.mul(weight, s);
//! let dtorque = g.derivative(torque, q)?;
//! assert_eq!(g.to_infix(dtorque), "9.81*m*cos(q)");
//! let values = g.eval(&[dtorque], &Bindings::new().with(q, 0.0).with(m, 2.0), EvalOptions::default())?;
//! assert_eq!(values, vec![9.81 * 2.0]);
//! // An unbound symbol is an error, not a panic.
//! assert!(g.eval(&[dtorque], &Bindings::new().with(q, 0.0), EvalOptions::default()).is_err());
//! # Ok::<(), exodyn_codegen::symbolic::SymbolicError>(())
//! ```

mod derive;
mod error;
mod eval;
mod graph;
mod node;
mod print;
mod quantity;
mod schedule;

pub use error::SymbolicError;
pub use eval::{Bindings, EvalOptions, Tape};
pub use graph::Graph;
pub use node::{Constant, Id, Node, Symbol, SymbolId, SymbolKind, Unary};
pub use quantity::{Quantity, Shape};
pub use schedule::{LExpr, OpCounts, Policy, Schedule};

#[cfg(test)]
mod tests;
