//! Reviewed snapshots: the two-link pendulum's equations and generated code, and the
//! texts of API misuse errors. Review changes with `cargo insta review`.

use exodyn_cli::commands::demo::TwoLinkPendulum;
use exodyn_codegen::emit::{Function, Input, RustFile};
use exodyn_codegen::symbolic::{Bindings, EvalOptions, Graph, Quantity, SymbolKind};

#[test]
fn pendulum_equations() {
    let p = TwoLinkPendulum::derive().unwrap();
    insta::assert_snapshot!(p.equations().unwrap());
}

#[test]
fn pendulum_generated_code() {
    let p = TwoLinkPendulum::derive().unwrap();
    insta::assert_snapshot!(p.rust_file().unwrap());
}

#[test]
fn misuse_error_messages() {
    let mut g = Graph::new();
    let q = g.symbol("q0", SymbolKind::JointPosition).unwrap();
    let m = g.symbol("m", SymbolKind::Parameter).unwrap();
    let s = g.sin(q);
    let y = g.mul(m, s);
    let nan = g.constant(f64::NAN);
    let bad = g.add(s, nan);
    let opts = EvalOptions {
        require_finite: true,
    };
    let mut messages = vec![
        g.symbol("q0", SymbolKind::Torque).unwrap_err().to_string(),
        g.symbol("left knee", SymbolKind::JointPosition)
            .unwrap_err()
            .to_string(),
        g.try_constant(f64::INFINITY).unwrap_err().to_string(),
        g.derivative(y, s).unwrap_err().to_string(),
        g.eval(&[y], &Bindings::new().with(q, 0.1), opts)
            .unwrap_err()
            .to_string(),
        g.eval(
            &[y],
            &Bindings::new().with(q, 0.1).with(q, 0.2).with(m, 1.0),
            opts,
        )
        .unwrap_err()
        .to_string(),
        g.eval(&[bad], &Bindings::new().with(q, 0.1), opts)
            .unwrap_err()
            .to_string(),
        Quantity::matrix("jacobian", &[vec![q, m], vec![q]])
            .unwrap_err()
            .to_string(),
    ];
    let function = |outputs: Vec<Quantity>, inputs: Vec<Input>| Function {
        name: "f".into(),
        doc: String::new(),
        inputs,
        outputs,
    };
    let q_input = Input::array("q", vec![q]);
    let cases = [
        function(vec![Quantity::scalar("y", y)], vec![q_input.clone()]),
        function(vec![Quantity::scalar("y", bad)], vec![q_input.clone()]),
        function(
            vec![Quantity::scalar("y", s)],
            vec![q_input.clone(), Input::array("again", vec![q])],
        ),
        function(
            vec![Quantity::scalar("y", s)],
            vec![Input::array("q", vec![s])],
        ),
        function(
            vec![Quantity {
                name: "v".into(),
                shape: exodyn_codegen::symbolic::Shape::Vector(3),
                entries: vec![s],
            }],
            vec![q_input.clone()],
        ),
        function(
            vec![Quantity::scalar("y", s)],
            vec![Input::array("q°", vec![q])],
        ),
    ];
    for f in cases {
        let mut file = RustFile::new("misuse", b"");
        file.function(f);
        messages.push(file.render(&g).unwrap_err().to_string());
    }
    insta::assert_snapshot!(messages.join("\n"));
}

fn load(path: &str) -> exodyn_codegen::description::Model {
    exodyn_codegen::description::load(std::path::Path::new(&format!("../{path}")), None)
        .map(|l| l.model)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Every shipped model, as a reviewer reads it: the operation count of each generated
/// function, then the equations of `g(q)` and `M(q)` (the Cass models for the thesis
/// patient their files name). A change of the derivation shows here as a reviewed diff.
#[test]
fn shipped_model_equations_and_operation_counts() {
    use exodyn_codegen::mechanics::FunctionId;
    insta::glob!("../../descriptions", "{models,reference}/*.yaml", |path| {
        let model = exodyn_codegen::load(path, None)
            .unwrap_or_else(|e| panic!("{e}"))
            .model;
        let generated = exodyn_codegen::generate(&model, &Default::default()).unwrap();
        let mut text = format!(
            "model {} ({} degrees of freedom), from {}\n\n{:<24} {:>7} {:>7} {:>5} {:>7} {:>9}\n",
            model.name,
            model.dof(),
            model.source,
            "function",
            "add",
            "mul",
            "div",
            "sin_cos",
            "arith"
        );
        for (name, c) in generated.op_counts() {
            text.push_str(&format!(
                "{name:<24} {:>7} {:>7} {:>5} {:>7} {:>9}\n",
                c.add,
                c.mul,
                c.div,
                c.sin_cos,
                c.arithmetic()
            ));
        }
        let d = &generated.derivation;
        let mut quantities = Vec::new();
        for id in [FunctionId::Gravity, FunctionId::MassMatrix] {
            if let Some(f) = d.function(&id) {
                quantities.extend(f.outputs.clone());
            }
        }
        text.push('\n');
        text.push_str(&d.graph.print_equations(&quantities).unwrap());
        insta::assert_snapshot!(text);
    });
}

/// The complete generated module of the 5-DOF Cass reference model.
#[test]
fn cass5_fixed_generated_source() {
    let model = load("descriptions/reference/cass5_fixed.yaml");
    let generated = exodyn_codegen::generate(&model, &Default::default()).unwrap();
    insta::assert_snapshot!(generated.code);
}

/// Kong's swing leg as the generator derives it from `kong7.yaml`: the operation counts
/// of its functions and the equations of buoyancy (`beta_b` the immersion) and of the
/// exact drag (SEEDS E2, E4), as a reviewer reads them.
#[test]
fn kong7_swing_sub_model_buoyancy_and_drag_equations() {
    use exodyn_codegen::mechanics::FunctionId;
    let model = load("descriptions/models/kong7.yaml");
    let spec = model
        .hydro
        .as_ref()
        .unwrap()
        .sub_models
        .iter()
        .find(|s| s.name == "swing_left")
        .unwrap();
    let swing = model.sub_model(spec).unwrap();
    let generated = exodyn_codegen::generate(&swing, &Default::default()).unwrap();
    let mut text = format!(
        "sub-model {} of {} (coordinates {:?})\n\n",
        swing.name,
        model.name,
        swing.joint_names()
    );
    for (name, c) in generated.op_counts() {
        if name.starts_with("buoyancy") || name.starts_with("drag") || name.starts_with("reynolds")
        {
            text.push_str(&format!(
                "{name:<24} add {:>5} mul {:>5} div {:>3} sin_cos {:>3}\n",
                c.add, c.mul, c.div, c.sin_cos
            ));
        }
    }
    let d = &generated.derivation;
    let mut quantities = Vec::new();
    for id in [FunctionId::Buoyancy, FunctionId::Drag] {
        quantities.extend(d.function(&id).unwrap().outputs.clone());
    }
    text.push('\n');
    text.push_str(&d.graph.print_equations(&quantities).unwrap());
    insta::assert_snapshot!(text);
}

/// Kamnik's PDRAMA filter as the generator derives it from `descriptions/systems/`: the
/// operation counts of `f`, `h` and their Jacobians, then their equations.
#[test]
fn pdrama_system_equations_and_operation_counts() {
    let path = std::path::Path::new("../descriptions/systems/pdrama.yaml");
    let system = exodyn_codegen::description::load_system(path).unwrap_or_else(|d| panic!("{d}"));
    let generated =
        exodyn_codegen::generate::generate_system(&system, &Default::default()).unwrap();
    let mut text = format!(
        "system {} ({} states, {} measurements, {} inputs)\n\n",
        system.name,
        system.states.len(),
        system.measurements.len(),
        system.inputs.len()
    );
    for (name, c) in generated.op_counts() {
        text.push_str(&format!(
            "{name:<18} add {:>4} mul {:>4} div {:>3} sin_cos {:>2}\n",
            c.add, c.mul, c.div, c.sin_cos
        ));
    }
    let quantities: Vec<_> = generated
        .functions
        .iter()
        .flat_map(|(_, q)| q.clone())
        .collect();
    text.push('\n');
    text.push_str(&generated.graph.print_equations(&quantities).unwrap());
    insta::assert_snapshot!(text);
}

/// The typed layouts name the same indices as the name lists.
#[test]
fn layouts_index_the_name_lists() {
    use exodyn_generated::{cass12, cass5, kong7, pdrama};
    assert_eq!(cass5::JOINT_NAMES[cass5::joint::KNEE], "knee");
    assert_eq!(
        cass5::JOINT_NAMES[cass5::joint::HIP_SAGITTAL],
        "hip_sagittal"
    );
    assert_eq!(cass12::JOINT_NAMES[cass12::joint::R_KNEE], "r_knee");
    assert_eq!(kong7::JOINT_NAMES[kong7::joint::ANKLE_RIGHT], "ankle_right");
    assert_eq!(
        kong7::swing_left::JOINT_NAMES[kong7::swing_left::joint::BASE_PITCH],
        "base_pitch"
    );
    assert_eq!(
        pdrama::MEASUREMENT_NAMES[pdrama::measurement::F_Z_SH],
        "f_z_sh"
    );
    assert_eq!(pdrama::STATE_NAMES[pdrama::state::F_Z_ROBO], "f_z_robo");
    assert_eq!(pdrama::INPUT_NAMES[pdrama::input::M_X_HIP], "m_x_hip");
}
