//! The standalone crate `exodyn generate --out DIR` writes: `Cargo.toml`, `src/lib.rs`
//! and `src/<model>.rs`, a `no_std` crate a firmware project outside this repository
//! depends on. The crate depends on `exodyn-runtime` by version, this generator's own
//! ([`RUNTIME_VERSION`]: the code it writes implements that runtime's traits), or, for
//! development and CI against a source tree, by path ([`RuntimeDependency`]).
//!
//! The crate is built whole in a temporary directory beside `DIR` and moved into place
//! only when every file is written, so `DIR` is never seen half-written: it holds the
//! previous crate or the new one, and on any failure it is left exactly as it was.
//! **Invariant:** nothing a user supplies reaches `Cargo.toml` or the Rust sources
//! unescaped: names are identifiers (checked by the loader), paths go through
//! [`crate::text::toml_string`] and [`crate::text::one_line`].

use std::path::{Path, PathBuf};

use super::{GenerateError, Generated};
use crate::description::Model;
use crate::emit::GENERATOR_VERSION;
use crate::text::{one_line, toml_string};

/// The version of `exodyn-runtime` this generator writes code for (the workspace's):
/// the default requirement of a standalone crate (`"0.1.0"` means `^0.1.0`).
pub const RUNTIME_VERSION: &str = env!("CARGO_PKG_VERSION");

/// How the standalone crate depends on `exodyn-runtime`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RuntimeDependency {
    /// `exodyn-runtime = "<requirement>"`: from crates.io (or the registry the firmware
    /// project uses).
    Version(String),
    /// `exodyn-runtime = { path = "<path>", version = "<RUNTIME_VERSION>" }`: a source
    /// tree's runtime, the path as written into `Cargo.toml` (relative to the crate
    /// directory, or absolute); cargo checks that it is a version this code was
    /// generated for.
    Path(String),
}

/// How the standalone crate is written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CrateOptions {
    /// Its dependency on `exodyn-runtime`.
    pub runtime: RuntimeDependency,
}

impl Default for CrateOptions {
    /// The runtime by version: [`RUNTIME_VERSION`].
    fn default() -> Self {
        CrateOptions {
            runtime: RuntimeDependency::Version(RUNTIME_VERSION.to_string()),
        }
    }
}

impl RuntimeDependency {
    /// The value of `exodyn-runtime` in `[dependencies]`, user text escaped.
    fn manifest_value(&self) -> String {
        match self {
            RuntimeDependency::Version(requirement) => toml_string(requirement),
            RuntimeDependency::Path(path) => format!(
                "{{ path = {}, version = {} }}",
                toml_string(path),
                toml_string(RUNTIME_VERSION)
            ),
        }
    }
}

/// Writes the standalone crate of `model` into `dir`, all or nothing.
///
/// `dir` may not exist yet, or be empty (the working directory too), or hold a crate
/// exodyn wrote before (its `Cargo.toml` and every file of its `src/` start with the
/// `@generated` line); a build's `target/` and `Cargo.lock` in it are kept, a previous
/// model's module is replaced. Anything else in `dir` is refused rather than deleted.
///
/// # Errors
/// [`GenerateError::Output`] for a directory that cannot be used, [`GenerateError::Io`]
/// naming the path that failed; in both cases `dir` is as it was.
pub fn write_crate(
    model: &Model,
    generated: &Generated,
    dir: &Path,
    options: &CrateOptions,
) -> Result<(), GenerateError> {
    if dir.as_os_str().is_empty() {
        return Err(GenerateError::Output {
            path: dir.to_path_buf(),
            reason: "the output directory is empty: give a directory to write the crate into"
                .into(),
        });
    }
    let exists = existing(dir, &model.name)?.is_some();
    let files = crate_files(model, generated, options);
    // An existing directory by its real name (`.` has no parent or name of its own), so
    // that the staging directory is its sibling.
    let resolved = if exists {
        dir.canonicalize().map_err(|error| GenerateError::Io {
            path: dir.to_path_buf(),
            error,
        })?
    } else {
        dir.to_path_buf()
    };
    let parent = match resolved.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let leaf = resolved
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "crate".into());
    let staging = unique_sibling(&parent, &leaf, "new")?;
    let result =
        stage(&staging, &files).and_then(|()| swap_in(&resolved, &staging, &parent, &leaf, exists));
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    result
}

/// The crate's files, relative paths and contents.
fn crate_files(
    model: &Model,
    generated: &Generated,
    options: &CrateOptions,
) -> Vec<(PathBuf, String)> {
    let name = &model.name;
    let package = name.replace('_', "-");
    let patient_note = model
        .patient
        .as_ref()
        .map(|p| format!(" for patient {} ({})", p.name, p.source))
        .unwrap_or_default();
    let cargo = format!(
        "# @generated by exodyn-codegen {GENERATOR_VERSION} from {}{}: a standalone no_std crate.\n\
         [package]\nname = {}\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
         [dependencies]\nexodyn-runtime = {}\n\n[workspace]\n",
        one_line(&model.source),
        one_line(&patient_note),
        toml_string(&package),
        options.runtime.manifest_value(),
    );
    let lib = format!(
        "// @generated by exodyn-codegen {GENERATOR_VERSION}: do not edit.\n\
         //! Dynamics of model `{name}` generated from `{}`{}.\n#![no_std]\n\n\
         pub use exodyn_runtime::Real;\n\n{}",
        one_line(&model.source),
        one_line(&patient_note),
        super::module_including(name, &format!("Model `{name}`."), &format!("\"{name}.rs\""),),
    );
    vec![
        (PathBuf::from("Cargo.toml"), cargo),
        (PathBuf::from("src/lib.rs"), lib),
        (
            PathBuf::from(format!("src/{name}.rs")),
            generated.code.clone(),
        ),
    ]
}

/// What an existing `dir` holds: `None` when it does not exist; otherwise checked to be
/// empty or a crate exodyn wrote (its `Cargo.toml` starts with the `@generated` line, and
/// `src/` holds only `lib.rs`, this model's module — generated, even if edited — and
/// other files that start with that line), whose `target/` and `Cargo.lock` stay.
fn existing(dir: &Path, model: &str) -> Result<Option<()>, GenerateError> {
    let io = |error| GenerateError::Io {
        path: dir.to_path_buf(),
        error,
    };
    let meta = match std::fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(e)),
    };
    if !meta.is_dir() {
        return Err(GenerateError::Output {
            path: dir.to_path_buf(),
            reason: "exists and is not a directory".into(),
        });
    }
    let names = entries(dir).map_err(io)?;
    if names.is_empty() {
        return Ok(Some(()));
    }
    let generated = |path: &Path| {
        use std::io::Read;
        let mut head = Vec::with_capacity(64);
        std::fs::File::open(path)
            .and_then(|f| f.take(64).read_to_end(&mut head))
            .is_ok_and(|_| {
                head.starts_with(b"# @generated by exodyn-codegen")
                    || head.starts_with(b"// @generated by exodyn-codegen")
            })
    };
    if !generated(&dir.join("Cargo.toml")) {
        return Err(GenerateError::Output {
            path: dir.to_path_buf(),
            reason: "the directory is not empty and holds no crate exodyn generated; \
                     refusing to replace it (choose a new or empty directory)"
                .into(),
        });
    }
    if let Some(other) = names
        .iter()
        .find(|n| !OURS.contains(&n.as_str()) && !KEPT.contains(&n.as_str()))
    {
        return Err(GenerateError::Output {
            path: dir.join(other),
            reason: "a file exodyn did not write is in the crate directory; \
                     refusing to replace the crate (move it elsewhere)"
                .into(),
        });
    }
    let src = dir.join("src");
    if src.is_dir() {
        let own = format!("{model}.rs");
        for name in entries(&src).map_err(io)? {
            let path = src.join(&name);
            let ours = name == "lib.rs" || name == own;
            if !(path.is_file() && (ours || generated(&path))) {
                return Err(GenerateError::Output {
                    path,
                    reason: "a file exodyn did not write is in the crate's `src/`; \
                             refusing to replace the crate (move it elsewhere)"
                        .into(),
                });
            }
        }
    }
    Ok(Some(()))
}

/// The crate's own entries, replaced on regeneration.
const OURS: [&str; 2] = ["Cargo.toml", "src"];
/// Build products kept across regenerations.
const KEPT: [&str; 2] = ["target", "Cargo.lock"];

/// The names in a directory, sorted.
fn entries(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        names.push(entry?.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    Ok(names)
}

/// A path `<parent>/.<leaf>.exodyn-<what>-<pid>[-k]` that does not exist yet.
fn unique_sibling(parent: &Path, leaf: &str, what: &str) -> Result<PathBuf, GenerateError> {
    let pid = std::process::id();
    for k in 0..1000 {
        let name = if k == 0 {
            format!(".{leaf}.exodyn-{what}-{pid}")
        } else {
            format!(".{leaf}.exodyn-{what}-{pid}-{k}")
        };
        let p = parent.join(name);
        if std::fs::symlink_metadata(&p).is_err() {
            return Ok(p);
        }
    }
    Err(GenerateError::Output {
        path: parent.to_path_buf(),
        reason: "cannot find a free name for a temporary directory".into(),
    })
}

/// Writes every file into the fresh directory `staging`.
fn stage(staging: &Path, files: &[(PathBuf, String)]) -> Result<(), GenerateError> {
    for (rel, contents) in files {
        let path = staging.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|error| GenerateError::Io {
                path: dir.to_path_buf(),
                error,
            })?;
        }
        std::fs::write(&path, contents).map_err(|error| GenerateError::Io {
            path: path.clone(),
            error,
        })?;
    }
    Ok(())
}

/// Moves the staged crate into `dir`. A new `dir` is the staging directory renamed. An
/// existing one (empty, or a crate exodyn wrote; it may be the working directory, which
/// cannot be renamed) has its own entries (`Cargo.toml`, `src`) moved aside, the new ones
/// moved in, and the old ones deleted; its `target/` and `Cargo.lock` stay. Any failure
/// before the last step puts the old entries back.
fn swap_in(
    dir: &Path,
    staging: &Path,
    parent: &Path,
    leaf: &str,
    exists: bool,
) -> Result<(), GenerateError> {
    if !exists {
        return std::fs::rename(staging, dir).map_err(|error| GenerateError::Io {
            path: dir.to_path_buf(),
            error,
        });
    }
    let old = unique_sibling(parent, leaf, "old")?;
    std::fs::create_dir(&old).map_err(|error| GenerateError::Io {
        path: old.clone(),
        error,
    })?;
    let mut moved_out: Vec<&str> = Vec::new();
    let mut moved_in: Vec<&str> = Vec::new();
    let undo = |moved_out: &[&str], moved_in: &[&str]| {
        for name in moved_in {
            let _ = std::fs::rename(dir.join(name), staging.join(name));
        }
        for name in moved_out {
            let _ = std::fs::rename(old.join(name), dir.join(name));
        }
        let _ = std::fs::remove_dir_all(&old);
    };
    for name in OURS {
        if std::fs::symlink_metadata(dir.join(name)).is_err() {
            continue;
        }
        if let Err(error) = std::fs::rename(dir.join(name), old.join(name)) {
            undo(&moved_out, &moved_in);
            return Err(GenerateError::Io {
                path: dir.join(name),
                error,
            });
        }
        moved_out.push(name);
    }
    for name in OURS {
        if let Err(error) = std::fs::rename(staging.join(name), dir.join(name)) {
            undo(&moved_out, &moved_in);
            return Err(GenerateError::Io {
                path: dir.join(name),
                error,
            });
        }
        moved_in.push(name);
    }
    // The new crate is in place; leftovers are only untidy.
    let _ = std::fs::remove_dir_all(&old);
    let _ = std::fs::remove_dir_all(staging);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_runtime_by_version_by_default_or_by_path() {
        let default = CrateOptions::default().runtime.manifest_value();
        assert_eq!(default, format!("\"{RUNTIME_VERSION}\""));
        let path = RuntimeDependency::Path("../rt \"x\" }\n[patch]".into()).manifest_value();
        assert_eq!(
            path,
            format!(
                "{{ path = \"../rt \\\"x\\\" }}\\n[patch]\", version = \"{RUNTIME_VERSION}\" }}"
            )
        );
    }
}
