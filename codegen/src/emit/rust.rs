//! One emitted function: validation, naming of intermediates, and tokens.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use super::{ident, EmitError, Function};
use crate::symbolic::{Graph, Id, LExpr, Node, Policy, Schedule, Shape, SymbolId, Unary};

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const PREFIX: u8 = 3;
const ATOM: u8 = 5;

/// Tokens of one function.
pub(super) fn function(
    graph: &Graph,
    f: &Function,
    real: &syn::Path,
) -> Result<syn::File, EmitError> {
    let fname = &f.name;
    let name_err = |what: &str, name: &str, reason: String| EmitError::InvalidName {
        what: what.into(),
        name: name.into(),
        reason,
    };
    let sym_err = |error| EmitError::Symbolic {
        function: fname.clone(),
        error,
    };
    let fn_ident = ident(fname).map_err(|r| name_err("function", fname, r))?;

    // Names in use: arguments and symbol locals. Intermediates avoid all of them.
    let mut taken: BTreeSet<String> = BTreeSet::new();
    let mut symbol_local: BTreeMap<SymbolId, String> = BTreeMap::new();
    let mut arg_names = Vec::new();
    for input in &f.inputs {
        let arg = ident(&input.name).map_err(|r| name_err("input", &input.name, r))?;
        if !taken.insert(arg.clone()) {
            return Err(EmitError::DuplicateName {
                function: fname.clone(),
                name: input.name.clone(),
            });
        }
        arg_names.push(arg);
        graph.check_ids(&input.symbols).map_err(sym_err)?;
        if let Some(c) = input.columns {
            if c == 0 || input.symbols.len() % c != 0 || input.scalar {
                return Err(EmitError::Internal {
                    message: format!(
                        "function `{fname}`: matrix input `{}` of {} symbols in rows of {c}",
                        input.name,
                        input.symbols.len()
                    ),
                    tokens: String::new(),
                });
            }
        }
        if input.scalar && input.symbols.len() != 1 {
            return Err(EmitError::NotASymbol {
                function: fname.clone(),
                input: input.name.clone(),
                position: input.symbols.len().min(1),
            });
        }
        for (position, &id) in input.symbols.iter().enumerate() {
            let s = graph.as_symbol(id).ok_or_else(|| EmitError::NotASymbol {
                function: fname.clone(),
                input: input.name.clone(),
                position,
            })?;
            let name = &graph.symbol_info(s).name;
            let local = ident(name).map_err(|r| name_err("symbol", name, r))?;
            // A scalar argument is the symbol's local itself: it must carry its name.
            if input.scalar {
                if local != arg_names.last().cloned().unwrap_or_default() {
                    return Err(name_err(
                        "scalar input",
                        &input.name,
                        format!("a scalar input is named after its symbol `{name}`"),
                    ));
                }
                if symbol_local.insert(s, local).is_some() {
                    return Err(EmitError::SymbolBoundTwice {
                        function: fname.clone(),
                        symbol: name.clone(),
                    });
                }
                continue;
            }
            if symbol_local.insert(s, local.clone()).is_some() || !taken.insert(local) {
                return Err(EmitError::SymbolBoundTwice {
                    function: fname.clone(),
                    symbol: name.clone(),
                });
            }
        }
    }
    let mut output_names = Vec::new();
    let mut roots = Vec::new();
    for q in &f.outputs {
        q.check().map_err(sym_err)?;
        graph.check_ids(&q.entries).map_err(sym_err)?;
        let out = ident(&q.name).map_err(|r| name_err("output", &q.name, r))?;
        if f.outputs.len() > 1 && !taken.insert(out.clone()) {
            return Err(EmitError::DuplicateName {
                function: fname.clone(),
                name: q.name.clone(),
            });
        }
        output_names.push(out);
        for &id in graph.reachable(&q.entries).iter() {
            match graph.node(id) {
                Node::Symbol(s) if !symbol_local.contains_key(s) => {
                    return Err(EmitError::MissingInput {
                        function: fname.clone(),
                        output: q.name.clone(),
                        symbol: graph.symbol_info(*s).name.clone(),
                    })
                }
                Node::Div(_, b) if graph.as_constant(*b) == Some(0.0) => {
                    return Err(EmitError::NonFiniteConstant {
                        function: fname.clone(),
                        output: q.name.clone(),
                        value: f64::INFINITY,
                    })
                }
                Node::Const(c) if !c.value().is_finite() => {
                    return Err(EmitError::NonFiniteConstant {
                        function: fname.clone(),
                        output: q.name.clone(),
                        value: c.value(),
                    })
                }
                _ => {}
            }
        }
        roots.extend_from_slice(&q.entries);
    }

    let schedule = Schedule::new(graph, &roots, Policy::Code);
    let used: BTreeSet<SymbolId> = graph
        .reachable(&roots)
        .into_iter()
        .filter_map(|id| graph.as_symbol(id))
        .collect();
    let names = name_intermediates(graph, &schedule, &symbol_local, &mut taken);
    let emitter = Emitter {
        graph,
        schedule: &schedule,
        names: &names,
        symbol_local: &symbol_local,
    };

    // Arguments and their destructuring.
    let mut params = Vec::new();
    let mut unpack = Vec::new();
    for (input, arg) in f.inputs.iter().zip(&arg_names) {
        let n = Literal::usize_unsuffixed(input.symbols.len());
        let any_used = input
            .symbols
            .iter()
            .any(|&id| graph.as_symbol(id).is_some_and(|s| used.contains(&s)));
        let arg_ident = make_ident(if any_used {
            arg.clone()
        } else {
            format!("_{arg}")
        });
        if input.scalar {
            params.push(quote! { #arg_ident: T });
            continue;
        }
        let pattern: Vec<TokenStream> = input
            .symbols
            .iter()
            .map(|&id| match graph.as_symbol(id) {
                Some(s) if used.contains(&s) => {
                    let local = make_ident(symbol_local[&s].clone());
                    quote! { #local }
                }
                _ => quote! { _ },
            })
            .collect();
        let pattern = match input.columns {
            Some(c) => {
                let (r, c_lit) = (
                    Literal::usize_unsuffixed(input.symbols.len() / c),
                    Literal::usize_unsuffixed(c),
                );
                params.push(quote! { #arg_ident: &[[T; #c_lit]; #r] });
                let rows = pattern.chunks(c).map(|row| quote! { [#(#row),*] });
                quote! { [#(#rows),*] }
            }
            None => {
                params.push(quote! { #arg_ident: &[T; #n] });
                quote! { [#(#pattern),*] }
            }
        };
        if any_used {
            unpack.push(quote! { let #pattern = *#arg_ident; });
        }
    }

    // Intermediates, in topological order; a sin/cos pair is one statement. Expressions
    // are built as syntax trees and put in place of placeholders after the (small)
    // skeleton is parsed: parsing every expression back from tokens would dominate the
    // time of large models.
    let mut exprs: Vec<Option<syn::Expr>> = Vec::new();
    let mut placeholder = |e: syn::Expr| -> TokenStream {
        let p = make_ident(format!("{PLACEHOLDER}{}", exprs.len()));
        exprs.push(Some(e));
        quote! { #p }
    };
    let mut statements: Vec<Statement> = Vec::new();
    let pair_of: BTreeMap<Id, (Id, Id)> = schedule
        .sin_cos_pairs
        .iter()
        .flat_map(|&(s, c)| [(s, (s, c)), (c, (s, c))])
        .collect();
    let mut done: BTreeSet<Id> = BTreeSet::new();
    for &id in &schedule.steps {
        if done.contains(&id) {
            continue;
        }
        if let Some(&(s, c)) = pair_of.get(&id) {
            let arg = match graph.node(s) {
                Node::Unary(Unary::Sin, a) => schedule.operand(graph, *a),
                _ => LExpr::Const(0.0),
            };
            let mut uses = Vec::new();
            named_references(&arg, &mut uses);
            let arg = placeholder(emitter.expr(&arg));
            let (sn, cn) = (make_ident(names[&s].clone()), make_ident(names[&c].clone()));
            statements.push(Statement {
                tokens: quote! { let (#sn, #cn) = T::sin_cos(#arg); },
                defines: vec![s, c],
                uses,
            });
            done.insert(s);
            done.insert(c);
            continue;
        }
        let name = make_ident(names[&id].clone());
        let definition = schedule.definition(graph, id);
        let mut uses = Vec::new();
        named_references(&definition, &mut uses);
        let value = placeholder(emitter.expr(&definition));
        statements.push(Statement {
            tokens: quote! { let #name = #value; },
            defines: vec![id],
            uses,
        });
    }
    let mut output_uses = Vec::new();
    for q in &f.outputs {
        for &id in &q.entries {
            named_references(&schedule.operand(graph, id), &mut output_uses);
        }
    }
    let statements = chunk_statements(statements, &output_uses, &names);

    // Outputs.
    let mut values = Vec::new();
    let mut types = Vec::new();
    for q in &f.outputs {
        let entries: Vec<TokenStream> = q
            .entries
            .iter()
            .map(|&id| placeholder(emitter.operand(id)))
            .collect();
        let (value, ty) = match q.shape {
            Shape::Scalar => (entries[0].clone(), quote! { T }),
            Shape::Vector(n) => {
                let n = Literal::usize_unsuffixed(n);
                (quote! { [#(#entries),*] }, quote! { [T; #n] })
            }
            Shape::Matrix(r, c) => {
                let rows: Vec<TokenStream> = if c == 0 {
                    vec![quote! { [] }; r]
                } else {
                    entries
                        .chunks(c)
                        .map(|row| quote! { [#(#row),*] })
                        .collect()
                };
                let (r, c) = (Literal::usize_unsuffixed(r), Literal::usize_unsuffixed(c));
                (quote! { [#(#rows),*] }, quote! { [[T; #c]; #r] })
            }
        };
        values.push(value);
        types.push(ty);
    }
    let doc = doc_lines(graph, f);
    let fn_ident = make_ident(fn_ident);
    let tokens = if f.outputs.len() == 1 {
        let (value, ty) = (&values[0], &types[0]);
        quote! {
            #(#[doc = #doc])*
            #[inline]
            pub fn #fn_ident<T: #real>(#(#params),*) -> #ty {
                #(#unpack)*
                #(#statements)*
                #value
            }
        }
    } else {
        let outs: Vec<Ident> = output_names.iter().cloned().map(make_ident).collect();
        quote! {
            #(#[doc = #doc])*
            #[inline]
            pub fn #fn_ident<T: #real>(#(#params,)* #(#outs: &mut #types),*) {
                #(#unpack)*
                #(#statements)*
                #(*#outs = #values;)*
            }
        }
    };
    let mut file: syn::File = syn::parse2(tokens.clone()).map_err(|e| EmitError::Internal {
        message: format!("tokens emitted for function `{fname}` do not parse: {e}"),
        tokens: tokens.to_string(),
    })?;
    for item in &mut file.items {
        if let syn::Item::Fn(function) = item {
            fill_block(&mut function.block, &mut exprs);
        }
    }
    if exprs.iter().any(Option::is_some) {
        return Err(EmitError::Internal {
            message: format!("function `{fname}`: an expression placeholder was not filled"),
            tokens: tokens.to_string(),
        });
    }
    Ok(file)
}

/// Prefix of the placeholder identifiers of the skeleton; never a valid exodyn name
/// (names from descriptions do not start with `__`).
const PLACEHOLDER: &str = "__exodyn_expression_";

/// Replaces the placeholders in `e` (in the shapes the skeleton uses: paths, arrays,
/// assignments, calls) by the expressions they stand for.
fn fill(e: &mut syn::Expr, exprs: &mut [Option<syn::Expr>]) {
    match e {
        syn::Expr::Path(p) => {
            let index = p.path.get_ident().and_then(|i| {
                i.to_string()
                    .strip_prefix(PLACEHOLDER)
                    .and_then(|k| k.parse::<usize>().ok())
            });
            if let Some(value) = index.and_then(|k| exprs.get_mut(k)).and_then(Option::take) {
                *e = value;
            }
        }
        syn::Expr::Array(a) => a.elems.iter_mut().for_each(|x| fill(x, exprs)),
        syn::Expr::Assign(a) => fill(&mut a.right, exprs),
        syn::Expr::Call(c) => c.args.iter_mut().for_each(|x| fill(x, exprs)),
        syn::Expr::Block(b) => fill_block(&mut b.block, exprs),
        _ => {}
    }
}

fn fill_block(block: &mut syn::Block, exprs: &mut [Option<syn::Expr>]) {
    for stmt in &mut block.stmts {
        match stmt {
            syn::Stmt::Local(local) => {
                if let Some(init) = &mut local.init {
                    fill(&mut init.expr, exprs);
                }
            }
            syn::Stmt::Expr(e, _) => fill(e, exprs),
            _ => {}
        }
    }
}

/// One `let` of a function body, with the intermediates it defines and reads.
struct Statement {
    tokens: TokenStream,
    defines: Vec<Id>,
    uses: Vec<Id>,
}

/// Bodies longer than this are split into blocks (see [`chunk_statements`]).
const CHUNK_ABOVE: usize = 512;
/// Statements per block of a split body.
const CHUNK: usize = 128;

/// Every named node that `e` reads.
fn named_references(e: &LExpr, out: &mut Vec<Id>) {
    match e {
        LExpr::Named(id) => out.push(*id),
        LExpr::Symbol(_) | LExpr::Const(_) => {}
        LExpr::Neg(a) | LExpr::Powi(a, _) | LExpr::Call(_, a) => named_references(a, out),
        LExpr::Add(a, b)
        | LExpr::Sub(a, b)
        | LExpr::Mul(a, b)
        | LExpr::Div(a, b)
        | LExpr::Min(a, b)
        | LExpr::Max(a, b)
        | LExpr::Atan2(a, b) => {
            named_references(a, out);
            named_references(b, out);
        }
        LExpr::Select(c, a, b) => {
            named_references(c, out);
            named_references(a, out);
            named_references(b, out);
        }
    }
}

/// The body's statements, with long bodies split into blocks of [`CHUNK`] statements
/// that hand on only the values read later: `let (t3, t9) = { let t0 = …; …; (t3, t9) };`.
///
/// Each `let` opens a lexical scope that lasts to the end of the function, and LLVM
/// builds debug information for nested scopes recursively: a debug build of a function
/// with a few thousand chained `let`s (the Coriolis matrix of a 12-DOF model) overflows
/// the compiler's stack. Blocks bound the nesting depth; release code is unchanged.
fn chunk_statements(
    statements: Vec<Statement>,
    output_uses: &[Id],
    names: &BTreeMap<Id, String>,
) -> Vec<TokenStream> {
    if statements.len() <= CHUNK_ABOVE {
        return statements.into_iter().map(|s| s.tokens).collect();
    }
    // Index of the last statement (or the outputs, `usize::MAX`) that reads each value.
    let mut last_use: BTreeMap<Id, usize> = BTreeMap::new();
    for (k, s) in statements.iter().enumerate() {
        for &u in &s.uses {
            last_use.insert(u, k);
        }
    }
    for &u in output_uses {
        last_use.insert(u, usize::MAX);
    }
    let mut out = Vec::new();
    let count = statements.len();
    let mut it = statements.into_iter().enumerate().peekable();
    while it.peek().is_some() {
        let chunk: Vec<(usize, Statement)> = it.by_ref().take(CHUNK).collect();
        let end = chunk.last().map_or(0, |(k, _)| *k);
        if end + 1 == count {
            // The last block's values go straight to the outputs.
            out.extend(chunk.into_iter().map(|(_, s)| s.tokens));
            break;
        }
        let exported: Vec<Ident> = chunk
            .iter()
            .flat_map(|(_, s)| s.defines.iter())
            .filter(|id| last_use.get(id).is_some_and(|&k| k > end))
            .map(|id| make_ident(names[id].clone()))
            .collect();
        let body = chunk.into_iter().map(|(_, s)| s.tokens);
        out.push(match exported.as_slice() {
            [] => quote! { { #(#body)* } },
            [one] => quote! { let #one = { #(#body)* #one }; },
            many => quote! { let (#(#many),*) = { #(#body)* (#(#many),*) }; },
        });
    }
    out
}

/// Names for the schedule's intermediates: `sin_q0`/`cos_q0` for the sine and cosine of
/// a symbol, `sin_q0_q1` of a sum of symbols, `t0, t1, ...` otherwise; never a name in
/// `taken`.
fn name_intermediates(
    graph: &Graph,
    schedule: &Schedule,
    symbol_local: &BTreeMap<SymbolId, String>,
    taken: &mut BTreeSet<String>,
) -> BTreeMap<Id, String> {
    let mut names = BTreeMap::new();
    let mut counter = 0usize;
    for &id in &schedule.steps {
        let trig_name = match graph.node(id) {
            Node::Unary(op @ (Unary::Sin | Unary::Cos), a) => {
                let prefix = if *op == Unary::Sin { "sin" } else { "cos" };
                let parts: Option<Vec<&str>> = match graph.node(*a) {
                    Node::Symbol(s) => Some(vec![symbol_local[s].as_str()]),
                    Node::Add(xs) => xs
                        .iter()
                        .map(|x| graph.as_symbol(*x).map(|s| symbol_local[&s].as_str()))
                        .collect(),
                    _ => None,
                };
                parts.map(|p| format!("{prefix}_{}", p.join("_")))
            }
            _ => None,
        };
        let mut name = trig_name.unwrap_or_else(|| {
            let n = format!("t{counter}");
            counter += 1;
            n
        });
        while taken.contains(&name) {
            name.push('_');
        }
        taken.insert(name.clone());
        names.insert(id, name);
    }
    names
}

fn doc_lines(graph: &Graph, f: &Function) -> Vec<String> {
    let mut doc: Vec<String> = f
        .doc
        .lines()
        .map(|l| {
            format!(" {}", crate::text::one_line(l))
                .trim_end()
                .to_string()
        })
        .collect();
    if !doc.is_empty() {
        doc.push(String::new());
    }
    doc.push(" # Arguments".into());
    for input in &f.inputs {
        let symbols: Vec<String> = input
            .symbols
            .iter()
            .filter_map(|&id| graph.as_symbol(id))
            .map(|s| format!("`{}`", graph.symbol_info(s).name))
            .collect();
        // No brackets: rustdoc would take `[`x`]` for a link.
        if input.scalar {
            doc.push(format!(" - `{}`: a scalar", input.name));
        } else if let Some(c) = input.columns {
            doc.push(format!(
                " - `{}`: {}×{c} array of arrays (`[i][j]`): {}",
                input.name,
                input.symbols.len() / c,
                symbols.join(", ")
            ));
        } else {
            doc.push(format!(" - `{}`: {}", input.name, symbols.join(", ")));
        }
    }
    doc.push(String::new());
    doc.push(if f.outputs.len() == 1 {
        " # Returns".into()
    } else {
        " # Outputs".into()
    });
    for q in &f.outputs {
        let shape = match q.shape {
            Shape::Scalar => "scalar".to_string(),
            Shape::Vector(n) => format!("vector of {n}"),
            Shape::Matrix(r, c) => format!("{r}×{c} matrix, row-major"),
        };
        doc.push(format!(" - `{}`: {shape}", q.name));
    }
    doc
}

fn make_ident(name: String) -> Ident {
    // Every name reaching here passed `ident`, or is built from such names.
    Ident::new(&name, Span::call_site())
}

struct Emitter<'a> {
    graph: &'a Graph,
    schedule: &'a Schedule,
    names: &'a BTreeMap<Id, String>,
    symbol_local: &'a BTreeMap<SymbolId, String>,
}

impl Emitter<'_> {
    fn operand(&self, id: Id) -> syn::Expr {
        self.expr(&self.schedule.operand(self.graph, id))
    }

    /// The syntax tree of `e`. Parentheses keep the evaluation order exactly that of the
    /// tree (and so of the operation counts).
    fn expr(&self, e: &LExpr) -> syn::Expr {
        match e {
            LExpr::Named(id) => path(&[&self.names[id]]),
            LExpr::Symbol(s) => path(&[&self.symbol_local[s]]),
            LExpr::Const(c) => constant(*c),
            LExpr::Add(a, b) => self.binary(a, syn::BinOp::Add(Default::default()), b, SUM),
            LExpr::Sub(a, b) => self.binary(a, syn::BinOp::Sub(Default::default()), b, SUM),
            LExpr::Mul(a, b) => self.binary(a, syn::BinOp::Mul(Default::default()), b, PRODUCT),
            LExpr::Div(a, b) => self.binary(a, syn::BinOp::Div(Default::default()), b, PRODUCT),
            LExpr::Neg(a) => negate(self.at_least(a, PREFIX + 1)),
            LExpr::Powi(a, n) => {
                let k = syn::Expr::Lit(syn::ExprLit {
                    attrs: Vec::new(),
                    lit: syn::Lit::Int(syn::LitInt::new(
                        &n.unsigned_abs().to_string(),
                        Span::call_site(),
                    )),
                });
                let k = if *n < 0 { negate(k) } else { k };
                call("powi", vec![self.expr(a), k])
            }
            LExpr::Call(f, a) => {
                let name = match f {
                    Unary::Sqrt => "sqrt",
                    Unary::Sin => "sin",
                    Unary::Cos => "cos",
                    Unary::Tan => "tan",
                    Unary::Tanh => "tanh",
                    Unary::Exp => "exp",
                    Unary::Abs => "abs",
                    Unary::Sign => "sgn",
                };
                call(name, vec![self.expr(a)])
            }
            LExpr::Min(a, b) => call("min", vec![self.expr(a), self.expr(b)]),
            LExpr::Max(a, b) => call("max", vec![self.expr(a), self.expr(b)]),
            LExpr::Atan2(y, x) => call("atan2", vec![self.expr(y), self.expr(x)]),
            LExpr::Select(c, a, b) => {
                let (c, a, b) = (self.expr(c), self.expr(a), self.expr(b));
                syn::parse_quote! { if #c > T::zero() { #a } else { #b } }
            }
        }
    }

    fn at_least(&self, e: &LExpr, prec: u8) -> syn::Expr {
        let inner = self.expr(e);
        if precedence(e) < prec {
            syn::Expr::Paren(syn::ExprParen {
                attrs: Vec::new(),
                paren_token: Default::default(),
                expr: Box::new(inner),
            })
        } else {
            inner
        }
    }

    fn binary(&self, a: &LExpr, op: syn::BinOp, b: &LExpr, prec: u8) -> syn::Expr {
        syn::Expr::Binary(syn::ExprBinary {
            attrs: Vec::new(),
            left: Box::new(self.at_least(a, prec)),
            op,
            right: Box::new(self.at_least(b, prec + 1)),
        })
    }
}

/// A path expression such as `t0` or `T::sin`.
fn path(segments: &[&str]) -> syn::Expr {
    let mut p = syn::Path {
        leading_colon: None,
        segments: syn::punctuated::Punctuated::new(),
    };
    for s in segments {
        p.segments
            .push(syn::PathSegment::from(make_ident((*s).to_string())));
    }
    syn::Expr::Path(syn::ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: p,
    })
}

/// `T::name(args...)`.
fn call(name: &str, args: Vec<syn::Expr>) -> syn::Expr {
    syn::Expr::Call(syn::ExprCall {
        attrs: Vec::new(),
        func: Box::new(path(&["T", name])),
        paren_token: Default::default(),
        args: args.into_iter().collect(),
    })
}

fn negate(e: syn::Expr) -> syn::Expr {
    syn::Expr::Unary(syn::ExprUnary {
        attrs: Vec::new(),
        op: syn::UnOp::Neg(Default::default()),
        expr: Box::new(e),
    })
}

/// Precedence of the tree `expr` produces for `e`; a select (an `if` expression) is
/// parenthesised wherever it is an operand.
fn precedence(e: &LExpr) -> u8 {
    match e {
        LExpr::Add(..) | LExpr::Sub(..) => SUM,
        LExpr::Mul(..) | LExpr::Div(..) => PRODUCT,
        LExpr::Neg(_) => PREFIX,
        LExpr::Select(..) => 0,
        _ => ATOM,
    }
}

/// `T::zero()`, `T::one()` or `T::lit(x)` with the shortest literal that round-trips.
fn constant(c: f64) -> syn::Expr {
    if c == 0.0 {
        return call("zero", Vec::new());
    }
    if c == 1.0 {
        return call("one", Vec::new());
    }
    // `{:?}` prints the shortest representation that round-trips, always with a `.` or
    // an exponent, so it is a valid float literal.
    let lit = syn::Expr::Lit(syn::ExprLit {
        attrs: Vec::new(),
        lit: syn::Lit::Float(syn::LitFloat::new(
            &format!("{:?}", c.abs()),
            Span::call_site(),
        )),
    });
    call("lit", vec![if c < 0.0 { negate(lit) } else { lit }])
}
