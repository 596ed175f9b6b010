//! The executable memory: one Cranelift module per [`compile`] call, kept alive by every
//! [`JitFunction`] taken from it and freed when the last one is dropped.

use std::sync::Arc;

use cranelift_codegen::ir::AbiParam;
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::FunctionBuilderContext;
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Linkage, Module};
use exodyn_codegen::emit;
use exodyn_codegen::symbolic::Graph;

use super::{libcalls, lower, JitError, MAX_ARRAYS};

/// The signature of every compiled function: input pointers, output pointers.
type Entry = unsafe extern "C" fn(*const *const f64, *const *mut f64);

/// Owns the module's code; frees it on drop.
struct Code {
    module: Option<JITModule>,
}

// SAFETY: after `finalize_definitions` the module is never used again but to free its
// memory in `drop`, which runs once, when no `JitFunction` refers to it any more; the
// code itself is immutable and reentrant (it touches only the arrays it is given and its
// own stack), so it may be called from any thread.
unsafe impl Send for Code {}
// SAFETY: as above: nothing reachable through `&Code` is ever mutated.
unsafe impl Sync for Code {}

impl Drop for Code {
    fn drop(&mut self) {
        if let Some(module) = self.module.take() {
            // SAFETY: every function pointer into this memory is held by a `JitFunction`
            // that holds this `Arc<Code>`; the last one is gone.
            unsafe { module.free_memory() };
        }
    }
}

/// The functions of one [`compile`](crate::compile) call.
#[derive(Clone)]
pub struct Compiled {
    functions: Vec<JitFunction>,
}

impl Compiled {
    /// The function of that name.
    pub fn function(&self, name: &str) -> Option<JitFunction> {
        self.functions.iter().find(|f| &*f.name == name).cloned()
    }

    /// Every function, in the order they were given.
    pub fn functions(&self) -> &[JitFunction] {
        &self.functions
    }
}

impl std::fmt::Debug for Compiled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(self.functions.iter().map(|x| &x.name))
            .finish()
    }
}

/// One compiled function: cheap to clone, callable from any thread.
#[derive(Clone)]
pub struct JitFunction {
    name: Arc<str>,
    entry: Entry,
    inputs: Arc<[usize]>,
    outputs: Arc<[usize]>,
    _code: Arc<Code>,
}

impl std::fmt::Debug for JitFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JitFunction")
            .field("name", &self.name)
            .field("inputs", &self.inputs)
            .field("outputs", &self.outputs)
            .finish()
    }
}

impl JitFunction {
    /// The function's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The length of each input array, in order.
    pub fn input_lengths(&self) -> &[usize] {
        &self.inputs
    }

    /// The length of each output array (entries, row-major), in order.
    pub fn output_lengths(&self) -> &[usize] {
        &self.outputs
    }

    /// Evaluates the function: `inputs[k]` the values of its `k`-th input array, each
    /// output written into `outputs[k]` (row-major).
    ///
    /// # Errors
    /// [`JitError::Arguments`] when the number or a length of the arrays differs from
    /// the function's; nothing is evaluated then.
    #[inline]
    pub fn call(&self, inputs: &[&[f64]], outputs: &mut [&mut [f64]]) -> Result<(), JitError> {
        let fits = inputs.len() == self.inputs.len()
            && outputs.len() == self.outputs.len()
            && inputs
                .iter()
                .zip(self.inputs.iter())
                .all(|(a, &n)| a.len() == n)
            && outputs
                .iter()
                .zip(self.outputs.iter())
                .all(|(a, &n)| a.len() == n);
        if !fits {
            return Err(JitError::Arguments {
                function: self.name.to_string(),
                expected: format!(
                    "input arrays of lengths {:?} and output arrays of lengths {:?}",
                    self.inputs, self.outputs
                ),
            });
        }
        let mut ins = [std::ptr::null::<f64>(); MAX_ARRAYS];
        let mut outs = [std::ptr::null_mut::<f64>(); MAX_ARRAYS];
        for (p, a) in ins.iter_mut().zip(inputs) {
            *p = a.as_ptr();
        }
        for (p, a) in outs.iter_mut().zip(outputs.iter_mut()) {
            *p = a.as_mut_ptr();
        }
        // SAFETY: the code was compiled for exactly these array counts and lengths
        // (checked above); it reads `self.inputs[k]` values through `ins[k]` and writes
        // `self.outputs[k]` values through `outs[k]`, nothing else; `_code` keeps it
        // mapped for the duration of the call.
        unsafe { (self.entry)(ins.as_ptr(), outs.as_ptr()) };
        Ok(())
    }
}

/// See [`crate::compile`].
pub(crate) fn compile(graph: &Graph, functions: &[emit::Function]) -> Result<Compiled, JitError> {
    let mut flags = settings::builder();
    let host = |e: &dyn std::fmt::Display| JitError::UnsupportedHost(e.to_string());
    flags.set("opt_level", "speed").map_err(|e| host(&e))?;
    // The lowering is checked by the tests against the interpreter and the generated
    // code; the verifier would double the compile time of every plant.
    flags
        .set("enable_verifier", "false")
        .map_err(|e| host(&e))?;
    let isa = cranelift_native::builder()
        .map_err(|e| host(&e))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| host(&e))?;
    let mut builder = JITBuilder::with_isa(isa, cranelift_module::default_libcall_names());
    for (name, ptr) in libcalls::symbols() {
        builder.symbol(name, ptr);
    }
    let mut module = JITModule::new(builder);
    let imports = lower::Imports::declare(&mut module).map_err(|e| JitError::Codegen {
        function: "(imports)".into(),
        reason: e,
    })?;
    let pointer = module.target_config().pointer_type();
    let mut ctx = module.make_context();
    let mut builder_ctx = FunctionBuilderContext::new();
    let mut ids: Vec<(FuncId, &emit::Function)> = Vec::with_capacity(functions.len());
    for (k, f) in functions.iter().enumerate() {
        if f.inputs.len() > MAX_ARRAYS || f.outputs.len() > MAX_ARRAYS {
            return Err(JitError::InvalidFunction {
                function: f.name.clone(),
                reason: format!("more than {MAX_ARRAYS} input or output arrays"),
            });
        }
        ctx.func.signature.params.push(AbiParam::new(pointer));
        ctx.func.signature.params.push(AbiParam::new(pointer));
        lower::function(
            graph,
            f,
            &mut module,
            &imports,
            &mut ctx.func,
            &mut builder_ctx,
        )?;
        let codegen = |e: &dyn std::fmt::Display| JitError::Codegen {
            function: f.name.clone(),
            reason: e.to_string(),
        };
        let id = module
            .declare_function(&format!("f{k}"), Linkage::Local, &ctx.func.signature)
            .map_err(|e| codegen(&e))?;
        module
            .define_function(id, &mut ctx)
            .map_err(|e| codegen(&e))?;
        module.clear_context(&mut ctx);
        ids.push((id, f));
    }
    module
        .finalize_definitions()
        .map_err(|e| JitError::Codegen {
            function: "(module)".into(),
            reason: e.to_string(),
        })?;
    let entries: Vec<*const u8> = ids
        .iter()
        .map(|(id, _)| module.get_finalized_function(*id))
        .collect();
    let code = Arc::new(Code {
        module: Some(module),
    });
    let functions = ids
        .iter()
        .zip(entries)
        .map(|((_, f), ptr)| {
            // SAFETY: `ptr` is the finalised code of a function whose signature is
            // `Entry`'s: two pointer arguments, no result (built above).
            let entry = unsafe { std::mem::transmute::<*const u8, Entry>(ptr) };
            JitFunction {
                name: f.name.as_str().into(),
                entry,
                inputs: f.inputs.iter().map(|i| i.symbols.len()).collect(),
                outputs: f.outputs.iter().map(|q| q.entries.len()).collect(),
                _code: Arc::clone(&code),
            }
        })
        .collect();
    Ok(Compiled { functions })
}
