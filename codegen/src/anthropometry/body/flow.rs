//! Where a segment meets the water: the lines along which hydrodynamic drag is
//! integrated, each with the width it presents to a flow across it (Kong et al. 2010,
//! SEEDS S7; E10: the element's projected area is the width times its length).

use super::*;

/// A straight line of a segment's solid, in the segment frame, and the width the solid
/// presents to a flow normal to the line in the sagittal (`x`–`z`) plane: its
/// medio-lateral extent, varying linearly from `width[0]` at `start` to `width[1]` at
/// the far end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowLine {
    /// Which solid (the segment itself, or a part of the HAT).
    pub segment: Segment,
    /// The line's first point (m).
    pub start: [f64; 3],
    /// Unit direction of the line.
    pub direction: [f64; 3],
    /// Length (m).
    pub length: f64,
    /// Width at the start and at the end (m).
    pub width: [f64; 2],
}

impl Body {
    /// The flow lines of `segment`, in its segment frame: one per solid, along the long
    /// axis from the proximal end. Widths: a frustum's end diameters; an elliptical
    /// cylinder's width (its medio-lateral axis); an ellipsoid's equal-area width
    /// `π r / 2` (its projected ellipse, `π r L / 2`, spread over its length `L`). The
    /// HAT gives the lines of its parts as [`Body::segment`] places them (trunk and head
    /// down from their cranial ends, both arms hanging from the shoulders).
    pub fn flow_lines(&self, segment: Segment) -> Vec<FlowLine> {
        if segment != Segment::Hat {
            return self
                .flow_line(segment, [0.0; 3], [0.0, 0.0, 1.0])
                .into_iter()
                .collect();
        }
        let down = [0.0, 0.0, -1.0];
        self.hat_parts()
            .into_iter()
            .filter_map(|(part, start)| self.flow_line(part, start, down))
            .collect()
    }

    /// One solid's line from `start` along `direction`.
    fn flow_line(
        &self,
        segment: Segment,
        start: [f64; 3],
        direction: [f64; 3],
    ) -> Option<FlowLine> {
        let dims = self.dimensions.get(&segment)?;
        let length = dims.length.value;
        let [p, q] = [dims.cross_section[0].value, dims.cross_section[1].value];
        let width = match shape(segment) {
            Shape::Frustum => [2.0 * p, 2.0 * q],
            Shape::Ellipsoid => [std::f64::consts::FRAC_PI_2 * p; 2],
            Shape::EllipticalCylinder => [p; 2],
            Shape::Union => return None,
        };
        (length > 0.0 && width.iter().all(|w| w.is_finite() && *w >= 0.0)).then_some(FlowLine {
            segment,
            start,
            direction,
            length,
            width,
        })
    }
}
