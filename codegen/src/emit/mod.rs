//! Lowers named quantities of a [`Graph`] to one formatted Rust
//! file of straight-line, allocation-free functions generic over the runtime's `Real`.
//!
//! **Invariant:** knows nothing about YAML or physics; everything it prints comes from the
//! [`Function`]s it is given. Tokens are built with `quote!`, parsed with `syn` and
//! formatted with `prettyplease`; the header is prepended as text. Output is a pure
//! function of the inputs: no time, path or hash-map order leaks into it.
//!
//! # Calling convention of emitted functions
//!
//! Inputs are fixed-size arrays or matrices by reference (`q: &[T; N]`,
//! `p: &[[T; C]; R]`), destructured into named locals (`_` where unused), so nothing is
//! ever indexed. A function with one output returns it by value
//! (`T`, `[T; N]` or `[[T; C]; R]`, row-major); a function with several outputs takes one
//! `&mut` array per output, named after it, and returns nothing.
//!
//! ```
//! use exodyn_codegen::emit::{Function, Input, RustFile};
//! use exodyn_codegen::symbolic::{Graph, Quantity, SymbolKind};
//!
//! let mut g = Graph::new();
//! let q = g.symbol("q0", SymbolKind::JointPosition)?;
//! let s = g.sin(q);
//! let torque = g.scale(4.905, s);
//! let mut file = RustFile::new("pendulum (hand-written)", b"pendulum v1");
//! file.function(Function {
//!     name: "gravity_torque".into(),
//!     doc: "Gravity torque of a point-mass pendulum (N·m).".into(),
//!     inputs: vec![Input::array("q", vec![q])],
//!     outputs: vec![Quantity::scalar("tau", torque)],
//! });
//! let code = file.render(&g).unwrap();
//! assert!(code.contains("pub fn gravity_torque<T: exodyn_runtime::Real>(q: &[T; 1]) -> T"));
//! // A matrix input: the trace of a 2×2 matrix reads its diagonal only.
//! let p: Vec<Vec<_>> = (0..2)
//!     .map(|i| (0..2).map(|j| g.symbol(&format!("p{i}{j}"), SymbolKind::Input)).collect())
//!     .collect::<Result<_, _>>()?;
//! let trace = g.add(p[0][0], p[1][1]);
//! let mut file = RustFile::new("trace (hand-written)", b"");
//! file.function(Function {
//!     name: "trace".into(),
//!     doc: String::new(),
//!     inputs: vec![Input::matrix("p", &p)],
//!     outputs: vec![Quantity::scalar("t", trace)],
//! });
//! let code = file.render(&g).unwrap();
//! assert!(code.contains("p: &[[T; 2]; 2]"));
//! assert!(code.contains("let [[p00, _], [_, p11]] = *p;"));
//! // A symbol that no input provides is an error naming it.
//! let m = g.symbol("m", SymbolKind::Parameter)?;
//! let bad = g.mul(m, s);
//! let mut file = RustFile::new("bad", b"");
//! file.function(Function {
//!     name: "f".into(),
//!     doc: String::new(),
//!     inputs: vec![Input::array("q", vec![q])],
//!     outputs: vec![Quantity::scalar("y", bad)],
//! });
//! assert!(file.render(&g).unwrap_err().to_string().contains("`m`"));
//! # Ok::<(), exodyn_codegen::symbolic::SymbolicError>(())
//! ```

mod rust;

use std::fmt;

use crate::symbolic::{Graph, Id, Quantity, SymbolicError};
use crate::text::{one_line, sha256_hex, to_identifier as ident};

/// Version of the generator, written into every header.
pub const GENERATOR_VERSION: &str = env!("CARGO_PKG_VERSION");

/// One input argument of an emitted function: a fixed-size array of symbols
/// (`q: &[T; N]`), an array of such arrays (`p: &[[T; C]; R]`, [`Input::matrix`]), or one
/// symbol passed by value (`beta_b: T`, [`Input::scalar`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Argument name, e.g. `q`.
    pub name: String,
    /// The symbol at each position of the array (`[i][j]` at `i · C + j` for a matrix).
    pub symbols: Vec<Id>,
    /// Passed by value: one symbol, the argument named after it.
    pub scalar: bool,
    /// A matrix of this many columns (`symbols.len()` a multiple of it), else an array.
    pub columns: Option<usize>,
}

impl Input {
    /// An array argument `name: &[T; N]` of `symbols`.
    pub fn array(name: &str, symbols: Vec<Id>) -> Input {
        Input {
            name: name.to_string(),
            symbols,
            scalar: false,
            columns: None,
        }
    }

    /// A matrix argument `name: &[[T; C]; R]` of `rows` (each of `C` symbols).
    pub fn matrix(name: &str, rows: &[Vec<Id>]) -> Input {
        Input {
            name: name.to_string(),
            symbols: rows.iter().flatten().copied().collect(),
            scalar: false,
            columns: Some(rows.first().map_or(0, Vec::len)),
        }
    }

    /// A scalar argument `name: T`, the value of `symbol`, whose name it must have.
    pub fn scalar(name: &str, symbol: Id) -> Input {
        Input {
            name: name.to_string(),
            symbols: vec![symbol],
            scalar: true,
            columns: None,
        }
    }
}

/// One function to emit.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// Function name (made an identifier by [`ident`]).
    pub name: String,
    /// Doc comment, one or more lines; argument and output lists are appended.
    pub doc: String,
    /// Input arrays, in argument order.
    pub inputs: Vec<Input>,
    /// Outputs: one is returned by value, several are written through `&mut`.
    pub outputs: Vec<Quantity>,
}

/// A generated file: a header, then functions in the order they were added.
#[derive(Clone, Debug)]
pub struct RustFile {
    source: String,
    input_digest: String,
    /// Header lines naming further inputs (the patient file).
    more_inputs: Vec<String>,
    real_trait: String,
    functions: Vec<Function>,
    items: Vec<proc_macro2::TokenStream>,
}

impl RustFile {
    /// A file generated from `source` (a workspace-relative path or a label), whose
    /// header records the SHA-256 of `input` (the bytes the generation depended on).
    pub fn new(source: &str, input: &[u8]) -> Self {
        RustFile {
            source: source.into(),
            input_digest: sha256_hex(input),
            more_inputs: Vec::new(),
            real_trait: "exodyn_runtime::Real".into(),
            functions: Vec::new(),
            items: Vec::new(),
        }
    }

    /// Records a further input in the header: `what` (e.g. `patient`), its label and
    /// SHA-256.
    pub fn also_from(mut self, what: &str, source: &str, sha256: &str) -> Self {
        self.more_inputs.push(format!(
            "// and {} {} (sha256 {}).\n",
            one_line(what),
            one_line(source),
            one_line(sha256)
        ));
        self
    }

    /// Path of the scalar trait the functions are generic over (default
    /// `exodyn_runtime::Real`).
    pub fn real_trait(mut self, path: &str) -> Self {
        self.real_trait = path.into();
        self
    }

    /// Adds a function.
    pub fn function(&mut self, function: Function) -> &mut Self {
        self.functions.push(function);
        self
    }

    /// Adds an item written by the caller (a constant, a type, a trait impl), emitted
    /// before the functions in the order added.
    pub fn item(&mut self, tokens: proc_macro2::TokenStream) -> &mut Self {
        self.items.push(tokens);
        self
    }

    /// The path of the scalar trait, as given to [`RustFile::real_trait`].
    pub fn real_trait_path(&self) -> &str {
        &self.real_trait
    }

    /// The two header lines.
    pub fn header(&self) -> String {
        format!(
            "// @generated by exodyn-codegen {GENERATOR_VERSION} from {} (input sha256 {}).\n\
             {}// Do not edit by hand: change the description and rebuild.\n",
            one_line(&self.source),
            self.input_digest,
            self.more_inputs.concat()
        )
    }

    /// Renders the formatted file.
    ///
    /// # Errors
    /// [`EmitError`] naming the function, output or symbol at fault.
    pub fn render(&self, graph: &Graph) -> Result<String, EmitError> {
        let real: syn::Path =
            syn::parse_str(&self.real_trait).map_err(|e| EmitError::InvalidName {
                what: "scalar trait path".into(),
                name: self.real_trait.clone(),
                reason: e.to_string(),
            })?;
        let mut names = std::collections::BTreeSet::new();
        let mut out = self.header();
        for (k, tokens) in self.items.iter().enumerate() {
            let file: syn::File = syn::parse2(tokens.clone()).map_err(|e| EmitError::Internal {
                message: format!("item {k} does not parse: {e}"),
                tokens: tokens.to_string(),
            })?;
            out.push('\n');
            out.push_str(&prettyplease::unparse(&file));
        }
        for f in &self.functions {
            if !names.insert(f.name.clone()) {
                return Err(EmitError::DuplicateName {
                    function: f.name.clone(),
                    name: f.name.clone(),
                });
            }
            let file = rust::function(graph, f, &real)?;
            out.push('\n');
            out.push_str(&prettyplease::unparse(&file));
        }
        Ok(out)
    }
}

/// Why a file could not be emitted.
#[derive(Clone, Debug, PartialEq)]
pub enum EmitError {
    /// A symbolic-layer error (foreign id, inconsistent shape).
    Symbolic {
        /// The function being emitted.
        function: String,
        /// The error.
        error: SymbolicError,
    },
    /// A name that cannot become a Rust identifier.
    InvalidName {
        /// What the name is for.
        what: String,
        /// The name.
        name: String,
        /// Why it was rejected.
        reason: String,
    },
    /// Two functions, arguments or outputs with one name.
    DuplicateName {
        /// The function.
        function: String,
        /// The repeated name.
        name: String,
    },
    /// An input entry that is not a symbol.
    NotASymbol {
        /// The function.
        function: String,
        /// The input argument.
        input: String,
        /// Position in the argument.
        position: usize,
    },
    /// A symbol provided by two inputs (or twice by one).
    SymbolBoundTwice {
        /// The function.
        function: String,
        /// The symbol.
        symbol: String,
    },
    /// An output depends on a symbol that no input provides.
    MissingInput {
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The symbol.
        symbol: String,
    },
    /// An output contains a NaN or infinite constant.
    NonFiniteConstant {
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The constant.
        value: f64,
    },
    /// The emitter produced tokens that do not parse: a bug in exodyn.
    Internal {
        /// What went wrong.
        message: String,
        /// The raw tokens, for the bug report.
        tokens: String,
    },
}

impl fmt::Display for EmitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EmitError::Symbolic { function, error } => write!(f, "function `{function}`: {error}"),
            EmitError::InvalidName { what, name, reason } => {
                write!(f, "{what} `{name}` is not a valid name: {reason}")
            }
            EmitError::DuplicateName { function, name } => {
                write!(f, "function `{function}`: the name `{name}` is used twice")
            }
            EmitError::NotASymbol {
                function,
                input,
                position,
            } => write!(
                f,
                "function `{function}`: entry {position} of input `{input}` is not a symbol"
            ),
            EmitError::SymbolBoundTwice { function, symbol } => write!(
                f,
                "function `{function}`: symbol `{symbol}` is bound twice by the inputs"
            ),
            EmitError::MissingInput {
                function,
                output,
                symbol,
            } => write!(
                f,
                "function `{function}`: output `{output}` depends on symbol `{symbol}`, which no input provides"
            ),
            EmitError::NonFiniteConstant {
                function,
                output,
                value,
            } => write!(
                f,
                "function `{function}`: output `{output}` contains the constant {value}, expected a finite number"
            ),
            EmitError::Internal { message, .. } => write!(
                f,
                "internal error: {message}; this is a bug in exodyn-codegen, please report it"
            ),
        }
    }
}

impl std::error::Error for EmitError {}
