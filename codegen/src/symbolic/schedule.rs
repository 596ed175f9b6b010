//! Lowering of a set of roots to straight-line form: which nodes get a name, and the
//! binary expression tree ([`LExpr`]) that computes each named node.
//!
//! The emitter turns exactly these trees into Rust and [`OpCounts`] counts exactly these
//! trees, so the operation counts are the operations of the generated code.

use std::collections::BTreeMap;
use std::fmt;

use super::graph::Graph;
use super::node::{Id, Node, SymbolId, Unary};

/// Shared nodes whose printed expansion is at most this many nodes are printed inline.
const PRINT_INLINE_SIZE: u64 = 16;

/// One binary (or unary) expression over named nodes, symbols and constants.
#[derive(Clone, Debug, PartialEq)]
pub enum LExpr {
    /// A node computed earlier under its own name.
    Named(Id),
    /// An input symbol.
    Symbol(SymbolId),
    /// A number.
    Const(f64),
    /// `a + b`.
    Add(Box<LExpr>, Box<LExpr>),
    /// `a - b`.
    Sub(Box<LExpr>, Box<LExpr>),
    /// `a * b`.
    Mul(Box<LExpr>, Box<LExpr>),
    /// `a / b`.
    Div(Box<LExpr>, Box<LExpr>),
    /// `-a`.
    Neg(Box<LExpr>),
    /// `a^n` for `n` other than -1 (a quotient) and, in code, 2 (a product).
    Powi(Box<LExpr>, i32),
    /// A unary function call.
    Call(Unary, Box<LExpr>),
    /// `min(a, b)`.
    Min(Box<LExpr>, Box<LExpr>),
    /// `max(a, b)`.
    Max(Box<LExpr>, Box<LExpr>),
    /// `atan2(y, x)`.
    Atan2(Box<LExpr>, Box<LExpr>),
    /// `if c > 0 { a } else { b }`.
    Select(Box<LExpr>, Box<LExpr>, Box<LExpr>),
}

/// How to decide which shared nodes get a name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    /// Generated code: every node whose value is used twice (roots included), and both
    /// halves of a `sin`/`cos` pair of one argument; nothing is ever computed twice.
    Code,
    /// Printed equations: only shared nodes with a large expansion, so small equations
    /// read as formulas.
    Print,
}

/// A lowered set of roots.
#[derive(Clone, Debug)]
pub struct Schedule {
    policy: Policy,
    first: usize,
    named: Vec<bool>,
    /// Named nodes in evaluation order (ascending id).
    pub steps: Vec<Id>,
    /// `(sin(x), cos(x))` pairs that are computed by one `sin_cos` call.
    pub sin_cos_pairs: Vec<(Id, Id)>,
    roots: Vec<Id>,
}

impl Schedule {
    /// Lowers `roots` (ids of `graph`, checked by the caller).
    pub fn new(graph: &Graph, roots: &[Id], policy: Policy) -> Self {
        let order = graph.reachable(roots);
        let first = order.first().map_or(0, |id| id.index());
        let last = order.last().map_or(0, |id| id.index());
        let span = last + 1 - first;
        let mut named = vec![false; span];
        let mut sin_cos_pairs = Vec::new();
        let at = |id: Id| id.index() - first;
        match policy {
            Policy::Code => {
                let mut forced = vec![false; span];
                let mut trig: BTreeMap<Id, (Option<Id>, Option<Id>)> = BTreeMap::new();
                for &id in &order {
                    match graph.node(id) {
                        Node::Unary(Unary::Sin, a) => trig.entry(*a).or_default().0 = Some(id),
                        Node::Unary(Unary::Cos, a) => trig.entry(*a).or_default().1 = Some(id),
                        _ => {}
                    }
                }
                for (s, c) in trig.into_values().filter_map(|p| match p {
                    (Some(s), Some(c)) => Some((s, c)),
                    _ => None,
                }) {
                    forced[at(s)] = true;
                    forced[at(c)] = true;
                    sin_cos_pairs.push((s, c));
                }
                sin_cos_pairs.sort();
                // Number of times each node's expression would be written out.
                let mut refs = vec![0u64; span];
                for &r in roots {
                    refs[at(r)] += 1;
                }
                for &id in order.iter().rev() {
                    let node = graph.node(id);
                    let i = at(id);
                    named[i] = !is_leaf(node)
                        && !is_pure_negation(graph, node)
                        && (forced[i] || refs[i] >= 2);
                    let expansions = if named[i] { 1 } else { refs[i] };
                    let multiplicity = if matches!(node, Node::Powi(_, 2)) {
                        2
                    } else {
                        1
                    };
                    node.for_each_child(|c| {
                        let r = &mut refs[at(c)];
                        *r = r.saturating_add(expansions.saturating_mul(multiplicity));
                    });
                }
            }
            Policy::Print => {
                let mut uses = vec![0u32; span];
                for &id in &order {
                    graph.node(id).for_each_child(|c| uses[at(c)] += 1);
                }
                let mut size = vec![0u64; span];
                for &id in &order {
                    let node = graph.node(id);
                    let mut s = 1u64;
                    node.for_each_child(|c| {
                        s = s.saturating_add(if named[at(c)] { 1 } else { size[at(c)] })
                    });
                    size[at(id)] = s;
                    named[at(id)] = !is_leaf(node)
                        && !is_pure_negation(graph, node)
                        && uses[at(id)] >= 2
                        && s > PRINT_INLINE_SIZE;
                }
            }
        }
        let steps = order.iter().copied().filter(|&id| named[at(id)]).collect();
        Schedule {
            policy,
            first,
            named,
            steps,
            sin_cos_pairs,
            roots: roots.to_vec(),
        }
    }

    /// True when `id` is computed under its own name.
    pub fn is_named(&self, id: Id) -> bool {
        id.index() >= self.first && self.named.get(id.index() - self.first) == Some(&true)
    }

    /// The expression that refers to `id` from a parent: its name, or its inline form.
    pub fn operand(&self, graph: &Graph, id: Id) -> LExpr {
        if self.is_named(id) {
            LExpr::Named(id)
        } else {
            self.definition(graph, id)
        }
    }

    /// The expression that computes `id` itself from its operands.
    pub fn definition(&self, graph: &Graph, id: Id) -> LExpr {
        let op = |c: Id| Box::new(self.operand(graph, c));
        match graph.node(id) {
            Node::Const(c) => LExpr::Const(c.value()),
            Node::Symbol(s) => LExpr::Symbol(*s),
            Node::Add(xs) => self.lower_sum(graph, xs),
            Node::Mul(xs) => match graph.as_constant(xs[0]) {
                Some(c) => self.lower_scaled_product(graph, c, &xs[1..]),
                None => self.lower_scaled_product(graph, 1.0, xs),
            },
            Node::Div(a, b) => LExpr::Div(op(*a), op(*b)),
            Node::Powi(a, 2) if self.policy == Policy::Code => LExpr::Mul(op(*a), op(*a)),
            Node::Powi(a, -1) => LExpr::Div(Box::new(LExpr::Const(1.0)), op(*a)),
            Node::Powi(a, n) => LExpr::Powi(op(*a), *n),
            Node::Unary(f, a) => LExpr::Call(*f, op(*a)),
            Node::Min(a, b) => LExpr::Min(op(*a), op(*b)),
            Node::Max(a, b) => LExpr::Max(op(*a), op(*b)),
            Node::Atan2(y, x) => LExpr::Atan2(op(*y), op(*x)),
            Node::Select {
                condition,
                positive,
                otherwise,
            } => LExpr::Select(op(*condition), op(*positive), op(*otherwise)),
        }
    }

    /// `c * f1 * f2 * ...`, with `c = -1` as a negation and `c = 1` left out.
    fn lower_scaled_product(&self, graph: &Graph, c: f64, factors: &[Id]) -> LExpr {
        let mut chain: Option<LExpr> = (c != 1.0 && c != -1.0).then_some(LExpr::Const(c));
        for &f in factors {
            let e = self.operand(graph, f);
            chain = Some(match chain {
                None => e,
                Some(acc) => LExpr::Mul(Box::new(acc), Box::new(e)),
            });
        }
        let chain = chain.unwrap_or(LExpr::Const(c.abs()));
        if c == -1.0 {
            LExpr::Neg(Box::new(chain))
        } else {
            chain
        }
    }

    /// Terms added or subtracted left to right in operand order, then the constant:
    /// `a - 2*b + c + 1.5`. The interpreter sums in the same order, so generated code and
    /// interpreter round alike.
    fn lower_sum(&self, graph: &Graph, terms: &[Id]) -> LExpr {
        let mut constant = 0.0;
        let mut acc: Option<LExpr> = None;
        for &t in terms {
            let (negative, e) = match graph.node(t) {
                Node::Const(c) => {
                    constant = c.value();
                    continue;
                }
                Node::Mul(xs) if !self.is_named(t) => match graph.as_constant(xs[0]) {
                    Some(c) if c < 0.0 => (true, self.lower_scaled_product(graph, -c, &xs[1..])),
                    _ => (false, self.operand(graph, t)),
                },
                _ => (false, self.operand(graph, t)),
            };
            acc = Some(match (acc, negative) {
                (None, false) => e,
                (None, true) => LExpr::Neg(Box::new(e)),
                // `-a + b` is `b - a` exactly (negation is exact, addition commutes), so
                // the negation is saved without changing a bit of the result.
                (Some(LExpr::Neg(a)), false) => LExpr::Sub(Box::new(e), a),
                (Some(a), false) => LExpr::Add(Box::new(a), Box::new(e)),
                (Some(a), true) => LExpr::Sub(Box::new(a), Box::new(e)),
            });
        }
        let Some(mut acc) = acc else {
            return LExpr::Const(constant);
        };
        if constant > 0.0 {
            acc = LExpr::Add(Box::new(acc), Box::new(LExpr::Const(constant)));
        } else if constant < 0.0 {
            acc = LExpr::Sub(Box::new(acc), Box::new(LExpr::Const(-constant)));
        }
        acc
    }

    /// Operations performed by code that follows this schedule.
    pub fn op_counts(&self, graph: &Graph) -> OpCounts {
        let mut counts = OpCounts::default();
        let mut paired: Vec<Id> = self
            .sin_cos_pairs
            .iter()
            .flat_map(|&(s, c)| [s, c])
            .collect();
        paired.sort();
        counts.sin_cos = self.sin_cos_pairs.len();
        for &id in &self.steps {
            if paired.binary_search(&id).is_err() {
                counts.count(&self.definition(graph, id));
            }
        }
        for &r in &self.roots {
            if !self.is_named(r) {
                counts.count(&self.definition(graph, r));
            }
        }
        counts
    }
}

fn is_leaf(node: &Node) -> bool {
    matches!(node, Node::Const(_) | Node::Symbol(_))
}

/// `-x` for a single operand `x`: always written inline, never named.
fn is_pure_negation(graph: &Graph, node: &Node) -> bool {
    matches!(node, Node::Mul(xs) if xs.len() == 2 && graph.as_constant(xs[0]) == Some(-1.0))
}

/// Floating-point operations of generated code, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (including those of integer powers).
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Single `sin`, `cos` or `tan` calls.
    pub trig: usize,
    /// Combined `sin_cos` calls (one per pair of sine and cosine of one argument).
    pub sin_cos: usize,
    /// `tanh` calls.
    pub tanh: usize,
    /// Cheap non-arithmetic operations: `abs`, `sign`, `min`, `max`, `select`.
    pub other: usize,
}

impl OpCounts {
    fn count(&mut self, e: &LExpr) {
        match e {
            LExpr::Named(_) | LExpr::Symbol(_) | LExpr::Const(_) => {}
            LExpr::Add(a, b) | LExpr::Sub(a, b) => {
                self.add += 1;
                self.count(a);
                self.count(b);
            }
            LExpr::Mul(a, b) => {
                self.mul += 1;
                self.count(a);
                self.count(b);
            }
            LExpr::Div(a, b) => {
                self.div += 1;
                self.count(a);
                self.count(b);
            }
            LExpr::Neg(a) => {
                self.neg += 1;
                self.count(a);
            }
            LExpr::Powi(a, n) => {
                // Binary exponentiation: squarings plus one multiplication per extra bit.
                let m = n.unsigned_abs();
                self.mul += (31 - m.leading_zeros()) as usize + m.count_ones() as usize - 1;
                self.div += usize::from(*n < 0);
                self.count(a);
            }
            LExpr::Call(f, a) => {
                match f {
                    Unary::Sqrt => self.sqrt += 1,
                    Unary::Sin | Unary::Cos | Unary::Tan => self.trig += 1,
                    Unary::Tanh => self.tanh += 1,
                    Unary::Exp => self.other += 1,
                    Unary::Abs | Unary::Sign => self.other += 1,
                }
                self.count(a);
            }
            LExpr::Atan2(a, b) => {
                self.trig += 1;
                self.count(a);
                self.count(b);
            }
            LExpr::Min(a, b) | LExpr::Max(a, b) => {
                self.other += 1;
                self.count(a);
                self.count(b);
            }
            LExpr::Select(c, a, b) => {
                self.other += 1;
                self.count(c);
                self.count(a);
                self.count(b);
            }
        }
    }

    /// Additions, multiplications, divisions and negations together.
    pub fn arithmetic(&self) -> usize {
        self.add + self.mul + self.div + self.neg
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} neg, {} sqrt, {} trig, {} sin_cos, {} tanh, {} other",
            self.add,
            self.mul,
            self.div,
            self.neg,
            self.sqrt,
            self.trig,
            self.sin_cos,
            self.tanh,
            self.other
        )
    }
}

impl Graph {
    /// Operation counts of code that computes `roots` with every shared node computed
    /// once (the emitter's schedule).
    pub fn op_counts(&self, roots: &[Id]) -> OpCounts {
        let roots: Vec<Id> = roots
            .iter()
            .copied()
            .filter(|r| self.get(*r).is_some())
            .collect();
        Schedule::new(self, &roots, Policy::Code).op_counts(self)
    }
}
