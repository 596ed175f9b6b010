//! Export of a [`Model`] as URDF, for users of Pinocchio, MuJoCo, Drake and ROS.
//!
//! Root links hang from a massless `world` link. Revolute joints get wide limits (±2π;
//! exodyn descriptions carry none) so that tools keep one coordinate per joint, as they
//! would not for URDF's `continuous` joints. MassDistribution frames sit at the centre of mass
//! with the link's axes.

use std::fmt::Write;

use exodyn_codegen::description::{JointKind, Model, Pose};

/// Roll, pitch and yaw of a rotation in URDF's convention `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy(pose: &Pose) -> [f64; 3] {
    let r = &pose.rotation;
    let pitch = (-r[2][0]).clamp(-1.0, 1.0).asin();
    if r[2][0].abs() < 1.0 - 1e-12 {
        [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
    } else {
        // Gimbal lock: only roll ± yaw is defined; put it all in yaw.
        [0.0, pitch, (-r[0][1]).atan2(r[1][1])]
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn triple(v: [f64; 3]) -> String {
    format!("{:?} {:?} {:?}", v[0], v[1], v[2])
}

/// The model as a URDF document.
pub fn to_urdf(model: &Model) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- exported by exodyn-codegen {} from {} -->",
        exodyn_codegen::emit::GENERATOR_VERSION,
        comment_text(&model.source)
    );
    let _ = writeln!(out, "<robot name=\"{}\">", escape(&model.name));
    let _ = writeln!(out, "  <link name=\"world\"/>");
    for link in &model.links {
        let i = &link.inertial;
        let _ = writeln!(out, "  <link name=\"{}\">", escape(&link.name));
        if i.mass > 0.0 {
            let t = &i.inertia;
            let _ = writeln!(out, "    <inertial>");
            let _ = writeln!(
                out,
                "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
                triple(i.com)
            );
            let _ = writeln!(out, "      <mass value=\"{:?}\"/>", i.mass);
            let _ = writeln!(
                out,
                "      <inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/>",
                t[0][0], t[0][1], t[0][2], t[1][1], t[1][2], t[2][2]
            );
            let _ = writeln!(out, "    </inertial>");
        }
        let _ = writeln!(out, "  </link>");
    }
    for link in &model.links {
        let j = &link.joint;
        let parent = link
            .parent
            .map_or("world", |p| model.links[p].name.as_str());
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        };
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{kind}\">",
            escape(&j.name)
        );
        let _ = writeln!(out, "    <parent link=\"{}\"/>", escape(parent));
        let _ = writeln!(out, "    <child link=\"{}\"/>", escape(&link.name));
        let _ = writeln!(
            out,
            "    <origin xyz=\"{}\" rpy=\"{}\"/>",
            triple(j.origin.translation),
            triple(rpy(&j.origin))
        );
        if j.kind != JointKind::Fixed {
            let _ = writeln!(out, "    <axis xyz=\"{}\"/>", triple(j.axis));
            let _ = writeln!(
                out,
                "    <limit lower=\"{:?}\" upper=\"{:?}\" effort=\"1000.0\" velocity=\"100.0\"/>",
                -std::f64::consts::TAU,
                std::f64::consts::TAU
            );
        }
        let _ = writeln!(out, "  </joint>");
    }
    let _ = writeln!(out, "</robot>");
    out
}

/// Text safe inside an XML comment: one line (control characters escaped), and no `--`
/// (XML 1.0, §2.5 forbids it in comments), written `-\u{2010}` instead.
fn comment_text(s: &str) -> String {
    let mut out = exodyn_codegen::text::one_line(s).into_owned();
    while out.contains("--") {
        out = out.replace("--", "-\u{2010}");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::rpy;
    use exodyn_codegen::description::Pose;

    #[test]
    fn rpy_inverts_the_urdf_convention() {
        for angles in [
            [0.1, -0.4, 2.0],
            [0.0, 0.0, 0.0],
            [-2.5, 1.2, -0.3],
            [0.3, std::f64::consts::FRAC_PI_2, 0.0],
        ] {
            let pose = Pose::from_xyz_rpy([0.0; 3], angles);
            let back = Pose::from_xyz_rpy([0.0; 3], rpy(&pose));
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (pose.rotation[i][j] - back.rotation[i][j]).abs() < 1e-9,
                        "{angles:?}"
                    );
                }
            }
        }
    }
}
