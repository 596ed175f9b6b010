//! SVG figures of a scenario's runs (plotters): family plots of the centre of mass, the
//! joint angles and the torques against time, one curve per run with unstable runs in
//! black, and sagittal and frontal stick figures. Axes carry units, every figure a
//! legend and the paper's figure number in its title.

use std::path::Path;

use plotters::prelude::*;

use crate::balance::Run;

/// A curve: legend label, whether its run was stable, and its points.
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Stable runs are coloured, unstable ones black.
    pub stable: bool,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
}

/// The colour of curve `k` of `n` stable curves: from blue to orange.
fn colour(k: usize, n: usize) -> RGBColor {
    let t = if n <= 1 {
        0.0
    } else {
        k as f64 / (n - 1) as f64
    };
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(31.0, 230.0), lerp(119.0, 120.0), lerp(180.0, 20.0))
}

fn range(curves: &[&Curve], pick: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.points.iter().map(&pick))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    // A flat curve (a joint that does not move, up to rounding) gets a readable range
    // of at least ±1 unit around its value.
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= 1e-9 * scale.max(1.0) {
        let half = (0.1 * scale).max(1.0);
        let mid = if scale < 1e-9 { 0.0 } else { 0.5 * (lo + hi) };
        return (mid - half, mid + half);
    }
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}

/// Draws panels of curves sharing the x axis into `path` (one panel per entry of
/// `panels`: its title and curves).
///
/// # Errors
/// The drawing backend's error, as text.
pub fn panels(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    panels: &[(String, Vec<Curve>)],
) -> Result<(), String> {
    let rows = panels.len().max(1) as u32;
    let height = 120 + 260 * rows;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| e.to_string())?;
    let areas = root.split_evenly((rows as usize, 1));
    for (area, (panel_title, curves)) in areas.iter().zip(panels) {
        let all: Vec<&Curve> = curves.iter().collect();
        let (x0, x1) = range(&all, |p| p.0);
        let (y0, y1) = range(&all, |p| p.1);
        let mut chart = ChartBuilder::on(area)
            .caption(panel_title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        let stable: Vec<&Curve> = curves.iter().filter(|c| c.stable).collect();
        let n_stable = stable.len();
        let mut k = 0;
        let few = curves.len() <= 14;
        let mut unstable_labelled = false;
        for c in curves {
            let style = if c.stable {
                let col = colour(k, n_stable);
                k += 1;
                col.stroke_width(2)
            } else {
                BLACK.stroke_width(1)
            };
            let series = chart
                .draw_series(LineSeries::new(
                    c.points.iter().copied().filter(|p| p.1.is_finite()),
                    style,
                ))
                .map_err(|e| e.to_string())?;
            let label = if few {
                Some(if c.stable {
                    c.label.clone()
                } else {
                    format!("{} (unstable)", c.label)
                })
            } else if !c.stable && !unstable_labelled {
                unstable_labelled = true;
                Some("unstable runs".to_string())
            } else {
                None
            };
            if let Some(label) = label {
                series
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
        if !few && n_stable > 0 {
            let first = colour(0, n_stable);
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(|e| e.to_string())?
                .label(format!(
                    "{n_stable} stable runs (blue → orange in legend order)"
                ))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], first.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// A stick figure of one run: the chain of link origins at each stick sample, projected
/// on the sagittal (`x`–`z`) or frontal (`y`–`z`) plane, coloured from early (blue) to
/// late (orange).
///
/// # Errors
/// The drawing backend's error, as text.
pub fn stick(path: &Path, title: &str, run: &Run, frontal: bool) -> Result<(), String> {
    let root = SVGBackend::new(path, (1000, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let horizontal = if frontal { 1 } else { 0 };
    let points: Vec<(f64, f64)> = run
        .sticks
        .iter()
        .flat_map(|(_, p)| p.iter().map(|o| (o[horizontal], o[2])))
        .collect();
    let top = points.iter().map(|p| p.1).fold(1.0f64, f64::max) + 0.1;
    let half = points.iter().map(|p| p.0.abs()).fold(0.3f64, f64::max) + 0.1;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-half..half, -0.05..top)
        .map_err(|e| e.to_string())?;
    let x_desc = if frontal {
        "y, to the left (m)"
    } else {
        "x, forward (m)"
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("z, up (m)")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    let n = run.sticks.len();
    for (k, (t, origins)) in run.sticks.iter().enumerate() {
        let col = colour(k, n);
        let line: Vec<(f64, f64)> = origins.iter().map(|o| (o[horizontal], o[2])).collect();
        let series = chart
            .draw_series(LineSeries::new(line, col.stroke_width(2)))
            .map_err(|e| e.to_string())?;
        if k == 0 || k + 1 == n {
            series.label(format!("t = {t:.2} s")).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
            });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// A stick-figure snapshot: its time (s) and its segments' end points `(x, z)` (m).
pub type Snapshot = (f64, Vec<[(f64, f64); 2]>);

/// Stick figures of line segments `(x, z)` (m) at successive times, side by side (each
/// snapshot shifted 0.8 m forward of the previous one), coloured from early (blue) to
/// late (orange), each labelled with its time, over the ground.
///
/// # Errors
/// The drawing backend's error, as text.
pub fn segments(path: &Path, title: &str, frames: &[Snapshot]) -> Result<(), String> {
    segments_with_arrows(path, title, frames, &[], &[])
}

/// A force arrow of a snapshot: its kind (an index into the kinds' legend), tail and
/// head `(x, z)` (m).
pub type Arrow = (usize, (f64, f64), (f64, f64));

/// [`segments`] with force arrows: `arrows[k]` are snapshot `k`'s, drawn with
/// arrowheads in the colour of their kind, each kind `(legend, colour)` in the legend.
///
/// # Errors
/// The drawing backend's error, as text.
pub fn segments_with_arrows(
    path: &Path,
    title: &str,
    frames: &[Snapshot],
    arrows: &[Vec<Arrow>],
    kinds: &[(&str, RGBColor)],
) -> Result<(), String> {
    let spacing = 0.8;
    let shifted: Vec<Snapshot> = frames
        .iter()
        .enumerate()
        .map(|(k, (t, segs))| {
            let dx = k as f64 * spacing;
            (
                *t,
                segs.iter()
                    .map(|s| [(s[0].0 + dx, s[0].1), (s[1].0 + dx, s[1].1)])
                    .collect(),
            )
        })
        .collect();
    let shifted_arrows: Vec<Vec<Arrow>> = arrows
        .iter()
        .enumerate()
        .map(|(k, list)| {
            let dx = k as f64 * spacing;
            list.iter()
                .map(|&(kind, a, b)| (kind, (a.0 + dx, a.1), (b.0 + dx, b.1)))
                .collect()
        })
        .collect();
    let heads = shifted_arrows.iter().flatten().flat_map(|(_, a, b)| [a, b]);
    let all = shifted
        .iter()
        .flat_map(|(_, s)| s.iter().flatten())
        .chain(heads);
    let (mut x0, mut x1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, z) in all {
        if x.is_finite() && z.is_finite() {
            (x0, x1, z0, z1) = (x0.min(x), x1.max(x), z0.min(z), z1.max(z));
        }
    }
    if !x0.is_finite() {
        (x0, x1, z0, z1) = (-1.0, 1.0, -1.0, 1.0);
    }
    let width = (x1 - x0 + 0.4).max(1.0);
    let height = z1 - z0 + 0.35;
    let px = 1400u32;
    let py = ((f64::from(px) * height / width) as u32 + 120).clamp(300, 900);
    let root = SVGBackend::new(path, (px, py)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - 0.2)..(x1 + 0.2), (z0 - 0.2)..(z1 + 0.15))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(format!("x, forward (m); snapshots {spacing} m apart"))
        .y_desc("z, up (m)")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(
            [(x0 - 0.2, z0), (x1 + 0.2, z0)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(|e| e.to_string())?
        .label("ground (lowest point drawn)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(120, 120, 120)));
    let n = shifted.len();
    for (k, (t, segs)) in shifted.iter().enumerate() {
        let col = colour(k, n);
        for s in segs {
            chart
                .draw_series(LineSeries::new(s.iter().copied(), col.stroke_width(3)))
                .map_err(|e| e.to_string())?;
        }
        let cx = segs.iter().flatten().map(|p| p.0).sum::<f64>() / (2 * segs.len().max(1)) as f64;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{t:.1} s"),
                (cx - 0.1, z0 - 0.12),
                ("sans-serif", 13),
            )))
            .map_err(|e| e.to_string())?;
    }
    for list in &shifted_arrows {
        for &(kind, a, b) in list {
            let col = kinds.get(kind).map_or(BLACK, |k| k.1);
            let (dx, dz) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dz);
            if len < 1e-9 {
                continue;
            }
            // Arrowhead: two strokes 25° off the shaft, 0.04 m long.
            let (ux, uz) = (dx / len, dz / len);
            let head = |angle: f64| {
                let (s, c) = angle.sin_cos();
                (
                    b.0 - 0.04 * (ux * c - uz * s),
                    b.1 - 0.04 * (ux * s + uz * c),
                )
            };
            let style = col.stroke_width(2);
            chart
                .draw_series(LineSeries::new([a, b], style))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(LineSeries::new([head(0.44), b, head(-0.44)], style))
                .map_err(|e| e.to_string())?;
        }
    }
    for &(label, col) in kinds {
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(|e| e.to_string())?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    for (k, label) in [(0, "first"), (n.saturating_sub(1), "last")] {
        if n == 0 || (k == 0 && label == "last" && n == 1) {
            continue;
        }
        let col = colour(k, n);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(|e| e.to_string())?
            .label(format!("{label} snapshot, t = {:.1} s", shifted[k].0))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}
