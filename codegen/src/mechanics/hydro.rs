//! Hydrodynamic terms of a planar (sub-)model in water (Kong et al. 2010; SEEDS S3–S12
//! with errata E2–E8, E11): buoyancy, the drag of quadratic cross-flow distributed along
//! each drag line, the paper's published drag, and Reynolds numbers.
//!
//! - **Buoyancy** is the generalised force of the buoyant forces `ρ_w V g↑` at the
//!   centres of buoyancy: `Q_b = β_b Σ ρ_w V (∂c/∂q)ᵀ (−g⃗)`. For uniform density
//!   (`V = m / ρ_b`) it is `β_b (ρ_w/ρ_b) g(q)`, the scaled holding torque (E8).
//! - **Drag** (exact): along a line from `p` in direction `e` (unit, in the plane with
//!   normal `ê`), the normal velocity `u(s) = a + b s` is linear: `a = v_p · n`,
//!   `b = Ω` (the link's rate about `ê`), `n = ê × e`. The drag per length
//!   `−½ ρ_w C_d w(s) u|u| n`, `w(s)` linear, has the generalised force
//!   `Q_i = −½ ρ_w C_d [(∂p/∂q_i · n) ∫ w u|u| ds + (∂ψ/∂q_i) ∫ w s u|u| ds]` (E4).
//!   The integrals keep the sign of `u` (E2): piecewise polynomials around the zero
//!   crossing `s* = −a/b`, emitted with `select` and `sgn`, never dividing by zero in
//!   the branch taken; they are odd in `(a, b)`, so drag never adds energy.
//! - **Drag as published** (Kong eqs. 10–11, kept to reproduce the paper's figures): for
//!   each joint from the tip down, `τ_j = −ρ_w C_d r P(a, b, L) − τ_{j+1}` with
//!   `P = L²(a²/2 + 2abL/3 + b²L²/4)`, the link's main line read as a cylinder of radius
//!   `r` (its mean half-width) and length `L` (its reach from the joint), `a` the
//!   joint's normal velocity: the square loses the sign of the flow (E2) and the
//!   recursion subtracts the distal torque and drops the distal force's moment (E4).
//! - **Reynolds number** of a line: its largest normal speed times its mean width over
//!   the kinematic viscosity (S6; a diagnostic, E21).

use super::spatial::{self, V3};
use super::tracer::Tracer;
use crate::description::{JointKind, Model};
use crate::symbolic::{Graph, Id};

/// `∫₀ˡ sᵏ u|u| ds` for `k = 0, 1, 2`, `u(s) = a + b s`: the signed moments of the
/// normal velocity's square, exact on both sides of a zero crossing.
pub(crate) fn signed_moments(g: &mut Graph, a: Id, b: Id, l: f64) -> [Id; 3] {
    let (a2, b2, ab) = (g.square(a), g.square(b), g.mul(a, b));
    // G_k(x) = ∫₀ˣ sᵏ u² ds = a² x^{k+1}/(k+1) + 2ab x^{k+2}/(k+2) + b² x^{k+3}/(k+3).
    let antiderivative = |g: &mut Graph, k: i32, x: Id| -> Id {
        let terms = [(a2, k + 1), (ab, k + 2), (b2, k + 3)].map(|(c, p)| {
            let power = g.powi(x, p);
            let factor = if c == ab { 2.0 } else { 1.0 } / f64::from(p);
            let t = g.mul(c, power);
            g.scale(factor, t)
        });
        g.sum(&terms)
    };
    let at_l = |g: &mut Graph, k: i32| -> Id {
        let terms = [(a2, k + 1), (ab, k + 2), (b2, k + 3)].map(|(c, p)| {
            let factor = if c == ab { 2.0 } else { 1.0 } * l.powi(p) / f64::from(p);
            g.scale(factor, c)
        });
        g.sum(&terms)
    };
    let bl = g.scale(l, b);
    let ul = g.add(a, bl);
    let a_plus_ul = g.add(a, ul);
    let same_sign = g.sign(a_plus_ul);
    let sign_a = g.sign(a);
    // Where the flow turns inside the line: a (ul) < 0, so b ≠ 0 there; elsewhere the
    // divisor is 1 and the branch is not taken.
    let abs_b = g.abs(b);
    let one = g.one();
    let b_safe = g.select(abs_b, b, one);
    let ratio = g.div(a, b_safe);
    let crossing = g.neg(ratio);
    let a_ul = g.mul(a, ul);
    let turns = g.neg(a_ul);
    [0, 1, 2].map(|k| {
        let whole = at_l(g, k);
        let same = g.mul(same_sign, whole);
        let to_crossing = antiderivative(g, k, crossing);
        let twice = g.scale(2.0, to_crossing);
        let split = g.sub(twice, whole);
        let changed = g.mul(sign_a, split);
        g.select(turns, changed, same)
    })
}

/// The signed drag moments `∫₀ˡ sᵏ u|u| ds` (`u = a + b s`, `k = 0, 1, 2`) evaluated for numbers through
/// the same graph the generated code is emitted from: for tests, and to check the
/// SEEDS E2 values by hand.
pub fn drag_integrals(a: f64, b: f64, l: f64) -> [f64; 3] {
    let mut g = Graph::new();
    let (Ok(sa), Ok(sb)) = (
        g.symbol("a", crate::symbolic::SymbolKind::Input),
        g.symbol("b", crate::symbolic::SymbolKind::Input),
    ) else {
        return [f64::NAN; 3];
    };
    let roots = signed_moments(&mut g, sa, sb, l);
    let bindings = crate::symbolic::Bindings::new().with(sa, a).with(sb, b);
    match g.eval(&roots, &bindings, Default::default()) {
        Ok(v) => [v[0], v[1], v[2]],
        Err(_) => [f64::NAN; 3],
    }
}

/// The published moment `P(a, b, L) = ∫₀ᴸ s (a + b s)² ds` (Kong eq. 10, E2's reading).
pub(crate) fn published_moment(g: &mut Graph, a: Id, b: Id, l: f64) -> Id {
    let (a2, b2, ab) = (g.square(a), g.square(b), g.mul(a, b));
    let t0 = g.scale(l * l / 2.0, a2);
    let t1 = g.scale(2.0 * l.powi(3) / 3.0, ab);
    let t2 = g.scale(l.powi(4) / 4.0, b2);
    g.sum(&[t0, t1, t2])
}

/// The unit normal of a planar model's plane: the world axis (zero pose) of its first
/// revolute joint.
pub fn plane_normal(model: &Model) -> [f64; 3] {
    let zero = model.zero_pose();
    model
        .links
        .iter()
        .enumerate()
        .find(|(_, l)| l.joint.kind == JointKind::Revolute)
        .map(|(k, l)| zero[k].rotate(l.joint.axis))
        .unwrap_or([0.0, 1.0, 0.0])
}

/// The world axes of a planar sub-model's virtual base (forward, up, plane normal):
/// the zero-pose axes of its leading `base_x`, `base_z` and `base_pitch` joints.
pub fn planar_base_axes(model: &Model) -> Option<[[f64; 3]; 3]> {
    let zero = model.zero_pose();
    let axis = |k: usize| -> Option<[f64; 3]> {
        let l = model.links.get(k)?;
        Some(zero[k].rotate(l.joint.axis))
    };
    Some([axis(0)?, axis(1)?, axis(2)?])
}

/// One line's kinematics: the world start point, the normal `n`, and the columns of
/// `∂p/∂q · n` and `∂ψ/∂q`.
struct LineKinematics {
    normal_velocity_at_start: Id,
    rate: Id,
    normal_columns: Vec<Id>,
    angle_columns: Vec<Id>,
}

impl Tracer<'_> {
    /// `a`, `b` and the Jacobian columns of a line of `link` starting at `start`
    /// (link frame) along `direction`.
    fn line_kinematics(
        &mut self,
        link: usize,
        start: [f64; 3],
        direction: [f64; 3],
        e: V3,
    ) -> LineKinematics {
        let pose = self.poses[link];
        let g = &mut self.g;
        let s = spatial::v3_const(g, start);
        let s = spatial::mul_v(g, &pose.r_world, s);
        let p = spatial::add(g, pose.p_world, s);
        let d = spatial::v3_const(g, direction);
        let dir = spatial::mul_v(g, &pose.r_world, d);
        let n = spatial::cross(g, e, dir);
        let (lin, ang) = self.point_jacobian(link, p);
        let g = &mut self.g;
        let normal_columns: Vec<Id> = lin.iter().map(|c| spatial::dot(g, *c, n)).collect();
        let angle_columns: Vec<Id> = ang.iter().map(|c| spatial::dot(g, *c, e)).collect();
        let weighted = |g: &mut Graph, cols: &[Id], qd: &[Id]| -> Id {
            let terms: Vec<Id> = cols.iter().zip(qd).map(|(&c, &v)| g.mul(c, v)).collect();
            g.sum(&terms)
        };
        let qd = self.qd.clone();
        LineKinematics {
            normal_velocity_at_start: weighted(g, &normal_columns, &qd),
            rate: weighted(g, &angle_columns, &qd),
            normal_columns,
            angle_columns,
        }
    }

    /// The plane normal as a constant vector.
    fn plane(&mut self) -> V3 {
        let e = plane_normal(self.model);
        spatial::v3_const(&mut self.g, e)
    }

    /// Generalised force of buoyancy, `β_b` the symbol `immersion`.
    pub fn buoyancy(&mut self, immersion: Id) -> Vec<Id> {
        let n = self.n();
        let Some(h) = self.model.hydro.clone() else {
            return vec![self.g.zero(); n];
        };
        let up = self.model.gravity.map(|x| -x);
        let mut q = vec![Vec::new(); n];
        for body in &h.bodies {
            let pose = self.poses[body.link];
            let g = &mut self.g;
            let c = spatial::v3_const(g, body.centre);
            let c = spatial::mul_v(g, &pose.r_world, c);
            let c = spatial::add(g, pose.p_world, c);
            let (lin, _) = self.point_jacobian(body.link, c);
            let g = &mut self.g;
            let force = spatial::v3_const(g, up.map(|x| x * h.water_density * body.volume));
            for (i, col) in lin.iter().enumerate() {
                let t = spatial::dot(g, *col, force);
                q[i].push(t);
            }
        }
        q.into_iter()
            .map(|terms| {
                let total = self.g.sum(&terms);
                self.g.mul(immersion, total)
            })
            .collect()
    }

    /// Generalised force of the exact distributed drag.
    pub fn drag(&mut self) -> Vec<Id> {
        let n = self.n();
        let Some(h) = self.model.hydro.clone() else {
            return vec![self.g.zero(); n];
        };
        let e = self.plane();
        let mut q = vec![Vec::new(); n];
        for line in &h.lines {
            let k = self.line_kinematics(line.link, line.start, line.direction, e);
            let g = &mut self.g;
            let [i0, i1, i2] = signed_moments(g, k.normal_velocity_at_start, k.rate, line.length);
            let (w0, slope) = (line.width[0], (line.width[1] - line.width[0]) / line.length);
            let force_integral = {
                let a = g.scale(w0, i0);
                let b = g.scale(slope, i1);
                g.add(a, b)
            };
            let moment_integral = {
                let a = g.scale(w0, i1);
                let b = g.scale(slope, i2);
                g.add(a, b)
            };
            let c = -0.5 * h.water_density * line.coefficient;
            for i in 0..n {
                let f = g.mul(k.normal_columns[i], force_integral);
                let m = g.mul(k.angle_columns[i], moment_integral);
                let both = g.add(f, m);
                q[i].push(g.scale(c, both));
            }
        }
        q.into_iter().map(|terms| self.g.sum(&terms)).collect()
    }

    /// The published drag recursion (module docs), zero on coordinates without a link of
    /// their own (a virtual base).
    pub fn drag_published(&mut self) -> Vec<Id> {
        let n = self.n();
        let zero = self.g.zero();
        let Some(h) = self.model.hydro.clone() else {
            return vec![zero; n];
        };
        let e = self.plane();
        // Each link's own term: its main (longest) line as a cylinder from the joint.
        let links = self.model.links.len();
        let mut own = vec![zero; links];
        for (link, slot) in own.iter_mut().enumerate() {
            let lines: Vec<_> = h.lines.iter().filter(|l| l.link == link).collect();
            let Some(main) = lines.iter().max_by(|a, b| a.length.total_cmp(&b.length)) else {
                continue;
            };
            // The main line's direction pointing away from the joint, and the lines'
            // reach along it.
            let reach_along = |d: [f64; 3]| {
                lines
                    .iter()
                    .flat_map(|l| {
                        let end = [0, 1, 2].map(|i| l.start[i] + l.length * l.direction[i]);
                        [l.start, end]
                    })
                    .map(|p| (0..3).map(|i| p[i] * d[i]).sum::<f64>())
                    .fold(0.0f64, f64::max)
            };
            let back = main.direction.map(|x| -x);
            let (direction, reach) = if reach_along(main.direction) >= reach_along(back) {
                (main.direction, reach_along(main.direction))
            } else {
                (back, reach_along(back))
            };
            if reach <= 0.0 {
                continue;
            }
            let radius = (main.width[0] + main.width[1]) / 4.0;
            let k = self.line_kinematics(link, [0.0; 3], direction, e);
            let p = published_moment(&mut self.g, k.normal_velocity_at_start, k.rate, reach);
            *slot = self
                .g
                .scale(-h.water_density * main.coefficient * radius, p);
        }
        // From the tip down: τ_j = own(link of j) − τ of the next joint beyond it.
        let mut tau_at_link = vec![zero; links];
        for link in (0..links).rev() {
            let child = (0..links).find(|&c| self.model.links[c].parent == Some(link));
            let beyond = child.map_or(zero, |c| tau_at_link[c]);
            tau_at_link[link] = self.g.sub(own[link], beyond);
        }
        // Virtual base coordinates have no joint of the paper's.
        let real = |d: usize| {
            self.model
                .sub_model_of
                .as_ref()
                .is_none_or(|s| s.coordinates.get(d).copied().flatten().is_some())
        };
        let mut out = vec![zero; n];
        for (link, l) in self.model.links.iter().enumerate() {
            if let (Some(d), JointKind::Revolute) = (l.joint.dof, l.joint.kind) {
                if real(d) {
                    out[d] = tau_at_link[link];
                }
            }
        }
        out
    }

    /// Reynolds number of every drag line.
    pub fn reynolds(&mut self) -> Vec<Id> {
        let Some(h) = self.model.hydro.clone() else {
            return Vec::new();
        };
        let e = self.plane();
        let mut out = Vec::with_capacity(h.lines.len());
        for line in &h.lines {
            let k = self.line_kinematics(line.link, line.start, line.direction, e);
            let g = &mut self.g;
            let at_end = {
                let bl = g.scale(line.length, k.rate);
                g.add(k.normal_velocity_at_start, bl)
            };
            let (s, t) = (g.abs(k.normal_velocity_at_start), g.abs(at_end));
            let fastest = g.max(s, t);
            let width = 0.5 * (line.width[0] + line.width[1]);
            out.push(g.scale(width / h.kinematic_viscosity, fastest));
        }
        out
    }
}
