//! The serde types of a model file, mirroring the YAML one-to-one.
//!
//! They check only shape and type (unknown fields are rejected everywhere); every value
//! constraint is checked afterwards, in `validate`, so that all of a file's errors are
//! reported at once. **Invariant:** no `flatten`, no `untagged`: both make serde_yaml's
//! positions and messages worse.

use std::fmt;

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

/// A whole model file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelFile {
    pub name: String,
    pub gravity: Option<[f64; 3]>,
    pub links: Vec<LinkDesc>,
    pub frames: Option<Vec<FrameDesc>>,
    pub generate: Option<Vec<String>>,
    pub jacobians: Option<Vec<String>>,
    pub linearisation_pose: Option<Vec<f64>>,
    pub symbolic: Option<Vec<String>>,
    pub patient: Option<String>,
    pub anthropometry: Option<AnthropometryDesc>,
    pub control: Option<ControlDesc>,
    pub hydrodynamics: Option<HydroDesc>,
}

/// `hydrodynamics`: the water, what of the model meets it, and the sub-models whose
/// buoyancy and drag are generated.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HydroDesc {
    pub water_density: Option<f64>,
    pub kinematic_viscosity: Option<f64>,
    pub volume: Option<String>,
    pub body_density: Option<f64>,
    pub drag_coefficient: Option<f64>,
    pub immersed: Option<Vec<String>>,
    pub links: Option<std::collections::BTreeMap<String, HydroLinkDesc>>,
    pub sub_models: Option<std::collections::BTreeMap<String, SubModelDesc>>,
}

/// `hydrodynamics.links.<link>`: one link's drag settings.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HydroLinkDesc {
    pub drag_coefficient: Option<f64>,
    pub width: Option<Width>,
    pub line: Option<LineDesc>,
}

/// `hydrodynamics.links.<link>.line`: a drag line given by hand (link frame).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LineDesc {
    pub from: [Length; 3],
    pub to: [Length; 3],
    pub width: Width,
}

/// A width: one number (constant) or `[start, end]`.
#[derive(Debug)]
pub(crate) enum Width {
    Constant(f64),
    Ends(Vec<f64>),
}

impl<'de> Deserialize<'de> for Width {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Width;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a width in metres or [start, end] widths")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Width, E> {
                Ok(Width::Constant(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Width, E> {
                Ok(Width::Constant(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Width, E> {
                Ok(Width::Constant(v as f64))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Width, A::Error> {
                let mut out = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    out.push(x);
                }
                Ok(Width::Ends(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// `hydrodynamics.sub_models.<name>`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SubModelDesc {
    pub base: String,
    pub tip: String,
    pub base_motion: Option<String>,
}

/// `control`: controllers designed at build time.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ControlDesc {
    pub lqr: Option<LqrDesc>,
}

/// `control.lqr`: weights of an LQR design, in the order of `joints`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LqrDesc {
    pub joints: Vec<String>,
    pub q: Vec<Weight>,
    pub r: Vec<Weight>,
    pub pose: Option<Vec<Angle>>,
}

/// One entry of a weight matrix: a number (the matrix is a diagonal) or a row.
#[derive(Debug)]
pub(crate) enum Weight {
    Number(f64),
    Row(Vec<f64>),
}

impl<'de> Deserialize<'de> for Weight {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Weight;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number (a diagonal entry) or a list of numbers (a row)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Weight, E> {
                Ok(Weight::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Weight, E> {
                Ok(Weight::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Weight, E> {
                Ok(Weight::Number(v as f64))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Weight, A::Error> {
                let mut row = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    row.push(x);
                }
                Ok(Weight::Row(row))
            }
        }
        d.deserialize_any(V)
    }
}

/// `anthropometry`: defaults for the segments of every link.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AnthropometryDesc {
    pub table: Option<String>,
    pub method: Option<String>,
}

/// One entry of `links`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LinkDesc {
    pub name: String,
    pub parent: Option<String>,
    pub joint: JointDesc,
    pub inertial: Option<InertialDesc>,
    pub segments: Option<Vec<SegmentUseDesc>>,
}

/// One entry of `links[i].segments`: an anatomical segment carried by the link.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SegmentUseDesc {
    pub name: String,
    pub side: Option<String>,
    pub method: Option<String>,
    pub proximal: Option<[Length; 3]>,
    pub axis: [f64; 3],
    pub lateral: Option<[f64; 3]>,
    pub separation: Option<Length>,
}

/// `links[i].joint`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointDesc {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: JointType,
    pub origin: Option<OriginDesc>,
    pub axis: Option<[f64; 3]>,
    pub dh: Option<DhDesc>,
    pub mdh: Option<DhDesc>,
}

/// `links[i].joint.type`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum JointType {
    Revolute,
    Prismatic,
    Fixed,
}

/// `links[i].joint.origin`: URDF-style placement.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OriginDesc {
    pub xyz: [Length; 3],
    pub rpy: Option<[Angle; 3]>,
}

/// `links[i].joint.dh` or `.mdh`: one row of a Denavit–Hartenberg table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DhDesc {
    pub a: f64,
    pub alpha: Angle,
    pub d: f64,
    pub theta: Angle,
}

/// `links[i].inertial`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InertialDesc {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia: InertiaDesc,
}

/// `links[i].inertial.inertia`: about the centre of mass, link-frame axes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InertiaDesc {
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub ixy: Option<f64>,
    pub ixz: Option<f64>,
    pub iyz: Option<f64>,
}

/// One entry of `frames`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FrameDesc {
    pub name: String,
    pub link: String,
    pub xyz: Option<[Length; 3]>,
    pub rpy: Option<[Angle; 3]>,
}

/// A length as written: a number of metres, or a string naming patient quantities
/// (`shank.length`, `-0.5 * hip_width`) that `validate` evaluates.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Length {
    Metres(f64),
    Text(String),
}

impl<'de> Deserialize<'de> for Length {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Length, D::Error> {
        deserializer
            .deserialize_any(NumberOrText(
                "a length: a number of metres or a string like `shank.length` or `-0.5 * hip_width`",
            ))
            .map(|a| match a {
                Angle::Radians(v) => Length::Metres(v),
                Angle::Text(s) => Length::Text(s),
            })
    }
}

/// An angle as written: a number of radians, or a string with a unit (`90 deg`,
/// `1.5 rad`) that `validate` parses (so that every bad angle of a file is reported).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Angle {
    Radians(f64),
    Text(String),
}

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Angle, D::Error> {
        deserializer.deserialize_any(NumberOrText(
            "an angle: a number of radians or a string like `90 deg` or `1.5 rad`",
        ))
    }
}

/// Reads a number or a string (what it expects, for messages).
struct NumberOrText(&'static str);

impl<'de> Visitor<'de> for NumberOrText {
    type Value = Angle;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Angle, E> {
        Ok(Angle::Radians(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Angle, E> {
        Ok(Angle::Radians(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Angle, E> {
        Ok(Angle::Radians(v as f64))
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Angle, E> {
        Ok(Angle::Radians(v as f64))
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Angle, E> {
        Ok(Angle::Radians(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Angle, E> {
        Ok(Angle::Text(v.to_string()))
    }
}
