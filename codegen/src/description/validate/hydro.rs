//! `hydrodynamics:`: the water, the drag lines and buoyant volumes of the immersed links
//! (from their segments' solids, or given by hand), and the sub-models to derive. Every
//! geometric value ends in the link frames of the assembled model.

use std::collections::BTreeSet;

use super::super::model::{
    BaseMotion, BuoyantBody, DragLine, Hydrodynamics, Link, Pose, SubModelSpec, VolumeSource,
    SEGMENT_DRAG_COEFFICIENT, WATER_DENSITY, WATER_KINEMATIC_VISCOSITY,
};
use super::super::schema::{HydroDesc, ModelFile, Width};
use super::values::fmt_number;
use super::Checker;
use crate::anthropometry::BODY_DENSITY;
use crate::text;

impl Checker<'_> {
    /// A number in `[lo, hi]` (`lo` excluded when `open`), else an error naming `what`.
    fn within(
        &mut self,
        path: &str,
        v: f64,
        (lo, hi, open): (f64, f64, bool),
        what: &str,
        unit: &str,
    ) -> Option<f64> {
        let ok = v.is_finite() && v <= hi && if open { v > lo } else { v >= lo };
        if ok {
            return Some(v);
        }
        let low = if open {
            format!("above {}", fmt_number(lo))
        } else {
            format!("from {}", fmt_number(lo))
        };
        let d = self
            .at_value(path, format!("{what} is out of range"))
            .with_label(format!(
                "expected {what} {low} to {}{unit}, found {}",
                fmt_number(hi),
                fmt_number(v)
            ));
        self.push(d);
        None
    }

    /// A width: constant, or `[start, end]`, each above 0 and at most 2 m.
    fn width(&mut self, path: &str, w: &Width) -> Option<[f64; 2]> {
        let ends = match w {
            Width::Constant(x) => vec![*x, *x],
            Width::Ends(v) if v.len() == 2 => v.clone(),
            Width::Ends(v) => {
                let d = self
                    .at_collection(path, "a width has one or two values")
                    .with_label(format!(
                        "expected a width in metres or [start, end], found {} values",
                        v.len()
                    ));
                self.push(d);
                return None;
            }
        };
        let a = self.within(path, ends[0], (0.0, 2.0, true), "width", " m");
        if matches!(w, Width::Constant(_)) {
            return a.map(|a| [a, a]);
        }
        let b = self.within(path, ends[1], (0.0, 2.0, true), "width", " m");
        Some([a?, b?])
    }

    /// The `hydrodynamics` section of `m` for the assembled `links` (`distal`: each
    /// model link's classic-DH transform from its declared frame, if any).
    pub(super) fn hydrodynamics(
        &mut self,
        m: &ModelFile,
        links: &[Link],
        distal: &[Option<Pose>],
    ) -> Option<Option<Hydrodynamics>> {
        let Some(h) = &m.hydrodynamics else {
            return Some(None);
        };
        let p = "hydrodynamics";
        let water_density = self.within(
            &format!("{p}.water_density"),
            h.water_density.unwrap_or(WATER_DENSITY),
            (1.0, 2000.0, false),
            "water density",
            " kg/m³",
        );
        let kinematic_viscosity = self.within(
            &format!("{p}.kinematic_viscosity"),
            h.kinematic_viscosity.unwrap_or(WATER_KINEMATIC_VISCOSITY),
            (0.0, 1e-2, true),
            "kinematic viscosity",
            " m²/s",
        );
        let body_density = self.within(
            &format!("{p}.body_density"),
            h.body_density.unwrap_or(BODY_DENSITY),
            (100.0, 3000.0, false),
            "body density",
            " kg/m³",
        );
        let default_cd = self.within(
            &format!("{p}.drag_coefficient"),
            h.drag_coefficient.unwrap_or(SEGMENT_DRAG_COEFFICIENT),
            (0.0, 5.0, false),
            "drag coefficient",
            "",
        );
        let volume = match h.volume.as_deref() {
            None | Some("solids") => Some(VolumeSource::Solids),
            Some("density") => Some(VolumeSource::Density),
            Some(other) => {
                let d = self
                    .at_value(
                        &format!("{p}.volume"),
                        format!("unknown volume source `{}`", text::bounded(other, 40)),
                    )
                    .with_label("expected `solids` (each segment's solid) or `density` (mass / body_density)");
                self.push(d);
                None
            }
        };
        let index = |name: &str| links.iter().position(|l| l.name == name);
        let names: Vec<&str> = links.iter().map(|l| l.name.as_str()).collect();
        let immersed: Option<BTreeSet<usize>> = match &h.immersed {
            None => Some((0..links.len()).collect()),
            Some(list) => {
                let mut set = BTreeSet::new();
                let mut ok = true;
                for (i, name) in list.iter().enumerate() {
                    match index(name) {
                        Some(k) => {
                            set.insert(k);
                        }
                        None => {
                            self.unknown_link(&format!("{p}.immersed[{i}]"), name, &names, false);
                            ok = false;
                        }
                    }
                }
                ok.then_some(set)
            }
        };
        // Carry on past a bad setting (with its default) so that every error is reported.
        let settings_ok = water_density.is_some()
            && kinematic_viscosity.is_some()
            && body_density.is_some()
            && default_cd.is_some()
            && volume.is_some()
            && immersed.is_some();
        let water_density = water_density.unwrap_or(WATER_DENSITY);
        let kinematic_viscosity = kinematic_viscosity.unwrap_or(WATER_KINEMATIC_VISCOSITY);
        let body_density = body_density.unwrap_or(BODY_DENSITY);
        let default_cd = default_cd.unwrap_or(SEGMENT_DRAG_COEFFICIENT);
        let volume = volume.unwrap_or(VolumeSource::Solids);
        let immersed = immersed.unwrap_or_else(|| (0..links.len()).collect());
        // The segments' parts, in model link frames.
        let into_link = |k: usize, point: [f64; 3]| match distal.get(k).copied().flatten() {
            Some(d) => d.apply(point),
            None => point,
        };
        let rotate_into = |k: usize, v: [f64; 3]| match distal.get(k).copied().flatten() {
            Some(d) => d.rotate(v),
            None => v,
        };
        // Buoyant volumes: with `density`, every immersed link's mass at ρ_b about its
        // centre of mass; with `solids`, each segment's solid (its mass at ρ_b where it
        // has none; links without segments are not buoyant).
        let mut bodies = Vec::new();
        match volume {
            VolumeSource::Density => {
                for (k, l) in links.iter().enumerate() {
                    if immersed.contains(&k) && l.inertial.mass > 0.0 {
                        bodies.push(BuoyantBody {
                            link: k,
                            name: l.name.clone(),
                            volume: l.inertial.mass / body_density,
                            centre: l.inertial.com,
                        });
                    }
                }
            }
            VolumeSource::Solids => {
                for part in &self.hydro_parts.bodies {
                    let Some(k) = index(&part.link) else { continue };
                    if !immersed.contains(&k) || part.mass <= 0.0 {
                        continue;
                    }
                    bodies.push(BuoyantBody {
                        link: k,
                        name: part.name.clone(),
                        volume: part.volume.unwrap_or(part.mass / body_density),
                        centre: into_link(k, part.centre),
                    });
                }
            }
        }
        let mut lines = Vec::new();
        for part in &self.hydro_parts.lines {
            let Some(k) = index(&part.link) else { continue };
            if !immersed.contains(&k) {
                continue;
            }
            lines.push(DragLine {
                link: k,
                name: part.name.clone(),
                start: into_link(k, part.start),
                direction: rotate_into(k, part.direction),
                length: part.length,
                width: part.width,
                coefficient: default_cd,
            });
        }
        // Per-link settings: a coefficient, a width, or a line by hand.
        let mut ok = settings_ok;
        for (name, desc) in h.links.iter().flatten() {
            let lp = format!("{p}.links.{name}");
            let Some(k) = index(name) else {
                self.unknown_link(&lp, name, &names, true);
                ok = false;
                continue;
            };
            let cd = match desc.drag_coefficient {
                Some(c) => self.within(
                    &format!("{lp}.drag_coefficient"),
                    c,
                    (0.0, 5.0, false),
                    "drag coefficient",
                    "",
                ),
                None => Some(default_cd),
            };
            let width = match &desc.width {
                Some(w) => self.width(&format!("{lp}.width"), w).map(Some),
                None => Some(None),
            };
            let line = match &desc.line {
                None => Some(None),
                Some(l) => {
                    let from = self.lengths3(&format!("{lp}.line.from"), &l.from);
                    let to = self.lengths3(&format!("{lp}.line.to"), &l.to);
                    let w = self.width(&format!("{lp}.line.width"), &l.width);
                    match (from, to, w) {
                        (Some(a), Some(b), Some(w)) => {
                            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                            if len > 1e-6 {
                                Some(Some((a, d.map(|x| x / len), len, w)))
                            } else {
                                let d = self
                                    .at_key(
                                        &format!("{lp}.line"),
                                        "a drag line needs two distinct ends",
                                    )
                                    .with_label(
                                        "expected `from` and `to` at least a micrometre apart",
                                    );
                                self.push(d);
                                None
                            }
                        }
                        _ => None,
                    }
                }
            };
            let (Some(cd), Some(width), Some(line)) = (cd, width, line) else {
                ok = false;
                continue;
            };
            if let Some((start, direction, length, w)) = line {
                lines.retain(|l| l.link != k);
                lines.push(DragLine {
                    link: k,
                    name: format!("{name} (line)"),
                    start: into_link(k, start),
                    direction: rotate_into(k, direction),
                    length,
                    width: w,
                    coefficient: cd,
                });
            }
            for l in lines.iter_mut().filter(|l| l.link == k) {
                l.coefficient = cd;
                if let Some(w) = width {
                    l.width = w;
                }
            }
        }
        let sub_models = self.sub_models(h, links, &names);
        if !ok {
            return None;
        }
        lines.sort_by_key(|l| l.link);
        bodies.sort_by_key(|b| b.link);
        Some(Some(Hydrodynamics {
            water_density,
            kinematic_viscosity,
            body_density,
            volume,
            lines,
            bodies,
            sub_models: sub_models?,
        }))
    }

    /// An unknown link named at `path` (a value, or a mapping key when `key`).
    fn unknown_link(&mut self, path: &str, name: &str, names: &[&str], key: bool) {
        let help = match self.closest(name, names.iter().copied()) {
            Some(near) => format!("did you mean `{near}`?"),
            None => format!("the links are {}", names.join(", ")),
        };
        let message = format!("unknown link `{}`", text::bounded(name, 64));
        let d = if key {
            self.at_key(path, message)
        } else {
            self.at_value(path, message)
        };
        let d = d
            .with_label("expected a link of this model")
            .with_help(help);
        self.push(d);
    }

    /// `hydrodynamics.sub_models`: names, ends, base motion; the chain itself is checked
    /// when derived.
    fn sub_models(
        &mut self,
        h: &HydroDesc,
        links: &[Link],
        names: &[&str],
    ) -> Option<Vec<SubModelSpec>> {
        let mut out = Vec::new();
        let mut ok = true;
        for (name, desc) in h.sub_models.iter().flatten() {
            let p = format!("hydrodynamics.sub_models.{name}");
            let reserved = text::is_keyword(name)
                || text::is_reserved_model_name(name)
                || name == "lqr"
                || name.starts_with('_');
            if !text::is_identifier(name) || reserved {
                let d = self
                    .at_key(&p, format!("sub-model name `{}` cannot be used", text::bounded(name, 40)))
                    .with_label("expected an identifier that is not a keyword, `lqr` or a reserved name (it names a generated module)");
                self.push(d);
                ok = false;
            }
            let base = links.iter().position(|l| l.name == desc.base);
            let tip = links.iter().position(|l| l.name == desc.tip);
            if base.is_none() {
                self.unknown_link(&format!("{p}.base"), &desc.base, names, false);
            }
            if tip.is_none() {
                self.unknown_link(&format!("{p}.tip"), &desc.tip, names, false);
            }
            let base_motion = match desc.base_motion.as_deref() {
                None | Some("fixed") => Some(BaseMotion::Fixed),
                Some("planar") => Some(BaseMotion::Planar),
                Some(other) => {
                    let d = self
                        .at_value(
                            &format!("{p}.base_motion"),
                            format!("unknown base motion `{}`", text::bounded(other, 40)),
                        )
                        .with_label("expected `fixed` (the base stays where the zero pose puts it) or `planar` (base_x, base_z, base_pitch given at run time)");
                    self.push(d);
                    None
                }
            };
            match (base, tip, base_motion) {
                (Some(b), Some(t), Some(motion)) if b != t => out.push(SubModelSpec {
                    name: name.clone(),
                    base: b,
                    tip: t,
                    base_motion: motion,
                }),
                (Some(b), Some(t), Some(_)) if b == t => {
                    let d = self
                        .at_value(&format!("{p}.tip"), "a sub-model's tip is its base")
                        .with_label("expected the last link of a chain that starts at `base`");
                    self.push(d);
                    ok = false;
                }
                _ => ok = false,
            }
        }
        ok.then_some(out)
    }
}
