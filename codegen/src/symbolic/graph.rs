//! The arena graph: hash-consing and the simplifying constructors.
//!
//! Every constructor returns the id of an existing equal node if there is one, so common
//! subexpressions are shared by construction. Simplification is local and bounded: a
//! constructor looks only at its operands and, for sums and products, one level below.

use std::collections::HashMap;

use super::error::SymbolicError;
use super::node::{Constant, Id, Node, Symbol, SymbolId, SymbolKind, Unary};
use rustc_hash::FxBuildHasher;

/// Nested sums (products) are flattened into their parent only while the flattened
/// operand list stays this short; this bounds the work of one constructor.
pub(crate) const FLATTEN_LIMIT: usize = 24;

/// A hash-consed expression graph. Nodes live in an arena in creation order, which is a
/// topological order; ids are indices into it.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    interned: HashMap<Node, Id, FxBuildHasher>,
    symbols: Vec<Symbol>,
    symbol_nodes: Vec<Id>,
    symbol_by_name: HashMap<String, SymbolId, FxBuildHasher>,
    /// Persistent memo of derivatives: `(node, variable) -> derivative`.
    pub(crate) derivative_cache: HashMap<(Id, SymbolId), Id, FxBuildHasher>,
    /// Non-zero finite constants by their position in the ordering of doubles, to find
    /// an existing constant within a few units in the last place.
    constants_by_order: std::collections::BTreeMap<u64, Id>,
}

/// Constants this many units in the last place apart or closer are one constant.
const CONSTANT_MERGE_ULPS: u64 = 4;

/// A double's position in the ordering of all doubles (adjacent doubles differ by 1).
fn order_of(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | (1 << 63)
    }
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes in the arena (reachable or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when no node has been created.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id, or `None` for an id of another graph.
    pub fn get(&self, id: Id) -> Option<&Node> {
        self.nodes.get(id.index())
    }

    /// The node behind an id of this graph.
    ///
    /// Ids are only created by this graph's constructors; an id from another, larger
    /// graph is a logic error that the fallible entry points (`eval`, `derivative`, the
    /// emitter) report as [`SymbolicError::ForeignId`] before they get here.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// Checks that every id belongs to this graph.
    pub fn check_ids(&self, ids: &[Id]) -> Result<(), SymbolicError> {
        match ids.iter().find(|id| id.index() >= self.nodes.len()) {
            Some(&id) => Err(SymbolicError::ForeignId { id }),
            None => Ok(()),
        }
    }

    /// The value of a constant node.
    pub fn as_constant(&self, id: Id) -> Option<f64> {
        match self.get(id) {
            Some(Node::Const(c)) => Some(c.value()),
            _ => None,
        }
    }

    /// The symbol behind a symbol node.
    pub fn as_symbol(&self, id: Id) -> Option<SymbolId> {
        match self.get(id) {
            Some(Node::Symbol(s)) => Some(*s),
            _ => None,
        }
    }

    /// The symbol behind a node that must be a symbol.
    pub fn expect_symbol(&self, id: Id) -> Result<SymbolId, SymbolicError> {
        self.check_ids(&[id])?;
        self.as_symbol(id).ok_or(SymbolicError::NotASymbol { id })
    }

    /// Name and kind of a symbol.
    pub fn symbol_info(&self, symbol: SymbolId) -> &Symbol {
        &self.symbols[symbol.index()]
    }

    /// The node of a symbol.
    pub fn symbol_node(&self, symbol: SymbolId) -> Id {
        self.symbol_nodes[symbol.index()]
    }

    /// Name of the symbol behind a symbol node, for messages.
    pub(crate) fn symbol_name(&self, symbol: SymbolId) -> &str {
        &self.symbols[symbol.index()].name
    }

    /// Looks a symbol up by name.
    pub fn find_symbol(&self, name: &str) -> Option<Id> {
        self.symbol_by_name
            .get(name)
            .map(|s| self.symbol_nodes[s.index()])
    }

    /// All symbols in declaration order.
    pub fn symbols(&self) -> impl Iterator<Item = (SymbolId, &Symbol)> {
        self.symbols
            .iter()
            .enumerate()
            .map(|(i, s)| (SymbolId(i as u32), s))
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.interned.get(&node) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.interned.insert(node, id);
        id
    }

    /// Declares a symbol, or returns the existing one of the same name and kind.
    ///
    /// # Errors
    /// [`SymbolicError::InvalidSymbolName`] for a name that is not an identifier, and
    /// [`SymbolicError::SymbolKindConflict`] when the name exists with another kind.
    pub fn symbol(&mut self, name: &str, kind: SymbolKind) -> Result<Id, SymbolicError> {
        if !crate::text::is_identifier(name) {
            return Err(SymbolicError::InvalidSymbolName { name: name.into() });
        }
        if let Some(&s) = self.symbol_by_name.get(name) {
            let existing = self.symbols[s.index()].kind;
            if existing != kind {
                return Err(SymbolicError::SymbolKindConflict {
                    name: name.into(),
                    existing,
                    requested: kind,
                });
            }
            return Ok(self.symbol_nodes[s.index()]);
        }
        let s = SymbolId(self.symbols.len() as u32);
        self.symbols.push(Symbol {
            name: name.into(),
            kind,
        });
        self.symbol_by_name.insert(name.into(), s);
        let id = self.intern(Node::Symbol(s));
        self.symbol_nodes.push(id);
        Ok(id)
    }

    /// A constant. Non-finite values are stored as they are; the evaluator and the
    /// emitter report them. Use [`Graph::try_constant`] to reject them up front.
    ///
    /// A non-zero finite value within 4 units in the last place of
    /// a constant already in the graph (same sign) *is* that constant: one quantity
    /// computed along two paths (`m·c` through the tree and through a transform) often
    /// differs in the last bit, and whether two such values share a node (and so a
    /// product in the generated code) must not depend on rounding luck. The value moves
    /// by at most a few parts in 10¹⁶.
    pub fn constant(&mut self, value: f64) -> Id {
        if value != 0.0 && value.is_finite() {
            let key = order_of(value);
            let range =
                key.saturating_sub(CONSTANT_MERGE_ULPS)..=key.saturating_add(CONSTANT_MERGE_ULPS);
            let nearest = self
                .constants_by_order
                .range(range)
                .min_by_key(|(k, _)| k.abs_diff(key))
                .map(|(_, &id)| id);
            if let Some(id) = nearest.filter(|&id| {
                self.as_constant(id)
                    .is_some_and(|c| c.signum() == value.signum())
            }) {
                return id;
            }
            let id = self.intern(Node::Const(Constant::new(value)));
            self.constants_by_order.insert(key, id);
            return id;
        }
        self.intern(Node::Const(Constant::new(value)))
    }

    /// A constant that must be finite.
    ///
    /// # Errors
    /// [`SymbolicError::NonFiniteConstant`] for NaN or an infinity.
    pub fn try_constant(&mut self, value: f64) -> Result<Id, SymbolicError> {
        if value.is_finite() {
            Ok(self.constant(value))
        } else {
            Err(SymbolicError::NonFiniteConstant {
                context: "constant".into(),
                value,
            })
        }
    }

    /// The constant 0.
    pub fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> Id {
        self.constant(1.0)
    }

    /// Canonical order of operands: constants, then symbols, then other nodes, each by id.
    pub(crate) fn order_key(&self, id: Id) -> (u8, Id) {
        let rank = match self.node(id) {
            Node::Const(_) => 0,
            Node::Symbol(_) => 1,
            _ => 2,
        };
        (rank, id)
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.sum(&[a, b])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let minus_b = self.neg(b);
        self.sum(&[a, minus_b])
    }

    /// `-a`, stored as the product `-1 * a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let minus_one = self.constant(-1.0);
        self.product(&[minus_one, a])
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.product(&[a, b])
    }

    /// `c * a` for a number `c`.
    pub fn scale(&mut self, c: f64, a: Id) -> Id {
        let c = self.constant(c);
        self.product(&[c, a])
    }

    /// Sum of any number of terms: constants folded, like terms collected (`x + x` is
    /// `2*x`, `x - x` is `0`), nested sums flattened when that collects something or the
    /// other operands are constants.
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let flattened_len: usize = terms
            .iter()
            .map(|&t| match self.node(t) {
                Node::Add(xs) => xs.len(),
                _ => 1,
            })
            .sum();
        let has_nested = flattened_len > terms.len();
        if has_nested && flattened_len <= FLATTEN_LIMIT {
            let mut flat = Vec::with_capacity(flattened_len);
            let mut nested_sums = 0;
            for &t in terms {
                match self.node(t) {
                    Node::Add(xs) => {
                        nested_sums += 1;
                        flat.extend_from_slice(xs)
                    }
                    _ => flat.push(t),
                }
            }
            let only_constants_beside = nested_sums == 1
                && terms
                    .iter()
                    .all(|&t| matches!(self.node(t), Node::Add(_) | Node::Const(_)));
            let collected = self.collect_terms(&flat);
            if collected.len() < flat.len() || only_constants_beside {
                return self.build_sum(collected);
            }
        }
        let direct = self.collect_terms(terms);
        self.build_sum(direct)
    }

    /// Splits a term into `(coefficient, base)`: `c * base` gives `(c, base)`, any other
    /// node `(1, node)`.
    fn split_coefficient(&self, t: Id) -> (f64, Id) {
        if let Node::Mul(xs) = self.node(t) {
            if let (Some(c), 2) = (self.as_constant(xs[0]), xs.len()) {
                return (c, xs[1]);
            }
        }
        (1.0, t)
    }

    fn collect_terms(&mut self, terms: &[Id]) -> Collected {
        let mut constant = 0.0;
        let mut constant_size = 0.0;
        let mut items: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
        for &t in terms {
            if let Some(c) = self.as_constant(t) {
                constant += c;
                constant_size += c.abs();
            } else {
                let (c, base) = self.split_coefficient(t);
                items.push((base, c));
            }
        }
        items.sort_by_key(|&(b, _)| self.order_key(b));
        // (base, coefficient, sum of the magnitudes merged into it)
        let mut merged: Vec<(Id, f64, f64)> = Vec::with_capacity(items.len());
        for (b, c) in items {
            match merged.last_mut() {
                Some((lb, lc, size)) if *lb == b => {
                    *lc += c;
                    *size += c.abs();
                }
                _ => merged.push((b, c, c.abs())),
            }
        }
        let items = merged
            .into_iter()
            .filter(|&(_, c, size)| !cancelled(c, size))
            .map(|(b, c, _)| (b, c))
            .collect();
        Collected {
            constant: if cancelled(constant, constant_size) {
                0.0
            } else {
                constant
            },
            identity: 0.0,
            items,
        }
    }

    fn build_sum(&mut self, collected: Collected) -> Id {
        let Collected {
            constant, items, ..
        } = collected;
        // A coefficient common to every term (up to sign) is factored out:
        // `9.81*a - 9.81*b` is `9.81*(a - b)`, one multiplication instead of two.
        if let [(_, c0), rest @ ..] = items.as_slice() {
            // The factor takes the sign of the first term, so `-2a - 2b` and `-(2a + 2b)`
            // are both `-2*(a + b)`.
            let common = c0.abs().copysign(*c0);
            if constant == 0.0
                && !rest.is_empty()
                && common.abs() != 1.0
                && rest.iter().all(|&(_, c)| c.abs() == common.abs())
            {
                let unit: Vec<(Id, f64)> = items.iter().map(|&(b, c)| (b, c / common)).collect();
                let inner = self.build_sum(Collected {
                    constant: 0.0,
                    identity: 0.0,
                    items: unit,
                });
                return self.scale(common, inner);
            }
        }
        let mut operands = Vec::with_capacity(items.len() + 1);
        for (base, c) in items {
            let term = if c == 1.0 { base } else { self.scale(c, base) };
            operands.push(term);
        }
        operands.sort_by_key(|&t| self.order_key(t));
        if constant != 0.0 || operands.is_empty() {
            let c = self.constant(constant);
            operands.insert(0, c);
        }
        match operands.len() {
            1 => operands[0],
            _ => self.intern(Node::Add(operands.into_boxed_slice())),
        }
    }

    /// Product of any number of factors: constants folded (`x*0` is `0`, `x*1` is `x`),
    /// coefficients of nested products hoisted (`y*(2*x)` is `2*(x*y)`), equal factors
    /// collected into powers (`x*x` is `x^2`), nested products flattened only when equal
    /// factors meet (otherwise they stay one shared factor).
    ///
    /// Canonical form: a monic product of two or more non-constant factors, or a scaled
    /// node `c * base` of exactly two operands whose base is not a constant.
    pub fn product(&mut self, factors: &[Id]) -> Id {
        let (coefficient, pairs) = self.factor_pairs(factors);
        let direct = self.collect_pairs(coefficient, pairs);
        if direct.constant == 0.0 {
            return self.zero();
        }
        let expanded_len: usize = direct
            .items
            .iter()
            .map(|&(b, e)| match self.node(b) {
                Node::Mul(xs) if e == 1.0 => xs.len(),
                _ => 1,
            })
            .sum();
        if expanded_len > direct.items.len() && expanded_len <= FLATTEN_LIMIT {
            let mut expanded: Vec<Id> = Vec::with_capacity(expanded_len);
            for &(b, e) in &direct.items {
                match self.node(b) {
                    Node::Mul(xs) if e == 1.0 => expanded.extend_from_slice(xs),
                    // Exponents were collected from `i32`s, so the cast is exact.
                    _ => expanded.push(self.power_node(b, e as i32)),
                }
            }
            let (c, pairs) = self.factor_pairs(&expanded);
            let flat = self.collect_pairs(c * direct.constant, pairs);
            if flat.items.len() < expanded_len {
                return self.build_product(flat);
            }
        }
        self.build_product(direct)
    }

    /// Splits factors into a numeric coefficient and `(base, exponent)` pairs; scaled
    /// nodes give up their coefficient.
    fn factor_pairs(&mut self, factors: &[Id]) -> (f64, Vec<(Id, i32)>) {
        let mut coefficient = 1.0;
        let mut pairs = Vec::with_capacity(factors.len());
        for &f in factors {
            match self.node(f) {
                Node::Const(c) => coefficient *= c.value(),
                Node::Powi(b, n) if *n > 0 => pairs.push((*b, *n)),
                Node::Mul(xs) if self.as_constant(xs[0]).is_some() => {
                    let (c, base) = self.split_coefficient(f);
                    coefficient *= c;
                    pairs.push((base, 1));
                }
                _ => pairs.push((f, 1)),
            }
        }
        (coefficient, pairs)
    }

    /// Sorts pairs canonically and merges equal bases by adding exponents.
    fn collect_pairs(&mut self, coefficient: f64, mut pairs: Vec<(Id, i32)>) -> Collected {
        if coefficient == 0.0 {
            pairs.clear();
        }
        // A coefficient within rounding of ±1 (`(a / b) * b`) is ±1, whatever the numbers
        // (see `cancelled`).
        let coefficient = if !pairs.is_empty() && cancelled(coefficient.abs() - 1.0, 1.0) {
            1.0f64.copysign(coefficient)
        } else {
            coefficient
        };
        pairs.sort_by_key(|&(b, _)| self.order_key(b));
        let mut merged: Vec<(Id, i32)> = Vec::with_capacity(pairs.len());
        for (b, n) in pairs {
            match merged.last_mut() {
                Some((lb, le)) if *lb == b && le.checked_add(n).is_some() => *le += n,
                _ => merged.push((b, n)),
            }
        }
        Collected {
            constant: coefficient,
            identity: 1.0,
            items: merged.into_iter().map(|(b, e)| (b, f64::from(e))).collect(),
        }
    }

    fn power_node(&mut self, base: Id, e: i32) -> Id {
        if e == 1 {
            base
        } else {
            self.intern(Node::Powi(base, e))
        }
    }

    fn build_product(&mut self, collected: Collected) -> Id {
        let Collected {
            constant: coefficient,
            items,
            ..
        } = collected;
        if coefficient == 0.0 {
            return self.zero();
        }
        let mut factors = Vec::with_capacity(items.len());
        for (base, e) in items {
            // Exponents were collected from `i32`s, so the cast is exact.
            let f = self.power_node(base, e as i32);
            factors.push(f);
        }
        factors.sort_by_key(|&t| self.order_key(t));
        let monic = match factors.len() {
            0 => return self.constant(coefficient),
            1 => factors[0],
            _ => self.intern(Node::Mul(factors.into_boxed_slice())),
        };
        if coefficient == 1.0 {
            monic
        } else {
            let c = self.constant(coefficient);
            self.intern(Node::Mul(Box::new([c, monic])))
        }
    }

    /// `a / b`. Folds constants, `a/1`, `a/-1`, `0/b`, and division by a power of two
    /// (an exact reciprocal) into a product; other divisions stay divisions, so `x/x`
    /// folds only for non-zero constants.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let (ca, cb) = (self.as_constant(a), self.as_constant(b));
        if let (Some(x), Some(y)) = (ca, cb) {
            if y != 0.0 {
                return self.constant(x / y);
            }
        }
        match cb {
            Some(1.0) => return a,
            Some(-1.0) => return self.neg(a),
            Some(y) if y != 0.0 && (1.0 / y).is_finite() && is_power_of_two(y) => {
                return self.scale(1.0 / y, a)
            }
            _ => {}
        }
        if ca == Some(0.0) {
            return a;
        }
        self.intern(Node::Div(a, b))
    }

    /// `a^n` for an integer `n`: `a^0 = 1`, `a^1 = a`, `(a^m)^n = a^(mn)` for positive
    /// exponents, constants folded.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        match n {
            0 => return self.one(),
            1 => return a,
            _ => {}
        }
        if let Some(x) = self.as_constant(a) {
            let v = powi_exact(x, n);
            if v.is_finite() {
                return self.constant(v);
            }
        }
        if n > 0 {
            // `(c*b)^n` is `c^n * b^n`, so the power of a scaled node shares `b^n`.
            let (c, base) = self.split_coefficient(a);
            if c != 1.0 {
                let cn = powi_exact(c, n);
                if cn.is_finite() && cn != 0.0 {
                    let bn = self.powi(base, n);
                    return self.scale(cn, bn);
                }
            }
        }
        if let Node::Powi(b, m) = *self.node(a) {
            if m > 0 && n > 0 {
                if let Some(mn) = m.checked_mul(n) {
                    return self.intern(Node::Powi(b, mn));
                }
            }
        }
        self.intern(Node::Powi(a, n))
    }

    /// `a * a`.
    pub fn square(&mut self, a: Id) -> Id {
        self.powi(a, 2)
    }

    /// If `a` is `-x` (a product with a negative coefficient), returns `x`.
    pub(crate) fn negated(&mut self, a: Id) -> Option<Id> {
        if let Node::Mul(xs) = self.node(a) {
            let c = self.as_constant(xs[0])?;
            if c < 0.0 {
                let (_, base) = self.split_coefficient(a);
                return Some(if c == -1.0 {
                    base
                } else {
                    self.scale(-c, base)
                });
            }
        }
        None
    }

    /// A unary function, folded on constants (with `libm`) and simplified for negated
    /// arguments: `sin(-x) = -sin(x)`, `cos(-x) = cos(x)`, `abs(-x) = abs(x)`, and for
    /// repeated application: `abs(abs(x))`, `sign(sign(x))`, `sqrt(x^2) = abs(x)`.
    pub fn unary(&mut self, op: Unary, a: Id) -> Id {
        if let Some(x) = self.as_constant(a) {
            let v = op.apply(x);
            if v.is_finite() || !x.is_finite() {
                return self.constant(v);
            }
        }
        match (op, self.node(a)) {
            (Unary::Abs, Node::Unary(Unary::Abs | Unary::Sqrt, _)) => return a,
            (Unary::Sign, Node::Unary(Unary::Sign, _)) => return a,
            (Unary::Sqrt, Node::Powi(x, 2)) => {
                let x = *x;
                return self.unary(Unary::Abs, x);
            }
            _ => {}
        }
        if let Some(x) = self.negated(a) {
            match op {
                Unary::Sin | Unary::Tan | Unary::Tanh | Unary::Sign => {
                    let inner = self.unary(op, x);
                    return self.neg(inner);
                }
                Unary::Cos | Unary::Abs => return self.unary(op, x),
                Unary::Sqrt | Unary::Exp => {}
            }
        }
        self.intern(Node::Unary(op, a))
    }

    /// `sqrt(a)`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        self.unary(Unary::Sqrt, a)
    }
    /// `sin(a)`.
    pub fn sin(&mut self, a: Id) -> Id {
        self.unary(Unary::Sin, a)
    }
    /// `cos(a)`.
    pub fn cos(&mut self, a: Id) -> Id {
        self.unary(Unary::Cos, a)
    }
    /// `tan(a)`.
    pub fn tan(&mut self, a: Id) -> Id {
        self.unary(Unary::Tan, a)
    }
    /// `tanh(a)`.
    pub fn tanh(&mut self, a: Id) -> Id {
        self.unary(Unary::Tanh, a)
    }
    /// `|a|`.
    pub fn abs(&mut self, a: Id) -> Id {
        self.unary(Unary::Abs, a)
    }
    /// `sign(a)`: -1, 0 or 1.
    pub fn sign(&mut self, a: Id) -> Id {
        self.unary(Unary::Sign, a)
    }

    /// `exp(a)`.
    pub fn exp(&mut self, a: Id) -> Id {
        self.unary(Unary::Exp, a)
    }

    /// `atan2(y, x)`, the angle of the point `(x, y)` in `(−π, π]`; folded on constants
    /// and odd in `y`.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        if let (Some(a), Some(b)) = (self.as_constant(y), self.as_constant(x)) {
            return self.constant(libm::atan2(a, b));
        }
        if let Some(inner) = self.negated(y) {
            let positive = self.atan2(inner, x);
            return self.neg(positive);
        }
        self.intern(Node::Atan2(y, x))
    }

    /// `min(a, b)`.
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        self.min_max(a, b, true)
    }

    /// `max(a, b)`.
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        self.min_max(a, b, false)
    }

    fn min_max(&mut self, a: Id, b: Id, is_min: bool) -> Id {
        if a == b {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_constant(a), self.as_constant(b)) {
            return self.constant(if is_min {
                libm::fmin(x, y)
            } else {
                libm::fmax(x, y)
            });
        }
        let (a, b) = if self.order_key(a) <= self.order_key(b) {
            (a, b)
        } else {
            (b, a)
        };
        self.intern(if is_min {
            Node::Min(a, b)
        } else {
            Node::Max(a, b)
        })
    }

    /// `if condition > 0 { positive } else { otherwise }` (a piecewise expression).
    pub fn select(&mut self, condition: Id, positive: Id, otherwise: Id) -> Id {
        if positive == otherwise {
            return positive;
        }
        if let Some(c) = self.as_constant(condition) {
            return if c > 0.0 { positive } else { otherwise };
        }
        self.intern(Node::Select {
            condition,
            positive,
            otherwise,
        })
    }

    /// Rebuilds `node` with its children replaced through `map`, re-running the
    /// simplifying constructors.
    pub(crate) fn rebuild(&mut self, node: &Node, map: impl Fn(Id) -> Id) -> Id {
        match node {
            Node::Const(c) => self.constant(c.value()),
            Node::Symbol(s) => map(self.symbol_nodes[s.index()]),
            Node::Add(xs) => {
                let xs: Vec<Id> = xs.iter().map(|&x| map(x)).collect();
                self.sum(&xs)
            }
            Node::Mul(xs) => {
                let xs: Vec<Id> = xs.iter().map(|&x| map(x)).collect();
                self.product(&xs)
            }
            Node::Div(a, b) => self.div(map(*a), map(*b)),
            Node::Powi(a, n) => self.powi(map(*a), *n),
            Node::Unary(op, a) => self.unary(*op, map(*a)),
            Node::Min(a, b) => self.min(map(*a), map(*b)),
            Node::Max(a, b) => self.max(map(*a), map(*b)),
            Node::Atan2(y, x) => self.atan2(map(*y), map(*x)),
            Node::Select {
                condition,
                positive,
                otherwise,
            } => self.select(map(*condition), map(*positive), map(*otherwise)),
        }
    }

    /// Copies the expressions `roots` of graph `source` into this graph (interned and
    /// simplified here), each symbol of `source` replaced by what `symbol` gives for it;
    /// the copies of `roots`, in order. `None` for a symbol is an error naming it.
    ///
    /// # Errors
    /// [`SymbolicError::MissingBinding`] for a symbol `symbol` does not map.
    pub fn import(
        &mut self,
        source: &Graph,
        roots: &[Id],
        symbol: impl Fn(&str) -> Option<Id>,
    ) -> Result<Vec<Id>, SymbolicError> {
        let mut copies: std::collections::BTreeMap<Id, Id> = std::collections::BTreeMap::new();
        for id in source.reachable(roots) {
            let node = source.node(id).clone();
            let copy = match &node {
                Node::Symbol(s) => {
                    let name = &source.symbol_info(*s).name;
                    symbol(name)
                        .ok_or_else(|| SymbolicError::MissingBinding { name: name.clone() })?
                }
                _ => {
                    let table = &copies;
                    self.rebuild(&node, |child| table.get(&child).copied().unwrap_or(child))
                }
            };
            copies.insert(id, copy);
        }
        Ok(roots
            .iter()
            .map(|r| copies.get(r).copied().unwrap_or(*r))
            .collect())
    }

    /// Ids of all nodes reachable from `roots`, ascending (children before parents).
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let Some(max) = roots.iter().map(|r| r.index()).max() else {
            return Vec::new();
        };
        let mut marked = vec![false; max + 1];
        for r in roots {
            marked[r.index()] = true;
        }
        for i in (0..=max).rev() {
            if marked[i] {
                self.nodes[i].for_each_child(|c| marked[c.index()] = true);
            }
        }
        marked
            .iter()
            .enumerate()
            .filter(|(_, &m)| m)
            .map(|(i, _)| Id(i as u32))
            .collect()
    }
}

/// Whether a sum of numbers whose magnitudes add up to `size` came out as `value` by
/// cancellation to rounding noise (within 32 units in the last place of `size`, zero
/// included). Such sums are exact zeros of the algebra (the component of an articulated
/// inertia along its joint axis, `I − U Uᵀ / D`), and must fold to zero for every set of
/// numbers, or whether a term survives would depend on rounding luck: generated code
/// would change shape from one patient to the next.
fn cancelled(value: f64, size: f64) -> bool {
    value.is_finite() && size.is_finite() && value.abs() <= 32.0 * f64::EPSILON * size
}

/// Result of collecting like terms (sums) or like factors (products): a constant part
/// and `(base, coefficient or exponent)` items in canonical order.
struct Collected {
    constant: f64,
    /// 0 for sums, 1 for products: a constant part equal to it is dropped.
    identity: f64,
    items: Vec<(Id, f64)>,
}

impl Collected {
    /// Number of operands the built node would have.
    fn len(&self) -> usize {
        self.items.len() + usize::from(self.constant != self.identity)
    }
}

fn is_power_of_two(y: f64) -> bool {
    let m = libm::frexp(y.abs()).0;
    m == 0.5
}

/// `x^n` by binary exponentiation, as the runtime's `Real::powi` computes it.
pub(crate) fn powi_exact(x: f64, n: i32) -> f64 {
    let mut base = x;
    let mut exp = n.unsigned_abs();
    let mut acc = 1.0;
    while exp > 0 {
        if exp & 1 == 1 {
            acc *= base;
        }
        base *= base;
        exp >>= 1;
    }
    if n < 0 {
        1.0 / acc
    } else {
        acc
    }
}
