//! Expression families compiled by `build.rs` and evaluated again by the tests with the
//! interpreter; each family exercises a different part of the simplifier and emitter.
//!
//! This file is shared: `build.rs` includes it with `#[path]`, and the crate exports it.

use exodyn_codegen::emit::{EmitError, Function, Input, RustFile};
use exodyn_codegen::symbolic::{Graph, Id, Quantity, SymbolKind, SymbolicError};

/// One family: a graph, its input symbols and its output expressions.
pub struct Family {
    /// Module name of the compiled family.
    pub name: &'static str,
    /// The graph.
    pub graph: Graph,
    /// Inputs `x[0..n]`.
    pub inputs: Vec<Id>,
    /// Outputs `y[0..m]`.
    pub outputs: Vec<Id>,
    /// Inputs are drawn uniformly from this interval.
    pub domain: (f64, f64),
}

/// Names of all families, in the order of [`all`].
pub const NAMES: [&str; 8] = [
    "polynomial",
    "trigonometric",
    "rational",
    "nonsmooth",
    "rotation_chain",
    "rotation_chain_jacobian",
    "pendulum",
    "tanh_and_powers",
];

fn inputs(g: &mut Graph, n: usize) -> Result<Vec<Id>, SymbolicError> {
    (0..n)
        .map(|i| g.symbol(&format!("x{i}"), SymbolKind::Input))
        .collect()
}

/// Every family.
///
/// # Errors
/// Only on misuse of the symbolic API.
pub fn all() -> Result<Vec<Family>, SymbolicError> {
    let mut families = Vec::new();
    for name in NAMES {
        let mut g = Graph::new();
        let x = inputs(&mut g, 3)?;
        let mut domain = (-2.0, 2.0);
        let outputs = match name {
            "polynomial" => {
                // x0^3 - 2 x0 x1 + x2^2 / 4 + 7 and (x0 + x1)^2 x2 - x1.
                let c = g.powi(x[0], 3);
                let p = g.mul(x[0], x[1]);
                let p = g.scale(-2.0, p);
                let q = g.square(x[2]);
                let four = g.constant(4.0);
                let q = g.div(q, four);
                let seven = g.constant(7.0);
                let y0 = g.sum(&[c, p, q, seven]);
                let s = g.add(x[0], x[1]);
                let s2 = g.square(s);
                let y1 = g.mul(s2, x[2]);
                let y1 = g.sub(y1, x[1]);
                vec![y0, y1]
            }
            "trigonometric" => {
                // sin(x0 + 2 x1) cos(x0) - tan(x1 / 3), sin(x0)^2 + cos(x0)^2, cos(x0 - x1).
                let two_x1 = g.scale(2.0, x[1]);
                let a = g.add(x[0], two_x1);
                let sa = g.sin(a);
                let c0 = g.cos(x[0]);
                let t = g.scale(1.0 / 3.0, x[1]);
                let t = g.tan(t);
                let y0 = g.mul(sa, c0);
                let y0 = g.sub(y0, t);
                let s0 = g.sin(x[0]);
                let s2 = g.square(s0);
                let c2 = g.square(c0);
                let y1 = g.add(s2, c2);
                let d = g.sub(x[0], x[1]);
                let y2 = g.cos(d);
                vec![y0, y1, y2]
            }
            "rational" => {
                // x0 / (1 + x1^2) + (x0 - x2) / (2 + sin x1), (x1^2 + 0.5)^-3.
                let one = g.one();
                let x1sq = g.square(x[1]);
                let den = g.add(one, x1sq);
                let a = g.div(x[0], den);
                let n = g.sub(x[0], x[2]);
                let two = g.constant(2.0);
                let s1 = g.sin(x[1]);
                let den2 = g.add(two, s1);
                let b = g.div(n, den2);
                let y0 = g.add(a, b);
                let half = g.constant(0.5);
                let base = g.add(x1sq, half);
                let y1 = g.powi(base, -3);
                let y2 = g.powi(den, -1);
                vec![y0, y1, y2]
            }
            "nonsmooth" => {
                // sqrt(1 + x0^2) tanh(x1) - |x2| sign(x0), min(x0, x1) + max(x1, x2),
                // select(x0 - x1, x2, -x2).
                let one = g.one();
                let x0sq = g.square(x[0]);
                let r = g.add(one, x0sq);
                let r = g.sqrt(r);
                let th = g.tanh(x[1]);
                let a = g.mul(r, th);
                let ab = g.abs(x[2]);
                let sg = g.sign(x[0]);
                let b = g.mul(ab, sg);
                let y0 = g.sub(a, b);
                let mn = g.min(x[0], x[1]);
                let mx = g.max(x[1], x[2]);
                let y1 = g.add(mn, mx);
                let d = g.sub(x[0], x[1]);
                let nx2 = g.neg(x[2]);
                let y2 = g.select(d, x[2], nx2);
                vec![y0, y1, y2]
            }
            "rotation_chain" => {
                domain = (-3.2, 3.2);
                rotation_chain(&mut g, &x)
            }
            "rotation_chain_jacobian" => {
                domain = (-3.2, 3.2);
                let t = rotation_chain(&mut g, &x);
                g.jacobian(&t, &x)?.into_iter().flatten().collect()
            }
            "pendulum" => {
                // Gravity torques and their Jacobian for unit parameters.
                let q01 = g.add(x[0], x[1]);
                let c0 = g.cos(x[0]);
                let c01 = g.cos(q01);
                let a = g.scale(9.81 * (2.0 * 0.2 + 1.5 * 0.4), c0);
                let b = g.scale(9.81 * 1.5 * 0.25, c01);
                let g0 = g.add(a, b);
                let grav = vec![g0, b];
                let mut out = grav.clone();
                out.extend(g.jacobian(&grav, &x[..2])?.into_iter().flatten());
                out
            }
            _ => {
                // tanh(x0 x1) x2^4 - 0.125 x0^5 / (3 + x1^2)^2.
                let p = g.mul(x[0], x[1]);
                let th = g.tanh(p);
                let x2_4 = g.powi(x[2], 4);
                let a = g.mul(th, x2_4);
                let x0_5 = g.powi(x[0], 5);
                let three = g.constant(3.0);
                let x1sq = g.square(x[1]);
                let den = g.add(three, x1sq);
                let den2 = g.square(den);
                let b = g.div(x0_5, den2);
                let b = g.scale(0.125, b);
                vec![g.sub(a, b)]
            }
        };
        families.push(Family {
            name,
            graph: g,
            inputs: x,
            outputs,
            domain,
        });
    }
    Ok(families)
}

/// The 12 entries (rotation row-major, then translation) of
/// `Rx(x0) T(0.1, 0, 0.3) Ry(x1) T(0, 0.2, 0) Rz(x2) T(0.05, 0, 0.4) Rx(x0 + x1)`.
fn rotation_chain(g: &mut Graph, x: &[Id]) -> Vec<Id> {
    let s01 = g.add(x[0], x[1]);
    let steps = [
        (0usize, x[0], [0.1, 0.0, 0.3]),
        (1, x[1], [0.0, 0.2, 0.0]),
        (2, x[2], [0.05, 0.0, 0.4]),
        (0, s01, [0.0, 0.0, 0.0]),
    ];
    let zero = g.zero();
    let one = g.one();
    let mut r = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    let mut p = [zero, zero, zero];
    for (axis, angle, offset) in steps {
        let (c, s) = (g.cos(angle), g.sin(angle));
        let ns = g.neg(s);
        let local = match axis {
            0 => [[one, zero, zero], [zero, c, ns], [zero, s, c]],
            1 => [[c, zero, s], [zero, one, zero], [ns, zero, c]],
            _ => [[c, ns, zero], [s, c, zero], [zero, zero, one]],
        };
        let mut next = [[zero; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let terms: Vec<Id> = (0..3).map(|k| g.mul(r[i][k], local[k][j])).collect();
                next[i][j] = g.sum(&terms);
            }
        }
        r = next;
        for i in 0..3 {
            let mut terms = vec![p[i]];
            for (k, &o) in offset.iter().enumerate() {
                let o = g.constant(o);
                terms.push(g.mul(r[i][k], o));
            }
            p[i] = g.sum(&terms);
        }
    }
    r.iter().flatten().copied().chain(p).collect()
}

/// The compiled module of every family: `pub mod <name> { pub fn eval<T>(x) -> [T; m] }`,
/// and `eval_family`, which dispatches on the name.
///
/// # Errors
/// When a family cannot be emitted.
pub fn compiled_source() -> Result<String, String> {
    let families = all().map_err(|e| e.to_string())?;
    let mut out = String::new();
    let mut dispatch = String::new();
    for f in &families {
        let mut file = RustFile::new(
            &format!("tests/src/families.rs ({})", f.name),
            f.name.as_bytes(),
        );
        file.function(Function {
            name: "eval".into(),
            doc: format!("Family `{}`.", f.name),
            inputs: vec![Input::array("x", f.inputs.clone())],
            outputs: vec![Quantity::vector("y", f.outputs.clone())],
        });
        let code = file
            .render(&f.graph)
            .map_err(|e: EmitError| e.to_string())?;
        out.push_str(&format!(
            "/// Compiled family `{0}`.\npub mod {0} {{\n{code}}}\n\n",
            f.name
        ));
        dispatch.push_str(&format!(
            "        \"{0}\" => Some({0}::eval::<T>(x.try_into().ok()?).to_vec()),\n",
            f.name
        ));
    }
    out.push_str(&format!(
        "/// Evaluates the compiled family `name` at `x`.\n\
         pub fn eval_family<T: exodyn_runtime::Real>(name: &str, x: &[T]) -> Option<Vec<T>> {{\n    \
         match name {{\n{dispatch}        _ => None,\n    }}\n}}\n"
    ));
    Ok(out)
}
