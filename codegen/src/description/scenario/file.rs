//! The scenario file's serde types: the YAML as written, unknown fields rejected.

use std::collections::BTreeMap;

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

use crate::description::schema::Angle;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    pub(super) name: String,
    pub(super) title: Option<String>,
    pub(super) kind: String,
    pub(super) model: String,
    pub(super) patient: Option<String>,
    pub(super) duration: f64,
    pub(super) control_rate: Option<f64>,
    pub(super) substeps: Option<u32>,
    pub(super) output_rate: Option<f64>,
    pub(super) figures: Option<BTreeMap<String, String>>,
    pub(super) balance: Option<BalanceDesc>,
    pub(super) aquatic: Option<super::aquatic::AquaticDesc>,
    pub(super) standing: Option<super::standing::StandingDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BalanceDesc {
    pub(super) authority: Option<f64>,
    pub(super) alpha: Option<Vec<f64>>,
    pub(super) beta: Option<f64>,
    pub(super) learning: Option<f64>,
    pub(super) learning_scope: Option<String>,
    pub(super) reaction_delay: Option<f64>,
    pub(super) legs: Option<Vec<u32>>,
    pub(super) saturation: Option<SaturationDesc>,
    pub(super) push: Option<PushDesc>,
    pub(super) plant: Option<PlantDesc>,
    pub(super) limits: Option<LimitsDesc>,
    pub(super) sweep: Option<SweepDesc>,
    pub(super) report: Option<ReportDesc>,
    pub(super) slot: Option<SlotDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SaturationDesc {
    pub(super) limit: f64,
    pub(super) scope: Option<String>,
    pub(super) per: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PushDesc {
    pub(super) start: f64,
    pub(super) duration: f64,
    pub(super) force: f64,
    pub(super) direction: String,
    pub(super) at: Option<String>,
    pub(super) model: Option<String>,
    pub(super) ankle: Option<AnkleDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnkleDesc {
    pub(super) sagittal: String,
    pub(super) coronal: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlantDesc {
    pub(super) mass: Option<f64>,
    pub(super) inertia: Option<f64>,
    pub(super) com: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LimitsDesc {
    pub(super) lean_anterior: Option<Angle>,
    pub(super) lean_posterior: Option<Angle>,
    pub(super) lean_lateral: Option<Angle>,
    pub(super) hyperextension: Option<HyperextensionDesc>,
    pub(super) divergence: Option<Angle>,
    pub(super) range: Option<BTreeMap<String, Vec<Angle>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HyperextensionDesc {
    pub(super) joint: String,
    pub(super) beyond: Angle,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SweepDesc {
    pub(super) authority: Option<Vec<f64>>,
    pub(super) direction: Option<Vec<String>>,
    pub(super) plant: Option<PlantSweep>,
    pub(super) saturation: Option<Vec<f64>>,
    pub(super) saturation_variant: Option<Vec<String>>,
    pub(super) families: Option<BTreeMap<String, SweepDesc>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ReportDesc {
    pub(super) thesis_tables: Option<bool>,
    pub(super) return_time: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SlotDesc {
    pub(super) period: f64,
    pub(super) amplitude: BTreeMap<String, Angle>,
}

/// `sweep.plant`: a keyword or a list of `[mass, inertia, com]` factors.
#[derive(Debug)]
pub(super) enum PlantSweep {
    Keyword(String),
    List(Vec<Vec<f64>>),
}

impl<'de> Deserialize<'de> for PlantSweep {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PlantSweep;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "`permutations`, `permutations27` or a list of [mass, inertia, com] factors",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<PlantSweep, E> {
                Ok(PlantSweep::Keyword(v.to_string()))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<PlantSweep, A::Error> {
                let mut rows = Vec::new();
                while let Some(row) = seq.next_element::<Vec<f64>>()? {
                    rows.push(row);
                }
                Ok(PlantSweep::List(rows))
            }
        }
        d.deserialize_any(V)
    }
}
