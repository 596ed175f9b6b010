//! State-space systems (`description::system`) to code: the formulas built into one
//! symbolic graph, a continuous system discretised (forward Euler or Heun), the
//! Jacobians `F = ∂f/∂x`, `H = ∂h/∂x` (and `∂f/∂u` when asked) differentiated on that
//! graph, the filter's covariance kernels traced on the same graph (`F P Fᵀ + Q` with
//! `F`'s zeros and constants folded, the scalar update's rank-one step and `P h` over
//! each row of `H`'s structural non-zeros, the `L D Lᵀ` pivots), and a module with `f`, `h`, their Jacobians, the kernels, the names, and a
//! `System<T>` implementing the runtime's `EkfModel`.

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
    /// The functions as the emitter took them (arguments and outputs), in emission
    /// order: what `exodyn-jit` compiles at run time.
    pub emitted: Vec<Function>,
    /// For each measurement, the first one whose row of `H` is the same expression (the
    /// chains of `EkfModel::next_with_row`).
    pub first_with_row: Vec<usize>,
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

/// An argument name no symbol of `g` has: `base`, lengthened by `_` until unused (and,
/// for the prefix of fresh symbols `{name}_…`, until no symbol starts with `{name}_`).
fn fresh_name(g: &Graph, base: &str, as_prefix: bool) -> String {
    let mut name = base.to_string();
    while g
        .symbols()
        .any(|(_, s)| s.name == name || (as_prefix && s.name.starts_with(&format!("{name}_"))))
    {
        name.push('_');
    }
    name
}

/// For each measurement, the first one whose row of `H` is the same node list (one
/// expression, by hash-consing).
fn first_with_row(hx: &[Vec<Id>]) -> Vec<usize> {
    (0..hx.len())
        .map(|j| (0..j).find(|&i| hx[i] == hx[j]).unwrap_or(j))
        .collect()
}

/// A square matrix argument `prefix` of fresh symbols `{prefix}_{c}_{r}` (all `n²`, so
/// that the argument is a plain `[T; n²]`) holding a symmetric matrix column by column,
/// as nalgebra's `as_slice` gives it (`[c · n + r]` is row r, column c), and the matrix
/// read from its lower triangle (`r ≥ c`).
fn symmetric_input(
    g: &mut Graph,
    prefix: &str,
    n: usize,
) -> Result<(Input, Vec<Vec<Id>>), GenerateError> {
    let rows = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    g.symbol(&format!("{prefix}_{a}_{b}"), SymbolKind::Input)
                        .map_err(symbolic)
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let lower = (0..n)
        .map(|a| (0..n).map(|b| rows[a.min(b)][a.max(b)]).collect())
        .collect();
    Ok((Input::array(prefix, rows.concat()), lower))
}

/// A vector argument `prefix` of fresh symbols `{prefix}_{a}`.
fn vector_input(g: &mut Graph, prefix: &str, n: usize) -> Result<(Input, Vec<Id>), GenerateError> {
    let v = (0..n)
        .map(|a| {
            g.symbol(&format!("{prefix}_{a}"), SymbolKind::Input)
                .map_err(symbolic)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((Input::array(prefix, v.clone()), v))
}

/// One kernel function: name, doc, inputs after `x`, `u` (and `p`) when it takes them,
/// outputs.
struct Kernel {
    name: String,
    doc: String,
    takes_state: bool,
    inputs: Vec<Input>,
    output: Quantity,
}

/// The extended Kalman filter's covariance kernels for the `n` states, traced on `g`
/// where `fx` is `F` and `hx` is `H`: straight-line code in place of the runtime's
/// dense loops. The kernels share one set of covariance symbols (each binds it as its
/// `cov`) and read only its lower triangle.
fn covariance_kernels(
    g: &mut Graph,
    fx: &[Vec<Id>],
    hx: &[Vec<Id>],
    first: &[usize],
    n: usize,
) -> Result<Vec<Kernel>, GenerateError> {
    // `F P Fᵀ + Q` as `G = F P`, then the lower triangle of `G Fᵀ`: zeros of F drop out
    // of every sum, ones leave their factor alone.
    let prefix = fresh_name(g, "cov", true);
    let (cov_in, p) = symmetric_input(g, &prefix, n)?;
    let prefix = fresh_name(g, "noise", true);
    let (noise_in, q) = symmetric_input(g, &prefix, n)?;
    let fp: Vec<Vec<Id>> = (0..n)
        .map(|a| {
            (0..n)
                .map(|l| {
                    let terms: Vec<Id> = (0..n).map(|k| g.mul(fx[a][k], p[k][l])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect();
    let mut predicted = Vec::with_capacity(n * (n + 1) / 2);
    for a in 0..n {
        for b in 0..=a {
            let mut terms: Vec<Id> = (0..n).map(|l| g.mul(fp[a][l], fx[b][l])).collect();
            terms.push(q[a][b]);
            predicted.push(g.sum(&terms));
        }
    }
    // The measurement update's step along P h: P − a (P h)(P h)ᵀ, dx + b P h.
    let prefix = fresh_name(g, "ph", true);
    let (ph_in, ph) = vector_input(g, &prefix, n)?;
    let prefix = fresh_name(g, "scalars", true);
    let (scalars_in, scalars) = vector_input(g, &prefix, 2)?;
    let prefix = fresh_name(g, "dx", true);
    let (dx_in, dx) = vector_input(g, &prefix, n)?;
    let k: Vec<Id> = ph.iter().map(|&v| g.mul(v, scalars[0])).collect();
    let step: Vec<Id> = ph.iter().map(|&v| g.mul(v, scalars[1])).collect();
    let mut updated = Vec::with_capacity(n * (n + 1) / 2 + n);
    for a in 0..n {
        for b in 0..=a {
            let t = g.mul(k[a], ph[b]);
            updated.push(g.sub(p[a][b], t));
        }
    }
    for a in 0..n {
        updated.push(g.add(dx[a], step[a]));
    }
    // Per measurement j: P hⱼ, hⱼ P hⱼ and hⱼ dx over the row's structural non-zeros,
    // its constant entries folded.
    let prefix = fresh_name(g, "hrow", true);
    let (hrow_in, hrow) = vector_input(g, &prefix, n)?;
    let mut columns = Vec::with_capacity(hx.len());
    for (j, row) in hx.iter().enumerate() {
        if first[j] != j {
            // A row met before: the filter takes this measurement with that one.
            continue;
        }
        let h: Vec<Option<Id>> = row
            .iter()
            .zip(&hrow)
            .map(|(&e, &sym)| match g.as_constant(e) {
                Some(0.0) => None,
                Some(_) => Some(e),
                None => Some(sym),
            })
            .collect();
        let mut out: Vec<Id> = (0..n)
            .map(|a| {
                let terms: Vec<Id> = (0..n)
                    .filter_map(|c| h[c].map(|hc| g.mul(p[a][c], hc)))
                    .collect();
                g.sum(&terms)
            })
            .collect();
        let hph: Vec<Id> = (0..n)
            .filter_map(|c| h[c].map(|hc| g.mul(hc, out[c])))
            .collect();
        let hdx: Vec<Id> = (0..n)
            .filter_map(|c| h[c].map(|hc| g.mul(hc, dx[c])))
            .collect();
        let (hph, hdx) = (g.sum(&hph), g.sum(&hdx));
        out.push(hph);
        out.push(hdx);
        columns.push(Kernel {
            name: format!("measurement_column_{j}"),
            doc: format!(
                "For measurement {j} (and any later one with the same row of `H`), from its row\n`hrow` of `H` (read where not structurally zero or constant), the lower triangle of\n`cov` (P) and the state change `dx`: `P h` (entries 0..N), `h P hᵀ` (N) and `h dx`\n(N + 1)."
            ),
            takes_state: false,
            inputs: vec![cov_in.clone(), hrow_in.clone(), dx_in.clone()],
            output: Quantity::vector("column", out),
        });
    }
    // The pivots of P = L D Lᵀ, row by row (`runtime::linalg::Ldlt`'s order).
    let a = &p;
    let mut l = vec![vec![g.zero(); n]; n];
    let mut d = Vec::with_capacity(n);
    for j in 0..n {
        let ld: Vec<Id> = (0..j).map(|k| g.mul(l[j][k], d[k])).collect();
        let mut pivot = a[j][j];
        for k in 0..j {
            let t = g.mul(l[j][k], ld[k]);
            pivot = g.sub(pivot, t);
        }
        d.push(pivot);
        let one = g.one();
        let inverse = g.div(one, pivot);
        for i in j + 1..n {
            let mut v = a[i][j];
            for k in 0..j {
                let t = g.mul(l[i][k], ld[k]);
                v = g.sub(v, t);
            }
            l[i][j] = g.mul(v, inverse);
        }
    }
    let mut kernels = vec![
        Kernel {
            name: "covariance_predict".into(),
            doc: "The predicted covariance `F P Fᵀ + Q` from the lower triangles of `cov` (P) and\n`noise` (Q), `F = ∂f/∂x` at `(x, u)` unrolled over its structural non-zeros: the\nlower triangle, row by row.".into(),
            takes_state: true,
            inputs: vec![cov_in.clone(), noise_in],
            output: Quantity::vector("lower", predicted),
        },
        Kernel {
            name: "covariance_update".into(),
            doc: "The measurement update's step from the lower triangle of `cov` (P), `ph` (P h),\n`scalars` (a, b) and `dx`: the lower triangle of `P − a (P h)(P h)ᵀ` row by row\n(entries 0..N(N+1)/2), then `dx + b P h`.".into(),
            takes_state: false,
            inputs: vec![cov_in.clone(), ph_in, scalars_in, dx_in.clone()],
            output: Quantity::vector("lower", updated),
        },
        Kernel {
            name: "covariance_pivots".into(),
            doc: "The pivots `D` of `P = L D Lᵀ` from the lower triangle of `cov` (P): P is\npositive definite exactly when all are positive and finite (a non-finite entry\nmakes a later pivot non-finite).".into(),
            takes_state: false,
            inputs: vec![cov_in.clone()],
            output: Quantity::vector("pivots", d),
        },
    ];
    kernels.extend(columns);
    Ok(kernels)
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
    let first = first_with_row(&hx);
    let kernels = covariance_kernels(&mut g, &fx, &hx, &first, x.len())?;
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
    file.item(items(s, &runtime, &runtime_path, &how, &first));
    // The argument names `x`, `u`, `p`, unless a state, input or parameter has one.
    let (arg_x, arg_u, arg_p) = (
        fresh_name(&g, "x", false),
        fresh_name(&g, "u", false),
        fresh_name(&g, "p", false),
    );
    let mut emitted = Vec::new();
    for (name, doc, outputs) in &functions {
        let mut inputs = vec![
            Input::array(&arg_x, x.clone()),
            Input::array(&arg_u, u.clone()),
        ];
        if !p.is_empty() {
            inputs.push(Input::array(&arg_p, p.clone()));
        }
        let function = Function {
            name: name.clone(),
            doc: format!("{doc}\n\nSystem `{}` ({how}), from `{}`.", s.name, s.source),
            inputs,
            outputs: outputs.clone(),
        };
        emitted.push(function.clone());
        file.function(function);
    }
    for k in kernels {
        let mut inputs = Vec::new();
        if k.takes_state {
            inputs.push(Input::array(&arg_x, x.clone()));
            inputs.push(Input::array(&arg_u, u.clone()));
            if !p.is_empty() {
                inputs.push(Input::array(&arg_p, p.clone()));
            }
        }
        inputs.extend(k.inputs);
        let function = Function {
            name: k.name.clone(),
            doc: format!(
                "{}\n\nA kernel of the filter for system `{}` ({how}), from `{}`. Matrix arguments\nare symmetric, column by column as nalgebra stores them; only entries on or below\nthe diagonal are read.",
                k.doc, s.name, s.source
            ),
            inputs,
            outputs: vec![k.output.clone()],
        };
        emitted.push(function.clone());
        file.function(function);
        functions.push((k.name, String::new(), vec![k.output]));
    }
    let code = file.render(&g)?;
    Ok(GeneratedSystem {
        graph: g,
        functions: functions.into_iter().map(|(n, _, q)| (n, q)).collect(),
        emitted,
        first_with_row: first,
        code,
    })
}

/// The constants, the `System<T>` type and its `EkfModel` implementation.
fn items(
    s: &SystemModel,
    runtime: &[String],
    rt: &syn::Path,
    how: &str,
    first: &[usize],
) -> proc_macro2::TokenStream {
    let (n, m, u) = (s.states.len(), s.measurements.len(), s.inputs.len());
    let (n_lit, m_lit, u_lit) = (
        Literal::usize_unsuffixed(n),
        Literal::usize_unsuffixed(m),
        Literal::usize_unsuffixed(u),
    );
    let p_lit = Literal::usize_unsuffixed(runtime.len());
    let n1_lit = Literal::usize_unsuffixed(n + 1);
    let n2_lit = Literal::usize_unsuffixed(n + 2);
    let lower_len = Literal::usize_unsuffixed(n * (n + 1) / 2);
    let nn_lit = Literal::usize_unsuffixed(n * n);
    // The lower triangle, row by row, into the matrix (nalgebra's `(row, column)` index;
    // constant indices of a fixed-size matrix, so no bounds check remains).
    let store_lower = (0..n)
        .flat_map(|a| (0..=a).map(move |b| (a, b)))
        .enumerate()
        .map(|(i, (a, b))| {
            let (i, a, b) = (
                Literal::usize_unsuffixed(i),
                Literal::usize_unsuffixed(a),
                Literal::usize_unsuffixed(b),
            );
            quote! { p[(#a, #b)] = lower[#i]; }
        })
        .collect::<Vec<_>>();
    // The diagonal's places in a lower triangle stored row by row.
    let diagonal = (0..n).map(|a| Literal::usize_unsuffixed(a * (a + 3) / 2));
    // Rows of H that are one expression (the same node of the hash-consed graph).
    let next_arms = (0..m).filter_map(|j| {
        let next = (j + 1..m).find(|&i| first[i] == first[j])?;
        let (j, next) = (
            Literal::usize_unsuffixed(j),
            Literal::usize_unsuffixed(next),
        );
        Some(quote! { #j => Some(#next), })
    });
    // Each measurement's column kernel: its row's first measurement's.
    let column_arms = (0..m).map(|j| {
        let f = format_ident!("measurement_column_{}", first[j]);
        let j = Literal::usize_unsuffixed(j);
        quote! { #j => #f(columns, h, dx), }
    });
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
    let layout = |module: &str, doc: &str, names: &[String]| {
        let entries: Vec<(&str, Option<&str>)> = names.iter().map(|n| (n.as_str(), None)).collect();
        super::index_module(module, doc, &entries)
    };
    let state_layout = layout("state", " The states by name: indices into `x`.", &s.states);
    let input_layout = layout("input", " The inputs by name: indices into `u`.", &s.inputs);
    let measurement_layout = layout(
        "measurement",
        " The measurements by name: indices into `z` (and the rows of `h` and `H`).",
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
        #state_layout
        #inputs
        #input_layout
        #measurements
        #measurement_layout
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
            // The kernels take the matrices as nalgebra's column-major slices (a fixed
            // size, so the conversion never fails) and read their lower triangles.
            fn covariance_predict(
                &self,
                x: &[T; #n_lit],
                u: &[T; #u_lit],
                p: &mut #rt::linalg::Matrix<T, #n_lit, #n_lit>,
                q: &#rt::linalg::Matrix<T, #n_lit, #n_lit>,
            ) -> bool {
                let (Ok(p_columns), Ok(q_columns)) = (<&[T; #nn_lit]>::try_from(p.as_slice()), <&[T; #nn_lit]>::try_from(q.as_slice())) else {
                    return false;
                };
                let lower = covariance_predict(x, u #call, p_columns, q_columns);
                let finite = [#(lower[#diagonal]),*].iter().all(|v| <T as #rt::Real>::is_finite(*v));
                if finite {
                    #(#store_lower)*
                }
                finite
            }
            #[inline(never)]
            fn covariance_update(
                &self,
                p: &mut #rt::linalg::Matrix<T, #n_lit, #n_lit>,
                dx: &mut [T; #n_lit],
                ph: &[T; #n_lit],
                a: T,
                b: T,
            ) {
                let Ok(columns) = <&[T; #nn_lit]>::try_from(p.as_slice()) else {
                    return;
                };
                let lower = covariance_update(columns, ph, &[a, b], dx);
                #(#store_lower)*
                *dx = core::array::from_fn(|a| lower[#lower_len + a]);
            }
            fn covariance_column(
                &self,
                j: usize,
                p: &#rt::linalg::Matrix<T, #n_lit, #n_lit>,
                h: &[T; #n_lit],
                dx: &[T; #n_lit],
                ph: &mut [T; #n_lit],
            ) -> (T, T) {
                let Ok(columns) = <&[T; #nn_lit]>::try_from(p.as_slice()) else {
                    return (T::lit(f64::NAN), T::lit(f64::NAN));
                };
                let c = match j {
                    #(#column_arms)*
                    _ => [T::lit(f64::NAN); #n2_lit],
                };
                *ph = core::array::from_fn(|a| c[a]);
                (c[#n_lit], c[#n1_lit])
            }
            fn next_with_row(&self, j: usize) -> Option<usize> {
                match j {
                    #(#next_arms)*
                    _ => None,
                }
            }
            fn is_positive_definite(&self, p: &#rt::linalg::Matrix<T, #n_lit, #n_lit>) -> bool {
                let zero = <T as #rt::Real>::zero();
                let Ok(columns) = <&[T; #nn_lit]>::try_from(p.as_slice()) else {
                    return false;
                };
                covariance_pivots(columns).iter().all(|d| <T as #rt::Real>::is_finite(*d) && *d > zero)
            }
        }
    }
}
