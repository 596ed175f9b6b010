//! The driver: a validated [`Model`] in, a formatted Rust module out ([`generate`]);
//! [`Builder`], the `prost-build`-style entry point for build scripts; and
//! [`write_crate`], the standalone crate `exodyn generate --out` writes.
//!
//! **Invariant:** `files` and `standalone` are the only code in the library that
//! writes to the file system, and every write is all-or-nothing: through a temporary
//! file or directory and a rename.

mod builder;
mod c_abi;
mod files;
mod items;
mod lqr;
mod standalone;
mod system;

use std::fmt;
use std::path::PathBuf;

pub use crate::text::RESERVED_MODEL_NAMES;
pub use builder::Builder;
pub use c_abi::{c_abi_wrappers, CModel};
pub use files::{write_files, write_if_changed};
pub use standalone::{write_crate, CrateOptions, RuntimeDependency, RUNTIME_VERSION};
pub use system::{generate_system, GeneratedSystem};

/// A typed layout: `pub mod <module>` with one `usize` constant per name, its index,
/// named by the name in upper case (`knee` → `KNEE`; a name that would repeat an earlier
/// constant gets its index appended), each documented with the name and, if given, its
/// unit. Generated code and its readers index arrays by these, never by literals.
pub(crate) fn index_module(
    module: &str,
    doc: &str,
    entries: &[(&str, Option<&str>)],
) -> proc_macro2::TokenStream {
    let module = quote::format_ident!("{}", module);
    let mut seen = std::collections::BTreeSet::new();
    let consts = entries.iter().enumerate().map(|(i, (name, unit))| {
        let mut constant = crate::text::to_identifier(&name.to_uppercase())
            .unwrap_or_else(|_| format!("ENTRY_{i}"));
        if !seen.insert(constant.clone()) {
            constant = format!("{constant}_{i}");
            seen.insert(constant.clone());
        }
        let ident = quote::format_ident!("{}", constant);
        let line = match unit {
            Some(u) => format!(" `{}` ({u}).", crate::text::one_line(name)),
            None => format!(" `{}`.", crate::text::one_line(name)),
        };
        let i = proc_macro2::Literal::usize_unsuffixed(i);
        quote::quote! {
            #[doc = #line]
            pub const #ident: usize = #i;
        }
    });
    quote::quote! {
        #[doc = #doc]
        pub mod #module {
            #(#consts)*
        }
    }
}

/// The one lint policy of a module that includes generated code, written on the `mod`
/// item by every includer (`Builder`'s `models.rs`, the standalone crate's `lib.rs`, the
/// tests' expression families): emitted literals are exact model values, which clippy's
/// `approx_constant` would take for approximations of π or e.
pub const MODULE_LINTS: &str = "#[allow(clippy::approx_constant, reason = \"emitted literals are exact model values, not approximations of constants\")]";

/// `pub mod name { include!(path) }` under [`MODULE_LINTS`], with a doc line.
pub fn module_including(name: &str, doc: &str, include: &str) -> String {
    format!("/// {doc}\n{MODULE_LINTS}\npub mod {name} {{\n    include!({include});\n}}\n")
}

use crate::description::{self, Model};
use crate::emit::{EmitError, Function, Input, RustFile};
use crate::mechanics::{Argument, Derivation, DerivationError};
use crate::symbolic::OpCounts;

/// Options of one generation run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Path of the runtime crate in the generated code (default `exodyn_runtime`).
    pub runtime: String,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            runtime: "exodyn_runtime".into(),
        }
    }
}

/// The result of generating one model.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The derivation (graph, symbols, functions), for counts and evaluation.
    pub derivation: Derivation,
    /// The formatted Rust source of the model's module.
    pub code: String,
}

impl Generated {
    /// Operation counts of each generated function, in emission order.
    pub fn op_counts(&self) -> Vec<(String, OpCounts)> {
        self.derivation
            .functions
            .iter()
            .map(|f| (f.name.clone(), self.derivation.graph.op_counts(&f.roots())))
            .collect()
    }
}

/// Why generation failed. Its `Display` starts with `error: ` like every diagnostic.
#[derive(Debug)]
pub enum GenerateError {
    /// The description is invalid.
    Description(description::Diagnostics),
    /// The model cannot be derived (too large, or a model built in code that breaks an
    /// invariant).
    Derivation(DerivationError),
    /// The emitter refused the derived functions.
    Emit(EmitError),
    /// The model's `control: lqr:` design failed.
    Control(crate::control::LqrError),
    /// Reading or writing a file failed.
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
    },
    /// An output path that cannot be used, with the reason.
    Output {
        /// The path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

impl fmt::Display for GenerateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GenerateError::Description(d) => write!(f, "{d}"),
            GenerateError::Derivation(DerivationError::Symbolic(e)) => {
                write!(f, "internal error: {e}; please report it")
            }
            GenerateError::Derivation(e) => write!(f, "error: {e}"),
            GenerateError::Emit(e @ EmitError::Internal { .. }) => write!(f, "{e}"),
            GenerateError::Emit(e) => write!(f, "error: {e}"),
            GenerateError::Control(e) => {
                write!(f, "error: the LQR design of `control: lqr:` failed: {e}")
            }
            GenerateError::Io { path, error } => write!(
                f,
                "error: {}: {error}",
                crate::text::one_line(&path.display().to_string())
            ),
            GenerateError::Output { path, reason } => write!(
                f,
                "error: {}: {reason}",
                crate::text::one_line(&path.display().to_string())
            ),
        }
    }
}

impl std::error::Error for GenerateError {}

impl From<DerivationError> for GenerateError {
    fn from(e: DerivationError) -> Self {
        GenerateError::Derivation(e)
    }
}

impl From<EmitError> for GenerateError {
    fn from(e: EmitError) -> Self {
        GenerateError::Emit(e)
    }
}

/// The functions of `derivation` (of `model`) as the emitter takes them: the argument
/// arrays of each (`q`, `qd`, `qdd`, `tau`, `beta_b`, then the symbolic parameters `p`)
/// and its outputs. The emitter writes them as Rust; `exodyn-jit` compiles the same
/// functions at run time.
pub fn functions(model: &Model, derivation: &Derivation) -> Vec<Function> {
    let n = model.dof();
    let inputs = |args: &[Argument]| -> Vec<Input> {
        let mut inputs: Vec<Input> = args
            .iter()
            .filter_map(|a| {
                let (name, symbols) = match a {
                    Argument::Q => ("q", &derivation.q),
                    Argument::Qd => ("qd", &derivation.qd),
                    Argument::Qdd => ("qdd", &derivation.qdd),
                    Argument::Tau => ("tau", &derivation.tau),
                    Argument::Immersion => {
                        return derivation.immersion.map(|b| Input::scalar("beta_b", b));
                    }
                };
                Some(Input::array(name, symbols.clone()))
            })
            .collect();
        if !derivation.params.is_empty() {
            inputs.push(Input::array("p", derivation.params.clone()));
        }
        inputs
    };
    derivation
        .functions
        .iter()
        .map(|f| Function {
            name: f.name.clone(),
            doc: format!(
                "{}\n\nModel `{}` ({n} degrees of freedom), from `{}`.",
                f.doc, model.name, model.source
            ),
            inputs: inputs(&f.arguments),
            outputs: f.outputs.clone(),
        })
        .collect()
}

/// Derives and emits every quantity of `model`.
///
/// # Errors
/// [`GenerateError`] when the model cannot be derived or the derived functions cannot
/// be emitted.
pub fn generate(model: &Model, options: &Options) -> Result<Generated, GenerateError> {
    // Values written as literals outside the graph (the emitter checks the graph's own).
    let literals = model
        .gravity
        .iter()
        .copied()
        .chain(model.parameter_values());
    if let Some(value) = literals.into_iter().find(|v| !v.is_finite()) {
        return Err(GenerateError::Emit(EmitError::NonFiniteConstant {
            function: "(model constants)".into(),
            output: "GRAVITY or a parameter default".into(),
            value,
        }));
    }
    let derivation = Derivation::new(model)?;
    let runtime: syn::Path = syn::parse_str(&options.runtime).map_err(|e| {
        GenerateError::Emit(EmitError::InvalidName {
            what: "runtime crate path".into(),
            name: crate::text::bounded(&options.runtime, 80),
            reason: e.to_string(),
        })
    })?;
    let mut file = RustFile::new(&model.source, model.source_text.as_bytes())
        .real_trait(&format!("{}::Real", options.runtime));
    if let Some(p) = &model.patient {
        file = file.also_from("patient", &p.source, &p.sha256);
    }
    file.item(items::model_items(model, &derivation, &runtime));
    if let Some(spec) = &model.lqr {
        let design = crate::control::design(model, spec).map_err(GenerateError::Control)?;
        file.item(lqr::lqr_module(&model.name, &design));
    }
    for f in functions(model, &derivation) {
        file.function(f);
    }
    let mut code = file.render(&derivation.graph)?;
    for spec in model.hydro.iter().flat_map(|h| &h.sub_models) {
        let sub = model.sub_model(spec).map_err(|reason| {
            GenerateError::Derivation(DerivationError::InvalidModel(format!(
                "sub-model `{}`: {reason}",
                spec.name
            )))
        })?;
        let inner = generate(&sub, options)?.code;
        let base = &model.links[spec.base].name;
        let tip = &model.links[spec.tip].name;
        code.push_str(&format!(
            "\n/// Sub-model `{}` of `{}`: the chain from `{base}` to `{tip}`, re-rooted at `{base}`, with its buoyancy and drag.\npub mod {} {{\n",
            spec.name, model.name, spec.name
        ));
        for line in inner.lines() {
            if line.is_empty() {
                code.push('\n');
            } else {
                code.push_str("    ");
                code.push_str(line);
                code.push('\n');
            }
        }
        code.push_str("}\n");
    }
    Ok(Generated { derivation, code })
}
