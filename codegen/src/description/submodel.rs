//! Sub-models derived from one body description by re-rooting its tree (Kong et al.
//! 2010, SEEDS S2): the chain from a base link to a tip link, the base fixed where the
//! zero pose puts it (a stance foot on the ground) or carried by a virtual planar base
//! (a swing leg hanging from a moving pelvis).
//!
//! Re-rooting keeps every coordinate's value and sign: a joint walked from child to
//! parent turns about the negated axis, so `q` means the same relative angle in the
//! full model and in every sub-model. New link frames sit at the joints the chain
//! enters them through; inertial data, frames, drag lines and buoyant volumes move with
//! them. The base link's own mass and the links off the chain are left out.

use super::model::{
    BaseMotion, Frame, Hydrodynamics, Joint, JointKind, Link, Model, Pose, QuantityKind,
    SubModelOf, SubModelSpec,
};
use crate::anthropometry::MassDistribution;

/// Cosine tolerance of the planarity check.
const PLANAR_TOLERANCE: f64 = 1e-9;

impl Pose {
    /// The inverse transform.
    pub fn inverse(&self) -> Pose {
        let r = self.rotation;
        let rotation = [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[j][i]));
        let t = self.translation;
        let translation = [0, 1, 2].map(|i| -(0..3).map(|k| rotation[i][k] * t[k]).sum::<f64>());
        Pose {
            rotation,
            translation,
        }
    }
}

fn neg(v: [f64; 3]) -> [f64; 3] {
    v.map(|x| -x)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| a[i] * b[i]).sum()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 1e-12).then(|| v.map(|x| x / n))
}

/// `v` without its component along the unit vector `e`.
fn reject(v: [f64; 3], e: [f64; 3]) -> [f64; 3] {
    let d = dot(v, e);
    [0, 1, 2].map(|i| v[i] - d * e[i])
}

impl Model {
    /// World pose of every link at `q = 0`.
    pub fn zero_pose(&self) -> Vec<Pose> {
        let mut out: Vec<Pose> = Vec::with_capacity(self.links.len());
        for l in &self.links {
            let own = l.joint.origin;
            let pose = match l.parent {
                Some(p) => out[p].compose(&own),
                None => own,
            };
            out.push(pose);
        }
        out
    }

    /// The links from `a` up to the root (`a` first).
    fn ancestry(&self, a: usize) -> Vec<usize> {
        let mut out = vec![a];
        while let Some(p) = self.links[*out.last().unwrap_or(&a)].parent {
            out.push(p);
        }
        out
    }

    /// The sub-model `spec` names: the chain from its base to its tip, re-rooted at the
    /// base; named `spec.name`, with the buoyancy, drag and Reynolds-number quantities
    /// when the model has `hydrodynamics`.
    ///
    /// # Errors
    /// A message when base and tip are not linked by a path of the tree, the chain has no
    /// moving joint, the model keeps parameters symbolic, or (with hydrodynamics) the
    /// chain is not planar: revolute axes parallel, prismatic axes and drag lines in the
    /// plane.
    pub fn sub_model(&self, spec: &SubModelSpec) -> Result<Model, String> {
        if !self.symbolic.is_empty() {
            return Err(
                "a model with symbolic parameters has no sub-models (their values would be lost)"
                    .into(),
            );
        }
        let (up, down) = (self.ancestry(spec.base), self.ancestry(spec.tip));
        let Some(common) = up.iter().position(|a| down.contains(a)) else {
            return Err(format!(
                "`{}` and `{}` are on separate trees",
                self.links[spec.base].name, self.links[spec.tip].name
            ));
        };
        let lca = up[common];
        let mut path: Vec<usize> = up[..=common].to_vec();
        let below = down.iter().position(|&a| a == lca).unwrap_or(0);
        path.extend(down[..below].iter().rev());
        let zero = self.zero_pose();

        // New frames: T[k] = old-from-new of path[k]; new links and joints in chain order.
        let mut transform = vec![Pose::IDENTITY; path.len()];
        let mut links: Vec<Link> = Vec::new();
        let mut coordinates: Vec<Option<usize>> = Vec::new();
        let mut next_dof = 0usize;
        let mut push_joint =
            |coords: &mut Vec<Option<usize>>, mut joint: Joint, original: Option<usize>| {
                if joint.kind != JointKind::Fixed {
                    joint.dof = Some(next_dof);
                    next_dof += 1;
                    coords.push(original);
                } else {
                    joint.dof = None;
                }
                joint
            };
        // The base.
        let base_pose = zero[spec.base];
        let base_name = self.links[spec.base].name.clone();
        let mut plane_normal = None;
        match spec.base_motion {
            BaseMotion::Fixed => {
                let joint = Joint {
                    name: format!("{base_name}_fixed"),
                    kind: JointKind::Fixed,
                    origin: base_pose,
                    axis: [0.0, 0.0, 1.0],
                    dof: None,
                };
                let joint = push_joint(&mut coordinates, joint, None);
                links.push(Link {
                    name: base_name.clone(),
                    parent: None,
                    joint,
                    inertial: MassDistribution::ZERO,
                });
            }
            BaseMotion::Planar => {
                // The plane: the chain's first revolute axis (in the world, zero pose).
                let e = self.chain_plane_normal(&path, &zero)?;
                plane_normal = Some(e);
                let up = unit(reject(neg(self.gravity), e))
                    .ok_or("gravity is normal to the chain's plane")?;
                let fwd = unit(reject([1.0, 0.0, 0.0], e)).unwrap_or_else(|| cross(e, up));
                // Axes in the base frame's own coordinates.
                let inv = base_pose.inverse();
                let (u1, u2, ue) = (inv.rotate(fwd), inv.rotate(up), inv.rotate(e));
                let virtual_link = |name: &str, joint: Joint, parent| Link {
                    name: name.to_string(),
                    parent,
                    joint,
                    inertial: MassDistribution::ZERO,
                };
                let j = push_joint(
                    &mut coordinates,
                    Joint {
                        name: "base_x".into(),
                        kind: JointKind::Prismatic,
                        origin: base_pose,
                        axis: u1,
                        dof: None,
                    },
                    None,
                );
                links.push(virtual_link(&format!("{base_name}_base_x"), j, None));
                let j = push_joint(
                    &mut coordinates,
                    Joint {
                        name: "base_z".into(),
                        kind: JointKind::Prismatic,
                        origin: Pose::IDENTITY,
                        axis: u2,
                        dof: None,
                    },
                    None,
                );
                links.push(virtual_link(&format!("{base_name}_base_z"), j, Some(0)));
                let j = push_joint(
                    &mut coordinates,
                    Joint {
                        name: "base_pitch".into(),
                        kind: JointKind::Revolute,
                        origin: Pose::IDENTITY,
                        axis: ue,
                        dof: None,
                    },
                    None,
                );
                links.push(virtual_link(&base_name, j, Some(1)));
            }
        }
        let mut index_of = vec![usize::MAX; self.links.len()];
        index_of[spec.base] = links.len() - 1;
        for k in 1..path.len() {
            let (prev, this) = (path[k - 1], path[k]);
            let parent_new = index_of[prev];
            let upward = self.links[prev].parent == Some(this);
            let (joint, t) = if upward {
                // `prev` hangs from `this` in the tree: walk its joint backwards.
                let old = &self.links[prev].joint;
                let origin = transform[k - 1].inverse();
                (
                    Joint {
                        name: old.name.clone(),
                        kind: old.kind,
                        origin,
                        axis: if old.kind == JointKind::Fixed {
                            old.axis
                        } else {
                            neg(old.axis)
                        },
                        dof: old.dof,
                    },
                    old.origin,
                )
            } else {
                let old = &self.links[this].joint;
                (
                    Joint {
                        origin: transform[k - 1].inverse().compose(&old.origin),
                        ..old.clone()
                    },
                    Pose::IDENTITY,
                )
            };
            transform[k] = t;
            let original = joint.dof;
            let joint = push_joint(&mut coordinates, joint, original);
            let inv = t.inverse();
            let inertial = self.links[this].inertial;
            links.push(Link {
                name: self.links[this].name.clone(),
                parent: Some(parent_new),
                joint,
                inertial: if inertial == MassDistribution::ZERO {
                    inertial
                } else {
                    inertial.transformed(&inv.rotation, inv.translation)
                },
            });
            index_of[this] = links.len() - 1;
        }
        if next_dof == coordinates.iter().filter(|c| c.is_none()).count() {
            return Err("the chain has no moving joint".into());
        }
        // Frames on the chain, moved into the new link frames.
        let new_transform = |old: usize| path.iter().position(|&p| p == old).map(|k| transform[k]);
        let mut frames = Vec::new();
        for f in &self.frames {
            if let (Some(t), true) = (new_transform(f.link), index_of[f.link] != usize::MAX) {
                frames.push(Frame {
                    name: f.name.clone(),
                    link: index_of[f.link],
                    offset: t.inverse().compose(&f.offset),
                });
            }
        }
        let hydro = self.hydro.as_ref().map(|h| {
            let keep = |link: usize| link != spec.base && index_of[link] != usize::MAX;
            let mut lines: Vec<_> = h
                .lines
                .iter()
                .filter(|l| keep(l.link))
                .map(|l| {
                    let inv = new_transform(l.link).unwrap_or(Pose::IDENTITY).inverse();
                    let mut l = l.clone();
                    l.start = inv.apply(l.start);
                    l.direction = inv.rotate(l.direction);
                    l.link = index_of[l.link];
                    l
                })
                .collect();
            lines.sort_by_key(|l| l.link);
            let mut bodies: Vec<_> = h
                .bodies
                .iter()
                .filter(|b| keep(b.link))
                .map(|b| {
                    let inv = new_transform(b.link).unwrap_or(Pose::IDENTITY).inverse();
                    let mut b = b.clone();
                    b.centre = inv.apply(b.centre);
                    b.link = index_of[b.link];
                    b
                })
                .collect();
            bodies.sort_by_key(|b| b.link);
            Hydrodynamics {
                lines,
                bodies,
                sub_models: Vec::new(),
                ..h.clone()
            }
        });
        let tip_name = self.links[spec.tip].name.clone();
        let mut quantities = QuantityKind::PLANT.to_vec();
        if hydro.is_some() {
            quantities.extend(QuantityKind::HYDRO);
        }
        let n = next_dof;
        let sub = Model {
            name: spec.name.clone(),
            source: self.source.clone(),
            source_text: self.source_text.clone(),
            gravity: self.gravity,
            links,
            frames,
            quantities,
            jacobian_frames: vec![tip_name],
            linearisation_pose: vec![0.0; n],
            symbolic: Vec::new(),
            patient: self.patient.clone(),
            lqr: None,
            hydro,
            sub_model_of: Some(SubModelOf {
                model: self.name.clone(),
                coordinates,
                base_motion: spec.base_motion,
            }),
        };
        if sub.hydro.is_some() {
            sub.check_planar(plane_normal)?;
        }
        sub.check()?;
        Ok(sub)
    }

    /// The unit normal of the chain's plane: the world axis (zero pose) of the first
    /// revolute joint on `path` below its first link.
    fn chain_plane_normal(&self, path: &[usize], zero: &[Pose]) -> Result<[f64; 3], String> {
        for w in path.windows(2) {
            let child = if self.links[w[0]].parent == Some(w[1]) {
                w[0]
            } else {
                w[1]
            };
            let j = &self.links[child].joint;
            if j.kind == JointKind::Revolute {
                let axis = zero[child].rotate(j.axis);
                return unit(axis).ok_or_else(|| "a joint axis is zero".to_string());
            }
        }
        Err("the chain has no revolute joint to set its plane".into())
    }

    /// Every revolute axis of this (sub-)model parallel to one normal, prismatic axes and
    /// drag lines perpendicular to it (at the zero pose, which a planar chain keeps).
    fn check_planar(&self, normal: Option<[f64; 3]>) -> Result<(), String> {
        let zero = self.zero_pose();
        let mut e = normal;
        for (k, l) in self.links.iter().enumerate() {
            if l.joint.kind == JointKind::Revolute {
                let a = unit(zero[k].rotate(l.joint.axis)).unwrap_or([0.0; 3]);
                let n = *e.get_or_insert(a);
                if (dot(a, n).abs() - 1.0).abs() > PLANAR_TOLERANCE {
                    return Err(format!("the chain is not planar: joint `{}` does not turn about the axis of the others, as hydrodynamics needs", l.joint.name));
                }
            }
        }
        let Some(e) = e else { return Ok(()) };
        for (k, l) in self.links.iter().enumerate() {
            if l.joint.kind == JointKind::Prismatic
                && dot(zero[k].rotate(l.joint.axis), e).abs() > PLANAR_TOLERANCE
            {
                return Err(format!(
                    "the chain is not planar: joint `{}` slides out of its plane",
                    l.joint.name
                ));
            }
        }
        if let Some(h) = &self.hydro {
            for line in &h.lines {
                if dot(zero[line.link].rotate(line.direction), e).abs() > 1e-6 {
                    return Err(format!("drag line `{}` of link `{}` leaves the chain's plane (the drag integrals assume a flow in that plane)", line.name, self.links[line.link].name));
                }
            }
        }
        Ok(())
    }
}
