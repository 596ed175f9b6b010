//! A patient's body: every segment's dimensions (measured or estimated, and which), and
//! each segment's mass, centre of mass and inertia by the method a description asks for.
//!
//! # Segment frames
//!
//! Every result is expressed in the segment's own frame: origin at the proximal end
//! (the heel for the foot; the cranial end, vertex or neck, for head and trunk whatever
//! end the table measures from; the midpoint of the hip joint centres for the HAT), `z`
//! along the long axis towards the other end, `y` medio-lateral (to the left), `x = y × z`. So the
//! radius of gyration about the medio-lateral axis gives `Iyy`, the longitudinal one
//! `Izz`, the third (antero-posterior for an upright segment, vertical for the foot) `Ixx`.
//!
//! # Methods
//!
//! - [`Method::Regression`]: mass fraction × body mass, centre of mass at the table's
//!   fraction of the length, moments `m (r·L)²` from the table's radii of gyration.
//!   Winter gives one radius per segment (medio-lateral) and none for the trunk: the
//!   missing ones keep de Leva's (1996, patient's sex) proportions to the medio-lateral
//!   radius, or are de Leva's radii in metres where Winter gives none, so that the three
//!   moments are those of a real body; the report says so. The fractions multiply the
//!   length the row defines them on ([`tables::DefiningLength`]), which for three of
//!   Winter's rows is not the segment's (below, *Winter's own lengths*).
//! - [`Method::Geometry`]: Hanavan's uniform solids at the segment's density (default
//!   [`BODY_DENSITY`]): frusta of right circular cones for foot, shank, thigh, upper arm
//!   and forearm (base at the proximal end); an elliptical cylinder for the trunk (width
//!   along `y`, depth along `x`); ellipsoids of revolution for head and hand (long
//!   semi-axis half the length, centred mid-length). Mass is density × volume.
//! - [`Method::Hanavan`]: the hybrid: regression mass, the solid's centre of mass and
//!   its inertia scaled to the regression mass.
//! - The HAT (head, arms, trunk) is the rigid union of head, trunk and both arms hanging
//!   at the sides (below), each part by the same method, summed about the common centre
//!   of mass by the parallel-axis theorem. With [`Method::Regression`] and a table that
//!   has a HAT row (Winter), the row gives mass, centre of mass and the medio-lateral
//!   radius; the other two keep the union's proportions to it.
//!
//! HAT layout, in the HAT frame (`z` up from the hip joint centres): the trunk spans
//! `0 ≤ z ≤ trunk.length`, the head sits on top of it; the shoulder joint centres are at
//! `z = hip_to_shoulder`, `y = ±shoulder_width / 2`, the arms hang straight down from them
//! (upper arm, forearm, hand end to end).
//!
//! # Estimates for missing measurements
//!
//! Every estimate is reported with its rule ([`Body::estimates`]).
//!
//! - A segment length: the table's length fraction × height.
//! - Frustum end radii: the taper ratio whose uniform frustum puts the centre of mass at
//!   the table's fraction (clamped to 0.26–0.74 of the length), the size whose volume at
//!   the segment's density has the table's mass. With one end measured, the other follows
//!   from the ratio alone.
//! - Head and hand radius: the ellipsoid with the table's mass.
//! - Trunk: width = mean of Drillis and Contini's hip and shoulder breadths, unless
//!   measured; depth (or width, if only the depth is measured) from the table's mass.
//! - `hip_width` (between the hip joint centres), by a published regression for the hip
//!   joint centres ([`tables::HipRegression`]): with `body.pelvis_width` (the distance
//!   between the anterior superior iliac spines) measured, Harrington et al. (2007), each
//!   centre `0.33 PW + 7.3 mm` from the midline; otherwise Hara et al. (2016), each centre
//!   `8 mm + 0.086 LL` from it, the leg length `LL` (anterior superior iliac spine to medial
//!   malleolus) taken as thigh + shank (hip to ankle joint centre: the spine lies some 30 %
//!   of the pelvis width above the hip joint centre, Bell et al. 1989, so this `LL` is a few
//!   centimetres short and the width about a centimetre narrow). The estimate is bounded
//!   to [`HIP_WIDTH_RANGE`] of the height (with a warning when the bound acts). The old
//!   rule, Drillis and Contini's hip breadth less one thigh diameter, fell to zero for heavy
//!   patients, whose frustum thighs are wide.
//! - `shoulder_width` (between the shoulder joint centres): Drillis and Contini's shoulder
//!   breadth less one upper-arm proximal diameter (the joint centre sits about one limb
//!   radius inside each side); `hip_to_shoulder` and `ankle_height` from their heights of
//!   the hip, shoulder and ankle; `heel_to_ankle`: a quarter of the foot length (a rule of
//!   thumb of ours, not a published regression: measure it where the foot matters).
//!
//! # Winter's own lengths
//!
//! Winter's head, hand and foot rows are defined between landmarks inside the segment the
//! model builds; their COM fraction and radius multiply the distance between those
//! landmarks, estimated for the patient (all three are approximations of ours: neither
//! Winter's Fig. 4.1 nor de Leva gives these distances):
//!
//! - Head and neck, C7–T1 to the ear canal: the head's length (vertex to C7, measured or
//!   estimated) less the vertex's height above the eyes, `(1 − 0.936) H` (Drillis and
//!   Contini's eye level): the ear canal lies on the Frankfurt plane, close to eye level.
//!   Winter puts the COM at the ear canal, so `(1 − 0.936) H` below the vertex.
//! - Hand, wrist axis to the second knuckle (proximal interphalangeal joint) of the middle
//!   finger: midway between de Leva's wrist-to-knuckle (WJC–MET3) and wrist-to-fingertip
//!   (WJC–DAC3) lengths, i.e. `(1 + r) / 2` times the first, `r` his fingertip-to-knuckle
//!   proportion (2.18); the wrist-to-knuckle length is the measured hand length, or the
//!   estimated wrist-to-fingertip length over `r`.
//! - Foot, lateral malleolus to the second metatarsal head: the straight line from the
//!   ankle (`heel_to_ankle` from the heel, `ankle_height` above the sole) to the metatarsal
//!   heads, taken on the sole [`METATARSAL_HEADS`] of the foot length from the heel (a rule
//!   of thumb of ours). The COM, at Winter's fraction of that line, is projected onto the
//!   foot's axis.
//!
//! # Checks
//!
//! A measured length more than 50 % from de Leva's estimate (the patient file measures
//! between de Leva's endpoints, whatever table the model uses) is an error, more than
//! 25 % a warning; a measured radius, width or depth off its estimate by more than a factor 2 a
//! warning; legs (ankle height + shank + thigh) as long as the body an error; a solid
//! of zero volume an error; a segment thicker than it is long (a frustum's end radius, an
//! ellipsoid's radius, the trunk's width or depth greater than the length) an error, as is
//! an estimated distance or one of Winter's own lengths that is not positive, or an ankle
//! at or in front of the metatarsal heads; a hip width, measured or estimated, outside
//! [`HIP_WIDTH_RANGE`] of the height a warning.

use std::collections::BTreeMap;

mod estimate;
mod flow;
pub use flow::FlowLine;
mod segments;

use super::inertia::MassDistribution;
use super::patient::{Patient, SegmentMeasurements};
use super::solids::{Solid, BODY_DENSITY};
use super::tables::{self, DefiningLength, Row, Table};
use super::{Segment, Sex};

/// The distance between the hip joint centres, as fractions of the height, that an adult's
/// can plausibly have. Both hip regressions give about 0.1 H for adults of usual
/// proportions (Hara's with a leg of 0.49 H: `2 (8 mm + 0.086 · 0.49 H)` = 0.094 H at
/// 1.75 m); the bounds are half and one and a half times that, far outside the spread of
/// adults. Past the upper one the centres would approach the body's own breadth at the
/// hips (0.191 H, Drillis and Contini), which holds them with the femoral necks and the
/// flesh outside them.
pub const HIP_WIDTH_RANGE: (f64, f64) = (0.05, 0.15);

/// Where the metatarsal heads lie along the foot, from the heel, as a fraction of its
/// length: a rule of thumb of ours (the ball of the foot), used only for Winter's foot
/// length (module docs).
pub const METATARSAL_HEADS: f64 = 0.75;

/// How a segment's inertial data are obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// From the regression table alone.
    Regression,
    /// From the uniform solid sized by the measurements.
    Geometry,
    /// Regression mass; the solid's centre of mass and inertia scaled to that mass.
    Hanavan,
}

impl Method {
    /// Every method.
    pub const ALL: [Method; 3] = [Method::Regression, Method::Geometry, Method::Hanavan];

    /// The name descriptions use.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Regression => "regression",
            Method::Geometry => "geometry",
            Method::Hanavan => "hanavan",
        }
    }

    /// Parses [`Method::as_str`].
    pub fn parse(s: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.as_str() == s)
    }
}

/// Which regression table a model uses (de Leva's is sex-specific).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TableChoice {
    /// de Leva (1996), male or female after the patient.
    DeLeva,
    /// Winter (2009).
    Winter,
}

impl TableChoice {
    /// Every choice.
    pub const ALL: [TableChoice; 2] = [TableChoice::DeLeva, TableChoice::Winter];

    /// The name descriptions use.
    pub fn as_str(self) -> &'static str {
        match self {
            TableChoice::DeLeva => "de_leva_1996",
            TableChoice::Winter => "winter_2009",
        }
    }

    /// Parses [`TableChoice::as_str`].
    pub fn parse(s: &str) -> Option<TableChoice> {
        TableChoice::ALL.into_iter().find(|t| t.as_str() == s)
    }

    /// The table for a patient of sex `sex`.
    pub fn table(self, sex: Sex) -> &'static Table {
        match self {
            TableChoice::DeLeva => tables::de_leva(sex),
            TableChoice::Winter => &tables::WINTER,
        }
    }
}

/// A problem with a patient's data: which field (`height`, `segments.shank.length`,
/// `body.hip_width`, ...) and what; errors stop the model from being built.
#[derive(Clone, Debug, PartialEq)]
pub struct Issue {
    /// The patient-file path of the field at fault (empty: the whole file).
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
    /// An error (else a warning).
    pub error: bool,
}

/// A number and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Sourced {
    /// The value (SI units).
    pub value: f64,
    /// `measured`, or the estimation rule.
    pub source: String,
}

impl Sourced {
    pub(super) fn measured(value: f64) -> Sourced {
        Sourced {
            value,
            source: "measured".to_string(),
        }
    }

    pub(super) fn estimated(value: f64, rule: String) -> Sourced {
        Sourced {
            value,
            source: format!("estimated: {rule}"),
        }
    }

    /// Whether the value was measured.
    pub fn is_measured(&self) -> bool {
        self.source == "measured"
    }
}

/// The dimensions of one segment's solid (whichever apply to its shape).
#[derive(Clone, Debug, PartialEq)]
pub struct Dimensions {
    /// Length between the endpoints.
    pub length: Sourced,
    /// Frusta: radii at the proximal and distal ends. Ellipsoids: the equatorial radius
    /// twice. Trunk: width and depth (full breadths).
    pub cross_section: [Sourced; 2],
}

/// One segment's result, in the segment frame (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentInertia {
    /// The segment.
    pub segment: Segment,
    /// The method used.
    pub method: Method,
    /// Length between the endpoints (m).
    pub length: f64,
    /// Mass, centre of mass and inertia about it.
    pub distribution: MassDistribution,
    /// The solid's volume, where a solid was used (m³).
    pub volume: Option<f64>,
    /// Where the mass came from.
    pub mass_source: String,
    /// Where the centre of mass came from.
    pub com_source: String,
    /// Where the inertia came from.
    pub inertia_source: String,
}

/// The shape family of a segment's solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Frustum,
    Ellipsoid,
    EllipticalCylinder,
    Union,
}

fn shape(segment: Segment) -> Shape {
    match segment {
        Segment::Head | Segment::Hand => Shape::Ellipsoid,
        Segment::Trunk => Shape::EllipticalCylinder,
        Segment::Hat => Shape::Union,
        Segment::UpperArm | Segment::Forearm | Segment::Thigh | Segment::Shank | Segment::Foot => {
            Shape::Frustum
        }
    }
}

/// A patient's body, every dimension resolved, for one regression table.
#[derive(Clone, Debug)]
pub struct Body {
    /// The patient.
    pub patient: Patient,
    /// The table estimates and regression use.
    pub table: &'static Table,
    dimensions: BTreeMap<Segment, Dimensions>,
    distances: BTreeMap<&'static str, Sourced>,
}

impl Body {
    /// Resolves every dimension of `patient` with `table`; `None` when an issue is an
    /// error. The issues (errors and warnings) come in patient-field order.
    pub fn new(patient: &Patient, table: TableChoice) -> (Option<Body>, Vec<Issue>) {
        let table = table.table(patient.sex);
        let mut body = Body {
            patient: patient.clone(),
            table,
            dimensions: BTreeMap::new(),
            distances: BTreeMap::new(),
        };
        let mut issues = Vec::new();
        for segment in Segment::ALL {
            if shape(segment) == Shape::Union {
                continue;
            }
            let dims = body.estimate(segment, &mut issues);
            body.dimensions.insert(segment, dims);
        }
        body.estimate_distances(&mut issues);
        body.check_proportions(&mut issues);
        body.check_defining_lengths(&mut issues);
        let ok = !issues.iter().any(|i| i.error);
        (ok.then_some(body), issues)
    }

    /// The density of a segment (kg/m³).
    pub fn density(&self, segment: Segment) -> f64 {
        self.measurements(segment)
            .density
            .or(self.patient.density)
            .unwrap_or(BODY_DENSITY)
    }

    /// The dimensions of a segment with a solid of its own (not the HAT).
    pub fn dimensions(&self, segment: Segment) -> Option<&Dimensions> {
        self.dimensions.get(&segment)
    }

    /// A named quantity descriptions may use in length expressions: `height`,
    /// `<segment>.length` (`hat.length` is `hip_to_shoulder`), or a body distance
    /// (`hip_width`, `shoulder_width`, `hip_to_shoulder`, `ankle_height`, `heel_to_ankle`).
    pub fn quantity(&self, name: &str) -> Option<f64> {
        if name == "height" {
            return Some(self.patient.height);
        }
        if let Some(d) = self.distances.get(name) {
            return Some(d.value);
        }
        let segment = Segment::parse(name.strip_suffix(".length")?)?;
        self.length(segment)
    }

    /// Every name [`Body::quantity`] knows, sorted.
    pub fn quantity_names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::iter::once("height".to_string())
            .chain(self.distances.keys().map(|k| k.to_string()))
            .chain(
                Segment::ALL
                    .iter()
                    .map(|s| format!("{}.length", s.as_str())),
            )
            .collect();
        names.sort();
        names
    }

    /// Every estimated value as `(field, value, rule)`, in patient-field order.
    pub fn estimates(&self) -> Vec<(String, f64, String)> {
        let mut out = Vec::new();
        for (segment, dims) in &self.dimensions {
            let names = cross_section_names(*segment);
            let fields = std::iter::once(("length", &dims.length))
                .chain(names.iter().copied().zip(dims.cross_section.iter()));
            let mut seen = Vec::new();
            for (field, value) in fields {
                if !value.is_measured() && !seen.contains(&field) {
                    seen.push(field);
                    out.push((
                        format!("segments.{}.{field}", segment.as_str()),
                        value.value,
                        rule_of(value),
                    ));
                }
            }
        }
        for (name, value) in &self.distances {
            if !value.is_measured() {
                out.push((format!("body.{name}"), value.value, rule_of(value)));
            }
        }
        out
    }

    /// Every body distance with its source, by name.
    pub fn distances(&self) -> &BTreeMap<&'static str, Sourced> {
        &self.distances
    }

    pub(super) fn length(&self, segment: Segment) -> Option<f64> {
        match segment {
            Segment::Hat => self.distances.get("hip_to_shoulder").map(|d| d.value),
            s => self.dimensions.get(&s).map(|d| d.length.value),
        }
    }

    pub(super) fn measurements(&self, segment: Segment) -> SegmentMeasurements {
        self.patient
            .segments
            .get(&segment)
            .copied()
            .unwrap_or_default()
    }

    /// The table's row for a segment (both shipped tables have every segment but the
    /// HAT in de Leva's; a missing row falls back to de Leva for the patient's sex).
    pub(super) fn row(&self, segment: Segment) -> (&'static Row, &'static Table) {
        match self.table.row(segment) {
            Some(row) => (row, self.table),
            None => {
                // Only the HAT lacks a row (de Leva's), and it never comes here; a row of
                // zeros would give zero masses, which the checks report.
                let fallback = tables::de_leva(self.patient.sex);
                (fallback.row(segment).unwrap_or(&FALLBACK_ROW), fallback)
            }
        }
    }

    pub(super) fn table_name(&self, table: &Table) -> String {
        match table.sex {
            Some(sex) => format!("{} {}", table.id, sex.as_str()),
            None => table.id.to_string(),
        }
    }

    pub(super) fn regression_mass(&self, segment: Segment) -> f64 {
        self.row(segment).0.mass_fraction * self.patient.mass
    }
}

/// The length a regression row's fractions are of, on one segment of one body.
#[derive(Clone, Debug, PartialEq)]
struct OwnLength {
    /// Between the row's landmarks (m).
    length: f64,
    /// Where the row's first landmark lies on the segment's axis, from its origin (m).
    start: f64,
    /// How far the line between the landmarks runs along the segment's axis (m).
    along: f64,
    /// The row's landmarks, for reports (empty: the segment's own endpoints).
    landmarks: &'static str,
    /// The estimation rule; `None` for the segment's own endpoints.
    rule: Option<String>,
}

/// The estimation rule of an estimated value (its source without `estimated: `).
fn rule_of(value: &Sourced) -> String {
    value
        .source
        .strip_prefix("estimated: ")
        .unwrap_or(&value.source)
        .to_string()
}

/// The names of a segment's cross-section measurements, as the patient file writes them.
pub fn cross_section_names(segment: Segment) -> [&'static str; 2] {
    match shape(segment) {
        Shape::Frustum => ["proximal_radius", "distal_radius"],
        Shape::Ellipsoid => ["radius", "radius"],
        Shape::EllipticalCylinder => ["width", "depth"],
        Shape::Union => ["", ""],
    }
}

fn solid_name(segment: Segment) -> &'static str {
    match shape(segment) {
        Shape::Frustum => "frustum of a right circular cone",
        Shape::Ellipsoid => "ellipsoid of revolution",
        Shape::EllipticalCylinder => "elliptical cylinder",
        Shape::Union => "union of parts",
    }
}

/// The frustum radius ratio `r1 / r0` whose centre of mass lies at `eta` of the length
/// from the `r0` end (STD-1: `eta = (1 + 2k + 3k²) / (4 (1 + k + k²))`, increasing in
/// `k` from 1/4 to 3/4), by bisection; `eta` must lie strictly between them.
pub fn taper_for_com(eta: f64) -> f64 {
    let f = |k: f64| (1.0 + 2.0 * k + 3.0 * k * k) / (4.0 * (1.0 + k + k * k));
    // Search k in (0, ∞) through k = t / (1 − t), t in (0, 1).
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid / (1.0 - mid)) < eta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    t / (1.0 - t)
}

/// Only for the shapes without a solid of their own, which `estimate` never sees.
fn unreachable_dims() -> [Sourced; 2] {
    [Sourced::measured(0.0), Sourced::measured(0.0)]
}

/// A row of zeros, for a table without any row (never shipped).
const FALLBACK_ROW: Row = Row {
    segment: Segment::Trunk,
    endpoints: "",
    mass_fraction: 0.0,
    com_fraction: 0.0,
    gyration: tables::Gyration {
        medio_lateral: None,
        antero_posterior: None,
        longitudinal: None,
    },
    length_fraction: 0.0,
    defining_length: DefiningLength::Endpoints,
};

/// A number for messages and reports ([`crate::text::number`]).
pub(crate) use crate::text::number as fmt;

#[cfg(test)]
mod tests;
