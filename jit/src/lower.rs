//! One [`emit::Function`] to Cranelift IR: the emitter's [`Schedule`] (which nodes get a
//! name, and the binary tree of each), walked in the same order, each named node one SSA
//! value, each `sin`/`cos` pair of one argument one `sin_cos` call, integer powers by
//! the runtime's binary exponentiation unrolled.

use std::collections::HashMap;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    types, AbiParam, FuncRef, Function, InstBuilder, MemFlags, StackSlotData, StackSlotKind, Value,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Linkage, Module};
use exodyn_codegen::emit;
use exodyn_codegen::symbolic::{Graph, Id, LExpr, Policy, Schedule, SymbolId, Unary};

use super::JitError;

/// The imported elementary functions, declared once per module.
pub(crate) struct Imports {
    unary: [(Unary, FuncId); 6],
    atan2: FuncId,
    fmin: FuncId,
    fmax: FuncId,
    sin_cos: FuncId,
}

impl Imports {
    pub(crate) fn declare(module: &mut JITModule) -> Result<Imports, String> {
        let f64_sig = |module: &JITModule, args: usize| {
            let mut s = module.make_signature();
            for _ in 0..args {
                s.params.push(AbiParam::new(types::F64));
            }
            s.returns.push(AbiParam::new(types::F64));
            s
        };
        let one = f64_sig(module, 1);
        let two = f64_sig(module, 2);
        let mut declare = |name: &str, sig: &cranelift_codegen::ir::Signature| {
            module
                .declare_function(name, Linkage::Import, sig)
                .map_err(|e| e.to_string())
        };
        let unary = [
            (Unary::Sin, declare("exodyn_sin", &one)?),
            (Unary::Cos, declare("exodyn_cos", &one)?),
            (Unary::Tan, declare("exodyn_tan", &one)?),
            (Unary::Tanh, declare("exodyn_tanh", &one)?),
            (Unary::Exp, declare("exodyn_exp", &one)?),
            (Unary::Sign, declare("exodyn_sgn", &one)?),
        ];
        let atan2 = declare("exodyn_atan2", &two)?;
        let fmin = declare("exodyn_fmin", &two)?;
        let fmax = declare("exodyn_fmax", &two)?;
        let pointer = module.target_config().pointer_type();
        let mut sc = module.make_signature();
        sc.params.push(AbiParam::new(types::F64));
        sc.params.push(AbiParam::new(pointer));
        let sin_cos = module
            .declare_function("exodyn_sin_cos", Linkage::Import, &sc)
            .map_err(|e| e.to_string())?;
        Ok(Imports {
            unary,
            atan2,
            fmin,
            fmax,
            sin_cos,
        })
    }
}

/// The imports as references of one function.
struct Refs {
    unary: Vec<(Unary, FuncRef)>,
    atan2: FuncRef,
    fmin: FuncRef,
    fmax: FuncRef,
    sin_cos: FuncRef,
}

/// Builds `f` into `func`, whose signature already takes the two pointer arguments.
pub(crate) fn function(
    graph: &Graph,
    f: &emit::Function,
    module: &mut JITModule,
    imports: &Imports,
    func: &mut Function,
    builder_ctx: &mut FunctionBuilderContext,
) -> Result<(), JitError> {
    let invalid = |reason: String| JitError::InvalidFunction {
        function: f.name.clone(),
        reason,
    };
    // Where each symbol is read from: (input array, position).
    let mut source: HashMap<SymbolId, (usize, usize)> = HashMap::new();
    for (k, input) in f.inputs.iter().enumerate() {
        for (i, &id) in input.symbols.iter().enumerate() {
            if graph.get(id).is_none() {
                return Err(invalid(format!(
                    "input `{}` names a foreign node",
                    input.name
                )));
            }
            let Some(s) = graph.as_symbol(id) else {
                return Err(invalid(format!(
                    "input `{}` holds a node that is not a symbol",
                    input.name
                )));
            };
            if source.insert(s, (k, i)).is_some() {
                return Err(invalid(format!(
                    "symbol `{}` is provided twice",
                    graph.symbol_info(s).name
                )));
            }
        }
    }
    let roots: Vec<Id> = f
        .outputs
        .iter()
        .flat_map(|q| q.entries.iter().copied())
        .collect();
    if roots.iter().any(|&r| graph.get(r).is_none()) {
        return Err(invalid("an output names a foreign node".into()));
    }
    let schedule = Schedule::new(graph, &roots, Policy::Code);
    let refs = Refs {
        unary: imports
            .unary
            .iter()
            .map(|&(op, id)| (op, module.declare_func_in_func(id, func)))
            .collect(),
        atan2: module.declare_func_in_func(imports.atan2, func),
        fmin: module.declare_func_in_func(imports.fmin, func),
        fmax: module.declare_func_in_func(imports.fmax, func),
        sin_cos: module.declare_func_in_func(imports.sin_cos, func),
    };
    let pointer = module.target_config().pointer_type();
    let mut b = FunctionBuilder::new(func, builder_ctx);
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    b.seal_block(block);
    let (args, outs) = (b.block_params(block)[0], b.block_params(block)[1]);
    let slot = b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 16, 3));
    let mut lowerer = Lowerer {
        graph,
        schedule: &schedule,
        b,
        refs,
        pointer,
        args,
        source,
        input_bases: vec![None; f.inputs.len()],
        symbols: HashMap::new(),
        named: HashMap::new(),
        function: &f.name,
    };
    let partner: HashMap<Id, Id> = schedule
        .sin_cos_pairs
        .iter()
        .flat_map(|&(s, c)| [(s, c), (c, s)])
        .collect();
    let sines: std::collections::HashSet<Id> =
        schedule.sin_cos_pairs.iter().map(|&(s, _)| s).collect();
    for &id in &schedule.steps {
        if lowerer.named.contains_key(&id) {
            continue;
        }
        if let Some(&other) = partner.get(&id) {
            let (sin, cos) = if sines.contains(&id) {
                (id, other)
            } else {
                (other, id)
            };
            let LExpr::Call(_, arg) = schedule.definition(graph, sin) else {
                return Err(JitError::Codegen {
                    function: f.name.clone(),
                    reason: "a sine of the schedule's pairs is not a call".into(),
                });
            };
            let x = lowerer.expr(&arg)?;
            let b = &mut lowerer.b;
            let addr = b.ins().stack_addr(pointer, slot, 0);
            b.ins().call(lowerer.refs.sin_cos, &[x, addr]);
            let s = b.ins().stack_load(types::F64, slot, 0);
            let c = b.ins().stack_load(types::F64, slot, 8);
            lowerer.named.insert(sin, s);
            lowerer.named.insert(cos, c);
            continue;
        }
        let value = lowerer.expr(&schedule.definition(graph, id))?;
        lowerer.named.insert(id, value);
    }
    let flags = MemFlags::trusted();
    for (k, q) in f.outputs.iter().enumerate() {
        let base = lowerer.b.ins().load(pointer, flags, outs, (k * 8) as i32);
        for (i, &id) in q.entries.iter().enumerate() {
            let v = match lowerer.named.get(&id) {
                Some(&v) => v,
                None => lowerer.expr(&schedule.definition(graph, id))?,
            };
            lowerer.b.ins().store(flags, v, base, (i * 8) as i32);
        }
    }
    lowerer.b.ins().return_(&[]);
    lowerer.b.finalize();
    Ok(())
}

struct Lowerer<'a, 'b> {
    graph: &'a Graph,
    schedule: &'a Schedule,
    b: FunctionBuilder<'b>,
    refs: Refs,
    pointer: types::Type,
    args: Value,
    source: HashMap<SymbolId, (usize, usize)>,
    input_bases: Vec<Option<Value>>,
    symbols: HashMap<SymbolId, Value>,
    named: HashMap<Id, Value>,
    function: &'a str,
}

impl Lowerer<'_, '_> {
    fn symbol(&mut self, s: SymbolId) -> Result<Value, JitError> {
        if let Some(&v) = self.symbols.get(&s) {
            return Ok(v);
        }
        let Some(&(k, i)) = self.source.get(&s) else {
            return Err(JitError::MissingSymbol {
                function: self.function.to_string(),
                symbol: self.graph.symbol_info(s).name.clone(),
            });
        };
        let flags = MemFlags::trusted();
        let base = match self.input_bases[k] {
            Some(base) => base,
            None => {
                let base = self
                    .b
                    .ins()
                    .load(self.pointer, flags, self.args, (k * 8) as i32);
                self.input_bases[k] = Some(base);
                base
            }
        };
        let v = self.b.ins().load(types::F64, flags, base, (i * 8) as i32);
        self.symbols.insert(s, v);
        Ok(v)
    }

    fn call(&mut self, f: FuncRef, args: &[Value]) -> Value {
        let inst = self.b.ins().call(f, args);
        self.b.inst_results(inst)[0]
    }

    /// The value of `e`. Chains of binary arithmetic (long sums and products) are walked
    /// down their left spine without recursion.
    fn expr(&mut self, e: &LExpr) -> Result<Value, JitError> {
        let mut spine = Vec::new();
        let mut left = e;
        while let LExpr::Add(a, r) | LExpr::Sub(a, r) | LExpr::Mul(a, r) | LExpr::Div(a, r) = left {
            spine.push((left, r.as_ref()));
            left = a;
        }
        let mut acc = self.leaf(left)?;
        for (op, right) in spine.into_iter().rev() {
            let r = self.expr(right)?;
            let ins = self.b.ins();
            acc = match op {
                LExpr::Add(..) => ins.fadd(acc, r),
                LExpr::Sub(..) => ins.fsub(acc, r),
                LExpr::Mul(..) => ins.fmul(acc, r),
                _ => ins.fdiv(acc, r),
            };
        }
        Ok(acc)
    }

    /// The value of an expression that is not binary arithmetic.
    fn leaf(&mut self, e: &LExpr) -> Result<Value, JitError> {
        Ok(match e {
            LExpr::Named(id) => match self.named.get(id) {
                Some(&v) => v,
                // A named node is defined before its first use (ascending id order).
                None => {
                    let d = self.schedule.definition(self.graph, *id);
                    let v = self.expr(&d)?;
                    self.named.insert(*id, v);
                    v
                }
            },
            LExpr::Symbol(s) => self.symbol(*s)?,
            LExpr::Const(c) => self.b.ins().f64const(*c),
            LExpr::Add(..) | LExpr::Sub(..) | LExpr::Mul(..) | LExpr::Div(..) => self.expr(e)?,
            LExpr::Neg(a) => {
                let a = self.expr(a)?;
                self.b.ins().fneg(a)
            }
            LExpr::Powi(a, n) => {
                let x = self.expr(a)?;
                self.powi(x, *n)
            }
            LExpr::Call(op, a) => {
                let x = self.expr(a)?;
                match op {
                    Unary::Sqrt => self.b.ins().sqrt(x),
                    Unary::Abs => self.b.ins().fabs(x),
                    _ => {
                        let f = self
                            .refs
                            .unary
                            .iter()
                            .find(|(u, _)| u == op)
                            .map(|&(_, f)| f)
                            .ok_or_else(|| JitError::Codegen {
                                function: self.function.to_string(),
                                reason: format!("no import for `{}`", op.name()),
                            })?;
                        self.call(f, &[x])
                    }
                }
            }
            LExpr::Min(a, b) | LExpr::Max(a, b) | LExpr::Atan2(a, b) => {
                let (x, y) = (self.expr(a)?, self.expr(b)?);
                let f = match e {
                    LExpr::Min(..) => self.refs.fmin,
                    LExpr::Max(..) => self.refs.fmax,
                    _ => self.refs.atan2,
                };
                self.call(f, &[x, y])
            }
            LExpr::Select(c, a, b) => {
                let c = self.expr(c)?;
                let (a, b) = (self.expr(a)?, self.expr(b)?);
                let zero = self.b.ins().f64const(0.0);
                let positive = self.b.ins().fcmp(FloatCC::GreaterThan, c, zero);
                self.b.ins().select(positive, a, b)
            }
        })
    }

    /// `x^n` exactly as the runtime's `Real::powi` computes it: binary exponentiation
    /// (the accumulator's first factor, 1, left out: it is exact), then `1 / acc` for a
    /// negative `n`.
    fn powi(&mut self, x: Value, n: i32) -> Value {
        let mut base = x;
        let mut exp = n.unsigned_abs();
        let mut acc: Option<Value> = None;
        while exp > 0 {
            if exp & 1 == 1 {
                acc = Some(match acc {
                    None => base,
                    Some(a) => self.b.ins().fmul(a, base),
                });
            }
            exp >>= 1;
            if exp > 0 {
                base = self.b.ins().fmul(base, base);
            }
        }
        let acc = match acc {
            Some(a) => a,
            None => self.b.ins().f64const(1.0),
        };
        if n < 0 {
            let one = self.b.ins().f64const(1.0);
            self.b.ins().fdiv(one, acc)
        } else {
            acc
        }
    }
}
