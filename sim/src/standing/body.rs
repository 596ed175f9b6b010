//! The planar body of a standing-up run, written out by hand from the model's numbers:
//! the positions, velocities and accelerations of the hip, the shoulders and the HAT's
//! centre of mass (the sensors need accelerations, which the generated kinematics do
//! not give), and the passive moments of the paralysed legs. The tests check the hand
//! kinematics against the generated poses and Jacobians.

use exodyn_codegen::description::{Model, Passive};

/// Rotation about +y of `(x, z)` by `theta`: the model's sagittal joints.
fn rot(theta: f64, (x, z): (f64, f64)) -> (f64, f64) {
    let (s, c) = theta.sin_cos();
    (x * c + z * s, -x * s + z * c)
}

/// The derivative direction of a rotated vector: `d/dθ R(θ) w = S R(θ) w`, `S(x, z) =
/// (z, −x)`.
fn perp((x, z): (f64, f64)) -> (f64, f64) {
    (z, -x)
}

/// A point of the chain and its motion (world `x` forward, `z` up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointMotion {
    /// Position (m).
    pub p: (f64, f64),
    /// Velocity (m/s).
    pub v: (f64, f64),
    /// Acceleration (m/s²).
    pub a: (f64, f64),
}

/// The chain's geometry: joint origins (in the parent's frame), the HAT's COM and the
/// shoulders (in the HAT's frame), all `(x, z)`.
#[derive(Clone, Debug)]
pub struct Body {
    /// Joint origins of ankle, knee and hip.
    pub origins: [(f64, f64); 3],
    /// Each link's centre of mass in its frame.
    pub coms: [(f64, f64); 3],
    /// The shoulders in the HAT's frame.
    pub shoulders: (f64, f64),
    /// Link masses (kg).
    pub masses: [f64; 3],
    /// HAT inertia about its COM, about y (kg·m²).
    pub hat_inertia: f64,
    /// Gravity (m/s², positive).
    pub g: f64,
    /// Passive joint moments.
    pub passive: Passive,
}

impl Body {
    /// The body of a planar three-link model (checked by the scenario: joints about +y,
    /// a frame `shoulders`).
    pub fn new(model: &Model, passive: Passive) -> Option<Body> {
        if model.links.len() != 3 {
            return None;
        }
        let xz = |v: [f64; 3]| (v[0], v[2]);
        let origins = [0, 1, 2].map(|i| xz(model.links[i].joint.origin.translation));
        let coms = [0, 1, 2].map(|i| xz(model.links[i].inertial.com));
        let masses = [0, 1, 2].map(|i| model.links[i].inertial.mass);
        let f = model.frames.iter().find(|f| f.name == "shoulders")?;
        if f.link != 2 {
            return None;
        }
        Some(Body {
            origins,
            coms,
            shoulders: xz(f.offset.translation),
            masses,
            hat_inertia: model.links[2].inertial.inertia[1][1],
            g: model.gravity.iter().map(|x| x * x).sum::<f64>().sqrt(),
            passive,
        })
    }

    /// Absolute angles of the links (rad) and their rates and accelerations.
    fn absolute(q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [[f64; 3]; 3] {
        let mut out = [[0.0; 3]; 3];
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for i in 0..3 {
            a += q[i];
            b += qd[i];
            c += qdd[i];
            out[i] = [a, b, c];
        }
        out
    }

    /// The motion of a point fixed at `local` in link `k`'s frame.
    pub fn point(
        &self,
        k: usize,
        local: (f64, f64),
        q: &[f64; 3],
        qd: &[f64; 3],
        qdd: &[f64; 3],
    ) -> PointMotion {
        let th = Self::absolute(q, qd, qdd);
        let mut m = PointMotion::default();
        // Vectors: origin of joint i+1 in link i's frame, then the point in link k's.
        let vectors = (0..k)
            .map(|i| (i, self.origins[i + 1]))
            .chain(std::iter::once((k, local)));
        for (i, w) in vectors {
            let [angle, rate, acc] = th[i];
            let v = rot(angle, w);
            let s = perp(v);
            m.p.0 += v.0;
            m.p.1 += v.1;
            m.v.0 += rate * s.0;
            m.v.1 += rate * s.1;
            m.a.0 += acc * s.0 - rate * rate * v.0;
            m.a.1 += acc * s.1 - rate * rate * v.1;
        }
        // The ankle's own origin is the world origin (pinned).
        m.p.0 += self.origins[0].0;
        m.p.1 += self.origins[0].1;
        m
    }

    /// The hip joint (the HAT's origin).
    pub fn hip(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> PointMotion {
        self.point(2, (0.0, 0.0), q, qd, qdd)
    }

    /// The shoulders.
    pub fn shoulders(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> PointMotion {
        self.point(2, self.shoulders, q, qd, qdd)
    }

    /// The HAT's centre of mass.
    pub fn hat_com(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> PointMotion {
        self.point(2, self.coms[2], q, qd, qdd)
    }

    /// The Jacobian `∂p/∂q` (rows x, z) of a point of link `k`.
    pub fn jacobian(&self, k: usize, local: (f64, f64), q: &[f64; 3]) -> [[f64; 3]; 2] {
        let p = self.point(k, local, q, &[0.0; 3], &[0.0; 3]).p;
        let mut j = [[0.0; 3]; 2];
        let [jx, jz] = &mut j;
        for (i, (cx, cz)) in jx.iter_mut().zip(jz.iter_mut()).enumerate().take(k + 1) {
            // Joint i turns everything beyond it about its own origin.
            let o = if i == 0 {
                self.origins[0]
            } else {
                self.point(i, (0.0, 0.0), q, &[0.0; 3], &[0.0; 3]).p
            };
            let s = perp((p.0 - o.0, p.1 - o.1));
            *cx = s.0;
            *cz = s.1;
        }
        j
    }

    /// The stick figure: ankle–knee, knee–hip, hip–shoulders (m).
    pub fn sticks(&self, q: &[f64; 3]) -> Vec<[(f64, f64); 2]> {
        let z = [0.0; 3];
        let ankle = self.origins[0];
        let knee = self.point(1, (0.0, 0.0), q, &z, &z).p;
        let hip = self.point(2, (0.0, 0.0), q, &z, &z).p;
        let sh = self.point(2, self.shoulders, q, &z, &z).p;
        vec![[ankle, knee], [knee, hip], [hip, sh]]
    }

    /// Passive joint moments of both legs together (N·m, on the coordinates ankle,
    /// knee, hip).
    ///
    /// Riener & Edrich (1999) give per-leg elastic moments of healthy subjects as double
    /// exponentials of the hip flexion `φ_H`, knee flexion `φ_K` and ankle dorsiflexion
    /// `φ_A` in degrees; here `φ_A = q_ankle`, `φ_K = −q_knee`, `φ_H = q_hip` (the model's
    /// angles, E38's merged legs counting twice). They stand in for subject MT's
    /// unknown values (E37), as does the linear damping.
    pub fn passive(&self, q: &[f64; 3], qd: &[f64; 3]) -> [f64; 3] {
        let Passive::RienerEdrich { damping } = self.passive else {
            return [0.0; 3];
        };
        let deg = 180.0 / std::f64::consts::PI;
        let (a, k, h) = (q[0] * deg, -q[1] * deg, q[2] * deg);
        // Exponents are bounded so a wild state gives a large, finite moment.
        let e = |x: f64| x.min(30.0).exp();
        let hip = e(1.4655 - 0.0034 * k - 0.0750 * h) - e(1.3403 - 0.0226 * k + 0.0305 * h) + 8.072;
        let knee = e(1.800 + 0.0460 * a - 0.0352 * k + 0.0217 * h)
            - e(-3.971 + 0.0004 * a + 0.0495 * k - 0.0128 * h)
            - 4.820
            + e(2.220 - 0.150 * k);
        let ankle =
            e(-7.9763 - 0.1949 * a + 0.0008 * k) - e(2.1016 + 0.0843 * a - 0.0176 * k) + 1.792;
        // Per leg, flexion/dorsiflexion positive; on the coordinates, both legs.
        [
            2.0 * (ankle - damping * qd[0]),
            2.0 * (-knee - damping * qd[1]),
            2.0 * (hip - damping * qd[2]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body() -> Body {
        Body {
            origins: [(0.0, 0.0), (0.0, 0.43), (0.0, 0.36)],
            coms: [(0.0, 0.24), (0.0, 0.23), (0.01, 0.34)],
            shoulders: (0.0, 0.49),
            masses: [3.6, 11.0, 43.7],
            hat_inertia: 2.1,
            g: 9.81,
            passive: Passive::None,
        }
    }

    #[test]
    fn velocities_and_accelerations_are_the_derivatives_of_positions() {
        let b = body();
        let (q, qd, qdd) = ([0.2, -1.4, 1.1], [0.5, -0.7, 0.9], [1.5, 2.0, -3.0]);
        let h = 1e-5;
        let at = |t: f64| {
            let qt: [f64; 3] = std::array::from_fn(|i| q[i] + qd[i] * t + 0.5 * qdd[i] * t * t);
            let qdt: [f64; 3] = std::array::from_fn(|i| qd[i] + qdd[i] * t);
            b.shoulders(&qt, &qdt, &qdd)
        };
        let (m, p, n) = (at(-h), at(0.0), at(h));
        let fd_v = ((n.p.0 - m.p.0) / (2.0 * h), (n.p.1 - m.p.1) / (2.0 * h));
        let fd_a = ((n.v.0 - m.v.0) / (2.0 * h), (n.v.1 - m.v.1) / (2.0 * h));
        assert!((fd_v.0 - p.v.0).abs() < 1e-7 && (fd_v.1 - p.v.1).abs() < 1e-7);
        assert!((fd_a.0 - p.a.0).abs() < 1e-6 && (fd_a.1 - p.a.1).abs() < 1e-6);
        // The Jacobian maps rates to the velocity.
        let j = b.jacobian(2, b.shoulders, &q);
        let v = (0..3).fold((0.0, 0.0), |acc, i| {
            (acc.0 + j[0][i] * qd[i], acc.1 + j[1][i] * qd[i])
        });
        assert!((v.0 - p.v.0).abs() < 1e-12 && (v.1 - p.v.1).abs() < 1e-12);
    }

    #[test]
    fn passive_moments_are_finite_and_resist_the_ends_of_the_range() {
        let b = Body {
            passive: Passive::RienerEdrich { damping: 1.0 },
            ..body()
        };
        let deg = std::f64::consts::PI / 180.0;
        // Deep hip flexion pulls the hip back; knee hyperextension pushes it into
        // flexion; full dorsiflexion pulls the ankle back.
        assert!(b.passive(&[0.0, -90.0 * deg, 130.0 * deg], &[0.0; 3])[2] < 0.0);
        assert!(b.passive(&[0.0, 10.0 * deg, 0.0], &[0.0; 3])[1] < 0.0);
        assert!(b.passive(&[30.0 * deg, 0.0, 0.0], &[0.0; 3])[0] < 0.0);
        let wild = b.passive(&[1e3, -1e3, 1e3], &[1e3; 3]);
        assert!(wild.iter().all(|x| x.is_finite()));
    }
}
