//! Parameters read from a link model (`link_model:` in a system file): a state-space
//! system attached to a body takes that body's numbers by name, so a filter built for a
//! patient cannot disagree with the plant generated for the same patient.
//!
//! ```yaml
//! link_model: { model: ../models/kamnik3.yaml, patient: ../patients/kamnik_mt.yaml }
//! parameters:
//!   m_hat: hat.mass                  # kg
//!   i_x: hat.inertia.yy              # kg·m², about the link's COM, link axes
//!   r_z_sh: shoulders.from_com.z     # m: a frame (or a link's joint) from its link's COM
//! ```
//!
//! With `coordinates:` (and `rates:`, `accelerations:`) naming the system's states or
//! inputs that are the model's joint coordinates, formulas may name its
//! coordinate-dependent quantities too ([`formula_quantity`]): `<point>.position.x`,
//! `.velocity.`, `.acceleration.` of a link's origin, `<link>.com` or a frame, and
//! `<link or frame>.rotation.xz`; the generator derives them on the link model's graph
//! (`mechanics::link_quantities`) and imports them into the system's.
//!
//! Parameter references, all constants of the model for its patient (in the link's frame):
//! `<link>.mass`, `<link>.com.<x|y|z>`, `<link>.inertia.<xx|yy|zz|xy|xz|yz>`,
//! `<point>.from_com.<x|y|z>` (a frame, or a link standing for its joint origin, from
//! the centre of mass of the link it is fixed to), and `total_mass`.

use crate::description::Model;

/// A link-model quantity a parameter names.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkQuantity {
    /// The model's total mass.
    TotalMass,
    /// A link's mass.
    Mass(usize),
    /// A component of a link's centre of mass (link frame).
    Com(usize, usize),
    /// A component `(row, column)` of a link's inertia about its centre of mass.
    Inertia(usize, usize, usize),
    /// A component of a point's position from its link's centre of mass: `(link,
    /// point in the link frame, axis)`.
    FromCom(usize, [f64; 3], usize),
}

/// The components a reference may end with.
const AXES: [&str; 3] = ["x", "y", "z"];
const INERTIA: [(&str, usize, usize); 6] = [
    ("xx", 0, 0),
    ("yy", 1, 1),
    ("zz", 2, 2),
    ("xy", 0, 1),
    ("xz", 0, 2),
    ("yz", 1, 2),
];

/// The index of component `a` (`x`, `y`, `z`), or what was expected.
fn axis(a: &str) -> Result<usize, String> {
    AXES.iter().position(|x| *x == a).ok_or_else(|| {
        format!(
            "`{}` is not a component: expected x, y or z",
            crate::text::bounded(a, 20)
        )
    })
}

/// Reads `text` as a reference into `model`, or says what was expected.
pub fn resolve(model: &Model, text: &str) -> Result<(LinkQuantity, f64), String> {
    let parts: Vec<&str> = text.trim().split('.').collect();
    if parts == ["total_mass"] {
        return Ok((
            LinkQuantity::TotalMass,
            model.links.iter().map(|l| l.inertial.mass).sum(),
        ));
    }
    let link_named = |n: &str| model.links.iter().position(|l| l.name == n);
    match parts.as_slice() {
        [name, field, rest @ ..] => {
            let field = *field;
            let names = || {
                let mut v: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
                v.extend(model.frames.iter().map(|f| f.name.as_str()));
                v.join(", ")
            };
            if field == "from_com" {
                let (link, point) = if let Some(i) = link_named(name) {
                    (i, [0.0; 3])
                } else if let Some(f) = model.frames.iter().find(|f| f.name == *name) {
                    (f.link, f.offset.translation)
                } else {
                    return Err(format!(
                        "`{}` is neither a link nor a frame of `{}` (it has {})",
                        crate::text::bounded(name, 40),
                        model.name,
                        names()
                    ));
                };
                let [a] = rest else {
                    return Err("expected `<point>.from_com.<x|y|z>`".into());
                };
                let a = axis(a)?;
                let value = point[a] - model.links[link].inertial.com[a];
                return Ok((LinkQuantity::FromCom(link, point, a), value));
            }
            let Some(link) = link_named(name) else {
                return Err(format!(
                    "`{}` is not a link of `{}` (it has {})",
                    crate::text::bounded(name, 40),
                    model.name,
                    model
                        .links
                        .iter()
                        .map(|l| l.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            };
            let m = &model.links[link].inertial;
            match (field, rest) {
                ("mass", []) => Ok((LinkQuantity::Mass(link), m.mass)),
                ("com", [a]) => {
                    let a = axis(a)?;
                    Ok((LinkQuantity::Com(link, a), m.com[a]))
                }
                ("inertia", [c]) => {
                    let Some(&(_, r, k)) = INERTIA.iter().find(|(n, _, _)| n == c) else {
                        return Err(format!(
                            "`{}` is not an inertia component: expected xx, yy, zz, xy, xz or yz",
                            crate::text::bounded(c, 20)
                        ));
                    };
                    Ok((LinkQuantity::Inertia(link, r, k), m.inertia[r][k]))
                }
                _ => Err(format!(
                    "`{}` is not a quantity of a link: expected `mass`, `com.<x|y|z>`, `inertia.<xx|yy|zz|xy|xz|yz>` or `from_com.<x|y|z>`",
                    crate::text::bounded(&parts[1..].join("."), 40)
                )),
            }
        }
        _ => Err("expected a number, `total_mass` or `<link or frame>.<quantity>`".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_read_the_models_numbers() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let loaded =
            crate::description::load(&root.join("descriptions/models/kamnik3.yaml"), None).unwrap();
        let m = &loaded.model;
        let hat = m.links.iter().position(|l| l.name == "hat").unwrap();
        let inertial = m.links[hat].inertial;
        assert_eq!(resolve(m, "hat.mass").unwrap().1, inertial.mass);
        assert_eq!(
            resolve(m, "hat.inertia.yy").unwrap().1,
            inertial.inertia[1][1]
        );
        assert_eq!(resolve(m, "hat.com.z").unwrap().1, inertial.com[2]);
        // The hip is the HAT's origin: below its COM by the COM height.
        assert_eq!(resolve(m, "hat.from_com.z").unwrap().1, -inertial.com[2]);
        let sh = resolve(m, "shoulders.from_com.z").unwrap().1;
        assert!(sh > 0.0 && sh < 0.5, "{sh}");
        let total: f64 = m.links.iter().map(|l| l.inertial.mass).sum();
        assert_eq!(resolve(m, "total_mass").unwrap().1, total);
        // Each wrong reference fails for its own reason.
        for (bad, why) in [
            (
                "hat",
                "expected a number, `total_mass` or `<link or frame>.<quantity>`",
            ),
            ("hat.massive", "`massive` is not a quantity of a link"),
            ("hat.com.w", "`w` is not a component: expected x, y or z"),
            ("hat.inertia.yx", "`yx` is not an inertia component"),
            ("head.mass", "`head` is not a link of"),
            ("nose.from_com.x", "`nose` is neither a link nor a frame of"),
            ("a.b.c.d", "`a` is not a link of"),
        ] {
            let e = resolve(m, bad).unwrap_err();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }
}

/// How a point of the link model moves: what a formula reads of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointMotion {
    /// World position (m).
    Position,
    /// World velocity (m/s): needs `rates:`.
    Velocity,
    /// World acceleration (m/s²): needs `rates:` and `accelerations:`.
    Acceleration,
}

/// A point of the link model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointRef {
    /// A link's origin (its joint).
    Origin(usize),
    /// A link's centre of mass.
    Com(usize),
    /// A frame's origin.
    Frame(usize),
}

/// A quantity of the link model that depends on its coordinates, named in a formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormulaQuantity {
    /// Component `axis` of a point's world position, velocity or acceleration.
    Point(PointRef, PointMotion, usize),
    /// Entry `(row, column)` of a link's or frame's rotation to the world: `Some(frame)`
    /// or `None` with the link.
    Rotation(usize, Option<usize>, usize, usize),
}

/// Reads a dotted formula name as a quantity of `model`: `<point>.<position | velocity |
/// acceleration>.<x|y|z>` with `<point>` a link (its origin), `<link>.com` or a frame,
/// and `<link or frame>.rotation.<xx|xy|…|zz>` (the world-from-link rotation's entry).
pub fn formula_quantity(model: &Model, text: &str) -> Result<FormulaQuantity, String> {
    let parts: Vec<&str> = text.split('.').collect();
    let link = |n: &str| model.links.iter().position(|l| l.name == n);
    let frame = |n: &str| model.frames.iter().position(|f| f.name == n);
    let motion = |m: &str| match m {
        "position" => Some(PointMotion::Position),
        "velocity" => Some(PointMotion::Velocity),
        "acceleration" => Some(PointMotion::Acceleration),
        _ => None,
    };
    let unknown = |n: &str| {
        let mut v: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
        v.extend(model.frames.iter().map(|f| f.name.as_str()));
        format!(
            "`{}` is neither a link nor a frame of `{}` (it has {})",
            crate::text::bounded(n, 40),
            model.name,
            v.join(", ")
        )
    };
    match parts.as_slice() {
        [name, "com", m, a] => {
            let l = link(name).ok_or_else(|| unknown(name))?;
            let m = motion(m).ok_or("expected `position`, `velocity` or `acceleration` after `com`")?;
            Ok(FormulaQuantity::Point(PointRef::Com(l), m, axis(a)?))
        }
        [name, "rotation", rc] => {
            let mut chars = rc.chars();
            let (Some(r), Some(c), None) = (chars.next(), chars.next(), chars.next()) else {
                return Err("expected a rotation entry such as `rotation.xz` (row, column)".into());
            };
            let (r, c) = (axis(&r.to_string())?, axis(&c.to_string())?);
            if let Some(l) = link(name) {
                Ok(FormulaQuantity::Rotation(l, None, r, c))
            } else if let Some(f) = frame(name) {
                Ok(FormulaQuantity::Rotation(model.frames[f].link, Some(f), r, c))
            } else {
                Err(unknown(name))
            }
        }
        [name, m, a] if motion(m).is_some() => {
            let m = motion(m).unwrap_or(PointMotion::Position);
            let p = if let Some(l) = link(name) {
                PointRef::Origin(l)
            } else if let Some(f) = frame(name) {
                PointRef::Frame(f)
            } else {
                return Err(unknown(name));
            };
            Ok(FormulaQuantity::Point(p, m, axis(a)?))
        }
        _ => Err("expected `<link or frame>.<position | velocity | acceleration>.<x|y|z>`, `<link>.com.<position | velocity | acceleration>.<x|y|z>` or `<link or frame>.rotation.<row><column>`".into()),
    }
}
