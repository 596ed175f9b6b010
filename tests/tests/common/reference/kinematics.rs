//! Kinematics and energies in plain 3D world-frame vectors.

use super::*;

impl Reference<'_> {
    // -----------------------------------------------------------------------------------
    // Kinematics (plain 3D, world coordinates)
    // -----------------------------------------------------------------------------------

    /// Number of degrees of freedom (moving joints).
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.model.links.iter().map(|l| l.inertial.mass).sum()
    }

    /// `parent_from_link = origin · motion(axis, q_dof)` of link `i`.
    pub fn parent_from_link(&self, i: usize, q: &[f64]) -> Rigid {
        let joint = &self.model.links[i].joint;
        let qi = joint.dof.map_or(0.0, |d| q[d]);
        Rigid::from_pose(&joint.origin).compose(&joint_motion(joint, qi))
    }

    /// `world_from_link` of every link as [`Rigid`], in `model.links` order.
    pub fn world_from_links(&self, q: &[f64]) -> Vec<Rigid> {
        let mut poses: Vec<Rigid> = Vec::with_capacity(self.model.links.len());
        for (i, link) in self.model.links.iter().enumerate() {
            let local = self.parent_from_link(i, q);
            let pose = match link.parent {
                Some(p) => poses[p].compose(&local),
                None => local,
            };
            poses.push(pose);
        }
        poses
    }

    /// `world_from_link` of every link, in `model.links` order.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Transform> {
        self.world_from_links(q)
            .into_iter()
            .map(Rigid::to_transform)
            .collect()
    }

    /// `world_from_frame` of a link or of a [`Model::frames`] entry, by name.
    pub fn frame_pose(&self, q: &[f64], name: &str) -> Option<Transform> {
        let (link, offset) = self.frame_attachment(name)?;
        let poses = self.world_from_links(q);
        Some(poses[link].compose(&offset).to_transform())
    }

    /// The link a named frame is attached to, with the constant `link_from_frame`.
    pub(super) fn frame_attachment(&self, name: &str) -> Option<(usize, Rigid)> {
        if let Some(i) = self.model.link_index(name) {
            return Some((i, Rigid::IDENTITY));
        }
        self.model
            .frames
            .iter()
            .find(|f| f.name == name)
            .map(|f| (f.link, Rigid::from_pose(&f.offset)))
    }

    /// World centre of mass of every link as arrays.
    pub(super) fn world_coms(&self, poses: &[Rigid]) -> Vec<V3> {
        poses
            .iter()
            .zip(&self.model.links)
            .map(|(pose, link)| pose.apply(link.inertial.com))
            .collect()
    }

    /// World centre of mass of every link, in `model.links` order.
    pub fn link_coms(&self, q: &[f64]) -> Vec<Vector3<f64>> {
        let poses = self.world_from_links(q);
        self.world_coms(&poses)
            .into_iter()
            .map(to_vector3)
            .collect()
    }

    /// Whole-body centre of mass in world coordinates (zero for a massless model).
    pub fn com(&self, q: &[f64]) -> Vector3<f64> {
        let total = self.total_mass();
        if total == 0.0 {
            return Vector3::zeros();
        }
        let poses = self.world_from_links(q);
        let mut weighted = ZERO3;
        for (c, link) in self.world_coms(&poses).into_iter().zip(&self.model.links) {
            weighted = add(weighted, scale(c, link.inertial.mass));
        }
        to_vector3(scale(weighted, 1.0 / total))
    }

    /// Link `i` and its ancestors, from `i` up to its root.
    pub(super) fn chain(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        successors(Some(i), |&j| self.model.links[j].parent)
    }

    /// World pose and world joint axis of every link.
    pub(super) fn world_links(&self, q: &[f64]) -> Vec<WorldLink> {
        self.world_from_links(q)
            .into_iter()
            .zip(&self.model.links)
            .map(|(pose, link)| WorldLink {
                pose,
                axis: mat_vec(&pose.rot, link.joint.axis),
            })
            .collect()
    }

    /// The nonzero columns of the geometric Jacobian of the world point `point` carried
    /// by link `link`, as `(dof, angular, linear)`: for each moving joint `j` on its chain,
    /// with world axis `z_j` through the world origin `o_j` of link `j`,
    /// `(z_j, z_j × (point − o_j))` (revolute) or `(0, z_j)` (prismatic).
    pub(super) fn point_jacobian_columns(
        &self,
        world: &[WorldLink],
        link: usize,
        point: V3,
    ) -> Vec<(usize, V3, V3)> {
        let mut columns = Vec::new();
        for j in self.chain(link) {
            let joint = &self.model.links[j].joint;
            let Some(dof) = joint.dof else { continue };
            let z = world[j].axis;
            match joint.kind {
                JointKind::Revolute => {
                    columns.push((dof, z, cross(z, sub(point, world[j].pose.pos))));
                }
                JointKind::Prismatic => columns.push((dof, ZERO3, z)),
                JointKind::Fixed => {}
            }
        }
        columns
    }

    /// Linear and angular velocity Jacobian columns (N each, world) of the world point
    /// `point` carried by link `link`.
    pub fn point_jacobian(&self, q: &[f64], link: usize, point: V3) -> (Vec<V3>, Vec<V3>) {
        let n = self.dof();
        let world = self.world_links(q);
        let (mut lin, mut ang) = (vec![ZERO3; n], vec![ZERO3; n]);
        for (dof, angular, linear) in self.point_jacobian_columns(&world, link, point) {
            lin[dof] = linear;
            ang[dof] = angular;
        }
        (lin, ang)
    }

    /// 6×N geometric Jacobian of a link or named frame (angular rows first, world
    /// coordinates, linear rows for the frame origin).
    pub fn geometric_jacobian(&self, q: &[f64], name: &str) -> Option<DMatrix<f64>> {
        let (link, offset) = self.frame_attachment(name)?;
        let world = self.world_links(q);
        let origin = world[link].pose.compose(&offset).pos;
        let mut jac = DMatrix::zeros(6, self.dof());
        for (dof, angular, linear) in self.point_jacobian_columns(&world, link, origin) {
            for k in 0..3 {
                jac[(k, dof)] = angular[k];
                jac[(3 + k, dof)] = linear[k];
            }
        }
        Some(jac)
    }

    /// 3×N Jacobian of the whole-body centre of mass, `Σ mᵢ J_com,i / M` (analytic; zero
    /// for a massless model).
    pub fn com_jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let n = self.dof();
        let total = self.total_mass();
        let mut columns = vec![ZERO3; n];
        if total != 0.0 {
            let world = self.world_links(q);
            for (i, link) in self.model.links.iter().enumerate() {
                let com = world[i].pose.apply(link.inertial.com);
                let weight = link.inertial.mass / total;
                for (dof, _, linear) in self.point_jacobian_columns(&world, i, com) {
                    columns[dof] = add(columns[dof], scale(linear, weight));
                }
            }
        }
        DMatrix::from_fn(3, n, |r, c| columns[c][r])
    }

    // -----------------------------------------------------------------------------------
    // Energy (plain 3D, world coordinates)
    // -----------------------------------------------------------------------------------

    /// Kinetic energy `Σ ½ mᵢ |v_com,i|² + ½ ωᵢᵀ I_world,i ωᵢ`, with the link velocities
    /// from the world-frame Jacobian columns (independent of the spatial recursions).
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let world = self.world_links(q);
        let mut energy = 0.0;
        for (i, link) in self.model.links.iter().enumerate() {
            let inertial = &link.inertial;
            let rot = &world[i].pose.rot;
            let com = world[i].pose.apply(inertial.com);
            let (mut omega, mut v_com) = (ZERO3, ZERO3);
            for (dof, angular, linear) in self.point_jacobian_columns(&world, i, com) {
                omega = add(omega, scale(angular, qd[dof]));
                v_com = add(v_com, scale(linear, qd[dof]));
            }
            let inertia_world = mat_mul(rot, &mat_mul(&inertial.inertia, &transpose(rot)));
            energy += 0.5 * inertial.mass * dot(v_com, v_com)
                + 0.5 * dot(omega, mat_vec(&inertia_world, omega));
        }
        energy
    }

    /// Potential energy `V = −Σ mᵢ gravityᵀ com_i` (so that `g(q) = ∂V/∂q`).
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let poses = self.world_from_links(q);
        self.world_coms(&poses)
            .into_iter()
            .zip(&self.model.links)
            .map(|(c, link)| -link.inertial.mass * dot(self.model.gravity, c))
            .sum()
    }
}
