//! Hand-built and random [`Model`] values for tests (no YAML involved).

use exodyn_codegen::description::{
    Frame, Joint, JointKind, Link, MassDistribution, Model, Pose, QuantityKind,
};
use exodyn_tests::Rng;

/// A link with the joint `<name>_joint`.
pub fn link(
    name: &str,
    parent: Option<usize>,
    kind: JointKind,
    origin: Pose,
    axis: [f64; 3],
    dof: Option<usize>,
    inertial: MassDistribution,
) -> Link {
    Link {
        name: name.to_string(),
        parent,
        joint: Joint {
            name: format!("{name}_joint"),
            kind,
            origin,
            axis,
            dof,
        },
        inertial,
    }
}

/// A model of these links and frames, generating every quantity, with Jacobians of every
/// frame and of the last link.
pub fn model(name: &str, gravity: [f64; 3], links: Vec<Link>, frames: Vec<Frame>) -> Model {
    let dof = links.iter().filter(|l| l.joint.dof.is_some()).count();
    let mut jacobian_frames: Vec<String> = frames.iter().map(|f| f.name.clone()).collect();
    if let Some(last) = links.last() {
        jacobian_frames.push(last.name.clone());
    }
    Model {
        name: name.to_string(),
        source: String::new(),
        source_text: String::new(),
        gravity,
        links,
        frames,
        quantities: QuantityKind::ALL.to_vec(),
        jacobian_frames,
        linearisation_pose: vec![0.0; dof],
        symbolic: Vec::new(),
        patient: None,
        lqr: None,
        hydro: None,
        sub_model_of: None,
    }
}

/// A uniformly distributed random unit vector.
pub fn random_unit(rng: &mut Rng) -> [f64; 3] {
    loop {
        let v = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if (0.1..=1.0).contains(&norm) {
            return [v[0] / norm, v[1] / norm, v[2] / norm];
        }
    }
}

/// A random rigid transform: translation in `[−0.4, 0.4]³`, random roll-pitch-yaw.
pub fn random_pose(rng: &mut Rng) -> Pose {
    let xyz = [
        rng.uniform(-0.4, 0.4),
        rng.uniform(-0.4, 0.4),
        rng.uniform(-0.4, 0.4),
    ];
    let rpy = [
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
    ];
    Pose::from_xyz_rpy(xyz, rpy)
}

/// Random physically valid mass properties: mass in `[0.3, 3]`, centre of mass in
/// `[−0.2, 0.2]³`, a rotated inertia whose principal moments satisfy the triangle
/// inequality (`I = Rᵀ·diag(b + c, a + c, a + b)·R` with positive `a, b, c`).
pub fn random_inertial(rng: &mut Rng) -> MassDistribution {
    let mass = rng.uniform(0.3, 3.0);
    let com = [
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
    ];
    let (a, b, c) = (
        rng.uniform(0.002, 0.05),
        rng.uniform(0.002, 0.05),
        rng.uniform(0.002, 0.05),
    );
    let principal = [b + c, a + c, a + b];
    let r = random_pose(rng).rotation;
    let mut inertia = [[0.0; 3]; 3];
    for (i, row) in inertia.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            *value = (0..3).map(|k| r[i][k] * principal[k] * r[j][k]).sum();
        }
    }
    // Exact symmetry, whatever the rounding of the sums above.
    inertia[1][0] = inertia[0][1];
    inertia[2][0] = inertia[0][2];
    inertia[2][1] = inertia[1][2];
    MassDistribution { mass, com, inertia }
}

/// A random tree of 6–8 links (deterministic in `seed`); see [`random_model_sized`].
pub fn random_model(seed: u64) -> Model {
    let n = 6 + (Rng::new(seed ^ 0x5eed).unit() * 3.0) as usize;
    random_model_sized(seed, n)
}

/// A random tree of `n ≥ 3` links (deterministic in `seed` and `n`).
///
/// - link 0 is a revolute root; links 1 and 2 both hang from link 0 (a branch), every
///   later link hangs from a random earlier one, or (one time in ten) from the world;
/// - joints are revolute, prismatic or fixed, with at least one of each;
/// - axes are random unit vectors (not coordinate axes), origins random rotations and
///   translations, mass properties from [`random_inertial`];
/// - coordinates are numbered in link order;
/// - gravity has magnitude 9.81 and is tilted by up to about 0.3 rad from `−z`;
/// - two named frames, `tool_a` on the last link and `tool_b` on link 2, with random
///   offsets.
pub fn random_model_sized(seed: u64, n: usize) -> Model {
    assert!(n >= 3, "random_model_sized needs at least 3 links");
    let mut rng = Rng::new(seed);
    let mut kinds: Vec<JointKind> = (0..n)
        .map(|_| {
            let u = rng.unit();
            if u < 0.6 {
                JointKind::Revolute
            } else if u < 0.85 {
                JointKind::Prismatic
            } else {
                JointKind::Fixed
            }
        })
        .collect();
    kinds[0] = JointKind::Revolute;
    if !kinds.contains(&JointKind::Prismatic) {
        kinds[1 + (rng.unit() * (n - 1) as f64) as usize] = JointKind::Prismatic;
    }
    if !kinds.contains(&JointKind::Fixed) {
        let candidates: Vec<usize> = (1..n)
            .filter(|&i| kinds[i] != JointKind::Prismatic)
            .collect();
        kinds[candidates[(rng.unit() * candidates.len() as f64) as usize]] = JointKind::Fixed;
    }
    let mut links = Vec::with_capacity(n);
    let mut next_dof = 0;
    for (i, &kind) in kinds.iter().enumerate() {
        let parent = match i {
            0 => None,
            1 | 2 => Some(0),
            _ if rng.unit() < 0.1 => None,
            _ => Some((rng.unit() * i as f64) as usize),
        };
        let dof = if kind == JointKind::Fixed {
            None
        } else {
            next_dof += 1;
            Some(next_dof - 1)
        };
        let axis = if kind == JointKind::Fixed {
            [0.0, 0.0, 1.0]
        } else {
            random_unit(&mut rng)
        };
        let origin = random_pose(&mut rng);
        let inertial = random_inertial(&mut rng);
        links.push(link(
            &format!("link{i}"),
            parent,
            kind,
            origin,
            axis,
            dof,
            inertial,
        ));
    }
    let frames = vec![
        Frame {
            name: "tool_a".to_string(),
            link: n - 1,
            offset: random_pose(&mut rng),
        },
        Frame {
            name: "tool_b".to_string(),
            link: 2,
            offset: random_pose(&mut rng),
        },
    ];
    let tilt = Pose::from_xyz_rpy(
        [0.0; 3],
        [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.0],
    );
    let gravity = tilt.rotate([0.0, 0.0, -9.81]);
    model(&format!("random_{seed}"), gravity, links, frames)
}

/// `n` numbers uniform in `[lo, hi)`.
pub fn random_vector(rng: &mut Rng, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(lo, hi)).collect()
}
