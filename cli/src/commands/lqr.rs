//! `exodyn lqr`'s outputs: the design as JSON (keys `joints`, `pose`, `Q`, `R`, `K` rows
//! in joint order, `P`, `gravity_stiffness`, `split_stiffness`,
//! `closed_loop_eigenvalues` and `open_loop_eigenvalues` as `{"re": [...], "im": [...]}`,
//! `riccati_residual_relative`)
//! and as a table.

use nalgebra::DMatrix;
use serde_json::{json, Value};

use exodyn_codegen::control::Lqr;

fn rows(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| json!((0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()))
            .collect(),
    )
}

/// The design as pretty JSON, with a final newline.
pub fn json(lqr: &Lqr) -> String {
    let eig = &lqr.care.closed_loop;
    let open = lqr.open_loop();
    let value = json!({
        "joints": lqr.joints,
        "pose": lqr.pose,
        "Q": rows(&lqr.q),
        "R": rows(&lqr.r),
        "K": rows(&lqr.care.k),
        "P": rows(&lqr.care.p),
        "gravity_stiffness": rows(&lqr.gravity_stiffness),
        "split_stiffness": rows(&lqr.split_stiffness()),
        "closed_loop_eigenvalues": {
            "re": eig.iter().map(|e| e.re).collect::<Vec<f64>>(),
            "im": eig.iter().map(|e| e.im).collect::<Vec<f64>>(),
        },
        "open_loop_eigenvalues": {
            "re": open.iter().map(|e| e.re).collect::<Vec<f64>>(),
            "im": open.iter().map(|e| e.im).collect::<Vec<f64>>(),
        },
        "riccati_residual_relative": lqr.care.residual,
    });
    let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
    text.push('\n');
    text
}

fn matrix(out: &mut String, title: &str, m: &DMatrix<f64>, labels: &[String]) {
    out.push_str(&format!("{title}\n"));
    for i in 0..m.nrows() {
        let label = labels.get(i).map_or("", String::as_str);
        let row: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:>12.5}", m[(i, j)]))
            .collect();
        out.push_str(&format!("  {label:<16}{}\n", row.join(" ")));
    }
}

/// The design as a table.
pub fn table(lqr: &Lqr) -> String {
    let n = lqr.dof();
    let mut out = format!(
        "LQR of the linearisation about q* = {:?} (joints {})\n\n",
        lqr.pose,
        lqr.joints.join(", ")
    );
    let labels: Vec<String> = lqr.joints.clone();
    let states: Vec<String> = lqr
        .joints
        .iter()
        .map(|j| format!("q_{j}"))
        .chain(lqr.joints.iter().map(|j| format!("qd_{j}")))
        .collect();
    matrix(
        &mut out,
        "K (u = −K [q − q*; qd]; columns q, then qd)",
        &lqr.care.k,
        &labels,
    );
    out.push('\n');
    matrix(
        &mut out,
        "K_p + ∂g/∂q (Cass's K_p − G_L, the split-law stiffness)",
        &lqr.split_stiffness(),
        &labels,
    );
    out.push('\n');
    matrix(&mut out, "P", &lqr.care.p, &states);
    let mut eig = lqr.care.closed_loop.clone();
    eig.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
    out.push_str("\nclosed-loop eigenvalues (rad/s)\n");
    for e in eig {
        out.push_str(&format!("  {:>12.6} {:+.6}i\n", e.re, e.im));
    }
    out.push_str("\nopen-loop eigenvalues (rad/s), the design model A unstabilised\n");
    for e in lqr.open_loop() {
        out.push_str(&format!("  {:>12.6} {:+.6}i\n", e.re, e.im));
    }
    let p_eig = lqr.care.p.clone().symmetric_eigen().eigenvalues;
    let (lo, hi) = p_eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e.abs()), hi.max(e.abs()))
    });
    out.push_str(&format!(
        "\nRiccati relative residual {:.3e}; condition of P {:.3e}; {} states\n",
        lqr.care.residual,
        hi / lo,
        2 * n
    ));
    out
}
