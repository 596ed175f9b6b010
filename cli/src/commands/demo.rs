//! The planar two-link pendulum written out by hand with the symbolic API: the smallest
//! complete example of the pipeline, used by `exodyn demo`, the snapshot tests and the
//! generated crate until descriptions drive generation.
//!
//! Both links swing in the vertical x–z plane (z up, gravity `-9.81 z`); `q0` is the
//! angle of link 1 from the x axis, `q1` that of link 2 relative to link 1. Link `i` has
//! mass `m{i}` with its centre of mass `l{i}c` along the link; link 1 is `l1` long.

use exodyn_codegen::emit::{EmitError, Function, Input, RustFile};
use exodyn_codegen::symbolic::{Graph, Id, Quantity, SymbolKind, SymbolicError};

/// Standard gravity used by the example (m/s²).
pub const GRAVITY: f64 = 9.81;

/// Symbols and derived quantities of the pendulum, all in one graph.
#[derive(Clone, Debug)]
pub struct TwoLinkPendulum {
    /// The graph holding every expression below.
    pub graph: Graph,
    /// Joint angles `[q0, q1]` (rad).
    pub q: Vec<Id>,
    /// Parameters `[m1, m2, l1, l1c, l2c]` (kg, kg, m, m, m).
    pub params: Vec<Id>,
    /// Centre of mass of link 1, `[x, z]` (m).
    pub com1: Vec<Id>,
    /// Centre of mass of link 2, `[x, z]` (m).
    pub com2: Vec<Id>,
    /// `d com1 / d q` (2×2, rows x and z).
    pub jacobian_com1: Vec<Vec<Id>>,
    /// `d com2 / d q` (2×2, rows x and z).
    pub jacobian_com2: Vec<Vec<Id>>,
    /// Potential energy `V = g (m1 z1 + m2 z2)` (J).
    pub potential_energy: Id,
    /// Gravity torques `dV/dq` (N·m).
    pub gravity: Vec<Id>,
}

impl TwoLinkPendulum {
    /// Derives every quantity.
    ///
    /// # Errors
    /// Only on misuse of the symbolic API, which this code does not commit.
    pub fn derive() -> Result<Self, SymbolicError> {
        let mut g = Graph::new();
        let q0 = g.symbol("q0", SymbolKind::JointPosition)?;
        let q1 = g.symbol("q1", SymbolKind::JointPosition)?;
        let names = ["m1", "m2", "l1", "l1c", "l2c"];
        let params = names
            .iter()
            .map(|n| g.symbol(n, SymbolKind::Parameter))
            .collect::<Result<Vec<_>, _>>()?;
        let [m1, m2, l1, l1c, l2c] = [params[0], params[1], params[2], params[3], params[4]];

        let q01 = g.add(q0, q1);
        let (c0, s0) = (g.cos(q0), g.sin(q0));
        let (c01, s01) = (g.cos(q01), g.sin(q01));
        let com1 = vec![g.mul(l1c, c0), g.mul(l1c, s0)];
        let elbow = [g.mul(l1, c0), g.mul(l1, s0)];
        let reach = [g.mul(l2c, c01), g.mul(l2c, s01)];
        let com2 = vec![g.add(elbow[0], reach[0]), g.add(elbow[1], reach[1])];
        let q = vec![q0, q1];
        let jacobian_com1 = g.jacobian(&com1, &q)?;
        let jacobian_com2 = g.jacobian(&com2, &q)?;
        let weight1 = g.mul(m1, com1[1]);
        let weight2 = g.mul(m2, com2[1]);
        let heights = g.add(weight1, weight2);
        let potential_energy = g.scale(GRAVITY, heights);
        let gravity = g.jacobian(&[potential_energy], &q)?.remove(0);
        Ok(TwoLinkPendulum {
            graph: g,
            q,
            params,
            com1,
            com2,
            jacobian_com1,
            jacobian_com2,
            potential_energy,
            gravity,
        })
    }

    /// The quantities in review order.
    ///
    /// # Errors
    /// Never for this model (the Jacobians are square).
    pub fn quantities(&self) -> Result<Vec<Quantity>, SymbolicError> {
        Ok(vec![
            Quantity::vector("com1", self.com1.clone()),
            Quantity::vector("com2", self.com2.clone()),
            Quantity::matrix("jacobian_com1", &self.jacobian_com1)?,
            Quantity::matrix("jacobian_com2", &self.jacobian_com2)?,
            Quantity::scalar("potential_energy", self.potential_energy),
            Quantity::vector("gravity", self.gravity.clone()),
        ])
    }

    /// The equations as printed for review.
    ///
    /// # Errors
    /// Never for this model.
    pub fn equations(&self) -> Result<String, SymbolicError> {
        self.graph.print_equations(&self.quantities()?)
    }

    /// The generated Rust file: one function per group of quantities.
    ///
    /// # Errors
    /// Never for this model.
    pub fn rust_file(&self) -> Result<String, EmitError> {
        let symbolic = |error| EmitError::Symbolic {
            function: "two_link_pendulum".into(),
            error,
        };
        let inputs = vec![
            Input::array("q", self.q.clone()),
            Input::array("p", self.params.clone()),
        ];
        let function = |name: &str, doc: &str, outputs: Vec<Quantity>| Function {
            name: name.into(),
            doc: doc.into(),
            inputs: inputs.clone(),
            outputs,
        };
        let label = "codegen/src/demo.rs (two-link pendulum written with the API)";
        let source = self.equations().map_err(symbolic)?;
        let mut file = RustFile::new(label, source.as_bytes());
        file.function(function(
            "com_positions",
            "Centres of mass of both links, `[x, z]` in metres.",
            vec![
                Quantity::vector("com1", self.com1.clone()),
                Quantity::vector("com2", self.com2.clone()),
            ],
        ))
        .function(function(
            "com_jacobians",
            "Jacobians `d com_i / d q` of both centres of mass (rows x, z; m/rad).",
            vec![
                Quantity::matrix("jacobian_com1", &self.jacobian_com1).map_err(symbolic)?,
                Quantity::matrix("jacobian_com2", &self.jacobian_com2).map_err(symbolic)?,
            ],
        ))
        .function(function(
            "potential_energy",
            "Potential energy of both links in gravity (J).",
            vec![Quantity::scalar("potential_energy", self.potential_energy)],
        ))
        .function(function(
            "gravity_torques",
            "Joint torques `dV/dq` that hold the pose against gravity (N·m).",
            vec![Quantity::vector("gravity", self.gravity.clone())],
        ));
        file.render(&self.graph)
    }
}

#[cfg(test)]
mod tests {
    use super::TwoLinkPendulum;
    use exodyn_codegen::symbolic::{Bindings, EvalOptions};

    #[test]
    fn gravity_matches_the_textbook_formula() {
        let p = TwoLinkPendulum::derive().unwrap();
        let (q0, q1) = (0.3, -0.7);
        let [m1, m2, l1, l1c, l2c] = [2.0, 1.5, 0.4, 0.2, 0.25];
        let b = Bindings::new()
            .with_all(&p.q, &[q0, q1])
            .with_all(&p.params, &[m1, m2, l1, l1c, l2c]);
        let g = p
            .graph
            .eval(&p.gravity, &b, EvalOptions::default())
            .unwrap();
        let g1 = 9.81 * m2 * l2c * f64::cos(q0 + q1);
        let g0 = 9.81 * (m1 * l1c + m2 * l1) * f64::cos(q0) + g1;
        assert!(
            (g[0] - g0).abs() < 1e-12 && (g[1] - g1).abs() < 1e-12,
            "{g:?}"
        );
    }
}
