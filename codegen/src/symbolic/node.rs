//! Node types of the expression graph: ids, symbols and operations.

use std::fmt;

/// Handle of a node in a [`Graph`](super::Graph). Copyable; only meaningful for the
/// graph that created it. Children always have smaller ids than their parents, so
/// ascending id order is a topological order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(pub(crate) u32);

impl Id {
    /// Position of the node in the arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for Id {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// Index of a symbol in the graph's symbol table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SymbolId(pub(crate) u32);

impl SymbolId {
    /// Position of the symbol in the table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a symbol stands for. Informational for the generator and the emitted docs; the
/// algebra treats every kind alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SymbolKind {
    /// A joint position `q_i` (rad or m).
    JointPosition,
    /// A joint velocity `qd_i`.
    JointVelocity,
    /// A joint acceleration `qdd_i`.
    JointAcceleration,
    /// A joint torque or force `tau_i`.
    Torque,
    /// A model parameter kept symbolic (mass, length, gain).
    Parameter,
    /// Any other runtime input (a sensor value, a time).
    Input,
}

/// A named symbol.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    /// Name, unique within the graph; used by the printers and the emitter.
    pub name: String,
    /// What the symbol stands for.
    pub kind: SymbolKind,
}

/// A unary elementary function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Unary {
    /// Square root.
    Sqrt,
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Hyperbolic tangent.
    Tanh,
    /// Exponential.
    Exp,
    /// Absolute value.
    Abs,
    /// Mathematical sign: -1, 0 or 1.
    Sign,
}

impl Unary {
    /// The function's name in printed equations.
    pub fn name(self) -> &'static str {
        match self {
            Unary::Sqrt => "sqrt",
            Unary::Sin => "sin",
            Unary::Cos => "cos",
            Unary::Tan => "tan",
            Unary::Tanh => "tanh",
            Unary::Exp => "exp",
            Unary::Abs => "abs",
            Unary::Sign => "sign",
        }
    }

    /// Applies the function to a number, with `libm` so that results are the same on
    /// every machine.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Unary::Sqrt => libm::sqrt(x),
            Unary::Sin => libm::sin(x),
            Unary::Cos => libm::cos(x),
            Unary::Tan => libm::tan(x),
            Unary::Tanh => libm::tanh(x),
            Unary::Exp => libm::exp(x),
            Unary::Abs => libm::fabs(x),
            Unary::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    x
                }
            }
        }
    }
}

/// A constant stored by its bit pattern so that nodes can be hashed; `-0.0` is stored as
/// `0.0` and every NaN as one canonical NaN.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Constant(u64);

impl Constant {
    pub(crate) fn new(x: f64) -> Self {
        let x = if x == 0.0 {
            0.0
        } else if x.is_nan() {
            f64::NAN
        } else {
            x
        };
        Constant(x.to_bits())
    }

    /// The value.
    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }
}

impl fmt::Debug for Constant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.value())
    }
}

/// One node of the graph. Sums and products are n-ary with canonically ordered operands
/// (a constant, if any, first); subtraction is a sum with a negated term and negation a
/// product with the constant `-1`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A number.
    Const(Constant),
    /// A named symbol.
    Symbol(SymbolId),
    /// Sum of two or more operands.
    Add(Box<[Id]>),
    /// Product of two or more operands.
    Mul(Box<[Id]>),
    /// Quotient `numerator / denominator`.
    Div(Id, Id),
    /// Integer power `base^exponent`; the exponent is never 0 or 1.
    Powi(Id, i32),
    /// A unary function.
    Unary(Unary, Id),
    /// The smaller operand (canonically ordered).
    Min(Id, Id),
    /// The larger operand (canonically ordered).
    Max(Id, Id),
    /// The four-quadrant arctangent `atan2(y, x)` of `(y, x)`.
    Atan2(Id, Id),
    /// `if condition > 0 { positive } else { otherwise }`.
    Select {
        /// Tested against zero.
        condition: Id,
        /// Value where the condition is positive.
        positive: Id,
        /// Value elsewhere (zero, negative or NaN condition).
        otherwise: Id,
    },
}

impl Node {
    /// Calls `f` on each child, in order.
    pub fn for_each_child(&self, mut f: impl FnMut(Id)) {
        match self {
            Node::Const(_) | Node::Symbol(_) => {}
            Node::Add(xs) | Node::Mul(xs) => xs.iter().copied().for_each(f),
            Node::Div(a, b) | Node::Min(a, b) | Node::Max(a, b) | Node::Atan2(a, b) => {
                f(*a);
                f(*b);
            }
            Node::Powi(a, _) | Node::Unary(_, a) => f(*a),
            Node::Select {
                condition,
                positive,
                otherwise,
            } => {
                f(*condition);
                f(*positive);
                f(*otherwise);
            }
        }
    }
}
