//! [`Builder`]: descriptions in, one module per model in `OUT_DIR`, for build scripts.

use std::path::{Path, PathBuf};

use super::files::write_if_changed;
use super::{generate, GenerateError, Options};
use crate::description;

/// Build-script entry point: descriptions in, one `<model>.rs` per model plus a
/// `models.rs` that declares them all, in `OUT_DIR`.
///
/// ```no_run
/// // build.rs
/// exodyn_codegen::Builder::new()
///     .descriptions_in("../descriptions/models")
///     .generate()
///     .unwrap_or_else(|e| panic!("{e}"));
/// // lib.rs: include!(concat!(env!("OUT_DIR"), "/models.rs"));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Builder {
    files: Vec<PathBuf>,
    dirs: Vec<PathBuf>,
    system_dirs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    options: Options,
    cargo: bool,
    source_root: Option<PathBuf>,
    patient: Option<PathBuf>,
    balance_plants: Vec<(PathBuf, String, Vec<String>)>,
}

impl Builder {
    /// A builder that prints `cargo:rerun-if-changed` lines (for build scripts).
    pub fn new() -> Self {
        Builder {
            cargo: true,
            ..Builder::default()
        }
    }

    /// Adds one description file.
    pub fn description(mut self, path: impl Into<PathBuf>) -> Self {
        self.files.push(path.into());
        self
    }

    /// Adds every `*.yaml` file of a directory (sorted by name).
    pub fn descriptions_in(mut self, dir: impl Into<PathBuf>) -> Self {
        self.dirs.push(dir.into());
        self
    }

    /// Adds every `*.yaml` state-space description of a directory (sorted by name; format
    /// in `description::system`), each generated as a module of its own.
    pub fn systems_in(mut self, dir: impl Into<PathBuf>) -> Self {
        self.system_dirs.push(dir.into());
        self
    }

    /// Adds the balance-experiment plant of one description
    /// ([`Model::balance_plant`](crate::description::Model::balance_plant): its inertial
    /// values runtime parameters, Jacobians of `push_points`) as module `name`: the
    /// compiled twin of the simulator's run-time plant, for comparisons and benchmarks.
    pub fn balance_plant(
        mut self,
        path: impl Into<PathBuf>,
        name: &str,
        push_points: &[&str],
    ) -> Self {
        self.balance_plants.push((
            path.into(),
            name.to_string(),
            push_points.iter().map(|p| p.to_string()).collect(),
        ));
        self
    }

    /// Output directory (default: the `OUT_DIR` environment variable).
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// Path of the runtime crate in generated code (default `exodyn_runtime`).
    pub fn runtime_crate(mut self, path: &str) -> Self {
        self.options.runtime = path.into();
        self
    }

    /// Directory that description paths are shown relative to in generated headers and
    /// docs (e.g. `..` from `generated/`, so headers say `descriptions/models/x.yaml`).
    pub fn source_root(mut self, dir: impl Into<PathBuf>) -> Self {
        self.source_root = Some(dir.into());
        self
    }

    /// The patient every model that takes anthropometry is built for, instead of the
    /// one each model file names with `patient:`.
    pub fn patient(mut self, path: impl Into<PathBuf>) -> Self {
        self.patient = Some(path.into());
        self
    }

    /// Whether to print `cargo:rerun-if-changed` lines (default on with [`Builder::new`]).
    pub fn cargo_metadata(mut self, on: bool) -> Self {
        self.cargo = on;
        self
    }

    /// The description files this builder will read, in order.
    ///
    /// # Errors
    /// When a directory cannot be listed.
    pub fn inputs(&self) -> Result<Vec<PathBuf>, GenerateError> {
        let mut files = self.files.clone();
        for dir in &self.dirs {
            let io = |error| GenerateError::Io {
                path: dir.clone(),
                error,
            };
            let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
                .map_err(io)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
                .collect();
            found.sort();
            files.extend(found);
        }
        Ok(files)
    }

    /// Loads, derives and writes every model; returns the written paths.
    ///
    /// # Errors
    /// Every description error of every file (rendered together), or the first emit or
    /// I/O error. Nothing is written unless every model generated.
    pub fn generate(&self) -> Result<Vec<PathBuf>, GenerateError> {
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => {
                PathBuf::from(
                    std::env::var_os("OUT_DIR").ok_or_else(|| GenerateError::Io {
                        path: PathBuf::from("$OUT_DIR"),
                        error: std::io::Error::new(
                            std::io::ErrorKind::NotFound,
                            "OUT_DIR is not set; call out_dir()",
                        ),
                    })?,
                )
            }
        };
        if self.cargo {
            for dir in &self.dirs {
                println!("cargo:rerun-if-changed={}", dir.display());
            }
        }
        let mut diagnostics = Vec::new();
        let mut outputs = Vec::new();
        let plants = self
            .balance_plants
            .iter()
            .map(|(p, n, x)| (p.clone(), Some((n, x))));
        let inputs = self.inputs()?.into_iter().map(|p| (p, None));
        for (path, plant) in inputs.chain(plants) {
            if self.cargo {
                println!("cargo:rerun-if-changed={}", path.display());
            }
            match description::load(&path, self.patient.as_deref()) {
                Ok(loaded) => {
                    let mut model = loaded.model;
                    // Labels relative to `source_root` when one is set (and the file is
                    // under it); the loader's project-relative labels otherwise.
                    let relative = |p: &Path| -> Option<String> {
                        let root = self.source_root.as_ref()?;
                        p.strip_prefix(root).ok().map(|r| r.display().to_string())
                    };
                    if let Some(rel) = relative(&path) {
                        model.source = rel;
                    }
                    if let (Some(patient), Some(file)) = (&mut model.patient, &loaded.patient_file)
                    {
                        if self.cargo {
                            println!("cargo:rerun-if-changed={}", file.display());
                        }
                        if let Some(rel) = relative(file) {
                            patient.source = rel;
                        }
                    }
                    if let Some((name, push_points)) = plant {
                        model = model.balance_plant(push_points);
                        model.name = name.clone();
                    }
                    outputs.push(model)
                }
                Err(d) => diagnostics.extend(d.0),
            }
        }
        let mut systems = Vec::new();
        for dir in &self.system_dirs {
            if self.cargo {
                println!("cargo:rerun-if-changed={}", dir.display());
            }
            let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
                .map_err(|error| GenerateError::Io {
                    path: dir.clone(),
                    error,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
                .collect();
            found.sort();
            for path in found {
                if self.cargo {
                    println!("cargo:rerun-if-changed={}", path.display());
                }
                match description::load_system(&path) {
                    Ok(mut system) => {
                        if let (true, Some(l)) = (self.cargo, &system.link_model) {
                            println!("cargo:rerun-if-changed={}", l.path.display());
                            if let Some(p) = &l.patient_path {
                                println!("cargo:rerun-if-changed={}", p.display());
                            }
                        }
                        if let Some(rel) = self
                            .source_root
                            .as_ref()
                            .and_then(|root| path.strip_prefix(root).ok())
                        {
                            system.source = rel.display().to_string();
                        }
                        systems.push(system);
                    }
                    Err(d) => diagnostics.extend(d.0),
                }
            }
        }
        if !diagnostics.is_empty() {
            return Err(GenerateError::Description(description::Diagnostics(
                diagnostics,
            )));
        }
        let mut seen = std::collections::BTreeMap::new();
        for system in &systems {
            if let Some(first) = seen.insert(system.name.clone(), system.source.clone()) {
                return Err(GenerateError::Output {
                    path: PathBuf::from(&system.source),
                    reason: format!(
                        "system name `{}` is also the name of {first}: each needs its own name",
                        system.name
                    ),
                });
            }
        }
        for model in &outputs {
            if let Some(first) = seen.insert(model.name.clone(), model.source.clone()) {
                return Err(GenerateError::Output {
                    path: PathBuf::from(&model.source),
                    reason: format!(
                        "model name `{}` is also the name of {first}: each model needs its own name",
                        model.name
                    ),
                });
            }
        }
        let mut rendered = Vec::new();
        for model in &outputs {
            let generated = generate(model, &self.options)?;
            rendered.push((model.name.clone(), generated.code));
        }
        for system in &systems {
            let generated = super::generate_system(system, &self.options)?;
            rendered.push((system.name.clone(), generated.code));
        }
        let mut written = Vec::new();
        let mut index = String::from("// @generated by exodyn-codegen: one module per model.\n");
        for (name, code) in &rendered {
            let path = out_dir.join(format!("{name}.rs"));
            write_if_changed(&path, code)?;
            index.push_str(&super::module_including(
                name,
                &format!("Generated from the `{name}` description."),
                &format!("concat!(env!(\"OUT_DIR\"), \"/{name}.rs\")"),
            ));
            written.push(path);
        }
        let index_path = out_dir.join("models.rs");
        write_if_changed(&index_path, &index)?;
        written.push(index_path);
        Ok(written)
    }
}
