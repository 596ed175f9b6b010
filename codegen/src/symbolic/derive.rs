//! Differentiation and substitution on the shared graph.
//!
//! Both walk the nodes reachable from the roots once, in ascending (topological) order,
//! and build the result with the simplifying constructors, so results share structure
//! with their inputs and with each other. Derivatives are memoised in the graph across
//! calls (second derivatives of Christoffel symbols and EKF Jacobians reuse first ones).

use super::error::SymbolicError;
use super::graph::Graph;
use super::node::{Id, Node, SymbolId, Unary};

impl Graph {
    /// `d root / d wrt` where `wrt` is a symbol node.
    ///
    /// # Errors
    /// [`SymbolicError::NotASymbol`] when `wrt` is not a symbol, and
    /// [`SymbolicError::ForeignId`] for an id of another graph.
    pub fn derivative(&mut self, root: Id, wrt: Id) -> Result<Id, SymbolicError> {
        Ok(self.derivatives(&[root], wrt)?[0])
    }

    /// The derivative of each root with respect to the symbol `wrt`, in one pass.
    ///
    /// # Errors
    /// As [`Graph::derivative`].
    pub fn derivatives(&mut self, roots: &[Id], wrt: Id) -> Result<Vec<Id>, SymbolicError> {
        self.check_ids(roots)?;
        let symbol = self.expect_symbol(wrt)?;
        let order = self.reachable(roots);
        Ok(self.derive_along(&order, roots, symbol))
    }

    /// Jacobian `J[i][j] = d exprs[i] / d wrt[j]` (rows follow `exprs`).
    ///
    /// # Errors
    /// As [`Graph::derivative`], for any entry of `wrt`.
    pub fn jacobian(&mut self, exprs: &[Id], wrt: &[Id]) -> Result<Vec<Vec<Id>>, SymbolicError> {
        self.check_ids(exprs)?;
        let symbols = wrt
            .iter()
            .map(|&w| self.expect_symbol(w))
            .collect::<Result<Vec<_>, _>>()?;
        let order = self.reachable(exprs);
        let mut rows = vec![Vec::with_capacity(wrt.len()); exprs.len()];
        for s in symbols {
            let column = self.derive_along(&order, exprs, s);
            for (row, d) in rows.iter_mut().zip(column) {
                row.push(d);
            }
        }
        Ok(rows)
    }

    /// Forward-mode differentiation over `order` (ascending, closed under children).
    fn derive_along(&mut self, order: &[Id], roots: &[Id], symbol: SymbolId) -> Vec<Id> {
        let zero = self.zero();
        let first = order.first().map_or(0, |id| id.index());
        let last = order.last().map_or(0, |id| id.index());
        // Dense map from node index (offset by `first`) to its derivative.
        let mut d = vec![zero; last + 1 - first];
        for &id in order {
            let result = if let Some(&cached) = self.derivative_cache.get(&(id, symbol)) {
                cached
            } else {
                let node = self.node(id).clone();
                let mut any_nonzero = false;
                node.for_each_child(|c| any_nonzero |= d[c.index() - first] != zero);
                let result = match node {
                    Node::Symbol(s) if s == symbol => self.one(),
                    _ if !any_nonzero => zero,
                    _ => self.derive_node(id, &node, |c| d[c.index() - first]),
                };
                self.derivative_cache.insert((id, symbol), result);
                result
            };
            d[id.index() - first] = result;
        }
        roots.iter().map(|r| d[r.index() - first]).collect()
    }

    /// The derivative of one node given the derivatives `d` of its children.
    fn derive_node(&mut self, id: Id, node: &Node, d: impl Fn(Id) -> Id) -> Id {
        let zero = self.zero();
        match *node {
            Node::Const(_) | Node::Symbol(_) => zero,
            Node::Add(ref xs) => {
                let terms: Vec<Id> = xs.iter().map(|&x| d(x)).filter(|&t| t != zero).collect();
                self.sum(&terms)
            }
            Node::Mul(ref xs) => {
                // Product rule: sum over factors of d(factor) times the other factors.
                let mut terms = Vec::new();
                for (i, &x) in xs.iter().enumerate() {
                    let dx = d(x);
                    if dx == zero {
                        continue;
                    }
                    let mut factors: Vec<Id> = Vec::with_capacity(xs.len());
                    factors.extend(
                        xs.iter()
                            .enumerate()
                            .filter(|&(j, _)| j != i)
                            .map(|(_, &y)| y),
                    );
                    factors.push(dx);
                    terms.push(self.product(&factors));
                }
                self.sum(&terms)
            }
            Node::Div(a, b) => {
                // d(a/b) = (da - (a/b) db) / b, reusing the quotient node itself.
                let (da, db) = (d(a), d(b));
                let db_term = self.mul(id, db);
                let numerator = self.sub(da, db_term);
                self.div(numerator, b)
            }
            Node::Powi(a, n) => {
                let k = self.constant(f64::from(n));
                let lower = match n.checked_sub(1) {
                    Some(m) => self.powi(a, m),
                    // n = i32::MIN: a^(n-1) = a^n / a.
                    None => self.div(id, a),
                };
                self.product(&[k, lower, d(a)])
            }
            Node::Unary(op, a) => {
                let da = d(a);
                let local = match op {
                    Unary::Sqrt => {
                        let two_root = self.scale(2.0, id);
                        let one = self.one();
                        self.div(one, two_root)
                    }
                    Unary::Sin => self.cos(a),
                    Unary::Cos => {
                        let s = self.sin(a);
                        self.neg(s)
                    }
                    Unary::Tan => {
                        let sq = self.square(id);
                        let one = self.one();
                        self.add(one, sq)
                    }
                    Unary::Tanh => {
                        let sq = self.square(id);
                        let one = self.one();
                        self.sub(one, sq)
                    }
                    Unary::Exp => id,
                    Unary::Abs => self.sign(a),
                    Unary::Sign => return zero,
                };
                self.mul(local, da)
            }
            Node::Min(a, b) => {
                // min(a, b) is a where b - a > 0.
                let switch = self.sub(b, a);
                self.select(switch, d(a), d(b))
            }
            Node::Max(a, b) => {
                let switch = self.sub(a, b);
                self.select(switch, d(a), d(b))
            }
            Node::Atan2(y, x) => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²).
                let (dy, dx) = (d(y), d(x));
                let a = self.mul(x, dy);
                let b = self.mul(y, dx);
                let num = self.sub(a, b);
                let (x2, y2) = (self.square(x), self.square(y));
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            Node::Select {
                condition,
                positive,
                otherwise,
            } => self.select(condition, d(positive), d(otherwise)),
        }
    }

    /// Replaces symbols by expressions in each root: `pairs` are `(symbol, replacement)`.
    ///
    /// # Errors
    /// [`SymbolicError::NotASymbol`] when a key is not a symbol,
    /// [`SymbolicError::BoundTwice`] when a symbol has two replacements, and
    /// [`SymbolicError::ForeignId`] for an id of another graph.
    pub fn substitute(
        &mut self,
        roots: &[Id],
        pairs: &[(Id, Id)],
    ) -> Result<Vec<Id>, SymbolicError> {
        self.check_ids(roots)?;
        let mut replacement = vec![None; self.symbols().count()];
        for &(sym, value) in pairs {
            self.check_ids(&[value])?;
            let s = self.expect_symbol(sym)?;
            if replacement[s.index()].replace(value).is_some() {
                return Err(SymbolicError::BoundTwice {
                    name: self.symbol_name(s).to_string(),
                });
            }
        }
        let order = self.reachable(roots);
        let first = order.first().map_or(0, |id| id.index());
        let last = order.last().map_or(0, |id| id.index());
        let mut map: Vec<Id> = (first..=last).map(|i| Id(i as u32)).collect();
        for &id in &order {
            let node = self.node(id).clone();
            let new = match node {
                Node::Symbol(s) => replacement[s.index()].unwrap_or(id),
                _ => self.rebuild(&node, |c| map[c.index() - first]),
            };
            map[id.index() - first] = new;
        }
        Ok(roots.iter().map(|r| map[r.index() - first]).collect())
    }
}
