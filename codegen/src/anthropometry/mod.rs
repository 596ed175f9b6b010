//! Anthropometry: body-level data (height, mass, measurements) to segment masses, centres
//! of mass and inertias.
//!
//! - `solids`: uniform-density solids with closed forms (Hanavan's shapes).
//! - `tables`: published regression tables (de Leva 1996, Winter 2009), cited per table.
//! - `patient`: the checked input (height, mass, sex, measurements).
//! - `body`: dimensions (measured or estimated) and per-segment inertial data by method.
//! - `inertia`: mass distributions, the parallel-axis theorem, rigid unions.
//!
//! **Invariant:** plain numbers in, plain numbers out: no YAML, no symbols.

pub mod body;
mod inertia;
mod patient;
pub(crate) mod solids;
pub mod tables;

pub use body::{Body, Dimensions, FlowLine, Issue, Method, SegmentInertia, Sourced, TableChoice};
pub use inertia::{principal_moments, MassDistribution};
pub use patient::{BodyMeasurements, Patient, SegmentMeasurements};
pub use solids::{MassProperties, Solid, BODY_DENSITY};

/// Sex, as regression tables distinguish it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sex {
    /// Male.
    Male,
    /// Female.
    Female,
}

impl Sex {
    /// `male` or `female`.
    pub fn as_str(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

/// An anatomical segment of one side (limbs) or of the midline (head, trunk, HAT).
///
/// Proximal and distal ends follow the tables: the end nearer the trunk is proximal
/// (the head's proximal end is the vertex, as de Leva measures it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Segment {
    /// Head and neck.
    Head,
    /// Whole trunk, from the neck to the hip joints.
    Trunk,
    /// Head, arms and trunk as one segment (Winter's HAT), from the hip joints up.
    Hat,
    /// Upper arm, shoulder joint to elbow.
    UpperArm,
    /// Forearm, elbow to wrist.
    Forearm,
    /// Hand.
    Hand,
    /// Thigh, hip joint to knee joint.
    Thigh,
    /// Shank (Winter's "leg"), knee joint to ankle.
    Shank,
    /// Foot, heel to toe tip.
    Foot,
}

impl Segment {
    /// Every segment, in table order.
    pub const ALL: [Segment; 9] = [
        Segment::Head,
        Segment::Trunk,
        Segment::Hat,
        Segment::UpperArm,
        Segment::Forearm,
        Segment::Hand,
        Segment::Thigh,
        Segment::Shank,
        Segment::Foot,
    ];

    /// The name descriptions use (`upper_arm`, `shank`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Segment::Head => "head",
            Segment::Trunk => "trunk",
            Segment::Hat => "hat",
            Segment::UpperArm => "upper_arm",
            Segment::Forearm => "forearm",
            Segment::Hand => "hand",
            Segment::Thigh => "thigh",
            Segment::Shank => "shank",
            Segment::Foot => "foot",
        }
    }

    /// Parses [`Segment::as_str`].
    pub fn parse(name: &str) -> Option<Segment> {
        Segment::ALL.into_iter().find(|s| s.as_str() == name)
    }

    /// Whether the body has one on each side.
    pub fn is_bilateral(self) -> bool {
        !matches!(self, Segment::Head | Segment::Trunk | Segment::Hat)
    }
}
