//! Formulas of state-space descriptions: the arithmetic engineers write, parsed with the
//! character offset of every name so that an unknown one is reported at its column.
//!
//! Grammar (`^` binds tighter than unary minus and associates to the right, so
//! `-x^2 = -(x^2)` and `2^3^2 = 2^9`):
//!
//! ```text
//! expr    = term (('+' | '-') term)*
//! term    = unary (('*' | '/') unary)*
//! unary   = ('-' | '+') unary | power
//! power   = primary ('^' unary)?
//! primary = number | name | function '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! Numbers are decimal with an optional exponent (`1.5e-3`) and an optional angle unit
//! (`5 deg`, `0.1 rad`, as in the models); names are ASCII letters, digits and `_`, not
//! starting with a digit, and with a `link_model:` also dotted references into it
//! (`hat.com.acceleration.x`, `link.rs`). Functions: `sin cos tan atan2 sqrt exp
//! tanh abs`. An exponent must be a constant (numbers only) whose value is an integer, or
//! ±0.5 (a square root).

/// A function a formula may call, with its argument count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    /// `sin(x)`.
    Sin,
    /// `cos(x)`.
    Cos,
    /// `tan(x)`.
    Tan,
    /// `atan2(y, x)`.
    Atan2,
    /// `sqrt(x)`.
    Sqrt,
    /// `exp(x)`.
    Exp,
    /// `tanh(x)`.
    Tanh,
    /// `abs(x)`.
    Abs,
}

impl Func {
    /// The functions by name.
    pub const ALL: [(&'static str, Func); 8] = [
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tan", Func::Tan),
        ("atan2", Func::Atan2),
        ("sqrt", Func::Sqrt),
        ("exp", Func::Exp),
        ("tanh", Func::Tanh),
        ("abs", Func::Abs),
    ];

    /// Number of arguments.
    pub fn arity(self) -> usize {
        if self == Func::Atan2 {
            2
        } else {
            1
        }
    }
}

/// A parsed formula.
#[derive(Clone, Debug, PartialEq)]
pub enum Formula {
    /// A number.
    Number(f64),
    /// A name and its character offset in the formula.
    Name(String, usize),
    /// `-a`.
    Neg(Box<Formula>),
    /// `a op b`, `op` one of `+ - * /`.
    Binary(char, Box<Formula>, Box<Formula>),
    /// `a ^ n`: an integer power, or `n = ±0.5` (a square root).
    Power(Box<Formula>, f64),
    /// A function call.
    Call(Func, Vec<Formula>),
}

impl Formula {
    /// Every name with its offset, in order of appearance.
    pub fn names(&self) -> Vec<(&str, usize)> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect<'a>(&'a self, out: &mut Vec<(&'a str, usize)>) {
        match self {
            Formula::Number(_) => {}
            Formula::Name(n, at) => out.push((n, *at)),
            Formula::Neg(a) | Formula::Power(a, _) => a.collect(out),
            Formula::Binary(_, a, b) => {
                a.collect(out);
                b.collect(out);
            }
            Formula::Call(_, args) => args.iter().for_each(|a| a.collect(out)),
        }
    }
}

/// A parse error: the character offset and what was expected.
#[derive(Clone, Debug, PartialEq)]
pub struct FormulaError {
    /// Character offset in the formula.
    pub offset: usize,
    /// What was expected.
    pub message: String,
}

/// Nesting deeper than this is refused.
const MAX_DEPTH: usize = 64;
/// Formulas longer than this (characters) are refused.
pub const MAX_LENGTH: usize = 4096;

/// Parses `text`.
///
/// # Errors
/// [`FormulaError`] at the offending character.
pub fn parse(text: &str) -> Result<Formula, FormulaError> {
    let chars: Vec<char> = text.chars().collect();
    if chars.len() > MAX_LENGTH {
        return Err(FormulaError {
            offset: MAX_LENGTH,
            message: format!("a formula is at most {MAX_LENGTH} characters"),
        });
    }
    let mut p = Parser { chars, at: 0 };
    p.skip();
    if p.at == p.chars.len() {
        return Err(p.error("expected a formula, found nothing"));
    }
    let f = p.expr(0)?;
    p.skip();
    if p.at < p.chars.len() {
        return Err(p.error("expected an operator (`+ - * / ^`) or the end of the formula"));
    }
    Ok(f)
}

struct Parser {
    chars: Vec<char>,
    at: usize,
}

impl Parser {
    fn error(&self, message: &str) -> FormulaError {
        FormulaError {
            offset: self.at,
            message: message.to_string(),
        }
    }

    fn skip(&mut self) {
        while self.chars.get(self.at).is_some_and(|c| c.is_whitespace()) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip();
        self.chars.get(self.at).copied()
    }

    fn deeper(&self, depth: usize) -> Result<usize, FormulaError> {
        if depth >= MAX_DEPTH {
            return Err(self.error(&format!("nested more than {MAX_DEPTH} deep")));
        }
        Ok(depth + 1)
    }

    fn expr(&mut self, depth: usize) -> Result<Formula, FormulaError> {
        let depth = self.deeper(depth)?;
        let mut a = self.term(depth)?;
        while let Some(op @ ('+' | '-')) = self.peek() {
            self.at += 1;
            let b = self.term(depth)?;
            a = Formula::Binary(op, Box::new(a), Box::new(b));
        }
        Ok(a)
    }

    fn term(&mut self, depth: usize) -> Result<Formula, FormulaError> {
        let mut a = self.unary(depth)?;
        while let Some(op @ ('*' | '/')) = self.peek() {
            self.at += 1;
            let b = self.unary(depth)?;
            a = Formula::Binary(op, Box::new(a), Box::new(b));
        }
        Ok(a)
    }

    fn unary(&mut self, depth: usize) -> Result<Formula, FormulaError> {
        let depth = self.deeper(depth)?;
        match self.peek() {
            Some('-') => {
                self.at += 1;
                Ok(Formula::Neg(Box::new(self.unary(depth)?)))
            }
            Some('+') => {
                self.at += 1;
                self.unary(depth)
            }
            _ => self.power(depth),
        }
    }

    fn power(&mut self, depth: usize) -> Result<Formula, FormulaError> {
        let base = self.primary(depth)?;
        if self.peek() != Some('^') {
            return Ok(base);
        }
        self.at += 1;
        self.skip();
        let at = self.at;
        let exponent = self.unary(depth)?;
        let value =
            constant(&exponent).filter(|n| n.fract() == 0.0 && n.abs() <= 64.0 || n.abs() == 0.5);
        match value {
            Some(n) => Ok(Formula::Power(Box::new(base), n)),
            None => Err(FormulaError {
                offset: at,
                message: "expected an integer exponent (at most 64 in size) or ±0.5".into(),
            }),
        }
    }

    fn primary(&mut self, depth: usize) -> Result<Formula, FormulaError> {
        match self.peek() {
            Some('(') => {
                self.at += 1;
                let e = self.expr(depth)?;
                if self.peek() != Some(')') {
                    return Err(self.error("expected `)`"));
                }
                self.at += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                let start = self.at;
                loop {
                    while self
                        .chars
                        .get(self.at)
                        .is_some_and(|c| c.is_ascii_alphanumeric() || *c == '_')
                    {
                        self.at += 1;
                    }
                    // A dot joins the parts of a link-model reference.
                    let next = self.chars.get(self.at + 1);
                    if self.chars.get(self.at) == Some(&'.')
                        && next.is_some_and(|c| c.is_ascii_alphabetic() || *c == '_')
                    {
                        self.at += 1;
                    } else {
                        break;
                    }
                }
                let name: String = self.chars[start..self.at].iter().collect();
                let func = Func::ALL.iter().find(|(n, _)| *n == name).map(|(_, f)| *f);
                match (func, self.peek()) {
                    (Some(f), Some('(')) => {
                        self.at += 1;
                        let mut args = vec![self.expr(depth)?];
                        while self.peek() == Some(',') {
                            self.at += 1;
                            args.push(self.expr(depth)?);
                        }
                        if self.peek() != Some(')') {
                            return Err(self.error("expected `,` or `)`"));
                        }
                        if args.len() != f.arity() {
                            return Err(FormulaError {
                                offset: start,
                                message: format!(
                                    "`{name}` takes {} argument{}, found {}",
                                    f.arity(),
                                    if f.arity() == 1 { "" } else { "s" },
                                    args.len()
                                ),
                            });
                        }
                        self.at += 1;
                        Ok(Formula::Call(f, args))
                    }
                    (Some(_), _) => Err(FormulaError {
                        offset: start,
                        message: format!("`{name}` is a function: expected `{name}(…)`"),
                    }),
                    (None, Some('(')) => Err(FormulaError {
                        offset: start,
                        message: format!(
                            "unknown function `{}`: expected one of {}",
                            crate::text::bounded(&name, 40),
                            Func::ALL.map(|(n, _)| n).join(", ")
                        ),
                    }),
                    (None, _) => Ok(Formula::Name(name, start)),
                }
            }
            Some(c) => Err(self.error(&format!("expected a number, a name or `(`, found `{c}`"))),
            None => {
                Err(self.error("expected a number, a name or `(`, found the end of the formula"))
            }
        }
    }

    fn number(&mut self) -> Result<Formula, FormulaError> {
        let start = self.at;
        let digits = |p: &mut Parser| {
            while p.chars.get(p.at).is_some_and(char::is_ascii_digit) {
                p.at += 1;
            }
        };
        digits(self);
        if self.chars.get(self.at) == Some(&'.') {
            self.at += 1;
            digits(self);
        }
        if matches!(self.chars.get(self.at), Some('e' | 'E'))
            && (self
                .chars
                .get(self.at + 1)
                .is_some_and(char::is_ascii_digit)
                || (matches!(self.chars.get(self.at + 1), Some('+' | '-'))
                    && self
                        .chars
                        .get(self.at + 2)
                        .is_some_and(char::is_ascii_digit)))
        {
            self.at += 2;
            digits(self);
        }
        let text: String = self.chars[start..self.at].iter().collect();
        // An angle unit may follow, as in the models' angles: `5 deg`, `0.1 rad`.
        let end = self.at;
        let mut unit = 1.0;
        let mut at = end;
        while self.chars.get(at).is_some_and(|c| *c == ' ') {
            at += 1;
        }
        let word_end = (at..=self.chars.len())
            .find(|&i| {
                !self
                    .chars
                    .get(i)
                    .is_some_and(|c| c.is_ascii_alphanumeric() || *c == '_')
            })
            .unwrap_or(at);
        let word: String = self.chars[at..word_end].iter().collect();
        match word.as_str() {
            "deg" => {
                unit = std::f64::consts::PI / 180.0;
                self.at = word_end;
            }
            "rad" => self.at = word_end,
            _ => {}
        }
        match text.parse::<f64>().map(|v| v * unit) {
            Ok(v) if v.is_finite() => Ok(Formula::Number(v)),
            _ => Err(FormulaError {
                offset: start,
                message: format!("`{text}` is not a finite number"),
            }),
        }
    }
}

/// The value of a formula made of numbers only (an exponent such as `2^3` or `(1 + 1)`).
fn constant(f: &Formula) -> Option<f64> {
    match f {
        Formula::Number(x) => Some(*x),
        Formula::Neg(a) => constant(a).map(|x| -x),
        Formula::Power(a, n) => constant(a).map(|x| x.powf(*n)),
        Formula::Binary(op, a, b) => {
            let (a, b) = (constant(a)?, constant(b)?);
            Some(match op {
                '+' => a + b,
                '-' => a - b,
                '*' => a * b,
                _ => a / b,
            })
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(f: &Formula) -> String {
        match f {
            Formula::Number(x) => format!("{x}"),
            Formula::Name(n, _) => n.clone(),
            Formula::Neg(a) => format!("(-{})", show(a)),
            Formula::Binary(op, a, b) => format!("({} {op} {})", show(a), show(b)),
            Formula::Power(a, n) => format!("({}^{n})", show(a)),
            Formula::Call(f, args) => format!(
                "{f:?}({})",
                args.iter().map(show).collect::<Vec<_>>().join(", ")
            ),
        }
    }

    #[test]
    fn precedence_associativity_and_functions() {
        for (text, expected) in [
            ("a + b * c", "(a + (b * c))"),
            ("a - b - c", "((a - b) - c)"),
            ("a / b * c", "((a / b) * c)"),
            ("-x^2", "(-(x^2))"),
            ("2^-1", "(2^-1)"),
            ("x^2^1", "(x^2)"),
            ("x^(1 + 1)", "(x^2)"),
            ("(a + b) * -c", "((a + b) * (-c))"),
            ("atan2(y, x) + sqrt(x)", "(Atan2(y, x) + Sqrt(x))"),
            ("1.5e-3 * dt", "(0.0015 * dt)"),
            ("x^0.5", "(x^0.5)"),
        ] {
            assert_eq!(show(&parse(text).unwrap()), expected, "{text}");
        }
        let f = parse("m_hat * A_y - f_y").unwrap();
        assert_eq!(f.names(), vec![("m_hat", 0), ("A_y", 8), ("f_y", 14)]);
    }

    #[test]
    fn errors_point_at_the_offending_character() {
        for (text, offset, fragment) in [
            ("a +", 3, "found the end"),
            ("a + * b", 4, "found `*`"),
            ("(a + b", 6, "expected `)`"),
            ("a b", 2, "expected an operator"),
            ("x^y", 2, "integer exponent"),
            ("x^1.5", 2, "integer exponent"),
            ("sinh(x)", 0, "unknown function `sinh`"),
            ("atan2(y)", 0, "takes 2 arguments"),
            ("sin + 1", 0, "is a function"),
            ("", 0, "found nothing"),
            ("1e999", 0, "not a finite number"),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.offset, offset, "{text}: {e:?}");
            assert!(e.message.contains(fragment), "{text}: {}", e.message);
        }
        let deep = "(".repeat(100) + "x" + &")".repeat(100);
        assert!(parse(&deep).unwrap_err().message.contains("nested"));
    }
}
