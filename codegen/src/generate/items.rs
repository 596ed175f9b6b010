//! The items of a generated module besides its functions: constants (`NAME`, `DOF`,
//! joint, link and parameter names, gravity), the `Model` type and its implementations of
//! the runtime's model traits.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::description::Model;
use crate::mechanics::{Derivation, FunctionId};

/// Constants, the model type and its trait implementations.
pub(super) fn model_items(model: &Model, d: &Derivation, runtime: &syn::Path) -> TokenStream {
    let n = model.dof();
    let n_lit = Literal::usize_unsuffixed(n);
    let joints = model.joint_names();
    let link_names: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    let links_lit = Literal::usize_unsuffixed(link_names.len());
    let p = model.symbolic.len();
    let p_lit = Literal::usize_unsuffixed(p);
    let param_names = d.parameter_names();
    let defaults: Vec<TokenStream> = model
        .symbolic
        .iter()
        .map(|s| {
            let v = model.parameter_value(s);
            let lit = Literal::f64_unsuffixed(v.abs());
            if v < 0.0 {
                quote! { T::lit(-#lit) }
            } else {
                quote! { T::lit(#lit) }
            }
        })
        .collect();
    let has = |id: FunctionId| d.function(&id).is_some();
    let (params_arg, struct_def) = if p == 0 {
        (
            quote! {},
            quote! {
                /// The model as a value implementing the runtime's model traits, computing
                /// in `T` (`f32` or `f64`); every parameter is folded into the code.
                #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
                pub struct Model<T> {
                    _scalar: core::marker::PhantomData<T>,
                }
                impl<T> Model<T> {
                    /// The model (it holds no data).
                    pub const fn new() -> Self {
                        Model { _scalar: core::marker::PhantomData }
                    }
                }
            },
        )
    } else {
        (
            quote! { , &self.params },
            quote! {
                /// The model with its symbolic parameters (see [`PARAMETER_NAMES`]),
                /// computing in `T` (`f32` or `f64`); `Default` gives the values of the
                /// description.
                #[derive(Clone, Copy, Debug, PartialEq)]
                pub struct Model<T> {
                    /// Values of the symbolic parameters, in [`PARAMETER_NAMES`] order.
                    pub params: [T; #p_lit],
                }
                impl<T: #runtime::Real> Default for Model<T> {
                    fn default() -> Self {
                        Model { params: [#(#defaults),*] }
                    }
                }
                impl<T: #runtime::Real> Model<T> {
                    /// The model with the description's parameter values.
                    pub fn new() -> Self {
                        Self::default()
                    }
                }
            },
        )
    };
    let generics = quote! { <T: #runtime::Real> };
    let ty = quote! { Model<T> };
    let mut impls = quote! {
        impl #generics #runtime::Plant for #ty {
            type Real = T;
            const NAME: &'static str = NAME;
            const SOURCE_SHA256: &'static str = SOURCE_SHA256;
            const PATIENT_SHA256: &'static str = PATIENT_SHA256;
            fn joint_names(&self) -> &'static [&'static str] { &JOINT_NAMES }
        }
    };
    // The trait's forward dynamics is the LDLᵀ solve where the model has one, else the
    // articulated-body algorithm (models above `CUBIC_DOF_LIMIT`).
    let forward = d.forward_dynamics().map(|f| format_ident!("{}", f.name));
    let dynamics = FunctionId::DYNAMICS
        .into_iter()
        .filter(|f| *f != FunctionId::ForwardDynamics)
        .chain([FunctionId::MassMatrixAndBias])
        .all(has);
    if let (true, Some(forward)) = (dynamics, forward) {
        impls.extend(quote! {
            impl #generics #runtime::RigidBodyDynamics<#n_lit> for #ty {
                fn mass_matrix(&self, q: &[T; #n_lit]) -> [[T; #n_lit]; #n_lit] { mass_matrix(q #params_arg) }
                fn coriolis(&self, q: &[T; #n_lit], qd: &[T; #n_lit]) -> [T; #n_lit] { coriolis(q, qd #params_arg) }
                fn gravity(&self, q: &[T; #n_lit]) -> [T; #n_lit] { gravity(q #params_arg) }
                fn nonlinear_effects(&self, q: &[T; #n_lit], qd: &[T; #n_lit]) -> [T; #n_lit] { nonlinear_effects(q, qd #params_arg) }
                fn mass_matrix_and_bias(&self, q: &[T; #n_lit], qd: &[T; #n_lit]) -> ([[T; #n_lit]; #n_lit], [T; #n_lit]) {
                    let mut m = [[T::zero(); #n_lit]; #n_lit];
                    let mut b = [T::zero(); #n_lit];
                    mass_matrix_and_bias(q, qd #params_arg, &mut m, &mut b);
                    (m, b)
                }
                fn inverse_dynamics(&self, q: &[T; #n_lit], qd: &[T; #n_lit], qdd: &[T; #n_lit]) -> [T; #n_lit] { inverse_dynamics(q, qd, qdd #params_arg) }
                fn forward_dynamics_unchecked(&self, q: &[T; #n_lit], qd: &[T; #n_lit], tau: &[T; #n_lit]) -> [T; #n_lit] { #forward(q, qd, tau #params_arg) }
            }
        });
    }
    let only_params = if p == 0 {
        quote! {}
    } else {
        quote! { &self.params }
    };
    if has(FunctionId::CentreOfMass) && has(FunctionId::ComJacobian) {
        impls.extend(quote! {
            impl #generics #runtime::CentreOfMass<#n_lit> for #ty {
                fn total_mass(&self) -> T { total_mass(#only_params) }
                fn centre_of_mass(&self, q: &[T; #n_lit]) -> [T; 3] { centre_of_mass(q #params_arg) }
                fn com_jacobian(&self, q: &[T; #n_lit]) -> [[T; #n_lit]; 3] { com_jacobian(q #params_arg) }
            }
        });
    }
    if has(FunctionId::KineticEnergy) && has(FunctionId::PotentialEnergy) {
        impls.extend(quote! {
            impl #generics #runtime::Energy<#n_lit> for #ty {
                fn kinetic_energy(&self, q: &[T; #n_lit], qd: &[T; #n_lit]) -> T { kinetic_energy(q, qd #params_arg) }
                fn potential_energy(&self, q: &[T; #n_lit]) -> T { potential_energy(q #params_arg) }
            }
        });
    }
    if has(FunctionId::Linearisation) {
        let pose = model.linearisation_pose.iter().map(|&v| signed_lit(v));
        let args = if p == 0 {
            quote! { &mut m, &mut dg }
        } else {
            quote! { &self.params, &mut m, &mut dg }
        };
        impls.extend(quote! {
            impl #generics #runtime::Linearisation<#n_lit> for #ty {
                fn linearisation_pose(&self) -> [T; #n_lit] { [#(T::lit(#pose)),*] }
                fn linearised_mass_matrix(&self) -> [[T; #n_lit]; #n_lit] {
                    let mut m = [[T::zero(); #n_lit]; #n_lit];
                    let mut dg = [[T::zero(); #n_lit]; #n_lit];
                    linearisation(#args);
                    m
                }
                fn gravity_stiffness(&self) -> [[T; #n_lit]; #n_lit] {
                    let mut m = [[T::zero(); #n_lit]; #n_lit];
                    let mut dg = [[T::zero(); #n_lit]; #n_lit];
                    linearisation(#args);
                    dg
                }
            }
        });
    }
    impls.extend(kinematics_impl(model, d, runtime, &params_arg));
    let (values, values_mut) = if p == 0 {
        (quote! { &[] }, quote! { &mut [] })
    } else {
        (quote! { &self.params }, quote! { &mut self.params })
    };
    impls.extend(quote! {
        impl #generics #runtime::Parameters for #ty {
            fn parameter_names(&self) -> &'static [&'static str] { &PARAMETER_NAMES }
            fn parameters(&self) -> &[T] { #values }
            fn parameters_mut(&mut self) -> &mut [T] { #values_mut }
        }
    });
    if model.lqr.is_some() {
        impls.extend(quote! {
            impl #generics #runtime::LqrDesign<#n_lit> for #ty {
                fn lqr_split_stiffness(&self) -> [[f64; #n_lit]; #n_lit] { lqr::SPLIT_STIFFNESS }
                fn lqr_kp(&self) -> [[f64; #n_lit]; #n_lit] { lqr::KP }
                fn lqr_kd(&self) -> [[f64; #n_lit]; #n_lit] { lqr::KD }
                fn lqr_gravity_stiffness(&self) -> [[f64; #n_lit]; #n_lit] { lqr::GRAVITY_STIFFNESS }
            }
        });
    }
    let hydro_items = hydro_items(model, d, runtime);
    impls.extend(hydro_items.0);
    let sub_model_consts = hydro_items.1;
    let frame_names = pose_frames(d);
    let frames_lit = Literal::usize_unsuffixed(frame_names.len());
    let jac_names = jacobian_frames(d);
    let jac_lit = Literal::usize_unsuffixed(jac_names.len());
    let source_sha = crate::text::sha256_hex(model.source_text.as_bytes());
    let patient_sha = model
        .patient
        .as_ref()
        .map_or(String::new(), |p| p.sha256.clone());
    let name = &model.name;
    // The joints by name: indices into `q`, `qd`, `qdd` and `tau`, with their units.
    let mut moving: Vec<(usize, &str, Option<&str>)> = model
        .links
        .iter()
        .filter_map(|l| {
            let unit = match l.joint.kind {
                crate::description::JointKind::Prismatic => "m",
                _ => "rad",
            };
            l.joint.dof.map(|d| (d, l.joint.name.as_str(), Some(unit)))
        })
        .collect();
    moving.sort_by_key(|j| j.0);
    let entries: Vec<(&str, Option<&str>)> = moving.iter().map(|j| (j.1, j.2)).collect();
    let joint_layout = super::index_module(
        "joint",
        " The joint coordinates by name: indices into `q`, `qd`, `qdd` and `tau`, with the units of `q`.",
        &entries,
    );
    let gravity = model.gravity.map(|v| {
        let a = Literal::f64_unsuffixed(v.abs());
        if v < 0.0 {
            quote! { -#a }
        } else {
            quote! { #a }
        }
    });
    quote! {
        /// Name of the model.
        pub const NAME: &str = #name;
        /// Number of degrees of freedom (length of `q`, `qd`, `qdd`, `tau`).
        pub const DOF: usize = #n_lit;
        /// Names of the moving joints, in coordinate order.
        pub const JOINT_NAMES: [&str; #n_lit] = [#(#joints),*];
        #joint_layout
        /// Names of the links, in model order.
        pub const LINK_NAMES: [&str; #links_lit] = [#(#link_names),*];
        /// Names of the symbolic parameters, in the order of the `p` argument.
        pub const PARAMETER_NAMES: [&str; #p_lit] = [#(#param_names),*];
        /// Gravitational acceleration in the world frame (m/s²).
        pub const GRAVITY: [f64; 3] = [#(#gravity),*];
        /// Names of the frames with a generated pose (`world_from_<frame>`), in the index
        /// order of the runtime's `Kinematics` trait.
        pub const FRAME_NAMES: [&str; #frames_lit] = [#(#frame_names),*];
        /// Names of the frames with a generated Jacobian (`jacobian_<frame>`).
        pub const JACOBIAN_FRAME_NAMES: [&str; #jac_lit] = [#(#jac_names),*];
        /// SHA-256 of the description file this module was generated from.
        pub const SOURCE_SHA256: &str = #source_sha;
        /// SHA-256 of the patient file the model was sized for (empty without one).
        pub const PATIENT_SHA256: &str = #patient_sha;
        #sub_model_consts
        #struct_def
        #impls
    }
}

/// A sub-model's constants (where it came from, its drag lines, its plane) and its
/// `Hydrodynamics` implementation.
fn hydro_items(model: &Model, d: &Derivation, runtime: &syn::Path) -> (TokenStream, TokenStream) {
    let n_lit = Literal::usize_unsuffixed(model.dof());
    let mut consts = TokenStream::new();
    if let Some(s) = &model.sub_model_of {
        let full = &s.model;
        let coords = s.coordinates.iter().map(|c| match c {
            Some(i) => {
                let i = Literal::usize_unsuffixed(*i);
                quote! { Some(#i) }
            }
            None => quote! { None },
        });
        let motion = match s.base_motion {
            crate::description::BaseMotion::Fixed => "fixed where the full model's zero pose puts it",
            crate::description::BaseMotion::Planar => "carried by the virtual coordinates `base_x`, `base_z` (m, along `BASE_AXES[0]` and `[1]`) and `base_pitch` (rad, about `BASE_AXES[2]`), zero at the full model's zero pose",
        };
        let doc = format!(" The base is {motion}.");
        consts.extend(quote! {
            /// The full model this sub-model was derived from.
            pub const FULL_MODEL: &str = #full;
            /// For each coordinate, the full model's coordinate it is (same value, same
            /// sign), or `None` for a virtual base coordinate.
            ///
            #[doc = #doc]
            pub const FULL_COORDINATES: [Option<usize>; #n_lit] = [#(#coords),*];
        });
        if s.base_motion == crate::description::BaseMotion::Planar {
            if let Some(axes) = crate::mechanics::planar_base_axes(model) {
                let rows = axes.iter().map(|v| {
                    let v = v.map(signed_lit);
                    quote! { [#(#v),*] }
                });
                consts.extend(quote! {
                    /// The virtual base's axes in the world: forward (`base_x`), up
                    /// (`base_z`) and the plane normal (`base_pitch` turns about it).
                    pub const BASE_AXES: [[f64; 3]; 3] = [#(#rows),*];
                });
            }
        }
    }
    let (Some(h), Some(_)) = (&model.hydro, &model.sub_model_of) else {
        return (TokenStream::new(), consts);
    };
    let lines: Vec<String> = h
        .lines
        .iter()
        .map(|l| format!("{}: {}", model.links[l.link].name, l.name))
        .collect();
    let lines_lit = Literal::usize_unsuffixed(lines.len());
    let normal = crate::mechanics::plane_normal_of(model).map(signed_lit);
    let rho = Literal::f64_unsuffixed(h.water_density);
    let nu = Literal::f64_unsuffixed(h.kinematic_viscosity);
    consts.extend(quote! {
        /// The drag lines, `link: segment`, in the order of `reynolds`.
        pub const DRAG_LINES: [&str; #lines_lit] = [#(#lines),*];
        /// Unit normal of the plane the chain moves in (world).
        pub const PLANE_NORMAL: [f64; 3] = [#(#normal),*];
        /// Water density ρ_w (kg/m³).
        pub const WATER_DENSITY: f64 = #rho;
        /// Kinematic viscosity ν_w of the water (m²/s).
        pub const KINEMATIC_VISCOSITY: f64 = #nu;
    });
    let has = |id: FunctionId| d.function(&id).is_some();
    if !(has(FunctionId::Buoyancy)
        && has(FunctionId::Drag)
        && has(FunctionId::DragPublished)
        && has(FunctionId::Reynolds))
    {
        return (TokenStream::new(), consts);
    }
    let has_base_axes = model
        .sub_model_of
        .as_ref()
        .is_some_and(|s| s.base_motion == crate::description::BaseMotion::Planar)
        && crate::mechanics::planar_base_axes(model).is_some();
    let base_axes = if has_base_axes {
        quote! { Some(BASE_AXES) }
    } else {
        quote! { None }
    };
    let coordinates = if model.sub_model_of.is_some() {
        quote! { &FULL_COORDINATES }
    } else {
        let all = (0..model.dof()).map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote! { Some(#i) }
        });
        quote! { &[#(#all),*] }
    };
    let impls = quote! {
        impl<T: #runtime::Real> #runtime::Hydrodynamics<#n_lit> for Model<T> {
            fn buoyancy(&self, q: &[T; #n_lit], beta_b: T) -> [T; #n_lit] { buoyancy(q, beta_b) }
            fn drag(&self, q: &[T; #n_lit], qd: &[T; #n_lit], mode: #runtime::DragMode) -> [T; #n_lit] {
                match mode {
                    #runtime::DragMode::Exact => drag(q, qd),
                    #runtime::DragMode::Published => drag_published(q, qd),
                }
            }
            fn reynolds_max(&self, q: &[T; #n_lit], qd: &[T; #n_lit]) -> T {
                reynolds(q, qd).iter().fold(T::zero(), |m, &r| m.max(r))
            }
            fn full_coordinates(&self) -> &'static [Option<usize>] { #coordinates }
            fn base_axes(&self) -> Option<[[f64; 3]; 3]> { #base_axes }
        }
    };
    (impls, consts)
}

/// `v` as a literal token, with its sign.
fn signed_lit(v: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(v.abs());
    if v < 0.0 {
        quote! { -#lit }
    } else {
        quote! { #lit }
    }
}

/// The frames with a generated pose, in emission order.
fn pose_frames(d: &Derivation) -> Vec<String> {
    d.functions
        .iter()
        .filter_map(|f| match &f.id {
            FunctionId::Pose(frame) => Some(frame.clone()),
            _ => None,
        })
        .collect()
}

/// The frames with a generated Jacobian, in emission order.
fn jacobian_frames(d: &Derivation) -> Vec<String> {
    d.functions
        .iter()
        .filter_map(|f| match &f.id {
            FunctionId::Jacobian(frame) => Some(frame.clone()),
            _ => None,
        })
        .collect()
}

/// The `Kinematics` implementation: a `match` over frame indices, calling the pose and
/// Jacobian functions.
fn kinematics_impl(
    model: &Model,
    d: &Derivation,
    runtime: &syn::Path,
    params_arg: &TokenStream,
) -> TokenStream {
    let n_lit = Literal::usize_unsuffixed(model.dof());
    let poses = pose_frames(d);
    let jacobians = jacobian_frames(d);
    let pose_arms = poses.iter().enumerate().map(|(i, f)| {
        let i = Literal::usize_unsuffixed(i);
        let fun = format_ident!("{}", FunctionId::Pose(f.clone()).name());
        quote! { #i => Some(#fun(q #params_arg)), }
    });
    let jac_arms = jacobians.iter().enumerate().map(|(i, f)| {
        let i = Literal::usize_unsuffixed(i);
        let fun = format_ident!("{}", FunctionId::Jacobian(f.clone()).name());
        quote! { #i => Some(#fun(q #params_arg)), }
    });
    // A function with no frame to choose from takes its arguments unnamed.
    let body = |arms: Vec<TokenStream>, ret: TokenStream, name: TokenStream| {
        if arms.is_empty() {
            quote! { fn #name(&self, _index: usize, _q: &[T; #n_lit]) -> #ret { None } }
        } else {
            quote! {
                fn #name(&self, index: usize, q: &[T; #n_lit]) -> #ret {
                    match index {
                        #(#arms)*
                        _ => None,
                    }
                }
            }
        }
    };
    let pose_fn = body(
        pose_arms.collect(),
        quote! { Option<#runtime::Pose<T>> },
        quote! { frame_pose },
    );
    let jac_fn = body(
        jac_arms.collect(),
        quote! { Option<[[T; #n_lit]; 6]> },
        quote! { frame_jacobian },
    );
    quote! {
        impl<T: #runtime::Real> #runtime::Kinematics<#n_lit> for Model<T> {
            fn frame_names(&self) -> &'static [&'static str] { &FRAME_NAMES }
            fn jacobian_frame_names(&self) -> &'static [&'static str] { &JACOBIAN_FRAME_NAMES }
            #pose_fn
            #jac_fn
        }
    }
}
