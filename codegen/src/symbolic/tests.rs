//! Unit tests of the simplifying constructors, written as one-line s-expression cases.

use super::*;

/// Builds an s-expression such as `(* (+ x 0) 1)` in `g`. Words are symbols, numbers are
/// constants; operators: `+ - * / neg pow sqrt sin cos tan tanh exp atan2 abs sign min max
/// select`.
pub(crate) fn parse(g: &mut Graph, text: &str) -> Id {
    let tokens: Vec<String> = text
        .replace('(', " ( ")
        .replace(')', " ) ")
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let mut pos = 0;
    let id = parse_at(g, &tokens, &mut pos);
    assert_eq!(pos, tokens.len(), "trailing tokens in {text}");
    id
}

fn parse_at(g: &mut Graph, tokens: &[String], pos: &mut usize) -> Id {
    let t = tokens[*pos].clone();
    *pos += 1;
    if t != "(" {
        return match t.parse::<f64>() {
            Ok(x) => g.constant(x),
            Err(_) => g.symbol(&t, SymbolKind::Input).expect("symbol"),
        };
    }
    let op = tokens[*pos].clone();
    *pos += 1;
    let mut args = Vec::new();
    let mut exponent = None;
    while tokens[*pos] != ")" {
        if op == "pow" && args.len() == 1 {
            exponent = Some(tokens[*pos].parse::<i32>().expect("integer exponent"));
            *pos += 1;
            continue;
        }
        args.push(parse_at(g, tokens, pos));
    }
    *pos += 1;
    match (op.as_str(), args.as_slice()) {
        ("+", xs) => g.sum(xs),
        ("*", xs) => g.product(xs),
        ("-", &[a]) | ("neg", &[a]) => g.neg(a),
        ("-", &[a, b]) => g.sub(a, b),
        ("/", &[a, b]) => g.div(a, b),
        ("pow", &[a]) => g.powi(a, exponent.expect("exponent")),
        ("sqrt", &[a]) => g.sqrt(a),
        ("sin", &[a]) => g.sin(a),
        ("cos", &[a]) => g.cos(a),
        ("tan", &[a]) => g.tan(a),
        ("tanh", &[a]) => g.tanh(a),
        ("exp", &[a]) => g.exp(a),
        ("atan2", &[a, b]) => g.atan2(a, b),
        ("abs", &[a]) => g.abs(a),
        ("sign", &[a]) => g.sign(a),
        ("min", &[a, b]) => g.min(a, b),
        ("max", &[a, b]) => g.max(a, b),
        ("select", &[c, a, b]) => g.select(c, a, b),
        _ => panic!(
            "bad s-expression operator {op} with {} arguments",
            args.len()
        ),
    }
}

/// Declares `x y z` first so that printed operand order is stable.
fn graph() -> Graph {
    let mut g = Graph::new();
    for name in ["x", "y", "z"] {
        g.symbol(name, SymbolKind::Input).unwrap();
    }
    g
}

fn check(input: &str, expected: &str) {
    let mut g = graph();
    let id = parse(&mut g, input);
    assert_eq!(g.to_infix(id), expected, "simplifying {input}");
}

#[test]
fn identities_and_folding() {
    check("(* (+ x 0) 1)", "x");
    check("(* x 0)", "0");
    check("(- (- x))", "x");
    check("(- x x)", "0");
    check("(/ 3 3)", "1");
    check("(/ x x)", "x/x");
    check("(sin 0)", "0");
    check("(cos 0)", "1");
    check("(+ 1 2 (* 3 4))", "15");
    check("(/ x 1)", "x");
    check("(/ x -1)", "-x");
    check("(/ x 4)", "0.25*x");
    check("(/ x 3)", "x/3");
    check("(/ 0 x)", "0");
    check("(pow x 0)", "1");
    check("(pow x 1)", "x");
    check("(pow (pow x 2) 3)", "x^6");
    check("(pow 2 10)", "1024");
    check("(sqrt 4)", "2");
    check("(sqrt -1)", "sqrt(-1)");
}

#[test]
fn like_terms_and_flattening() {
    check("(+ x x)", "2*x");
    check("(+ (* 2 x) (* 3 x))", "5*x");
    check("(+ x y (- x))", "y");
    check("(+ (+ x y) (- x))", "y");
    check("(+ (+ x 1) 2)", "x + 3");
    check("(* 2 (* 3 x))", "6*x");
    check("(* x x)", "x^2");
    check("(* x x x)", "x^3");
    check("(* (pow x 2) x)", "x^3");
    check("(* (* x y) (* x y))", "(x*y)^2");
    check("(* (* x y) (* x z))", "y*z*x^2");
    check("(- (+ x y) (+ y x))", "0");
    check("(+ (* x y) (* y x))", "2*x*y");
    check("(- y x)", "y - x");
    check("(- (- x) y)", "-x - y");
    check("(+ x (* -2 y) 1)", "x - 2*y + 1");
    check("(- 1 x)", "-x + 1");
}

#[test]
fn functions_of_negated_arguments() {
    check("(sin (- x))", "-sin(x)");
    check("(cos (- x))", "cos(x)");
    check("(abs (- x))", "abs(x)");
    check("(abs (abs x))", "abs(x)");
    check("(sign (sign x))", "sign(x)");
    check("(sqrt (pow x 2))", "abs(x)");
    check("(tanh (* -2 x))", "-tanh(2*x)");
}

#[test]
fn min_max_select() {
    check("(min x x)", "x");
    check("(max 1 2)", "2");
    check("(min y x)", "min(x, y)");
    check("(select 1 x y)", "x");
    check("(select -1 x y)", "y");
    check("(select z x x)", "x");
    check("(select z x y)", "select(z > 0, x, y)");
}

#[test]
fn hash_consing_shares_equal_nodes() {
    let mut g = graph();
    let a = parse(&mut g, "(+ (* x y) (sin z))");
    let n = g.len();
    let b = parse(&mut g, "(+ (sin z) (* y x))");
    assert_eq!(a, b);
    assert_eq!(g.len(), n, "rebuilding an equal expression creates no node");
    let c = parse(&mut g, "(- (* x y) (sin z))");
    assert_ne!(a, c);
}

#[test]
fn bounded_flattening_keeps_long_sums_nested() {
    let mut g = Graph::new();
    let mut acc = g.zero();
    for i in 0..200 {
        let s = g.symbol(&format!("v{i}"), SymbolKind::Input).unwrap();
        acc = g.add(acc, s);
    }
    // A long chain of distinct terms stays a chain of bounded nodes: linear size.
    assert!(g.len() < 200 * 3, "{} nodes", g.len());
    for id in g.reachable(&[acc]) {
        if let Node::Add(xs) = g.node(id) {
            assert!(xs.len() <= graph::FLATTEN_LIMIT);
        }
    }
}

#[test]
fn derivatives_by_rule() {
    let mut g = graph();
    let x = g.find_symbol("x").unwrap();
    let y = g.find_symbol("y").unwrap();
    let cases = [
        ("(* x x y)", "2*x*y"),
        ("(sin (* 2 x))", "2*cos(2*x)"),
        ("(cos x)", "-sin(x)"),
        ("(/ y x)", "-y/x/x"),
        ("(pow x 3)", "3*x^2"),
        ("(tanh x)", "-tanh(x)^2 + 1"),
        ("(sqrt x)", "1/(2*sqrt(x))"),
        ("(abs x)", "sign(x)"),
        ("(min x y)", "select(y - x > 0, 1, 0)"),
        ("(exp (* 2 x))", "2*exp(2*x)"),
        ("(atan2 y x)", "-y/(x^2 + y^2)"),
        ("(atan2 x y)", "y/(x^2 + y^2)"),
        ("(+ y 3)", "0"),
    ];
    for (input, expected) in cases {
        let e = parse(&mut g, input);
        let d = g.derivative(e, x).unwrap();
        assert_eq!(g.to_infix(d), expected, "d/dx {input}");
    }
    let e = parse(&mut g, "(* x y)");
    assert_eq!(g.derivative(e, e), Err(SymbolicError::NotASymbol { id: e }));
    let dy = g.derivative(e, y).unwrap();
    assert_eq!(g.to_infix(dy), "x", "d/dy (* x y)");
}

#[test]
fn jacobian_and_substitution() {
    let mut g = graph();
    let (x, y) = (g.find_symbol("x").unwrap(), g.find_symbol("y").unwrap());
    let f = parse(&mut g, "(* x (sin y))");
    let h = parse(&mut g, "(+ x y)");
    let j = g.jacobian(&[f, h], &[x, y]).unwrap();
    let printed: Vec<String> = j.iter().flatten().map(|&e| g.to_infix(e)).collect();
    assert_eq!(printed, ["sin(y)", "x*cos(y)", "1", "1"]);
    let two = g.constant(2.0);
    let s = g.substitute(&[f], &[(x, two), (y, x)]).unwrap();
    assert_eq!(g.to_infix(s[0]), "2*sin(x)");
    assert_eq!(
        g.substitute(&[f], &[(x, two), (x, y)]),
        Err(SymbolicError::BoundTwice { name: "x".into() })
    );
}

#[test]
fn evaluation_errors_name_the_symbol() {
    let mut g = graph();
    let (x, y) = (g.find_symbol("x").unwrap(), g.find_symbol("y").unwrap());
    let f = parse(&mut g, "(/ x y)");
    let opts = EvalOptions::default();
    assert_eq!(
        g.eval(&[f], &Bindings::new().with(x, 1.0), opts),
        Err(SymbolicError::MissingBinding { name: "y".into() })
    );
    assert_eq!(
        g.eval(
            &[f],
            &Bindings::new().with(x, 1.0).with(x, 2.0).with(y, 1.0),
            opts
        ),
        Err(SymbolicError::BoundTwice { name: "x".into() })
    );
    let b = Bindings::new().with(x, 1.0).with(y, 0.0);
    assert_eq!(g.eval(&[f], &b, opts).unwrap(), vec![f64::INFINITY]);
    let strict = EvalOptions {
        require_finite: true,
    };
    assert_eq!(
        g.eval(&[f], &b, strict),
        Err(SymbolicError::NonFiniteResult {
            root: 0,
            value: f64::INFINITY
        })
    );
    assert!(matches!(
        g.try_constant(f64::NAN),
        Err(SymbolicError::NonFiniteConstant { .. })
    ));
    assert!(matches!(
        g.symbol("2x", SymbolKind::Input),
        Err(SymbolicError::InvalidSymbolName { .. })
    ));
    assert!(matches!(
        g.symbol("x", SymbolKind::Parameter),
        Err(SymbolicError::SymbolKindConflict { .. })
    ));
    let foreign = Id(1_000_000);
    assert_eq!(
        g.eval(&[foreign], &b, opts),
        Err(SymbolicError::ForeignId { id: foreign })
    );
    assert_eq!(
        g.derivative(foreign, x),
        Err(SymbolicError::ForeignId { id: foreign })
    );
}

#[test]
fn op_counts_follow_the_lowering() {
    let mut g = graph();
    let e = parse(&mut g, "(+ (* 2 x y) (- (sin z)) (cos z) (pow x 5))");
    let c = g.op_counts(&[e]);
    // 2*x*y: 2 mul; x^5 by squaring: 3 mul; sin/cos of z: one sin_cos; 2*x*y + cos z +
    // x^5 - sin z: 3 add.
    assert_eq!((c.mul, c.add, c.sin_cos, c.trig, c.neg), (5, 3, 1, 0, 0));
}

#[test]
fn printed_equations_name_large_shared_subexpressions() {
    let mut g = graph();
    let big = parse(
        &mut g,
        "(+ (* x y z) (sin (* x y)) (cos (+ x z)) (* y y z) (tanh x))",
    );
    let a = g.mul(big, big);
    let x = g.find_symbol("x").unwrap();
    let b = g.add(big, x);
    let text = g
        .print_equations(&[Quantity::vector("v", vec![a, b])])
        .unwrap();
    assert!(text.starts_with("w0 = "), "{text}");
    assert!(text.contains("v[0] = w0^2\nv[1] = x + w0\n"), "{text}");
}

/// The `n`-th double after `x` (before, for negative `n`), of the same sign.
fn ulps(x: f64, n: i64) -> f64 {
    f64::from_bits((x.to_bits() as i64 + n) as u64)
}

#[test]
fn constants_a_few_ulps_apart_are_one_constant() {
    let mut g = graph();
    let a = g.constant(0.3);
    assert_eq!(g.constant(ulps(0.3, 4)), a);
    assert_eq!(g.constant(ulps(0.3, -4)), a);
    assert_ne!(g.constant(ulps(0.3, 5)), a);
    assert_eq!(g.as_constant(a), Some(0.3));
    // Never across a sign, and never into or out of zero.
    let m = g.constant(-0.3);
    assert_ne!(m, a);
    assert_eq!(g.as_constant(m), Some(-0.3));
    let zero = g.zero();
    let tiny = g.constant(f64::from_bits(1));
    assert_ne!(tiny, zero);
    assert_eq!(g.as_constant(tiny), Some(f64::from_bits(1)));
    // Non-finite constants stay what they are.
    let inf = g.constant(f64::INFINITY);
    assert_eq!(g.as_constant(inf), Some(f64::INFINITY));
    assert_ne!(g.constant(f64::MAX), inf);
}

#[test]
fn sums_that_cancel_to_rounding_are_zero_and_unit_coefficients_are_one() {
    let mut g = graph();
    let x = g.find_symbol("x").unwrap();
    // 0.1 + 0.2 - 0.3 is 5.6e-17 in floating point: zero here.
    let terms = [0.1, 0.2, -0.3].map(|c| g.scale(c, x));
    assert_eq!(g.sum(&terms), g.zero());
    let constants = [0.1, 0.2, -0.3].map(|c| g.constant(c));
    assert_eq!(g.sum(&constants), g.zero());
    // A true difference far above rounding survives.
    let d = [g.scale(1.0, x), g.scale(-0.999_999, x)];
    let kept = g.sum(&d);
    assert_ne!(kept, g.zero());
    // (1/3) * 3 is 1 within rounding: the product is x itself.
    let third = g.scale(1.0 / 3.0, x);
    assert_eq!(g.scale(3.0, third), x);
    // Non-finite values are never taken for cancellations.
    let inf = g.constant(f64::INFINITY);
    let one = g.one();
    let s = g.sum(&[inf, one]);
    assert_eq!(g.as_constant(s), Some(f64::INFINITY));
    let y = g.find_symbol("y").unwrap();
    let big = g.scale(f64::INFINITY, x);
    let with_inf = g.sum(&[big, y]);
    assert_ne!(with_inf, y);
}

#[test]
fn exp_and_atan2_fold_evaluate_and_differentiate() {
    let mut g = graph();
    check("(exp 0)", "1");
    check("(atan2 1 1)", &format!("{}", std::f64::consts::FRAC_PI_4));
    check("(atan2 (neg y) x)", "-atan2(y, x)");
    let (x, y) = (g.find_symbol("x").unwrap(), g.find_symbol("y").unwrap());
    // Against libm and central differences in all four quadrants.
    let e = parse(&mut g, "(* (exp (* 0.3 x)) (atan2 y x))");
    let (dx, dy) = (g.derivative(e, x).unwrap(), g.derivative(e, y).unwrap());
    let at = |g: &Graph, id: Id, a: f64, b: f64| -> f64 {
        g.eval(
            &[id],
            &Bindings::new().with(x, a).with(y, b),
            EvalOptions::default(),
        )
        .unwrap()[0]
    };
    for (a, b) in [
        (0.7, 0.2),
        (-0.7, 0.2),
        (-0.7, -0.2),
        (0.7, -0.2),
        (0.1, 2.0),
    ] {
        let v = at(&g, e, a, b);
        assert!((v - libm::exp(0.3 * a) * libm::atan2(b, a)).abs() < 1e-15);
        let h = 1e-6;
        let fx = (at(&g, e, a + h, b) - at(&g, e, a - h, b)) / (2.0 * h);
        let fy = (at(&g, e, a, b + h) - at(&g, e, a, b - h)) / (2.0 * h);
        assert!((at(&g, dx, a, b) - fx).abs() < 1e-8, "d/dx at ({a}, {b})");
        assert!((at(&g, dy, a, b) - fy).abs() < 1e-8, "d/dy at ({a}, {b})");
    }
}

#[test]
fn exp_and_atan2_are_emitted_as_runtime_calls() {
    use crate::emit::{Function, Input, RustFile};
    let mut g = graph();
    let (x, y) = (g.find_symbol("x").unwrap(), g.find_symbol("y").unwrap());
    let e = parse(&mut g, "(+ (exp x) (atan2 y x))");
    let mut file = RustFile::new("exp_atan2", b"");
    file.function(Function {
        name: "f".into(),
        doc: String::new(),
        inputs: vec![Input::array("v", vec![x, y])],
        outputs: vec![Quantity::scalar("out", e)],
    });
    let code = file.render(&g).unwrap();
    assert!(
        code.contains("T::exp(") && code.contains("T::atan2("),
        "{code}"
    );
}
