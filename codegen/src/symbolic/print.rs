//! Deterministic infix printing of derived equations, for reviews and snapshots.
//!
//! Output depends only on the graph's structure: operands appear in canonical order,
//! parentheses only where precedence needs them, and large shared subexpressions are
//! printed once as `w0 = ...` and referred to by name.

use std::fmt::Write;

use super::error::SymbolicError;
use super::graph::Graph;
use super::node::Id;
use super::quantity::Quantity;
use super::schedule::{LExpr, Policy, Schedule};

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const PREFIX: u8 = 3;
const POWER: u8 = 4;
const ATOM: u8 = 5;

impl Graph {
    /// Prints each quantity entry as `name[i] = expr`, after the shared intermediates.
    ///
    /// # Errors
    /// [`SymbolicError::InconsistentShape`] for a quantity whose entries do not fill its
    /// shape, and [`SymbolicError::ForeignId`] for an id of another graph.
    pub fn print_equations(&self, quantities: &[Quantity]) -> Result<String, SymbolicError> {
        let mut roots = Vec::new();
        for q in quantities {
            q.check()?;
            self.check_ids(&q.entries)?;
            roots.extend_from_slice(&q.entries);
        }
        let schedule = Schedule::new(self, &roots, Policy::Print);
        let printer = Printer {
            graph: self,
            schedule: &schedule,
        };
        let mut out = String::new();
        for &id in &schedule.steps {
            let _ = writeln!(
                out,
                "{} = {}",
                printer.name(id),
                printer.expr(&schedule.definition(self, id))
            );
        }
        for q in quantities {
            for (k, &id) in q.entries.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "{}{} = {}",
                    q.name,
                    q.index_label(k),
                    printer.expr(&schedule.operand(self, id))
                );
            }
        }
        Ok(out)
    }

    /// One expression in infix form, with every subexpression written out.
    pub fn to_infix(&self, id: Id) -> String {
        if self.get(id).is_none() {
            return format!("<foreign {id}>");
        }
        let schedule = Schedule::new(self, &[id], Policy::Print);
        let printer = Printer {
            graph: self,
            schedule: &schedule,
        };
        let mut out = String::new();
        for &step in &schedule.steps {
            let _ = write!(
                out,
                "{} = {}; ",
                printer.name(step),
                printer.expr(&schedule.definition(self, step))
            );
        }
        out.push_str(&printer.expr(&schedule.operand(self, id)));
        out
    }
}

struct Printer<'a> {
    graph: &'a Graph,
    schedule: &'a Schedule,
}

impl Printer<'_> {
    fn name(&self, id: Id) -> String {
        let k = self.schedule.steps.binary_search(&id).unwrap_or(usize::MAX);
        format!("w{k}")
    }

    fn expr(&self, e: &LExpr) -> String {
        self.with_precedence(e).0
    }

    /// The text of `e` and its precedence.
    fn with_precedence(&self, e: &LExpr) -> (String, u8) {
        match e {
            LExpr::Named(id) => (self.name(*id), ATOM),
            LExpr::Symbol(s) => (self.graph.symbol_info(*s).name.clone(), ATOM),
            LExpr::Const(c) => {
                let text = format!("{c}");
                let prec = if *c < 0.0 { PREFIX } else { ATOM };
                (text, prec)
            }
            LExpr::Add(a, b) => self.binary(a, " + ", b, SUM, false),
            LExpr::Sub(a, b) => self.binary(a, " - ", b, SUM, true),
            LExpr::Mul(a, b) => self.binary(a, "*", b, PRODUCT, false),
            LExpr::Div(a, b) => self.binary(a, "/", b, PRODUCT, true),
            LExpr::Neg(a) => (format!("-{}", self.at_least(a, PRODUCT)), PREFIX),
            LExpr::Powi(a, n) => {
                let exponent = if *n < 0 {
                    format!("({n})")
                } else {
                    n.to_string()
                };
                (format!("{}^{exponent}", self.at_least(a, ATOM)), POWER)
            }
            LExpr::Call(f, a) => (format!("{}({})", f.name(), self.expr(a)), ATOM),
            LExpr::Min(a, b) => (format!("min({}, {})", self.expr(a), self.expr(b)), ATOM),
            LExpr::Max(a, b) => (format!("max({}, {})", self.expr(a), self.expr(b)), ATOM),
            LExpr::Atan2(y, x) => (format!("atan2({}, {})", self.expr(y), self.expr(x)), ATOM),
            LExpr::Select(c, a, b) => (
                format!(
                    "select({} > 0, {}, {})",
                    self.expr(c),
                    self.expr(a),
                    self.expr(b)
                ),
                ATOM,
            ),
        }
    }

    fn at_least(&self, e: &LExpr, prec: u8) -> String {
        let (text, p) = self.with_precedence(e);
        if p < prec {
            format!("({text})")
        } else {
            text
        }
    }

    /// A left-associative binary operator; the right operand of `-` and `/` needs a
    /// strictly higher precedence, and a negative right operand is always parenthesised.
    fn binary(&self, a: &LExpr, op: &str, b: &LExpr, prec: u8, strict_right: bool) -> (String, u8) {
        let left = self.at_least(a, prec);
        let (right, p) = self.with_precedence(b);
        if op == " + " && p >= prec && p != PREFIX {
            // `a + -3*x - y` reads `a - 3*x - y`: the sign belongs to the first term.
            if let Some(rest) = right.strip_prefix('-') {
                return (format!("{left} - {rest}"), prec);
            }
        }
        let right = if p < prec || (strict_right && p == prec) || p == PREFIX {
            format!("({right})")
        } else {
            right
        };
        (format!("{left}{op}{right}"), prec)
    }
}
