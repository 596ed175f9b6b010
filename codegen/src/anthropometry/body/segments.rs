//! Inertial data of a body's segments: by regression, by Hanavan's uniform solids, or
//! by the hybrid, and the HAT as a union of parts (module docs of `body`).

use super::*;

impl Body {
    // ----- inertial data ----------------------------------------------------------------

    pub(super) fn solid(&self, segment: Segment, dims: &Dimensions) -> Option<Solid> {
        let l = dims.length.value;
        let [p, q] = [&dims.cross_section[0].value, &dims.cross_section[1].value];
        Some(match shape(segment) {
            Shape::Frustum => Solid::circular_frustum(l, *p, *q),
            Shape::Ellipsoid => Solid::Ellipsoid {
                semi_axes: [*p, *p, l / 2.0],
            },
            Shape::EllipticalCylinder => Solid::EllipticalFrustum {
                length: l,
                base: (q / 2.0, p / 2.0),
                top: (q / 2.0, p / 2.0),
            },
            Shape::Union => return None,
        })
    }

    /// A segment's mass, centre of mass and inertia by `method`, in its segment frame.
    ///
    /// # Errors
    ///
    /// When the segment's solid has no volume (reported by [`Body::new`] already, so only
    /// for a body built otherwise).
    pub fn segment(&self, segment: Segment, method: Method) -> Result<SegmentInertia, Issue> {
        if segment == Segment::Hat {
            return self.hat(method);
        }
        let dims = self.dimensions.get(&segment).ok_or_else(|| Issue {
            field: String::new(),
            message: format!("no dimensions for the {}", segment.as_str()),
            help: None,
            error: true,
        })?;
        let l = dims.length.value;
        let (row, table) = self.row(segment);
        let table_name = self.table_name(table);
        match method {
            Method::Regression => {
                let mass = row.mass_fraction * self.patient.mass;
                let own = self.defining_length(segment)?;
                let (radii, radii_source) = self.radii(segment, own.length);
                let diagonal = radii.map(|r| mass * (r * own.length).powi(2));
                let of_what = |what: &str| match &own.rule {
                    Some(rule) => {
                        format!("{what} of {} {} m ({rule})", own.landmarks, fmt(own.length))
                    }
                    None => what.to_string(),
                };
                // Head and trunk frames start at the cranial end whatever the table; a
                // table that measures from the caudal end places the COM in metres from
                // there, along its own length (a measured length follows de Leva's
                // landmarks, not the table's). Elsewhere the COM lies at the fraction of
                // the row's own length from its first landmark, projected onto the axis.
                let (com, com_source) = if self.caudal_first(segment) {
                    let own_length = match own.rule {
                        Some(_) => own.length,
                        None => row.length_fraction * self.patient.height,
                    };
                    let source = match own.rule {
                        Some(_) => of_what(&format!(
                            "{table_name} fraction {} from the caudal end",
                            fmt(row.com_fraction)
                        )),
                        None => format!(
                            "{table_name} fraction {} of its {} m from the caudal end",
                            fmt(row.com_fraction),
                            fmt(own_length)
                        ),
                    };
                    (l - row.com_fraction * own_length, source)
                } else {
                    (
                        own.start + row.com_fraction * own.along,
                        of_what(&format!("{table_name} fraction {}", fmt(row.com_fraction))),
                    )
                };
                let radii_source = match own.rule {
                    Some(_) => of_what(&format!("{radii_source}, as fractions")),
                    None => radii_source,
                };
                Ok(SegmentInertia {
                    segment,
                    method,
                    length: l,
                    distribution: MassDistribution::principal(mass, [0.0, 0.0, com], diagonal),
                    volume: None,
                    mass_source: format!("{table_name} mass fraction {}", fmt(row.mass_fraction)),
                    com_source,
                    inertia_source: radii_source,
                })
            }
            Method::Geometry | Method::Hanavan => {
                let density = self.density(segment);
                let solid = self.solid(segment, dims).ok_or_else(|| Issue {
                    field: String::new(),
                    message: format!("the {} has no solid", segment.as_str()),
                    help: None,
                    error: true,
                })?;
                let props = solid.mass_properties(density).ok_or_else(|| Issue {
                    field: format!("segments.{}", segment.as_str()),
                    message: format!(
                        "the {}'s measurements give a solid of zero volume",
                        segment.as_str()
                    ),
                    help: None,
                    error: true,
                })?;
                let com = match shape(segment) {
                    Shape::Ellipsoid => [0.0, 0.0, l / 2.0],
                    _ => props.com,
                };
                let solid_name = solid_name(segment);
                let geometric =
                    MassDistribution::principal(props.mass, com, props.principal_inertia);
                if method == Method::Geometry {
                    return Ok(SegmentInertia {
                        segment,
                        method,
                        length: l,
                        distribution: geometric,
                        volume: Some(props.volume),
                        mass_source: format!("{solid_name} volume × {} kg/m³", fmt(density)),
                        com_source: solid_name.to_string(),
                        inertia_source: solid_name.to_string(),
                    });
                }
                let mass = row.mass_fraction * self.patient.mass;
                let scale = mass / props.mass;
                let mut distribution = geometric;
                distribution.mass = mass;
                for row in distribution.inertia.iter_mut() {
                    for e in row.iter_mut() {
                        *e *= scale;
                    }
                }
                Ok(SegmentInertia {
                    segment,
                    method,
                    length: l,
                    distribution,
                    volume: Some(props.volume),
                    mass_source: format!("{table_name} mass fraction {}", fmt(row.mass_fraction)),
                    com_source: solid_name.to_string(),
                    inertia_source: format!("{solid_name}, scaled to the regression mass"),
                })
            }
        }
    }

    /// Radii of gyration `[x, y, z]` of the segment frame as fractions of the length, and
    /// their source.
    ///
    /// Radii the table lacks come from de Leva (1996) for the patient's sex, as *ratios*:
    /// with the medio-lateral radius given (Winter), the other two are de Leva's ratios
    /// to de Leva's medio-lateral radius times it, so the three moments keep de Leva's
    /// proportions (a uniformly scaled real body, which satisfies the triangle
    /// inequality); with none given (Winter's trunk), de Leva's radii in metres.
    pub(super) fn radii(&self, segment: Segment, defining: f64) -> ([f64; 3], String) {
        let (row, table) = self.row(segment);
        let own = self.table_name(table);
        let g = row.gyration;
        let given = [g.antero_posterior, g.medio_lateral, g.longitudinal];
        if let [Some(x), Some(y), Some(z)] = given {
            return ([x, y, z], format!("{own} radii of gyration"));
        }
        let fallback_table = tables::de_leva(self.patient.sex);
        let fallback = fallback_table.row(segment).map(|r| r.gyration);
        let dl = fallback.map_or([0.0; 3], |f| {
            [f.antero_posterior, f.medio_lateral, f.longitudinal].map(|r| r.unwrap_or(0.0))
        });
        let names = ["antero-posterior", "medio-lateral", "longitudinal"];
        let borrowed: Vec<&str> = given
            .iter()
            .zip(names)
            .filter(|(r, _)| r.is_none())
            .map(|(_, n)| n)
            .collect();
        let other = self.table_name(fallback_table);
        match given[1] {
            Some(ml) if dl[1] > 0.0 => {
                let scale = ml / dl[1];
                let radii = [0, 1, 2].map(|i| given[i].unwrap_or(dl[i] * scale));
                let source = format!(
                    "{own} radii of gyration; {} in {other}'s proportion to the medio-lateral one",
                    borrowed.join(", ")
                );
                (radii, source)
            }
            _ => {
                // de Leva's radii in metres (for de Leva's length: measured, which
                // follows de Leva's landmarks, or estimated), as fractions of this
                // table's length.
                let dl_length = self.measurements(segment).length.unwrap_or_else(|| {
                    fallback_table
                        .row(segment)
                        .map_or(0.0, |r| r.length_fraction * self.patient.height)
                });
                let to_this = if defining > 0.0 {
                    dl_length / defining
                } else {
                    0.0
                };
                let radii = [0, 1, 2].map(|i| given[i].unwrap_or(dl[i] * to_this));
                let source = format!(
                    "{} radii of gyration of {other} (in metres, for its own segment length); {own} gives none",
                    borrowed.join(", ")
                );
                (radii, source)
            }
        }
    }

    /// Where the HAT's parts start, in the HAT frame (origin at the hip-joint centre):
    /// trunk and head at their cranial ends, each arm's upper arm, forearm and hand
    /// hanging from its shoulder; every part's frame points down from there.
    pub(super) fn hat_parts(&self) -> [(Segment, [f64; 3]); 8] {
        let trunk = self.length(Segment::Trunk).unwrap_or(0.0);
        let head = self.length(Segment::Head).unwrap_or(0.0);
        let shoulder = self
            .distances
            .get("hip_to_shoulder")
            .map_or(0.0, |d| d.value);
        let y = self
            .distances
            .get("shoulder_width")
            .map_or(0.0, |d| d.value)
            / 2.0;
        let upper = self.length(Segment::UpperArm).unwrap_or(0.0);
        let fore = self.length(Segment::Forearm).unwrap_or(0.0);
        let arm = |y: f64| {
            [
                (Segment::UpperArm, [0.0, y, shoulder]),
                (Segment::Forearm, [0.0, y, shoulder - upper]),
                (Segment::Hand, [0.0, y, shoulder - upper - fore]),
            ]
        };
        let [l0, l1, l2] = arm(-y);
        let [r0, r1, r2] = arm(y);
        [
            (Segment::Trunk, [0.0, 0.0, trunk]),
            (Segment::Head, [0.0, 0.0, trunk + head]),
            l0,
            l1,
            l2,
            r0,
            r1,
            r2,
        ]
    }

    /// The HAT: union of its parts (module docs), or Winter's HAT row for regression.
    pub(super) fn hat(&self, method: Method) -> Result<SegmentInertia, Issue> {
        let l = self.length(Segment::Hat).unwrap_or(0.0);
        let down = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
        let mut parts = Vec::new();
        let mut volume = Some(0.0);
        let mut place = |s: Segment, rotation, origin| -> Result<(), Issue> {
            let part = self.segment(s, method)?;
            volume = volume.zip(part.volume).map(|(a, b)| a + b);
            parts.push(part.distribution.moved(rotation, origin));
            Ok(())
        };
        for (part, origin) in self.hat_parts() {
            place(part, &down, origin)?;
        }
        let union = MassDistribution::combine(&parts);
        let parts_note = "union of head, trunk and both arms hanging";
        let sub = |m: Method| -> String {
            match m {
                Method::Regression => format!("{} per part", self.table_name(self.table)),
                Method::Geometry => "solids per part".to_string(),
                Method::Hanavan => "Hanavan per part".to_string(),
            }
        };
        let row = self.table.row(Segment::Hat);
        match (method, row) {
            (Method::Regression, Some(row)) => {
                let table_name = self.table_name(self.table);
                let mass = row.mass_fraction * self.patient.mass;
                // The union's moments scaled to the row's medio-lateral one: the
                // union's proportions, the table's size.
                let radius = |i: usize| (union.inertia[i][i] / union.mass).sqrt() / l;
                let ml = row.gyration.medio_lateral.unwrap_or_else(|| radius(1));
                let scale = if radius(1) > 0.0 { ml / radius(1) } else { 1.0 };
                let diagonal =
                    [radius(0) * scale, ml, radius(2) * scale].map(|r| mass * (r * l).powi(2));
                Ok(SegmentInertia {
                    segment: Segment::Hat,
                    method,
                    length: l,
                    distribution: MassDistribution::principal(
                        mass,
                        [0.0, 0.0, row.com_fraction * l],
                        diagonal,
                    ),
                    volume: None,
                    mass_source: format!("{table_name} mass fraction {}", fmt(row.mass_fraction)),
                    com_source: format!("{table_name} fraction {}", fmt(row.com_fraction)),
                    inertia_source: format!(
                        "{table_name} medio-lateral radius {}; the other two in the proportions of the {parts_note}",
                        fmt(ml)
                    ),
                })
            }
            _ => Ok(SegmentInertia {
                segment: Segment::Hat,
                method,
                length: l,
                distribution: union,
                volume,
                mass_source: format!("sum of head, trunk and both arms, {}", sub(method)),
                com_source: parts_note.to_string(),
                inertia_source: format!("{parts_note}, about its COM (parallel-axis theorem)"),
            }),
        }
    }

    /// Whether the table measures a head or trunk from its caudal end (Winter: from C7–T1
    /// and from the greater trochanter; de Leva measures both from the cranial end).
    pub(super) fn caudal_first(&self, segment: Segment) -> bool {
        let (_, table) = self.row(segment);
        table.id == "winter_2009" && matches!(segment, Segment::Head | Segment::Trunk)
    }
}
