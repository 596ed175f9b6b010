//! The `exodyn` command line.
//!
//! Exit status: 0 on success, 2 on bad usage or bad input (having written nothing), 1 on
//! an I/O failure. Nothing here panics: every write to standard output goes through
//! [`Out`], which treats a closed pipe (`exodyn … | head`) as the end of the output and
//! any other write error (`> /dev/full`) as a failure with a message.
#![forbid(unsafe_code)]

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use exodyn_cli::commands::demo::TwoLinkPendulum;
use exodyn_cli::commands::eval::{self as evaluate, EvalError, Evaluator};
use exodyn_cli::commands::{anthropometry as report, lqr, urdf};
use exodyn_codegen::description::{self, chain_yaml, ChainAxes, Diagnostics, Loaded, Model};
use exodyn_codegen::generate::{
    generate, write_crate, write_files, write_if_changed, CrateOptions, Options, RuntimeDependency,
};
use exodyn_codegen::{text, GenerateError};

/// Derives rigid-body dynamics of human and exoskeleton link chains and writes them as
/// allocation-free, no_std Rust.
#[derive(Parser)]
#[command(name = "exodyn", version, about, long_about = None)]
#[command(propagate_version = true, disable_help_subcommand = false)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The model file and the patient it is sized for.
#[derive(Args)]
struct ModelArgs {
    /// The model description (YAML).
    model: PathBuf,
    /// The patient whose anthropometry the model takes (default: the model file's
    /// `patient:`).
    #[arg(long, value_name = "PATIENT.yaml")]
    patient: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a model description, a state-space system (`descriptions/systems/`) or a
    /// scenario (`descriptions/scenarios/`).
    Check(ModelArgs),
    /// Print the generated module, or write a standalone no_std crate into a directory.
    Generate {
        #[command(flatten)]
        model: ModelArgs,
        /// Write a standalone crate into DIR (all or nothing) instead of printing the
        /// module.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Depend on the exodyn-runtime crate at PATH, written into Cargo.toml as given
        /// (relative to DIR, or absolute), instead of on exodyn-runtime of this version
        /// from crates.io (the default): for development and CI against a source tree.
        #[arg(
            long = "runtime-path",
            alias = "runtime",
            value_name = "PATH",
            requires = "out"
        )]
        runtime_path: Option<String>,
    },
    /// Segment masses, centres of mass and inertias the model takes from its patient,
    /// with their sources.
    Anthropometry {
        #[command(flatten)]
        model: ModelArgs,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Operation count of each generated function.
    Ops(ModelArgs),
    /// Design an LQR balance controller on the model's linearisation: K, P, closed-loop
    /// eigenvalues and the Riccati residual.
    Lqr {
        #[command(flatten)]
        model: ModelArgs,
        /// State weight: 2N comma-separated numbers (the diagonal, angles then rates, in
        /// coordinate order); default: the model's `control: lqr:`.
        #[arg(
            long,
            value_name = "Q1,...",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        q: Option<Vec<f64>>,
        /// Input weight: N comma-separated numbers (the diagonal, coordinate order).
        #[arg(
            long,
            value_name = "R1,...",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        r: Option<Vec<f64>>,
        /// Linearisation pose: N joint positions (rad or m), coordinate order.
        #[arg(
            long,
            value_name = "Q*1,...",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        pose: Option<Vec<f64>>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The model as URDF.
    Urdf {
        #[command(flatten)]
        model: ModelArgs,
        /// Write to FILE instead of standard output.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Run a scenario (descriptions/scenarios/*.yaml) and write one CSV per run,
    /// summary.json, summary.md and SVG figures into a directory.
    Simulate {
        /// The scenario description (YAML).
        scenario: PathBuf,
        /// The output directory (written all or nothing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Evaluate the dynamics at the states of a JSON file, without compiling.
    Eval {
        #[command(flatten)]
        model: ModelArgs,
        /// A JSON list of objects with `q`, `qd` and optionally `qdd`, `tau`.
        #[arg(long, value_name = "FILE.json")]
        states: PathBuf,
    },
    /// The description of an N-link test chain.
    Chain {
        /// Number of links, 1 to 1000.
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1000))]
        n: u16,
        /// Every joint about y (a planar chain) instead of alternating axes.
        #[arg(long)]
        planar: bool,
        /// Write to FILE instead of standard output.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// The two-link pendulum written by hand with the symbolic API.
    Demo {
        /// Only the equations.
        #[arg(long, group = "part")]
        equations: bool,
        /// Only the generated Rust.
        #[arg(long, group = "part")]
        code: bool,
        /// Only the operation counts.
        #[arg(long, group = "part")]
        ops: bool,
        /// Write two_link_pendulum.rs and .txt into DIR.
        #[arg(long, value_name = "DIR", conflicts_with = "part")]
        out: Option<PathBuf>,
    },
}

/// A failure: the message (already starting with `error:`) and the exit status.
struct Failure(String, u8);

impl Failure {
    fn input(message: impl std::fmt::Display) -> Failure {
        Failure(message.to_string(), 2)
    }

    fn io(message: impl std::fmt::Display) -> Failure {
        Failure(message.to_string(), 1)
    }
}

/// A generation error: bad input (2) or a failed write (1).
fn generate_failure(e: GenerateError) -> Failure {
    match e {
        GenerateError::Io { .. } => Failure::io(e),
        _ => Failure::input(e),
    }
}

/// Standard output that never panics: a closed pipe ends the output quietly.
struct Out {
    closed: bool,
}

impl Out {
    fn write(&mut self, text: &str) -> Result<(), Failure> {
        self.write_bytes(text.as_bytes())
    }

    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        if self.closed {
            return Ok(());
        }
        let mut stdout = std::io::stdout().lock();
        match stdout.write_all(bytes).and_then(|()| stdout.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            Err(e) => Err(Failure::io(format!(
                "error: cannot write to standard output: {e}"
            ))),
        }
    }
}

/// Writes to standard error, ignoring failures (there is nowhere left to report them).
fn warn(text: &str) {
    let _ = writeln!(std::io::stderr(), "{}", text.trim_end());
}

fn main() -> ExitCode {
    let mut out = Out { closed: false };
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().to_string();
            return match e.kind() {
                clap::error::ErrorKind::DisplayHelp
                | clap::error::ErrorKind::DisplayVersion
                | clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
                    if e.exit_code() == 0 =>
                {
                    match out.write(&text) {
                        Ok(()) => ExitCode::SUCCESS,
                        Err(Failure(m, code)) => {
                            warn(&m);
                            ExitCode::from(code)
                        }
                    }
                }
                _ => {
                    // `exodyn` alone shows the help, after the error every failure starts with.
                    if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
                    {
                        warn(&format!("error: a command is required\n\n{text}"));
                    } else {
                        warn(&text);
                    }
                    ExitCode::from(2)
                }
            };
        }
    };
    match run(cli.command, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message, code)) => {
            warn(&message);
            ExitCode::from(code)
        }
    }
}

fn run(command: Command, out: &mut Out) -> Result<(), Failure> {
    match command {
        Command::Check(m) => check(&m, out),
        Command::Generate {
            model,
            out: dir,
            runtime_path,
        } => generate_command(&model, dir.as_deref(), runtime_path, out),
        Command::Anthropometry { model, json } => anthropometry(&model, json, out),
        Command::Ops(m) => ops(&m, out),
        Command::Lqr {
            model,
            q,
            r,
            pose,
            json,
        } => lqr(&model, q, r, pose, json, out),
        Command::Urdf { model, out: file } => {
            let model = load(&model)?.model;
            write_or_print(file.as_deref(), &urdf::to_urdf(&model), out)
        }
        Command::Eval { model, states } => eval(&model, &states, out),
        Command::Simulate { scenario, out: dir } => simulate(&scenario, &dir, out),
        Command::Chain {
            n,
            planar,
            out: file,
        } => {
            let axes = if planar {
                ChainAxes::Planar
            } else {
                ChainAxes::Alternating
            };
            write_or_print(file.as_deref(), &chain_yaml(usize::from(n), axes), out)
        }
        Command::Demo {
            equations,
            code,
            ops,
            out: dir,
        } => demo(equations, code, ops, dir.as_deref(), out),
    }
}

/// Loads and validates a model for the `--patient` given (or the file's own), printing
/// warnings to standard error.
fn load(a: &ModelArgs) -> Result<Loaded, Failure> {
    match description::load(&a.model, a.patient.as_deref()) {
        Ok(loaded) => {
            if !loaded.warnings.is_empty() {
                warn(&Diagnostics(loaded.warnings.clone()).to_string());
            }
            Ok(loaded)
        }
        Err(diagnostics) => Err(Failure::input(diagnostics)),
    }
}

/// What `check` reads a file as.
#[derive(PartialEq)]
enum FileKind {
    Model,
    System,
    Scenario,
}

/// A state-space system has top-level `states:`, a scenario top-level `kind:` and
/// `model:`, and neither has `links:`. Anything else — unreadable, not a regular file
/// (a FIFO is read only once, by the model loader), over 16 MiB — is checked as a model.
fn file_kind(path: &std::path::Path) -> FileKind {
    let regular = std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() <= 16 << 20);
    if !regular {
        return FileKind::Model;
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return FileKind::Model;
    };
    let top = |key: &str| text.lines().any(|l| l.starts_with(key));
    if top("links:") {
        FileKind::Model
    } else if top("states:") {
        FileKind::System
    } else if top("kind:") && top("model:") {
        FileKind::Scenario
    } else {
        FileKind::Model
    }
}

fn check_scenario(a: &ModelArgs, out: &mut Out) -> Result<(), Failure> {
    if a.patient.is_some() {
        return Err(Failure::input(
            "error: a scenario names its own patient: `--patient` is for link models",
        ));
    }
    let loaded = description::load_scenario(&a.model).map_err(Failure::input)?;
    let s = &loaded.scenario;
    let kind = match &s.kind {
        description::ScenarioKind::Balance(_) => "balance",
        description::ScenarioKind::Aquatic(_) => "aquatic",
        description::ScenarioKind::Standing(_) => "standing",
    };
    out.write(&format!(
        "ok: scenario `{}` ({kind}) on `{}`: {} s at {} Hz\n",
        s.name, loaded.loaded.model.name, s.duration, s.control_rate
    ))
}

fn check_system(a: &ModelArgs, out: &mut Out) -> Result<(), Failure> {
    if a.patient.is_some() {
        return Err(Failure::input(
            "error: a state-space system takes no patient: `--patient` is for link models",
        ));
    }
    let system = description::load_system(&a.model).map_err(Failure::input)?;
    let generated = exodyn_codegen::generate::generate_system(&system, &Default::default())
        .map_err(Failure::input)?;
    let operations: usize = generated
        .op_counts()
        .iter()
        .map(|(_, c)| c.arithmetic())
        .sum();
    let runtime = system.parameters.iter().filter(|p| p.2).count();
    out.write(&format!(
        "ok: system `{}`: {} states, {} inputs, {} measurements, {runtime} runtime parameter{}; {} ({operations} operations)\n",
        system.name,
        system.states.len(),
        system.inputs.len(),
        system.measurements.len(),
        if runtime == 1 { "" } else { "s" },
        generated.functions.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", "),
    ))
}

fn check(a: &ModelArgs, out: &mut Out) -> Result<(), Failure> {
    match file_kind(&a.model) {
        FileKind::System => return check_system(a, out),
        FileKind::Scenario => return check_scenario(a, out),
        FileKind::Model => {}
    }
    let model = load(a)?.model;
    let estimate = exodyn_codegen::mechanics::estimated_nodes(&model);
    let limit = exodyn_codegen::mechanics::DEFAULT_NODE_LIMIT;
    if estimate > limit {
        warn(&format!(
            "warning: model `{}` is too large to generate with these quantities: about {estimate} \
             expression nodes, over the limit of {limit}\n = help: ask for fewer quantities with \
             `generate:`",
            model.name
        ));
    }
    let patient = model
        .patient
        .as_ref()
        .map(|p| format!(" for patient `{}` ({})", p.name, text::one_line(&p.source)))
        .unwrap_or_default();
    out.write(&format!(
        "ok: model `{}`{patient}: {} links, {} degrees of freedom, total mass {} kg\n",
        model.name,
        model.links.len(),
        model.dof(),
        text::number(model.total_mass())
    ))
}

fn anthropometry(a: &ModelArgs, json: bool, out: &mut Out) -> Result<(), Failure> {
    let loaded = load(a)?;
    let text = if json {
        report::json(&loaded)
    } else {
        report::table(&loaded)
    };
    match text {
        Some(text) => out.write(&text),
        None => Err(Failure::input(format!(
            "error: model `{}` takes nothing from a patient (no link has `segments`)",
            loaded.model.name
        ))),
    }
}

fn generate_command(
    a: &ModelArgs,
    dir: Option<&Path>,
    runtime_path: Option<String>,
    out: &mut Out,
) -> Result<(), Failure> {
    if dir.is_some_and(|d| d.as_os_str().is_empty()) {
        return Err(Failure::input(
            "error: `--out` is empty: give a directory to write the crate into",
        ));
    }
    let model = load(a)?.model;
    let generated = generate(&model, &Options::default()).map_err(generate_failure)?;
    let Some(dir) = dir else {
        return out.write(&generated.code);
    };
    let options = match runtime_path {
        Some(path) => CrateOptions {
            runtime: RuntimeDependency::Path(path),
        },
        None => CrateOptions::default(),
    };
    write_crate(&model, &generated, dir, &options).map_err(generate_failure)?;
    out.write(&format!(
        "wrote crate `{}` into {}\n",
        model.name.replace('_', "-"),
        text::one_line(&dir.display().to_string())
    ))
}

fn ops(a: &ModelArgs, out: &mut Out) -> Result<(), Failure> {
    let model: Model = load(a)?.model;
    // The counts come from the derivation; nothing needs to be emitted.
    let d = exodyn_codegen::mechanics::Derivation::new(&model)
        .map_err(|e| generate_failure(e.into()))?;
    let mut text = format!(
        "{:<28} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>7} {:>5} {:>9}\n",
        "function", "add", "mul", "div", "neg", "sqrt", "trig", "sin_cos", "other", "arith"
    );
    for (name, c) in d
        .functions
        .iter()
        .map(|f| (&f.name, d.graph.op_counts(&f.roots())))
    {
        text.push_str(&format!(
            "{name:<28} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>7} {:>5} {:>9}\n",
            c.add,
            c.mul,
            c.div,
            c.neg,
            c.sqrt,
            c.trig,
            c.sin_cos,
            c.other + c.tanh,
            c.arithmetic()
        ));
    }
    out.write(&text)
}

fn simulate(scenario: &Path, dir: &Path, out: &mut Out) -> Result<(), Failure> {
    if dir.as_os_str().is_empty() {
        return Err(Failure::input(
            "error: `--out` is empty: give a directory to write into",
        ));
    }
    let start = std::time::Instant::now();
    // A progress bar on a terminal, redrawn as each run of a sweep finishes.
    let bar = |done: usize, total: usize| {
        if total > 1 {
            let width = 30;
            let filled = width * done / total;
            eprint!(
                "\r[{}{}] {done}/{total} runs",
                "#".repeat(filled),
                " ".repeat(width - filled)
            );
            if done == total {
                eprintln!();
            }
        }
    };
    let progress: Option<exodyn_sim::Progress> = if std::io::stderr().is_terminal() {
        Some(&bar)
    } else {
        None
    };
    match exodyn_sim::run_scenario(scenario, dir, progress) {
        Ok(done) => out.write(&format!(
            "{}{} runs ({} stable) in {:.1} s; wrote {} files into {}\n",
            done.reports,
            done.runs,
            done.stable,
            start.elapsed().as_secs_f64(),
            done.files.len(),
            text::one_line(&dir.display().to_string())
        )),
        Err(e @ exodyn_sim::SimError::Output { .. }) => Err(Failure::io(e)),
        Err(e) => Err(Failure::input(e)),
    }
}

fn lqr(
    a: &ModelArgs,
    q: Option<Vec<f64>>,
    r: Option<Vec<f64>>,
    pose: Option<Vec<f64>>,
    json: bool,
    out: &mut Out,
) -> Result<(), Failure> {
    let model = load(a)?.model;
    let n = model.dof();
    let diagonal = |v: &[f64]| -> Vec<Vec<f64>> {
        (0..v.len())
            .map(|i| {
                (0..v.len())
                    .map(|j| if i == j { v[i] } else { 0.0 })
                    .collect()
            })
            .collect()
    };
    let given = model.lqr.clone();
    let spec = match (q, r, given) {
        (Some(q), Some(r), given) => exodyn_codegen::description::LqrSpec {
            joints: model.joint_names().iter().map(|s| s.to_string()).collect(),
            q: diagonal(&q),
            r: diagonal(&r),
            pose: pose.clone().or_else(|| given.map(|g| g.pose)).unwrap_or_else(|| model.linearisation_pose.clone()),
        },
        (None, None, Some(mut given)) => {
            if let Some(p) = pose {
                given.pose = p;
            }
            given
        }
        (None, None, None) => {
            return Err(Failure::input(format!(
                "error: model `{}` has no `control: lqr:` section: give the weights with `--q` ({} numbers) and `--r` ({n} numbers)",
                model.name,
                2 * n
            )))
        }
        _ => {
            return Err(Failure::input(
                "error: give both `--q` and `--r`, or neither (the model's `control: lqr:` weights)",
            ))
        }
    };
    let lengths = [
        ("--q", spec.q.len(), 2 * n),
        ("--r", spec.r.len(), n),
        ("--pose", spec.pose.len(), n),
    ];
    if let Some((flag, found, want)) = lengths.iter().find(|(_, f, w)| f != w) {
        return Err(Failure::input(format!(
            "error: `{flag}` has {found} values, expected {want} for model `{}` (joints {})",
            model.name,
            model.joint_names().join(", ")
        )));
    }
    let design = exodyn_codegen::control::design(&model, &spec)
        .map_err(|e| Failure::input(format!("error: {e}")))?;
    let text = if json {
        lqr::json(&design)
    } else {
        lqr::table(&design)
    };
    out.write(&text)
}

fn write_or_print(
    destination: Option<&Path>,
    contents: &str,
    out: &mut Out,
) -> Result<(), Failure> {
    match destination {
        Some(path) if path.as_os_str().is_empty() => Err(Failure::input(
            "error: `--out` is empty: give a file to write",
        )),
        Some(path) => {
            write_if_changed(path, contents).map_err(generate_failure)?;
            out.write(&format!(
                "wrote {}\n",
                text::one_line(&path.display().to_string())
            ))
        }
        None => out.write(contents),
    }
}

/// Largest states input read into memory (from a pipe or a device); regular files are
/// streamed whatever their size.
const MAX_PIPED_STATES: u64 = 256 * 1024 * 1024;

/// Largest `exodyn eval` output built in memory before it is written (100 000 states of a
/// two-link model make 82 MB); larger outputs take two passes in constant memory.
const MAX_EVAL_OUTPUT_IN_MEMORY: usize = 512 * 1024 * 1024;

fn eval(a: &ModelArgs, states: &Path, out: &mut Out) -> Result<(), Failure> {
    let model = load(a)?.model;
    let label = states.display().to_string();
    let cannot = |reason: &dyn std::fmt::Display| {
        Failure::input(format!(
            "error: cannot read states file {}: {reason}",
            text::one_line(&label)
        ))
    };
    let meta = std::fs::metadata(states).map_err(|e| cannot(&e))?;
    if meta.is_dir() {
        return Err(cannot(&"it is a directory"));
    }
    // A pipe (`--states /dev/stdin`) can be read once: hold it in memory, bounded.
    let piped: Option<Vec<u8>> = if meta.is_file() {
        None
    } else {
        use std::io::Read;
        let mut bytes = Vec::new();
        std::fs::File::open(states)
            .and_then(|f| f.take(MAX_PIPED_STATES + 1).read_to_end(&mut bytes))
            .map_err(|e| cannot(&e))?;
        if bytes.len() as u64 > MAX_PIPED_STATES {
            return Err(cannot(&format!(
                "more than {MAX_PIPED_STATES} bytes from a pipe; write them to a file, which is streamed"
            )));
        }
        Some(bytes)
    };
    let open = || -> Result<Box<dyn std::io::Read + '_>, Failure> {
        match &piped {
            Some(bytes) => Ok(Box::new(bytes.as_slice())),
            None => std::fs::File::open(states)
                .map(|f| Box::new(f) as Box<dyn std::io::Read>)
                .map_err(|e| cannot(&e)),
        }
    };
    // Bad input (malformed, or a state where the dynamics are not finite) writes nothing.
    let evaluator = Evaluator::new(&model).map_err(|e| eval_failure(e, states, None))?;
    // One pass into memory (nothing is written unless every state evaluates); above
    // the bound, a checking pass, then a writing one, in constant memory.
    match evaluator.write_to_memory(&label, open()?, MAX_EVAL_OUTPUT_IN_MEMORY) {
        Ok(Some(bytes)) => return out.write_bytes(&bytes),
        Ok(None) => {}
        Err(e) => return Err(eval_failure(e, states, piped.as_deref())),
    }
    if let Err(e) = evaluator.check(&label, open()?) {
        return Err(eval_failure(e, states, piped.as_deref()));
    }
    let mut buffer = std::io::BufWriter::new(OutWriter(out));
    evaluator
        .write(&label, open()?, &mut buffer)
        .map_err(|e| eval_failure(e, states, piped.as_deref()))?;
    buffer
        .flush()
        .map_err(|e| Failure::io(format!("error: cannot write to standard output: {e}")))
}

/// An evaluation error, with the NaN/Infinity hint read from the line it points at (at
/// most its first kilobytes, whatever the input).
fn eval_failure(e: EvalError, states: &Path, piped: Option<&[u8]>) -> Failure {
    let e = match &e {
        EvalError::Input { line, column, .. } => {
            use std::io::{BufRead, Read};
            let reader: Box<dyn std::io::Read + '_> = match piped {
                Some(bytes) => Box::new(bytes),
                None => match std::fs::File::open(states) {
                    Ok(f) => Box::new(f),
                    Err(_) => Box::new(std::io::empty()),
                },
            };
            let mut lines = std::io::BufReader::new(reader.take(64 * 1024 * 1024)).split(b'\n');
            let at = match lines.nth(line.saturating_sub(1)) {
                Some(Ok(bytes)) => {
                    let shown = &bytes[..bytes.len().min(1 << 16)];
                    String::from_utf8_lossy(shown)
                        .chars()
                        .skip(column.saturating_sub(1))
                        .take(32)
                        .collect()
                }
                _ => String::new(),
            };
            evaluate::with_hint_at(e, &at)
        }
        _ => e,
    };
    match e {
        EvalError::Io(_) => Failure::io(e),
        _ => Failure::input(e),
    }
}

/// [`Out`] as an `io::Write`, for buffered streaming.
struct OutWriter<'a>(&'a mut Out);

impl Write for OutWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self.0.write_bytes(buf) {
            Ok(()) => Ok(buf.len()),
            Err(Failure(m, _)) => Err(std::io::Error::other(m)),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn demo(
    equations: bool,
    code_only: bool,
    ops_only: bool,
    dir: Option<&Path>,
    out: &mut Out,
) -> Result<(), Failure> {
    let internal = |e: &dyn std::fmt::Display| Failure::input(format!("internal error: {e}"));
    let p = TwoLinkPendulum::derive().map_err(|e| internal(&e))?;
    let eqs = p.equations().map_err(|e| internal(&e))?;
    let code = p.rust_file().map_err(|e| internal(&e))?;
    let mut ops = String::new();
    for q in p.quantities().map_err(|e| internal(&e))? {
        ops.push_str(&format!(
            "{:<18} {}\n",
            q.name,
            p.graph.op_counts(&q.entries)
        ));
    }
    if let Some(dir) = dir {
        if dir.as_os_str().is_empty() {
            return Err(Failure::input(
                "error: `--out` is empty: give a directory to write into",
            ));
        }
        write_files(&[
            (dir.join("two_link_pendulum.rs"), code),
            (dir.join("two_link_pendulum.txt"), format!("{eqs}\n{ops}")),
        ])
        .map_err(generate_failure)?;
        return out.write(&format!(
            "wrote two_link_pendulum.rs and two_link_pendulum.txt into {}\n",
            text::one_line(&dir.display().to_string())
        ));
    }
    if equations {
        out.write(&eqs)
    } else if code_only {
        out.write(&code)
    } else if ops_only {
        out.write(&ops)
    } else {
        out.write(&format!(
            "# equations\n{eqs}\n# operation counts\n{ops}\n# generated Rust\n{code}"
        ))
    }
}
