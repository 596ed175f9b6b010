//! State-space systems (`description::system`) to code: the formulas built into one
//! symbolic graph, a continuous system discretised (forward Euler or Heun), the
//! Jacobians `F = ∂f/∂x`, `H = ∂h/∂x` (and `∂f/∂u` when asked) differentiated on that
//! graph, and a module with `f`, `h`, their Jacobians, the names, and a `System<T>`
//! implementing the runtime's `EkfModel`.

use std::collections::BTreeMap;

use proc_macro2::Literal;
use quote::{format_ident, quote};

use super::{GenerateError, Options};
use crate::description::system::formula::{Formula, Func};
use crate::description::{Discretisation, SystemModel};
use crate::emit::{EmitError, Function, Input, RustFile};
use crate::mechanics::DerivationError;
use crate::symbolic::{Graph, Id, OpCounts, Quantity, SymbolKind};

/// A generated system: its graph, functions and module text.
#[derive(Clone, Debug)]
pub struct GeneratedSystem {
    /// The graph every function was built on.
    pub graph: Graph,
    /// Each function's name and outputs, in emission order.
    pub functions: Vec<(String, Vec<Quantity>)>,
    /// The formatted Rust module.
    pub code: String,
}

impl GeneratedSystem {
    /// Operation counts of each generated function.
    pub fn op_counts(&self) -> Vec<(String, OpCounts)> {
        self.functions
            .iter()
            .map(|(name, outputs)| {
                let roots: Vec<Id> = outputs
                    .iter()
                    .flat_map(|q| q.entries.iter().copied())
                    .collect();
                (name.clone(), self.graph.op_counts(&roots))
            })
            .collect()
    }

    /// The named function's outputs.
    pub fn outputs(&self, name: &str) -> Option<&[Quantity]> {
        self.functions
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, q)| q.as_slice())
    }
}

fn symbolic(e: crate::symbolic::SymbolicError) -> GenerateError {
    GenerateError::Derivation(DerivationError::Symbolic(e))
}

/// Builds `f` in `g` with the values of `env`.
/// Builds the link-model quantities the formulas name (dotted names) into `g` under
/// those names: derived on the link model's own graph, then imported with its
/// coordinates, rates and accelerations replaced by the system's names for them.
fn link_model_quantities(
    g: &mut Graph,
    s: &SystemModel,
    env: &mut BTreeMap<String, Id>,
) -> Result<(), GenerateError> {
    let formulas = s
        .definitions
        .iter()
        .map(|(_, f)| f)
        .chain(&s.dynamics)
        .chain(&s.measurement);
    let mut names: Vec<String> = formulas
        .flat_map(|f| f.names().into_iter().map(|(n, _)| n.to_string()))
        .filter(|n| n.contains('.'))
        .collect();
    names.sort();
    names.dedup();
    if names.is_empty() {
        return Ok(());
    }
    let invalid = |m: String| GenerateError::Derivation(DerivationError::InvalidModel(m));
    let Some(link) = &s.link_model else {
        return Err(invalid(format!(
            "`{}` names a link model but the system has none (the description was not checked)",
            names[0]
        )));
    };
    let quantities = names
        .iter()
        .map(|n| {
            crate::description::system::link::formula_quantity(&link.model, n).map_err(invalid)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (source, roots) = crate::mechanics::link_quantities(&link.model, &quantities)
        .map_err(GenerateError::Derivation)?;
    let by_name = |name: &str| -> Option<Id> {
        let (list, index) = [("qdd", 2), ("qd", 1), ("q", 0)]
            .iter()
            .find_map(|(prefix, k)| {
                name.strip_prefix(prefix)
                    .and_then(|i| i.parse::<usize>().ok())
                    .map(|i| (*k, i))
            })?;
        env.get(link.coordinates[list].get(index)?).copied()
    };
    let copies = g.import(&source, &roots, by_name).map_err(symbolic)?;
    for (name, id) in names.into_iter().zip(copies) {
        env.insert(name, id);
    }
    Ok(())
}

fn build(g: &mut Graph, f: &Formula, env: &BTreeMap<String, Id>) -> Result<Id, GenerateError> {
    Ok(match f {
        Formula::Number(x) => g.constant(*x),
        Formula::Name(n, _) => *env.get(n).ok_or_else(|| {
            GenerateError::Derivation(DerivationError::InvalidModel(format!(
                "unknown name `{n}` (the description was not checked)"
            )))
        })?,
        Formula::Neg(a) => {
            let a = build(g, a, env)?;
            g.neg(a)
        }
        Formula::Binary(op, a, b) => {
            let (a, b) = (build(g, a, env)?, build(g, b, env)?);
            match op {
                '+' => g.add(a, b),
                '-' => g.sub(a, b),
                '*' => g.mul(a, b),
                _ => g.div(a, b),
            }
        }
        Formula::Power(a, n) => {
            let a = build(g, a, env)?;
            if *n == 0.5 {
                g.sqrt(a)
            } else if *n == -0.5 {
                let one = g.one();
                let s = g.sqrt(a);
                g.div(one, s)
            } else if *n == 0.0 {
                g.one()
            } else {
                g.powi(a, *n as i32)
            }
        }
        Formula::Call(func, args) => {
            let args = args
                .iter()
                .map(|a| build(g, a, env))
                .collect::<Result<Vec<_>, _>>()?;
            match (func, args.as_slice()) {
                (Func::Atan2, &[y, x]) => g.atan2(y, x),
                (Func::Sin, &[a]) => g.sin(a),
                (Func::Cos, &[a]) => g.cos(a),
                (Func::Tan, &[a]) => g.tan(a),
                (Func::Sqrt, &[a]) => g.sqrt(a),
                (Func::Exp, &[a]) => g.exp(a),
                (Func::Tanh, &[a]) => g.tanh(a),
                (Func::Abs, &[a]) => g.abs(a),
                _ => {
                    return Err(GenerateError::Derivation(DerivationError::InvalidModel(
                        format!(
                            "`{func:?}` with {} arguments (the description was not checked)",
                            args.len()
                        ),
                    )))
                }
            }
        }
    })
}

fn names_const(name: &str, doc: &str, names: &[String]) -> proc_macro2::TokenStream {
    let ident = format_ident!("{}", name);
    let n = Literal::usize_unsuffixed(names.len());
    quote! {
        #[doc = #doc]
        pub const #ident: [&str; #n] = [#(#names),*];
    }
}

/// Derives and emits the system.
///
/// # Errors
/// [`GenerateError`] when a formula cannot be built or emitted.
pub fn generate_system(
    s: &SystemModel,
    options: &Options,
) -> Result<GeneratedSystem, GenerateError> {
    let mut g = Graph::new();
    let mut env = BTreeMap::new();
    let symbols = |g: &mut Graph,
                   names: &[String],
                   kind: SymbolKind,
                   env: &mut BTreeMap<String, Id>|
     -> Result<Vec<Id>, GenerateError> {
        names
            .iter()
            .map(|n| {
                let id = g.symbol(n, kind).map_err(symbolic)?;
                env.insert(n.clone(), id);
                Ok(id)
            })
            .collect()
    };
    let x = symbols(&mut g, &s.states, SymbolKind::Input, &mut env)?;
    let u = symbols(&mut g, &s.inputs, SymbolKind::Input, &mut env)?;
    let runtime: Vec<String> = s
        .parameters
        .iter()
        .filter(|p| p.2)
        .map(|p| p.0.clone())
        .collect();
    let p = symbols(&mut g, &runtime, SymbolKind::Parameter, &mut env)?;
    for (name, value, at_runtime) in &s.parameters {
        if !at_runtime {
            let c = g.try_constant(*value).map_err(symbolic)?;
            env.insert(name.clone(), c);
        }
    }
    let dt = g.try_constant(s.period).map_err(symbolic)?;
    env.insert("dt".into(), dt);
    let pi = g.constant(std::f64::consts::PI);
    env.insert("pi".into(), pi);
    link_model_quantities(&mut g, s, &mut env)?;
    for (name, f) in &s.definitions {
        let id = build(&mut g, f, &env)?;
        env.insert(name.clone(), id);
    }
    let given = s
        .dynamics
        .iter()
        .map(|f| build(&mut g, f, &env))
        .collect::<Result<Vec<_>, _>>()?;
    let h = s
        .measurement
        .iter()
        .map(|f| build(&mut g, f, &env))
        .collect::<Result<Vec<_>, _>>()?;
    // The discrete map.
    let step = |g: &mut Graph, x: Id, rate: Id, scale: f64| {
        let d = g.scale(scale * s.period, rate);
        g.add(x, d)
    };
    let f: Vec<Id> = match s.continuous {
        None => given.clone(),
        Some(Discretisation::Euler) => x
            .iter()
            .zip(&given)
            .map(|(&xi, &gi)| step(&mut g, xi, gi, 1.0))
            .collect(),
        Some(Discretisation::Heun) => {
            let predicted: Vec<Id> = x
                .iter()
                .zip(&given)
                .map(|(&xi, &gi)| step(&mut g, xi, gi, 1.0))
                .collect();
            let pairs: Vec<(Id, Id)> = x.iter().copied().zip(predicted).collect();
            let at_predicted = g.substitute(&given, &pairs).map_err(symbolic)?;
            x.iter()
                .zip(given.iter().zip(&at_predicted))
                .map(|(&xi, (&k1, &k2))| {
                    let both = g.add(k1, k2);
                    step(&mut g, xi, both, 0.5)
                })
                .collect()
        }
    };
    let fx = g.jacobian(&f, &x).map_err(symbolic)?;
    let hx = g.jacobian(&h, &x).map_err(symbolic)?;
    let mut functions: Vec<(String, String, Vec<Quantity>)> = vec![
        (
            "f".into(),
            "The state transition `x_{k+1} = f(x_k, u_k)`.".into(),
            vec![Quantity::vector("x_next", f.clone())],
        ),
        (
            "f_jacobian".into(),
            "`F = ∂f/∂x` (row-major, N×N).".into(),
            vec![Quantity::matrix("f_x", &fx).map_err(symbolic)?],
        ),
        (
            "h".into(),
            "The measurement `z = h(x, u)`.".into(),
            vec![Quantity::vector("z", h.clone())],
        ),
        (
            "h_jacobian".into(),
            "`H = ∂h/∂x` (row-major, M×N).".into(),
            vec![Quantity::matrix("h_x", &hx).map_err(symbolic)?],
        ),
    ];
    if s.input_jacobian {
        let fu = g.jacobian(&f, &u).map_err(symbolic)?;
        functions.push((
            "f_input_jacobian".into(),
            "`∂f/∂u` (row-major, N×U).".into(),
            vec![Quantity::matrix("f_u", &fu).map_err(symbolic)?],
        ));
    }
    let how = match s.continuous {
        None => "discrete".to_string(),
        Some(Discretisation::Euler) => format!(
            "continuous, discretised by forward Euler with dt = {} s",
            s.period
        ),
        Some(Discretisation::Heun) => format!(
            "continuous, discretised by Heun's method with dt = {} s",
            s.period
        ),
    };
    let mut file = RustFile::new(&s.source, s.source_text.as_bytes())
        .real_trait(&format!("{}::Real", options.runtime));
    if let Some(l) = &s.link_model {
        file = file.also_from("link model", &l.source, &l.sha256);
        if let Some(p) = &l.patient {
            file = file.also_from("patient", &p.source, &p.sha256);
        }
    }
    let runtime_path: syn::Path = syn::parse_str(&options.runtime).map_err(|e| {
        GenerateError::Emit(EmitError::InvalidName {
            what: "runtime crate path".into(),
            name: crate::text::bounded(&options.runtime, 80),
            reason: e.to_string(),
        })
    })?;
    file.item(items(s, &runtime, &runtime_path, &how));
    for (name, doc, outputs) in &functions {
        let mut inputs = vec![Input::array("x", x.clone()), Input::array("u", u.clone())];
        if !p.is_empty() {
            inputs.push(Input::array("p", p.clone()));
        }
        file.function(Function {
            name: name.clone(),
            doc: format!("{doc}\n\nSystem `{}` ({how}), from `{}`.", s.name, s.source),
            inputs,
            outputs: outputs.clone(),
        });
    }
    let code = file.render(&g)?;
    Ok(GeneratedSystem {
        graph: g,
        functions: functions.into_iter().map(|(n, _, q)| (n, q)).collect(),
        code,
    })
}

/// The constants, the `System<T>` type and its `EkfModel` implementation.
fn items(
    s: &SystemModel,
    runtime: &[String],
    rt: &syn::Path,
    how: &str,
) -> proc_macro2::TokenStream {
    let (n, m, u) = (s.states.len(), s.measurements.len(), s.inputs.len());
    let (n_lit, m_lit, u_lit) = (
        Literal::usize_unsuffixed(n),
        Literal::usize_unsuffixed(m),
        Literal::usize_unsuffixed(u),
    );
    let p_lit = Literal::usize_unsuffixed(runtime.len());
    let name = &s.name;
    let period = Literal::f64_unsuffixed(s.period);
    let defaults: Vec<_> = s
        .parameters
        .iter()
        .filter(|p| p.2)
        .map(|p| {
            let l = Literal::f64_unsuffixed(p.1.abs());
            if p.1 < 0.0 {
                quote! { -#l }
            } else {
                quote! { #l }
            }
        })
        .collect();
    let states = names_const(
        "STATE_NAMES",
        " Names of the states, in the order of `x`.",
        &s.states,
    );
    let inputs = names_const(
        "INPUT_NAMES",
        " Names of the inputs, in the order of `u`.",
        &s.inputs,
    );
    let measurements = names_const(
        "MEASUREMENT_NAMES",
        " Names of the measurements, in the order of `z`.",
        &s.measurements,
    );
    let parameters = names_const(
        "PARAMETER_NAMES",
        " Names of the runtime parameters, in the order of `p`.",
        runtime,
    );
    let doc = format!(" The system `{name}` ({how}) as a value implementing the runtime's `EkfModel`, holding its runtime parameters.");
    let (call, field) = if runtime.is_empty() {
        (quote! {}, quote! {})
    } else {
        (quote! { , &self.p }, quote! { pub p: [T; #p_lit], })
    };
    let new_body = if runtime.is_empty() {
        quote! { Self { _real: core::marker::PhantomData } }
    } else {
        quote! { Self { p: DEFAULT_PARAMETERS.map(T::lit), _real: core::marker::PhantomData } }
    };
    quote! {
        /// Name of the system.
        pub const NAME: &str = #name;
        /// Number of states (`N`), measurements (`M`) and inputs (`U`).
        pub const SIZES: (usize, usize, usize) = (#n_lit, #m_lit, #u_lit);
        /// The filter period `dt` (s) the formulas were written for.
        pub const PERIOD: f64 = #period;
        #states
        #inputs
        #measurements
        #parameters
        /// The description's values of the runtime parameters.
        pub const DEFAULT_PARAMETERS: [f64; #p_lit] = [#(#defaults),*];

        #[doc = #doc]
        #[derive(Clone, Copy, Debug)]
        pub struct System<T> {
            /// The runtime parameters (`PARAMETER_NAMES`), the description's values by default.
            #field
            _real: core::marker::PhantomData<T>,
        }

        impl<T: #rt::Real> System<T> {
            /// The system with the description's parameter values.
            pub fn new() -> Self {
                #new_body
            }
        }

        impl<T: #rt::Real> Default for System<T> {
            fn default() -> Self {
                Self::new()
            }
        }

        impl<T: #rt::linalg::Scalar> #rt::estimate::EkfModel<#n_lit, #m_lit, #u_lit> for System<T> {
            type Real = T;
            fn f(&self, x: &[T; #n_lit], u: &[T; #u_lit]) -> [T; #n_lit] {
                f(x, u #call)
            }
            fn f_jacobian(&self, x: &[T; #n_lit], u: &[T; #u_lit]) -> [[T; #n_lit]; #n_lit] {
                f_jacobian(x, u #call)
            }
            fn h(&self, x: &[T; #n_lit], u: &[T; #u_lit]) -> [T; #m_lit] {
                h(x, u #call)
            }
            fn h_jacobian(&self, x: &[T; #n_lit], u: &[T; #u_lit]) -> [[T; #n_lit]; #m_lit] {
                h_jacobian(x, u #call)
            }
        }
    }
}
