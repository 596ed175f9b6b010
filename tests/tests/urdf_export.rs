//! The URDF export of the shipped models loads in an independent URDF parser (`urdf-rs`)
//! and round-trips masses, centres of mass, inertias, joint types, axes and placements.

use std::path::Path;

use exodyn_cli::commands::urdf::to_urdf;
use exodyn_codegen::description::{self, JointKind, Pose};

fn check_round_trip(path: &str) {
    let model = description::load(Path::new(&format!("../{path}")), None)
        .map(|l| l.model)
        .unwrap_or_else(|e| panic!("{e}"));
    let text = to_urdf(&model);
    let robot = urdf_rs::read_from_string(&text).unwrap_or_else(|e| panic!("{path}: {e}\n{text}"));
    assert_eq!(robot.name, model.name);
    // Every link plus the world.
    assert_eq!(robot.links.len(), model.links.len() + 1);
    assert_eq!(robot.joints.len(), model.links.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
    for link in &model.links {
        let l = robot.links.iter().find(|l| l.name == link.name).unwrap();
        let i = &link.inertial;
        assert!(close(l.inertial.mass.value, i.mass), "{} mass", link.name);
        if i.mass > 0.0 {
            for k in 0..3 {
                assert!(
                    close(l.inertial.origin.xyz.0[k], i.com[k]),
                    "{} com",
                    link.name
                );
            }
            let t = &l.inertial.inertia;
            let got = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
            let want = [
                i.inertia[0][0],
                i.inertia[0][1],
                i.inertia[0][2],
                i.inertia[1][1],
                i.inertia[1][2],
                i.inertia[2][2],
            ];
            for (g, w) in got.iter().zip(want) {
                assert!(close(*g, w), "{} inertia {got:?} vs {want:?}", link.name);
            }
        }
        let j = robot
            .joints
            .iter()
            .find(|j| j.name == link.joint.name)
            .unwrap();
        let parent = link
            .parent
            .map_or("world", |p| model.links[p].name.as_str());
        assert_eq!(j.parent.link, parent);
        assert_eq!(j.child.link, link.name);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => panic!("unexpected joint type {other:?}"),
        };
        assert_eq!(kind, link.joint.kind);
        let origin = Pose::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
        for r in 0..3 {
            assert!(close(
                origin.translation[r],
                link.joint.origin.translation[r]
            ));
            for c in 0..3 {
                let (g, w) = (origin.rotation[r][c], link.joint.origin.rotation[r][c]);
                assert!((g - w).abs() < 1e-12, "{} origin rotation", link.joint.name);
            }
        }
        if kind != JointKind::Fixed {
            for k in 0..3 {
                assert!(
                    close(j.axis.xyz.0[k], link.joint.axis[k]),
                    "{} axis",
                    link.joint.name
                );
            }
        }
    }
}

#[test]
fn cass5_fixed_round_trips() {
    check_round_trip("descriptions/reference/cass5_fixed.yaml");
}

#[test]
fn every_shipped_model_round_trips() {
    for path in [
        "descriptions/reference/cass12_fixed.yaml",
        "descriptions/models/cass5.yaml",
        "descriptions/models/cass12.yaml",
        "descriptions/models/two_link_pendulum.yaml",
        "descriptions/models/planar3_dh.yaml",
        "descriptions/models/planar3_mdh.yaml",
    ] {
        check_round_trip(path);
    }
}
