//! The f64 interpreter: evaluates roots of the graph without compiling anything.
//!
//! [`Tape`] is the compiled form for repeated evaluation (property tests, `exodyn eval`):
//! the reachable nodes in topological order with children resolved to slots. It
//! evaluates the graph's own n-ary nodes, independently of how the emitter lowers them,
//! so comparing the two is a real cross-check.

use super::error::SymbolicError;
use super::graph::{powi_exact, Graph};
use super::node::{Id, Node, SymbolId, Unary};

/// Values for symbols, given as `(symbol node, value)` pairs. Problems (a node that is
/// not a symbol, a symbol bound twice) are reported when the bindings are used.
#[derive(Clone, Debug, Default)]
pub struct Bindings {
    pairs: Vec<(Id, f64)>,
}

impl Bindings {
    /// No bindings.
    pub fn new() -> Self {
        Self::default()
    }

    /// Binds `symbol` to `value`.
    pub fn set(&mut self, symbol: Id, value: f64) -> &mut Self {
        self.pairs.push((symbol, value));
        self
    }

    /// Builder form of [`Bindings::set`].
    pub fn with(mut self, symbol: Id, value: f64) -> Self {
        self.pairs.push((symbol, value));
        self
    }

    /// Binds each symbol of `symbols` to the value at the same position.
    pub fn with_all(mut self, symbols: &[Id], values: &[f64]) -> Self {
        self.pairs
            .extend(symbols.iter().copied().zip(values.iter().copied()));
        self
    }
}

/// What the interpreter checks beyond bindings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalOptions {
    /// Report NaN or infinite results as [`SymbolicError::NonFiniteResult`].
    pub require_finite: bool,
}

#[derive(Clone, Debug)]
enum Step {
    Const(f64),
    Input(usize),
    Add(Box<[u32]>),
    Mul(Box<[u32]>),
    Div(u32, u32),
    Powi(u32, i32),
    Unary(Unary, u32),
    Min(u32, u32),
    Max(u32, u32),
    Atan2(u32, u32),
    Select(u32, u32, u32),
}

/// Compiled evaluation program for a fixed list of roots.
#[derive(Clone, Debug)]
pub struct Tape {
    steps: Vec<Step>,
    roots: Vec<u32>,
    symbols: Vec<(SymbolId, Id, String)>,
}

impl Tape {
    /// Compiles the nodes reachable from `roots`.
    ///
    /// # Errors
    /// [`SymbolicError::ForeignId`] for an id of another graph.
    pub fn new(graph: &Graph, roots: &[Id]) -> Result<Self, SymbolicError> {
        graph.check_ids(roots)?;
        let order = graph.reachable(roots);
        let first = order.first().map_or(0, |id| id.index());
        let last = order.last().map_or(0, |id| id.index());
        let mut slot = vec![u32::MAX; last + 1 - first];
        let mut steps = Vec::with_capacity(order.len());
        let mut symbols = Vec::new();
        for (i, &id) in order.iter().enumerate() {
            slot[id.index() - first] = i as u32;
            let s = |c: &Id| slot[c.index() - first];
            let step = match graph.node(id) {
                Node::Const(c) => Step::Const(c.value()),
                Node::Symbol(sym) => {
                    symbols.push((*sym, id, graph.symbol_name(*sym).to_string()));
                    Step::Input(symbols.len() - 1)
                }
                Node::Add(xs) => Step::Add(xs.iter().map(s).collect()),
                Node::Mul(xs) => Step::Mul(xs.iter().map(s).collect()),
                Node::Div(a, b) => Step::Div(s(a), s(b)),
                Node::Powi(a, n) => Step::Powi(s(a), *n),
                Node::Unary(op, a) => Step::Unary(*op, s(a)),
                Node::Min(a, b) => Step::Min(s(a), s(b)),
                Node::Max(a, b) => Step::Max(s(a), s(b)),
                Node::Atan2(y, x) => Step::Atan2(s(y), s(x)),
                Node::Select {
                    condition,
                    positive,
                    otherwise,
                } => Step::Select(s(condition), s(positive), s(otherwise)),
            };
            steps.push(step);
        }
        let roots = roots.iter().map(|r| slot[r.index() - first]).collect();
        Ok(Tape {
            steps,
            roots,
            symbols,
        })
    }

    /// The value of the first operand when it is a constant.
    fn constant_first(&self, xs: &[u32]) -> Option<f64> {
        match xs.first().map(|&i| &self.steps[i as usize]) {
            Some(Step::Const(c)) => Some(*c),
            _ => None,
        }
    }

    /// The symbol nodes the roots depend on, in the order [`Tape::eval_inputs`] expects.
    pub fn inputs(&self) -> Vec<Id> {
        self.symbols.iter().map(|(_, id, _)| *id).collect()
    }

    /// Evaluates the roots with values looked up in `bindings`.
    ///
    /// # Errors
    /// [`SymbolicError::MissingBinding`] for a needed symbol without a value,
    /// [`SymbolicError::BoundTwice`], [`SymbolicError::NotASymbol`] for a bound node that
    /// is not a symbol, and [`SymbolicError::NonFiniteResult`] when `options` ask for it.
    pub fn eval(
        &self,
        graph: &Graph,
        bindings: &Bindings,
        options: EvalOptions,
    ) -> Result<Vec<f64>, SymbolicError> {
        let mut by_symbol: Vec<Option<f64>> = vec![None; graph.symbols().count()];
        for &(id, value) in &bindings.pairs {
            let s = graph.expect_symbol(id)?;
            if by_symbol[s.index()].replace(value).is_some() {
                return Err(SymbolicError::BoundTwice {
                    name: graph.symbol_name(s).to_string(),
                });
            }
        }
        let inputs = self
            .symbols
            .iter()
            .map(|(s, _, name)| {
                by_symbol
                    .get(s.index())
                    .copied()
                    .flatten()
                    .ok_or_else(|| SymbolicError::MissingBinding { name: name.clone() })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        self.eval_inputs(&inputs, options)
    }

    /// Evaluates the roots with `inputs[i]` the value of `self.inputs()[i]`.
    ///
    /// # Errors
    /// [`SymbolicError::MissingBinding`] when `inputs` is too short, and
    /// [`SymbolicError::NonFiniteResult`] when `options` ask for it.
    pub fn eval_inputs(
        &self,
        inputs: &[f64],
        options: EvalOptions,
    ) -> Result<Vec<f64>, SymbolicError> {
        if let Some((_, _, name)) = self.symbols.get(inputs.len()) {
            return Err(SymbolicError::MissingBinding { name: name.clone() });
        }
        let mut v: Vec<f64> = Vec::with_capacity(self.steps.len());
        for step in &self.steps {
            let x = |i: &u32| v[*i as usize];
            let value = match step {
                Step::Const(c) => *c,
                Step::Input(i) => inputs[*i],
                // Non-constant terms left to right, then the constant (which canonical
                // order puts first), as the emitted code adds them.
                Step::Add(xs) => match self.constant_first(xs) {
                    Some(c) => xs[1..].iter().map(x).fold(0.0, |a, b| a + b) + c,
                    None => xs.iter().map(x).fold(0.0, |a, b| a + b),
                },
                Step::Mul(xs) => xs.iter().map(x).product(),
                Step::Div(a, b) => x(a) / x(b),
                Step::Powi(a, n) => powi_exact(x(a), *n),
                Step::Unary(op, a) => op.apply(x(a)),
                Step::Min(a, b) => libm::fmin(x(a), x(b)),
                Step::Max(a, b) => libm::fmax(x(a), x(b)),
                Step::Atan2(a, b) => libm::atan2(x(a), x(b)),
                Step::Select(c, p, o) => {
                    if x(c) > 0.0 {
                        x(p)
                    } else {
                        x(o)
                    }
                }
            };
            v.push(value);
        }
        let out: Vec<f64> = self.roots.iter().map(|&r| v[r as usize]).collect();
        if options.require_finite {
            if let Some((root, &value)) = out.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(SymbolicError::NonFiniteResult { root, value });
            }
        }
        Ok(out)
    }
}

impl Graph {
    /// Evaluates `roots` once. For many evaluations build a [`Tape`].
    ///
    /// # Errors
    /// As [`Tape::eval`].
    pub fn eval(
        &self,
        roots: &[Id],
        bindings: &Bindings,
        options: EvalOptions,
    ) -> Result<Vec<f64>, SymbolicError> {
        Tape::new(self, roots)?.eval(self, bindings, options)
    }
}
