//! Symbolic pipeline benchmark: a chain of 30 homogeneous transforms with joint rotations
//! about alternating x/y/z axes and constant link offsets. Each iteration builds the
//! chain in a fresh graph, multiplies it out, differentiates the 12 entries of the end
//! transform with respect to the 30 angles, counts operations, and emits and formats the
//! code. Stages are also measured on their own.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_codegen::emit::{Function, Input, RustFile};
use exodyn_codegen::symbolic::{Graph, Id, Quantity, SymbolKind};
use std::hint::black_box;

const LINKS: usize = 30;

/// The end transform's 12 entries (rotation row-major, then translation) and the angles.
fn chain(g: &mut Graph) -> (Vec<Id>, Vec<Id>) {
    let q: Vec<Id> = (0..LINKS)
        .map(|i| {
            g.symbol(&format!("q{i}"), SymbolKind::JointPosition)
                .expect("valid name")
        })
        .collect();
    let (zero, one) = (g.zero(), g.one());
    let mut r = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    let mut p = [zero; 3];
    for (i, &angle) in q.iter().enumerate() {
        let (c, s) = (g.cos(angle), g.sin(angle));
        let ns = g.neg(s);
        let local = match i % 3 {
            0 => [[one, zero, zero], [zero, c, ns], [zero, s, c]],
            1 => [[c, zero, s], [zero, one, zero], [ns, zero, c]],
            _ => [[c, ns, zero], [s, c, zero], [zero, zero, one]],
        };
        let mut next = [[zero; 3]; 3];
        for (row, next_row) in r.iter().zip(next.iter_mut()) {
            for (j, entry) in next_row.iter_mut().enumerate() {
                let terms: Vec<Id> = (0..3).map(|k| g.mul(row[k], local[k][j])).collect();
                *entry = g.sum(&terms);
            }
        }
        r = next;
        let offset = [0.1, 0.02 * (i % 3) as f64, 0.25];
        for (row, pi) in r.iter().zip(p.iter_mut()) {
            let mut terms = vec![*pi];
            for (k, &o) in offset.iter().enumerate() {
                terms.push(g.scale(o, row[k]));
            }
            *pi = g.sum(&terms);
        }
    }
    (r.iter().flatten().copied().chain(p).collect(), q)
}

struct Outcome {
    nodes: usize,
    ops: String,
    code_bytes: usize,
}

fn pipeline() -> Outcome {
    let mut g = Graph::new();
    let (end, q) = chain(&mut g);
    let jacobian = g.jacobian(&end, &q).expect("symbols");
    let entries: Vec<Id> = jacobian.iter().flatten().copied().collect();
    let ops = g.op_counts(&entries).to_string();
    let mut file = RustFile::new("codegen/benches/transform_chain.rs", b"30-link chain");
    file.function(Function {
        name: "end_transform_jacobian".into(),
        doc: "d T / d q of the 30-link chain.".into(),
        inputs: vec![Input::array("q", q)],
        outputs: vec![Quantity::matrix("d_end_d_q", &jacobian).expect("rectangular")],
    });
    let code = file.render(&g).expect("emits");
    Outcome {
        nodes: g.len(),
        ops,
        code_bytes: code.len(),
    }
}

fn bench(c: &mut Criterion) {
    let o = pipeline();
    let mut g = Graph::new();
    let (end, _) = chain(&mut g);
    let chain_nodes = g.len();
    let chain_ops = g.op_counts(&end);
    eprintln!("end transform: {chain_nodes} nodes, {chain_ops}");
    eprintln!(
        "with 12x30 Jacobian: {} nodes, {}; {} bytes of code",
        o.nodes, o.ops, o.code_bytes
    );

    c.bench_function("chain30/build", |b| {
        b.iter(|| {
            let mut g = Graph::new();
            black_box(chain(&mut g));
        })
    });
    c.bench_function("chain30/build+jacobian", |b| {
        b.iter(|| {
            let mut g = Graph::new();
            let (end, q) = chain(&mut g);
            black_box(g.jacobian(&end, &q).expect("symbols"));
        })
    });
    c.bench_function("chain30/full_pipeline", |b| {
        b.iter(|| black_box(pipeline()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
