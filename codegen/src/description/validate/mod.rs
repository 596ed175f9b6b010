//! Checks a deserialised [`ModelFile`] and normalises it into a [`Model`].
//!
//! Every value constraint and cross-reference is checked here, each problem becoming a
//! [`Diagnostic`] positioned through [`Locations`]; checking goes on after an error so
//! that a file's independent errors are all reported at once.
//! **Invariant:** nothing here indexes, unwraps or divides on user data without a check.
//!
//! The conventions it implements are documented on the parent module
//! ([`crate::description`]).

mod control;
mod hydro;
mod links;
mod outputs;
mod segments;
mod structure;
mod values;

use super::diagnostic::{closest, Diagnostic, MAX_SHOWN};
use super::locate::{token_at, LineIndex, Locations, Pos};
use super::model::{Joint, Model, Pose, QuantityKind};
use super::schema::{JointType, Length, ModelFile};
use crate::anthropometry::{Body, MassDistribution, Method, SegmentInertia, TableChoice};
use crate::text;
use structure::{assemble, Assembled};

/// The default gravity (m/s²), along −z.
pub(crate) const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Relative tolerance of the triangle inequality of principal moments.
const TRIANGLE_TOLERANCE: f64 = 1e-9;

/// Relative tolerance of definiteness (smallest over largest principal moment).
const DEFINITE_TOLERANCE: f64 = 1e-12;

/// A link as read, before ordering.
struct Draft {
    name: String,
    joint: Joint,
    /// Classic DH: the distal transform joint-from-declared-frame.
    distal: Option<Pose>,
    inertial: MassDistribution,
}

/// Which side(s) of the body a link's segment stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Side {
    /// A midline segment (head, trunk, HAT).
    Midline,
    /// The left one.
    Left,
    /// The right one.
    Right,
    /// Both, lumped into one link.
    Both,
}

impl Side {
    /// The name descriptions use (`midline` is never written).
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Midline => "midline",
            Side::Left => "left",
            Side::Right => "right",
            Side::Both => "both",
        }
    }
}

/// One segment a link carries, as the anthropometry step computed it.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentUse {
    /// The link's name.
    pub link: String,
    /// Which side(s).
    pub side: Side,
    /// One side's result, in the segment frame.
    pub result: SegmentInertia,
    /// The mass the link receives from it (twice the result's for `both`).
    pub mass: f64,
}

/// What the checker knows of the patient.
#[derive(Clone, Copy)]
pub(crate) struct PatientContext<'a> {
    /// The patient's body, when one was given and accepted.
    pub body: Option<&'a Body>,
    /// A patient was given (its errors, if any, are reported already).
    pub given: bool,
}

/// A buoyant part of a link's segments, in the declared link frame.
#[derive(Clone, Debug)]
pub(crate) struct PartBody {
    link: String,
    name: String,
    mass: f64,
    /// The solid's volume, where a solid was used.
    volume: Option<f64>,
    centre: [f64; 3],
}

/// A flow line of a link's segments, in the declared link frame.
#[derive(Clone, Debug)]
pub(crate) struct PartLine {
    link: String,
    name: String,
    start: [f64; 3],
    direction: [f64; 3],
    length: f64,
    width: [f64; 2],
}

/// What of the links' segments can meet water (used by `hydrodynamics:`).
#[derive(Clone, Debug, Default)]
pub(crate) struct HydroParts {
    bodies: Vec<PartBody>,
    lines: Vec<PartLine>,
}

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    lines: LineIndex<'a>,
    loc: Locations,
    diags: Vec<Diagnostic>,
    patient: PatientContext<'a>,
    /// The "needs a patient" error was reported.
    patient_missing_reported: bool,
    default_method: Method,
    uses: Vec<SegmentUse>,
    hydro_parts: HydroParts,
}

/// Checks `m` (read from `text`, labelled `file`); returns the model when there is no
/// error, every diagnostic (errors and warnings) found, and the segments taken from the
/// patient.
pub(crate) fn build(
    file: &str,
    text: &str,
    m: &ModelFile,
    patient: PatientContext<'_>,
) -> (Option<Model>, Vec<Diagnostic>, Vec<SegmentUse>) {
    let mut c = Checker {
        file,
        text,
        lines: LineIndex::new(text),
        loc: Locations::index(text),
        diags: Vec::new(),
        patient,
        patient_missing_reported: false,
        default_method: Method::Hanavan,
        uses: Vec::new(),
        hydro_parts: HydroParts::default(),
    };
    let model = c.model(m);
    let mut diags = c.diags;
    diags.sort_by_key(|d| (d.line, d.column));
    // Source lines for the diagnostics that will be shown (copying the line of each of
    // thousands would make a hostile file's validation quadratic).
    for d in diags.iter_mut().take(MAX_SHOWN) {
        d.source_line = c.lines.line(d.line).map(str::to_string);
    }
    let ok = !diags.iter().any(Diagnostic::is_error);
    (if ok { model } else { None }, diags, c.uses)
}

/// The table `anthropometry.table` names (default de Leva), if it names one.
pub(crate) fn table_choice(m: &ModelFile) -> Option<TableChoice> {
    match m.anthropometry.as_ref().and_then(|a| a.table.as_deref()) {
        None => Some(TableChoice::DeLeva),
        Some(t) => TableChoice::parse(t),
    }
}

/// Whether the model takes anything from a patient.
pub(crate) fn needs_patient(m: &ModelFile) -> bool {
    let text = |l: &Length| matches!(l, Length::Text(_));
    m.links.iter().any(|l| {
        l.segments.as_ref().is_some_and(|s| !s.is_empty())
            || l.joint
                .origin
                .as_ref()
                .is_some_and(|o| o.xyz.iter().any(text))
    }) || m
        .frames
        .iter()
        .flatten()
        .any(|f| f.xyz.as_ref().is_some_and(|x| x.iter().any(text)))
}

impl<'a> Checker<'a> {
    // ----- positions and messages -------------------------------------------------------

    fn at(&self, pos: Pos, path: &str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, pos.line, pos.column, path, message)
    }

    /// An error at the value of `path`.
    fn at_value(&self, path: &str, message: impl Into<String>) -> Diagnostic {
        self.at(self.loc.value(path), path, message)
    }

    /// An error at the key of `path`.
    fn at_key(&self, path: &str, message: impl Into<String>) -> Diagnostic {
        self.at(self.loc.key(path), path, message)
    }

    /// An error at a collection: its value when written inline (`{ … }`, `[ … ]`), else its
    /// key (a block collection has no better single position).
    fn at_collection(&self, path: &str, message: impl Into<String>) -> Diagnostic {
        let v = self.loc.value(path);
        let inline = self
            .lines
            .line(v.line)
            .map(|l| token_at(l, v.column))
            .is_some_and(|t| t.starts_with(['{', '[']));
        if inline || !self.loc.has(path) {
            self.at(v, path, message)
        } else {
            self.at_key(path, message)
        }
    }

    /// The source text of the value at `path`, for "found …".
    fn found(&self, path: &str) -> String {
        let v = self.loc.value(path);
        let token = self
            .lines
            .line(v.line)
            .map(|l| token_at(l, v.column))
            .unwrap_or("");
        if token.is_empty() {
            "nothing".to_string()
        } else {
            token.to_string()
        }
    }

    /// The name among `names` nearest to `word`, as a "did you mean" suggestion; none once
    /// more diagnostics were found than are shown (so that thousands of unknown names do
    /// not cost thousands of searches).
    fn closest<'n>(&self, word: &str, names: impl Iterator<Item = &'n str>) -> Option<&'n str> {
        if self.diags.len() >= MAX_SHOWN {
            return None;
        }
        closest(word, names)
    }

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    // ----- the model --------------------------------------------------------------------

    fn model(&mut self, m: &ModelFile) -> Option<Model> {
        let mut name_ok = self.ident("name", &m.name, "model name");
        let reserved = if text::is_keyword(&m.name) {
            Some("a Rust keyword")
        } else if text::is_reserved_model_name(&m.name) {
            Some("a name the generated crate uses for a file, a dependency or an item")
        } else if m.name.starts_with('_') {
            Some("not usable as a package name, which must start with a letter")
        } else {
            None
        };
        if let (true, Some(why)) = (name_ok, reserved) {
            let d = self
                .at_value("name", format!("model name `{}` is reserved", m.name))
                .with_label(format!("`{}` is {why}", m.name))
                .with_help(
                    "the model name becomes a Rust module, a file name and a package name in the \
                     generated code; besides keywords, `lib`, `main`, `build`, `core`, `std`, \
                     `alloc`, `models`, `Real` and names starting with `exodyn` are reserved",
                );
            self.push(d);
            name_ok = false;
        }
        let gravity = match &m.gravity {
            Some(g) => self.finite3("gravity", g),
            None => Some(DEFAULT_GRAVITY),
        };
        self.anthropometry_defaults(m);

        let drafts: Vec<Option<Draft>> = m
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| self.link(i, l))
            .collect();
        self.unique_names(m);
        let structure = self.structure(m);
        let dof = m
            .links
            .iter()
            .filter(|l| l.joint.kind != JointType::Fixed)
            .count();
        if m.links.is_empty() {
            let d = self
                .at_collection("links", "model has no links")
                .with_label("expected at least one link with a moving joint")
                .with_help("each entry of `links` is a mapping with `name`, `joint` and optionally `parent` and `inertial`");
            self.push(d);
        } else if dof == 0 {
            let d = self
                .at_key("links", "model has no moving joint")
                .with_label("expected at least one link with a `revolute` or `prismatic` joint")
                .with_help("a model without degrees of freedom has no dynamics to generate");
            self.push(d);
        }

        // Geometry in model order, once every link is readable and the tree is sound.
        let built = match (
            structure,
            drafts.into_iter().collect::<Option<Vec<Draft>>>(),
        ) {
            (Some((order, parents)), Some(drafts)) => Some(assemble(drafts, &order, &parents)),
            _ => None,
        };
        let names: Vec<&str> = m.links.iter().map(|l| l.name.as_str()).collect();
        let frames = self.frames(m, built.as_ref());
        let before = self.diags.len();
        let quantities = self.quantities(m, dof);
        let generate_ok = !self
            .diags
            .get(before..)
            .unwrap_or(&[])
            .iter()
            .any(Diagnostic::is_error);
        let jacobian_frames = self.jacobians(m, &names, &quantities, generate_ok);
        let linearisation_pose = self.linearisation_pose(m, dof);
        let symbolic = self.symbolic(m, built.as_ref().map(|b| b.file_to_model.as_slice()));
        let moving: Vec<&str> = m
            .links
            .iter()
            .filter(|l| l.joint.kind != JointType::Fixed)
            .map(|l| l.joint.name.as_str())
            .collect();
        let lqr = self.control(m, &moving, linearisation_pose.as_deref());

        let Assembled {
            links,
            dh_frames,
            file_to_model,
            distal,
        } = built?;
        let mut distal_by_model = vec![None; links.len()];
        for (f, &k) in file_to_model.iter().enumerate() {
            if let Some(slot) = distal_by_model.get_mut(k) {
                *slot = distal.get(f).copied().flatten();
            }
        }
        let hydro = self.hydrodynamics(m, &links, &distal_by_model);
        // A moving joint must carry mass, or M is singular and forward dynamics divides
        // by zero.
        let mut subtree_mass: Vec<f64> = links.iter().map(|l| l.inertial.mass).collect();
        for i in (0..links.len()).rev() {
            if let Some(p) = links[i].parent {
                subtree_mass[p] += subtree_mass[i];
            }
        }
        let mut massless_ok = true;
        let solves = quantities.contains(&QuantityKind::ForwardDynamics);
        for (file_index, &model_index) in file_to_model.iter().enumerate() {
            let link = &links[model_index];
            if solves && link.joint.dof.is_some() && subtree_mass[model_index] <= 0.0 {
                massless_ok = false;
                let d = self
                    .at_key(
                        &format!("links[{file_index}].joint"),
                        format!("joint `{}` moves no mass, so forward dynamics cannot be solved", link.joint.name),
                    )
                    .with_label("expected a link with mass at or beyond this joint")
                    .with_help(
                        "the mass matrix is singular when a moving joint carries no mass; give a link beyond the joint an `inertial` block, make the joint `fixed`, or leave `forward_dynamics` out of `generate`",
                    );
                self.push(d);
            }
        }
        if !massless_ok {
            return None;
        }
        let mut frames = frames?;
        frames.extend(dh_frames);
        if !name_ok {
            return None;
        }
        let model = Model {
            name: m.name.clone(),
            source: self.file.to_string(),
            source_text: self.text.to_string(),
            gravity: gravity?,
            links,
            frames,
            quantities,
            jacobian_frames,
            linearisation_pose: linearisation_pose?,
            symbolic: symbolic?,
            patient: None,
            lqr: lqr?,
            hydro: hydro?,
            sub_model_of: None,
        };
        // Every sub-model must derive (a path of the tree, a planar chain).
        let mut sub_ok = true;
        for spec in model.hydro.iter().flat_map(|h| &h.sub_models) {
            if let Err(reason) = model.sub_model(spec) {
                let d = self
                    .at_key(
                        &format!("hydrodynamics.sub_models.{}", spec.name),
                        format!("sub-model `{}` cannot be derived", spec.name),
                    )
                    .with_label(reason)
                    .with_help("a sub-model is the chain of links from `base` to `tip`; with hydrodynamics its joints must turn about one axis (a planar chain)");
                self.push(d);
                sub_ok = false;
            }
        }
        sub_ok.then_some(model)
    }
}
