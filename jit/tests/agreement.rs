//! Compiled-at-run-time functions against the two other evaluations of the same graph:
//! the interpreter (`Tape`, which evaluates the graph's own n-ary nodes) for every
//! function of every shipped model, and the generated Rust (`exodyn-generated`, built
//! from the same derivation by the emitter), which must agree bit for bit.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use exodyn_codegen::description;
use exodyn_codegen::generate;
use exodyn_codegen::mechanics::Derivation;
use exodyn_codegen::symbolic::{EvalOptions, Tape};
use exodyn_jit::plant::{JitModel, Selection};
use exodyn_runtime::{CentreOfMass, Kinematics, Plant, RigidBodyDynamics};

/// A small deterministic generator (xorshift64*), values in [-1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        x as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn descriptions(folder: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../descriptions")
        .join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("descriptions folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_function_of_every_shipped_model_agrees_with_the_interpreter() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut checked = 0;
    for path in descriptions("models")
        .into_iter()
        .chain(descriptions("reference"))
    {
        let loaded = description::load(&path, None).unwrap_or_else(|d| panic!("{d}"));
        let mut models = vec![loaded.model.clone()];
        for spec in loaded.model.hydro.iter().flat_map(|h| &h.sub_models) {
            models.push(loaded.model.sub_model(spec).expect("sub-model"));
        }
        for model in models {
            let derivation = Derivation::new(&model).expect("derivation");
            let jit = JitModel::from_derivation(&model, &derivation, None, Selection::Every)
                .expect("compiled");
            for (f, d) in generate::functions(&model, &derivation)
                .iter()
                .zip(&derivation.functions)
            {
                let compiled = jit.function(&d.id).expect("every function compiled");
                let roots = d.roots();
                let tape = Tape::new(&derivation.graph, &roots).expect("tape");
                for _ in 0..5 {
                    let inputs: Vec<Vec<f64>> = f
                        .inputs
                        .iter()
                        .map(|i| {
                            i.symbols
                                .iter()
                                .map(|&s| {
                                    let name = &derivation.graph.symbol_info(
                                        derivation.graph.as_symbol(s).expect("symbol"),
                                    );
                                    // Parameters near their size, states in [-1, 1).
                                    if name.name.starts_with("beta") {
                                        0.5 + 0.4 * rng.next()
                                    } else {
                                        rng.next()
                                    }
                                })
                                .collect()
                        })
                        .collect();
                    // The interpreter takes its inputs in its own symbol order.
                    let by_id: std::collections::HashMap<_, f64> = f
                        .inputs
                        .iter()
                        .zip(&inputs)
                        .flat_map(|(i, v)| i.symbols.iter().copied().zip(v.iter().copied()))
                        .collect();
                    let tape_inputs: Vec<f64> = tape.inputs().iter().map(|id| by_id[id]).collect();
                    let expected = tape
                        .eval_inputs(&tape_inputs, EvalOptions::default())
                        .expect("interpreter");
                    let mut outs: Vec<Vec<f64>> = f
                        .outputs
                        .iter()
                        .map(|q| vec![f64::NAN; q.entries.len()])
                        .collect();
                    let ins: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
                    let mut out_refs: Vec<&mut [f64]> =
                        outs.iter_mut().map(Vec::as_mut_slice).collect();
                    compiled.call(&ins, &mut out_refs).expect("lengths");
                    let got: Vec<f64> = outs.concat();
                    assert_eq!(got.len(), expected.len());
                    for (k, (a, b)) in got.iter().zip(&expected).enumerate() {
                        let scale = a.abs().max(b.abs()).max(1.0);
                        assert!(
                            (a - b).abs() <= 1e-12 * scale || (a.is_nan() && b.is_nan()),
                            "{} {} entry {k}: compiled {a}, interpreter {b}",
                            model.name,
                            d.name
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 500, "only {checked} evaluations");
}

#[test]
fn compiled_at_run_time_equals_the_generated_code_bit_for_bit() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../descriptions/models/cass12.yaml");
    let loaded = description::load(&path, None).unwrap_or_else(|d| panic!("{d}"));
    let jit = Arc::new(JitModel::new(&loaded.model).expect("compiled"));
    let plant = jit.plant::<12>().expect("12 degrees of freedom");
    let generated = exodyn_generated::cass12::Model::<f64>::new();
    let mut rng = Rng(7);
    for _ in 0..200 {
        let q: [f64; 12] = std::array::from_fn(|_| rng.next());
        let qd: [f64; 12] = std::array::from_fn(|_| 3.0 * rng.next());
        let tau: [f64; 12] = std::array::from_fn(|_| 50.0 * rng.next());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(plant.mass_matrix(&q).as_flattened()),
            bits(generated.mass_matrix(&q).as_flattened())
        );
        let (m, b) = plant.mass_matrix_and_bias(&q, &qd);
        let (gm, gb) = generated.mass_matrix_and_bias(&q, &qd);
        assert_eq!(bits(m.as_flattened()), bits(gm.as_flattened()));
        assert_eq!(bits(&b), bits(&gb));
        assert_eq!(
            bits(&plant.forward_dynamics_unchecked(&q, &qd, &tau)),
            bits(&generated.forward_dynamics_unchecked(&q, &qd, &tau))
        );
        assert_eq!(
            bits(&plant.inverse_dynamics(&q, &qd, &tau)),
            bits(&generated.inverse_dynamics(&q, &qd, &tau))
        );
        assert_eq!(
            bits(&plant.centre_of_mass(&q)),
            bits(&generated.centre_of_mass(&q))
        );
        for i in 0..plant.frame_names().len() {
            assert_eq!(
                bits(plant.frame_pose(i, &q).expect("pose").as_flattened()),
                bits(generated.frame_pose(i, &q).expect("pose").as_flattened())
            );
        }
    }
    assert_eq!(plant.frame_names(), generated.frame_names());
    assert_eq!(plant.joint_names(), generated.joint_names());
}

#[test]
fn a_call_with_wrong_lengths_is_refused() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../descriptions/models/two_link_pendulum.yaml");
    let loaded = description::load(&path, None).unwrap_or_else(|d| panic!("{d}"));
    let jit = JitModel::new(&loaded.model).expect("compiled");
    let g = jit
        .function(&exodyn_codegen::mechanics::FunctionId::Gravity)
        .expect("gravity");
    let mut out = [0.0; 2];
    let err = g.call(&[&[0.1]], &mut [&mut out]).unwrap_err();
    assert!(err.to_string().contains("lengths [2]"), "{err}");
    assert!(g.call(&[&[0.1, 0.2]], &mut [&mut out[..1]]).is_err());
    assert!(g.call(&[], &mut [&mut out]).is_err());
    g.call(&[&[0.1, 0.2]], &mut [&mut out])
        .expect("right lengths");
    assert!(out.iter().all(|x| x.is_finite()));
}
