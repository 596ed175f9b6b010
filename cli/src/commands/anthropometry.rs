//! The anthropometry report of `exodyn anthropometry`: per segment a model's links carry,
//! the method, length, mass, centre of mass and principal inertias, with the source of
//! each number; the totals against the body mass; every estimated measurement.

use serde_json::{json, Value};

use exodyn_codegen::anthropometry::{Body, Method, Segment};
use exodyn_codegen::description::{Anthropometry, Loaded, Side};
use exodyn_codegen::text::number as fmt;

/// The whole body (head, trunk, both arms and legs) by each method: `(method, mass)`.
fn whole_body(body: &Body) -> Vec<(Method, f64)> {
    Method::ALL
        .into_iter()
        .filter_map(|m| {
            let mut total = 0.0;
            for s in Segment::ALL.into_iter().filter(|s| *s != Segment::Hat) {
                let count = if s.is_bilateral() { 2.0 } else { 1.0 };
                total += count * body.segment(s, m).ok()?.distribution.mass;
            }
            Some((m, total))
        })
        .collect()
}

/// The report as text, or `None` when the model takes nothing from a patient.
pub fn table(loaded: &Loaded) -> Option<String> {
    let a = loaded.anthropometry.as_ref()?;
    let p = &a.body.patient;
    let mut out = String::new();
    out.push_str(&format!(
        "model {} for patient {} ({}): {}, {} m, {} kg; table {}\n\n",
        loaded.model.name,
        p.name,
        exodyn_codegen::text::one_line(&a.patient.source),
        p.sex.as_str(),
        fmt(p.height),
        fmt(p.mass),
        table_name(a)
    ));
    out.push_str(
        "Per segment, one side. Segment frame: origin at the proximal end (the cranial end for head\n\
         and trunk, the hips for the HAT), z along the segment, y medio-lateral. COM is the distance\n\
         from that origin; inertias are principal moments about the COM.\n\n",
    );
    let header = [
        "link",
        "segment",
        "side",
        "method",
        "length m",
        "mass kg",
        "COM m",
        "Ixx kg·m²",
        "Iyy kg·m²",
        "Izz kg·m²",
    ];
    let rows: Vec<[String; 10]> = a
        .uses
        .iter()
        .map(|u| {
            let d = &u.result.distribution;
            [
                u.link.clone(),
                u.result.segment.as_str().to_string(),
                side_name(u.side).to_string(),
                u.result.method.as_str().to_string(),
                fixed(u.result.length, 4),
                fixed(d.mass, 3),
                fixed(d.com[2], 4),
                fixed(d.inertia[0][0], 5),
                fixed(d.inertia[1][1], 5),
                fixed(d.inertia[2][2], 5),
            ]
        })
        .collect();
    let mut widths = header.map(|h| h.chars().count());
    for r in &rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| -> String {
        let mut s = String::new();
        for (i, (c, w)) in cells.iter().zip(widths).enumerate() {
            let pad = w - c.chars().count();
            if i < 4 {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
            s.push_str("  ");
        }
        s.trim_end().to_string() + "\n"
    };
    out.push_str(&line(&header.map(String::from)));
    for r in &rows {
        out.push_str(&line(r));
    }
    let total: f64 = a.uses.iter().map(|u| u.mass).sum();
    let diff = total - p.mass;
    out.push_str(&format!(
        "\nsegments in the model: {} kg (both sides counted where lumped); body mass {} kg; difference {} kg ({} %)\n",
        fixed(total, 3),
        fmt(p.mass),
        signed(diff, 3),
        signed(100.0 * diff / p.mass, 2)
    ));
    out.push_str(&format!(
        "model total mass (links with their own inertial data included): {} kg\n",
        fixed(loaded.model.total_mass(), 3)
    ));
    out.push_str("\nwhole body (head, trunk, both arms and legs) by each method:\n");
    for (method, mass) in whole_body(&a.body) {
        let diff = mass - p.mass;
        out.push_str(&format!(
            "  {:<10} {} kg; difference {} kg ({} %)\n",
            method.as_str(),
            fixed(mass, 3),
            signed(diff, 3),
            signed(100.0 * diff / p.mass, 2)
        ));
    }
    out.push_str("\nsources:\n");
    for u in &a.uses {
        out.push_str(&format!(
            "  {} ({}): mass: {}; COM: {}; inertia: {}\n",
            u.link,
            u.result.segment.as_str(),
            u.result.mass_source,
            u.result.com_source,
            u.result.inertia_source
        ));
    }
    out.push_str("\nbody distances:\n");
    for (name, v) in a.distances() {
        out.push_str(&format!(
            "  {name} = {} m ({})\n",
            fixed(v.value, 4),
            v.source
        ));
    }
    let estimates = a.estimates();
    out.push_str(&format!(
        "\nestimated measurements ({}):\n",
        estimates.len()
    ));
    for (field, value, rule) in estimates {
        out.push_str(&format!("  {field} = {} m ({rule})\n", fixed(value, 4)));
    }
    Some(out)
}

/// The report as JSON, or `None` when the model takes nothing from a patient.
pub fn json(loaded: &Loaded) -> Option<String> {
    let a = loaded.anthropometry.as_ref()?;
    let p = &a.body.patient;
    let segments: Vec<Value> = a
        .uses
        .iter()
        .map(|u| {
            let d = &u.result.distribution;
            json!({
                "link": u.link,
                "segment": u.result.segment.as_str(),
                "side": side_name(u.side),
                "method": u.result.method.as_str(),
                "length": u.result.length,
                "mass": d.mass,
                "link_mass": u.mass,
                "com": d.com,
                "principal_inertia": [d.inertia[0][0], d.inertia[1][1], d.inertia[2][2]],
                "volume": u.result.volume,
                "sources": {
                    "mass": u.result.mass_source,
                    "com": u.result.com_source,
                    "inertia": u.result.inertia_source,
                },
            })
        })
        .collect();
    let total: f64 = a.uses.iter().map(|u| u.mass).sum();
    let estimates: Vec<Value> = a
        .estimates()
        .into_iter()
        .map(|(field, value, rule)| json!({ "field": field, "value": value, "rule": rule }))
        .collect();
    let distances: serde_json::Map<String, Value> = a
        .distances()
        .into_iter()
        .map(|(k, v)| {
            (
                k.to_string(),
                json!({ "value": v.value, "source": v.source }),
            )
        })
        .collect();
    let value = json!({
        "model": loaded.model.name,
        "patient": {
            "name": p.name,
            "file": a.patient.source,
            "sha256": a.patient.sha256,
            "sex": p.sex.as_str(),
            "age": p.age,
            "height": p.height,
            "mass": p.mass,
        },
        "table": table_name(a),
        "segments": segments,
        "totals": {
            "segments_mass": total,
            "body_mass": p.mass,
            "difference": total - p.mass,
            "model_mass": loaded.model.total_mass(),
        },
        "whole_body": whole_body(&a.body)
            .into_iter()
            .map(|(m, mass)| (m.as_str().to_string(), json!(mass)))
            .collect::<serde_json::Map<String, Value>>(),
        "distances": distances,
        "estimated": estimates,
    });
    serde_json::to_string_pretty(&value).ok().map(|s| s + "\n")
}

fn table_name(a: &Anthropometry) -> String {
    let t = a.body.table;
    match t.sex {
        Some(s) => format!("{} ({})", t.id, s.as_str()),
        None => t.id.to_string(),
    }
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Midline => "-",
        s => s.as_str(),
    }
}

fn fixed(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn signed(x: f64, digits: usize) -> String {
    let s = fixed(x, digits);
    if s.starts_with('-') || s.chars().all(|c| c == '0' || c == '.') {
        s
    } else {
        format!("+{s}")
    }
}
