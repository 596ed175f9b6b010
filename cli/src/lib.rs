//! The back-ends of the `exodyn` command line, a library so that the workspace's tests
//! read the same code the commands run: each module is one command's work on a loaded
//! model, returning text (the binary, `main.rs`, parses arguments, reads files and writes
//! the results).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod commands;
