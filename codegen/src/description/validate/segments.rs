//! Segments a link takes from the patient: the anthropometry defaults, each
//! `links[i].segments` entry placed in the link frame, and the check that their sum is a
//! rigid body.

use super::super::schema::{ModelFile, SegmentUseDesc};
use super::values::fmt_number;
use super::{
    Checker, PartBody, PartLine, SegmentUse, Side, DEFINITE_TOLERANCE, TRIANGLE_TOLERANCE,
};
use crate::anthropometry::{
    principal_moments, Body, MassDistribution, Method, Segment, TableChoice,
};

impl<'a> Checker<'a> {
    /// The patient's body; without one, reports (once) that the model needs a patient.
    pub(super) fn body_or_report(&mut self, path: &str) -> Option<&'a Body> {
        if let Some(body) = self.patient.body {
            return Some(body);
        }
        if !self.patient.given && !self.patient_missing_reported {
            self.patient_missing_reported = true;
            let d = self
                .at_value(path, "this model takes dimensions from a patient, and none is given")
                .with_label("expected a patient for this value")
                .with_help("pass `--patient PATIENT.yaml`, or name a default with `patient: ../patients/<name>.yaml` in the model file");
            self.push(d);
        }
        None
    }

    pub(super) fn anthropometry_defaults(&mut self, m: &ModelFile) {
        let Some(a) = &m.anthropometry else { return };
        if let Some(t) = &a.table {
            if TableChoice::parse(t).is_none() {
                let names = TableChoice::ALL.map(TableChoice::as_str);
                let d = self
                    .at_value(
                        "anthropometry.table",
                        format!("unknown regression table `{t}`"),
                    )
                    .with_label(format!("expected one of {}", names.join(", ")));
                self.push(d);
            }
        }
        if let Some(method) = &a.method {
            match Method::parse(method) {
                Some(method) => self.default_method = method,
                None => self.unknown_method("anthropometry.method", method),
            }
        }
    }

    pub(super) fn unknown_method(&mut self, path: &str, method: &str) {
        let names = Method::ALL.map(Method::as_str);
        let d = self
            .at_value(path, format!("unknown anthropometry method `{method}`"))
            .with_label(format!("expected one of {}", names.join(", ")))
            .with_help("regression: the table alone; geometry: solids at body density; hanavan: regression mass with the solid's shape");
        self.push(d);
    }

    /// The link's own inertial data joined with its segments'.
    pub(super) fn with_segments(
        &mut self,
        p: &str,
        link: &str,
        uses: &[SegmentUseDesc],
        own: MassDistribution,
    ) -> Option<MassDistribution> {
        let mut parts = vec![own];
        let mut ok = true;
        for (k, u) in uses.iter().enumerate() {
            match self.segment_use(&format!("{p}.segments[{k}]"), link, u) {
                Some(placed) => parts.extend(placed),
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let joined = MassDistribution::combine(&parts);
        // The anthropometry step should only ever produce real bodies; check as for an
        // `inertial` block, in case a method or a measurement does not.
        let [l1, l2, l3] = principal_moments(&joined.inertia);
        let size = l1.abs() + l2.abs() + l3.abs();
        if joined.mass > 0.0
            && (l1 <= DEFINITE_TOLERANCE * l3.abs() || l3 > l1 + l2 + TRIANGLE_TOLERANCE * size)
        {
            let d = self
                .at_key(&format!("{p}.segments"), "the link's segments give an inertia no rigid body has")
                .with_label(format!(
                    "principal moments {}, {} and {} kg·m²",
                    fmt_number(l1),
                    fmt_number(l2),
                    fmt_number(l3)
                ))
                .with_help("try another `method` for these segments (`exodyn anthropometry` shows where each number comes from)");
            self.push(d);
            return None;
        }
        Some(joined)
    }

    /// One entry of `links[i].segments`, placed in the link frame (one part per side).
    pub(super) fn segment_use(
        &mut self,
        p: &str,
        link: &str,
        u: &SegmentUseDesc,
    ) -> Option<Vec<MassDistribution>> {
        let segment = match Segment::parse(&u.name) {
            Some(s) => Some(s),
            None => {
                let names = Segment::ALL.map(Segment::as_str);
                let help = match self.closest(&u.name, names.iter().copied()) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => format!("segments: {}", names.join(", ")),
                };
                let d = self
                    .at_value(
                        &format!("{p}.name"),
                        format!("unknown segment `{}`", u.name),
                    )
                    .with_label(format!("expected one of {}", names.join(", ")))
                    .with_help(help);
                self.push(d);
                None
            }
        };
        let side = segment.and_then(|s| self.side(p, s, u.side.as_deref()));
        let method = match &u.method {
            None => Some(self.default_method),
            Some(m) => {
                let parsed = Method::parse(m);
                if parsed.is_none() {
                    self.unknown_method(&format!("{p}.method"), m);
                }
                parsed
            }
        };
        let proximal = match &u.proximal {
            Some(x) => self.lengths3(&format!("{p}.proximal"), x),
            None => Some([0.0; 3]),
        };
        let axis = self.direction(&format!("{p}.axis"), &u.axis);
        let lateral = self.direction(
            &format!("{p}.lateral"),
            &u.lateral.unwrap_or([0.0, 1.0, 0.0]),
        );
        let separation = match &u.separation {
            None => Some(0.0),
            Some(s) => {
                let v = self.length(&format!("{p}.separation"), s);
                if v.is_some() && side != Some(Side::Both) {
                    let d = self
                        .at_key(
                            &format!("{p}.separation"),
                            "`separation` needs `side: both`",
                        )
                        .with_label("only two lumped sides are separated")
                        .warning();
                    self.push(d);
                }
                v
            }
        };
        let (segment, side, method, proximal, axis, lateral, separation) = (
            segment?,
            side?,
            method?,
            proximal?,
            axis?,
            lateral?,
            separation?,
        );
        let dot: f64 = axis.iter().zip(&lateral).map(|(a, b)| a * b).sum();
        if dot.abs() > 1e-6 {
            let path = if u.lateral.is_some() {
                format!("{p}.lateral")
            } else {
                format!("{p}.axis")
            };
            let d = self
                .at_collection(&path, "segment `lateral` is not perpendicular to its `axis`")
                .with_label(format!("expected directions at right angles, found cos = {}", fmt_number(dot)))
                .with_help("`axis` runs from the proximal to the distal end; `lateral` is the medio-lateral direction (default `[0, 1, 0]`)");
            self.push(d);
            return None;
        }
        let body = self.body_or_report(&format!("{p}.name"))?;
        let result = match body.segment(segment, method) {
            Ok(r) => r,
            Err(issue) => {
                let d = self.at_value(&format!("{p}.name"), issue.message);
                self.push(d);
                return None;
            }
        };
        // Segment frame columns: x = lateral × axis, y = lateral, z = axis.
        let x = [
            lateral[1] * axis[2] - lateral[2] * axis[1],
            lateral[2] * axis[0] - lateral[0] * axis[2],
            lateral[0] * axis[1] - lateral[1] * axis[0],
        ];
        let rotation = [0, 1, 2].map(|i| [x[i], lateral[i], axis[i]]);
        let offsets: &[f64] = if side == Side::Both {
            &[-0.5, 0.5]
        } else {
            &[0.0]
        };
        let rotate =
            |v: [f64; 3]| [0, 1, 2].map(|i| (0..3).map(|k| rotation[i][k] * v[k]).sum::<f64>());
        let lines = body.flow_lines(segment);
        let mut placed = Vec::with_capacity(offsets.len());
        for f in offsets {
            let origin = [0, 1, 2].map(|i| proximal[i] + f * separation * lateral[i]);
            let part = result.distribution.moved(&rotation, origin);
            let label = match side {
                Side::Midline => segment.as_str().to_string(),
                Side::Both if *f < 0.0 => format!("{} (right)", segment.as_str()),
                Side::Both => format!("{} (left)", segment.as_str()),
                s => format!("{} ({})", segment.as_str(), s.as_str()),
            };
            self.hydro_parts.bodies.push(PartBody {
                link: link.to_string(),
                name: label.clone(),
                mass: part.mass,
                volume: result.volume,
                centre: part.com,
            });
            for line in &lines {
                let start = rotate(line.start);
                self.hydro_parts.lines.push(PartLine {
                    link: link.to_string(),
                    name: if line.segment == segment {
                        label.clone()
                    } else {
                        format!("{label}: {}", line.segment.as_str())
                    },
                    start: [0, 1, 2].map(|i| start[i] + origin[i]),
                    direction: rotate(line.direction),
                    length: line.length,
                    width: line.width,
                });
            }
            placed.push(part);
        }
        self.uses.push(SegmentUse {
            link: link.to_string(),
            side,
            mass: result.distribution.mass * offsets.len() as f64,
            result,
        });
        Some(placed)
    }

    pub(super) fn side(&mut self, p: &str, segment: Segment, side: Option<&str>) -> Option<Side> {
        let path = format!("{p}.side");
        match (segment.is_bilateral(), side) {
            (false, None) => Some(Side::Midline),
            (false, Some(_)) => {
                let d = self
                    .at_value(&path, format!("the {} has no sides", segment.as_str()))
                    .with_label("expected no `side` for a midline segment")
                    .with_help("remove `side`");
                self.push(d);
                None
            }
            (true, Some("left")) => Some(Side::Left),
            (true, Some("right")) => Some(Side::Right),
            (true, Some("both")) => Some(Side::Both),
            (true, other) => {
                let found = other.map_or("nothing".to_string(), |s| format!("`{s}`"));
                let d = if other.is_some() {
                    self.at_value(&path, format!("unknown side {found}"))
                } else {
                    self.at_key(
                        &format!("{p}.name"),
                        format!("the {} needs a `side`", segment.as_str()),
                    )
                };
                let d = d
                    .with_label(format!(
                        "expected `side: left`, `right` or `both`, found {found}"
                    ))
                    .with_help(
                        "`both` lumps the two sides into this link (masses and inertias summed)",
                    );
                self.push(d);
                None
            }
        }
    }
}
