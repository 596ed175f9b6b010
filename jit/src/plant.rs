//! Models loaded at run time as values of the runtime's model traits.
//!
//! [`JitModel::new`] derives a checked [`Model`] (the same [`Derivation`] the generator
//! emits), designs its LQR gains when the description asks for them, and compiles every
//! derived function; [`JitModel::plant`] gives a [`JitPlant<N>`], which implements
//! `Plant`, `RigidBodyDynamics<N>`, `CentreOfMass<N>`, `Energy<N>`, `Linearisation<N>`,
//! `Kinematics<N>`, `Parameters`, `LqrDesign<N>` and `Hydrodynamics<N>` exactly as a
//! generated `Model<f64>` does, so every controller and simulator written against the
//! traits runs it unchanged. Clones share the compiled code; each keeps its own
//! parameter values.
//!
//! Names the traits hand out as `&'static` (joints, frames, parameters, a sub-model's
//! coordinates) are interned for the life of the process: one copy per distinct list,
//! however many plants are built.

use std::collections::BTreeSet;
use std::sync::{Arc, Mutex};

use exodyn_codegen::control::{self, Lqr};
use exodyn_codegen::description::{BaseMotion, Model};
use exodyn_codegen::generate;
use exodyn_codegen::mechanics::{self, Derivation, FunctionId};
use exodyn_runtime::{
    CentreOfMass, DragMode, Energy, Hydrodynamics, Kinematics, Linearisation, LqrDesign,
    Parameters, Plant, Pose, RigidBodyDynamics,
};

use super::{JitError, JitFunction};

/// Why a model could not be prepared.
#[derive(Debug)]
pub enum PlantError {
    /// The derivation failed (a model too large for its quantities, an invalid model).
    Derivation(mechanics::DerivationError),
    /// The LQR design of its `control:` section failed.
    Control(control::LqrError),
    /// Compiling failed.
    Jit(JitError),
    /// The model lacks what the caller needs.
    Missing(String),
}

impl std::fmt::Display for PlantError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlantError::Derivation(e) => write!(f, "{e}"),
            PlantError::Control(e) => write!(f, "LQR design: {e}"),
            PlantError::Jit(e) => write!(f, "{e}"),
            PlantError::Missing(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for PlantError {}

/// Which of a derivation's functions a [`JitModel`] compiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// The functions the model traits call: every function but `coriolis_matrix`,
    /// `cass_form` and `link_centres_of_mass` (cubic or unused by a plant; most of the
    /// compile time of a large model) and, beside the LDLᵀ `forward_dynamics`, the ABA
    /// one.
    Plant,
    /// Every function of the derivation, as the generator emits them.
    Every,
}

impl Selection {
    fn keeps(self, id: &FunctionId, derivation: &Derivation) -> bool {
        match (self, id) {
            (Selection::Every, _) => true,
            (
                Selection::Plant,
                FunctionId::CoriolisMatrix | FunctionId::CassForm | FunctionId::LinkCentresOfMass,
            ) => false,
            (Selection::Plant, FunctionId::ForwardDynamicsAba) => {
                derivation.function(&FunctionId::ForwardDynamics).is_none()
            }
            (Selection::Plant, _) => true,
        }
    }
}

/// Which compiled function each trait method calls, by position in `functions`.
#[derive(Default)]
struct Slots {
    mass_matrix: Option<usize>,
    coriolis: Option<usize>,
    gravity: Option<usize>,
    nonlinear_effects: Option<usize>,
    mass_matrix_and_bias: Option<usize>,
    inverse_dynamics: Option<usize>,
    forward_dynamics: Option<usize>,
    total_mass: Option<usize>,
    centre_of_mass: Option<usize>,
    com_jacobian: Option<usize>,
    kinetic_energy: Option<usize>,
    potential_energy: Option<usize>,
    linearisation: Option<usize>,
    buoyancy: Option<usize>,
    drag: Option<usize>,
    drag_published: Option<usize>,
    reynolds: Option<usize>,
    poses: Vec<usize>,
    jacobians: Vec<usize>,
}

/// The LQR gains, row-major N×N each.
struct Gains {
    split: Vec<f64>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    gravity_stiffness: Vec<f64>,
}

/// A model compiled in this process: its functions by [`FunctionId`], its names, its
/// parameter defaults and, with a `control:` section, its LQR design.
pub struct JitModel {
    name: String,
    dof: usize,
    functions: Vec<(FunctionId, JitFunction)>,
    slots: Slots,
    joint_names: &'static [&'static str],
    frame_names: &'static [&'static str],
    jacobian_frame_names: &'static [&'static str],
    parameter_names: &'static [&'static str],
    defaults: Vec<f64>,
    linearisation_pose: Vec<f64>,
    lqr: Option<Gains>,
    full_coordinates: &'static [Option<usize>],
    base_axes: Option<[[f64; 3]; 3]>,
}

impl std::fmt::Debug for JitModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JitModel")
            .field("name", &self.name)
            .field("dof", &self.dof)
            .field("functions", &self.functions.len())
            .finish()
    }
}

impl JitModel {
    /// Derives `model` and compiles the functions its plant calls
    /// ([`Selection::Plant`]).
    ///
    /// # Errors
    /// [`PlantError`] when the derivation, the LQR design or the compilation fails.
    pub fn new(model: &Model) -> Result<JitModel, PlantError> {
        let derivation = Derivation::new(model).map_err(PlantError::Derivation)?;
        let lqr = match &model.lqr {
            Some(spec) => Some(control::design(model, spec).map_err(PlantError::Control)?),
            None => None,
        };
        Self::from_derivation(model, &derivation, lqr.as_ref(), Selection::Plant)
    }

    /// Compiles the `selection` of the functions of `derivation` (of `model`), with
    /// `lqr` its design.
    ///
    /// # Errors
    /// [`PlantError::Jit`] when the compilation fails.
    pub fn from_derivation(
        model: &Model,
        derivation: &Derivation,
        lqr: Option<&Lqr>,
        selection: Selection,
    ) -> Result<JitModel, PlantError> {
        let (ids, emitted): (Vec<FunctionId>, Vec<_>) = derivation
            .functions
            .iter()
            .zip(generate::functions(model, derivation))
            .filter(|(d, _)| selection.keeps(&d.id, derivation))
            .map(|(d, f)| (d.id.clone(), f))
            .unzip();
        let compiled = super::compile(&derivation.graph, &emitted).map_err(PlantError::Jit)?;
        let functions: Vec<(FunctionId, JitFunction)> = ids
            .into_iter()
            .zip(compiled.functions().iter().cloned())
            .collect();
        let at = |id: FunctionId| functions.iter().position(|(f, _)| *f == id);
        let forward = derivation.forward_dynamics().map(|f| f.id.clone());
        let slots = Slots {
            mass_matrix: at(FunctionId::MassMatrix),
            coriolis: at(FunctionId::Coriolis),
            gravity: at(FunctionId::Gravity),
            nonlinear_effects: at(FunctionId::NonlinearEffects),
            mass_matrix_and_bias: at(FunctionId::MassMatrixAndBias),
            inverse_dynamics: at(FunctionId::InverseDynamics),
            forward_dynamics: forward.and_then(at),
            total_mass: at(FunctionId::TotalMass),
            centre_of_mass: at(FunctionId::CentreOfMass),
            com_jacobian: at(FunctionId::ComJacobian),
            kinetic_energy: at(FunctionId::KineticEnergy),
            potential_energy: at(FunctionId::PotentialEnergy),
            linearisation: at(FunctionId::Linearisation),
            buoyancy: at(FunctionId::Buoyancy),
            drag: at(FunctionId::Drag),
            drag_published: at(FunctionId::DragPublished),
            reynolds: at(FunctionId::Reynolds),
            poses: (0..functions.len())
                .filter(|&i| matches!(functions[i].0, FunctionId::Pose(_)))
                .collect(),
            jacobians: (0..functions.len())
                .filter(|&i| matches!(functions[i].0, FunctionId::Jacobian(_)))
                .collect(),
        };
        let frame = |ids: &[usize]| -> Vec<String> {
            ids.iter()
                .map(|&i| match &functions[i].0 {
                    FunctionId::Pose(f) | FunctionId::Jacobian(f) => f.clone(),
                    other => other.name(),
                })
                .collect()
        };
        let parameter_names = derivation.parameter_names();
        let flat = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
                .collect()
        };
        let gains = lqr.map(|l| Gains {
            split: flat(&l.split_stiffness()),
            kp: flat(&l.kp()),
            kd: flat(&l.kd()),
            gravity_stiffness: flat(&l.gravity_stiffness),
        });
        let n = model.dof();
        let full_coordinates: Vec<Option<usize>> = match &model.sub_model_of {
            Some(s) => s.coordinates.clone(),
            None => (0..n).map(Some).collect(),
        };
        let base_axes = model
            .sub_model_of
            .as_ref()
            .filter(|s| s.base_motion == BaseMotion::Planar)
            .and_then(|_| mechanics::planar_base_axes(model));
        let joints: Vec<String> = model.joint_names().iter().map(|s| s.to_string()).collect();
        Ok(JitModel {
            name: model.name.clone(),
            dof: n,
            joint_names: intern_names(&joints),
            frame_names: intern_names(&frame(&slots.poses)),
            jacobian_frame_names: intern_names(&frame(&slots.jacobians)),
            parameter_names: intern_names(&parameter_names),
            defaults: model.parameter_values(),
            linearisation_pose: model.linearisation_pose.clone(),
            lqr: gains,
            full_coordinates: intern_coordinates(&full_coordinates),
            base_axes,
            functions,
            slots,
        })
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The compiled function `id`, if the derivation has it.
    pub fn function(&self, id: &FunctionId) -> Option<&JitFunction> {
        self.functions.iter().find(|(f, _)| f == id).map(|(_, f)| f)
    }

    /// The compiled forward dynamics the plant integrates with: `forward_dynamics`
    /// (LDLᵀ) when the derivation has it, else `forward_dynamics_aba`.
    pub fn forward_dynamics(&self) -> Option<&JitFunction> {
        self.slots.forward_dynamics.map(|i| &self.functions[i].1)
    }

    /// Every compiled function, in the derivation's order.
    pub fn functions(&self) -> impl Iterator<Item = (&FunctionId, &JitFunction)> {
        self.functions.iter().map(|(id, f)| (id, f))
    }

    /// The parameter values of the description, in `parameter_names` order.
    pub fn parameter_defaults(&self) -> &[f64] {
        &self.defaults
    }

    /// The world pose `[R | p]` of `frame` at `q` (any length: checked), with the
    /// description's parameter values; `None` without such a frame or for a `q` of
    /// another length.
    pub fn frame_pose(&self, frame: &str, q: &[f64]) -> Option<Pose<f64>> {
        let f = self.function(&FunctionId::Pose(frame.to_string()))?;
        let mut pose = [[0.0; 4]; 3];
        let result = if self.defaults.is_empty() {
            f.call(&[q], &mut [pose.as_flattened_mut()])
        } else {
            f.call(&[q, &self.defaults], &mut [pose.as_flattened_mut()])
        };
        result.ok().map(|()| pose)
    }

    /// Fails naming the first of `ids` the derivation lacks.
    ///
    /// # Errors
    /// [`PlantError::Missing`].
    pub fn require(&self, ids: &[FunctionId]) -> Result<(), PlantError> {
        match ids.iter().find(|id| self.function(id).is_none()) {
            Some(id) => Err(PlantError::Missing(format!(
                "model `{}` has no function `{}`",
                self.name,
                id.name()
            ))),
            None => Ok(()),
        }
    }

    /// The model as a plant of `N` degrees of freedom with the description's parameter
    /// values, or `None` when it has another number.
    pub fn plant<const N: usize>(self: &Arc<Self>) -> Option<JitPlant<N>> {
        (self.dof == N).then(|| JitPlant {
            model: Arc::clone(self),
            params: self.defaults.clone(),
        })
    }
}

/// A [`JitModel`] as a value of the runtime's model traits, with `N` its degrees of
/// freedom and its own parameter values. A method whose function the derivation lacks
/// (a quantity the description did not ask for) returns NaN; check with
/// [`JitModel::require`] first.
#[derive(Clone, Debug)]
pub struct JitPlant<const N: usize> {
    model: Arc<JitModel>,
    params: Vec<f64>,
}

impl<const N: usize> JitPlant<N> {
    /// The compiled model.
    pub fn model(&self) -> &Arc<JitModel> {
        &self.model
    }

    /// Calls the function in `slot` with `args`, the parameters after them, writing
    /// `outs`; false (outputs untouched) when the model lacks it.
    #[inline]
    fn call(&self, slot: Option<usize>, args: &[&[f64]], outs: &mut [&mut [f64]]) -> bool {
        let Some(i) = slot else {
            return false;
        };
        let mut all: [&[f64]; 5] = [&[]; 5];
        let k = args.len().min(4);
        all[..k].copy_from_slice(&args[..k]);
        let k = if self.params.is_empty() {
            k
        } else {
            all[k] = &self.params;
            k + 1
        };
        self.model.functions[i].1.call(&all[..k], outs).is_ok()
    }

    /// A vector output of the function in `slot`, NaN when it is missing.
    #[inline]
    fn vector<const K: usize>(&self, slot: Option<usize>, args: &[&[f64]]) -> [f64; K] {
        let mut out = [f64::NAN; K];
        if !self.call(slot, args, &mut [&mut out]) {
            out = [f64::NAN; K];
        }
        out
    }

    /// A matrix output (`R` rows of `C`) of the function in `slot`, NaN when missing.
    #[inline]
    fn matrix<const R: usize, const C: usize>(
        &self,
        slot: Option<usize>,
        args: &[&[f64]],
    ) -> [[f64; C]; R] {
        let mut out = [[f64::NAN; C]; R];
        if !self.call(slot, args, &mut [out.as_flattened_mut()]) {
            out = [[f64::NAN; C]; R];
        }
        out
    }

    fn gains(&self, pick: impl Fn(&Gains) -> &[f64]) -> [[f64; N]; N] {
        let mut m = [[f64::NAN; N]; N];
        if let Some(g) = &self.model.lqr {
            let v = pick(g);
            if v.len() == N * N {
                m.as_flattened_mut().copy_from_slice(v);
            }
        }
        m
    }

    fn linearisation(&self) -> ([[f64; N]; N], [[f64; N]; N]) {
        let mut m = [[f64::NAN; N]; N];
        let mut dg = [[f64::NAN; N]; N];
        if !self.call(
            self.model.slots.linearisation,
            &[],
            &mut [m.as_flattened_mut(), dg.as_flattened_mut()],
        ) {
            return ([[f64::NAN; N]; N], [[f64::NAN; N]; N]);
        }
        (m, dg)
    }
}

impl<const N: usize> Plant for JitPlant<N> {
    type Real = f64;
    const NAME: &'static str = "run-time plant";
    fn joint_names(&self) -> &'static [&'static str] {
        self.model.joint_names
    }
}

impl<const N: usize> RigidBodyDynamics<N> for JitPlant<N> {
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.matrix(self.model.slots.mass_matrix, &[q])
    }
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.vector(self.model.slots.coriolis, &[q, qd])
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        self.vector(self.model.slots.gravity, &[q])
    }
    fn nonlinear_effects(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.vector(self.model.slots.nonlinear_effects, &[q, qd])
    }
    fn mass_matrix_and_bias(&self, q: &[f64; N], qd: &[f64; N]) -> ([[f64; N]; N], [f64; N]) {
        let mut m = [[0.0; N]; N];
        let mut b = [0.0; N];
        if !self.call(
            self.model.slots.mass_matrix_and_bias,
            &[q, qd],
            &mut [m.as_flattened_mut(), &mut b],
        ) {
            return ([[f64::NAN; N]; N], [f64::NAN; N]);
        }
        (m, b)
    }
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        self.vector(self.model.slots.inverse_dynamics, &[q, qd, qdd])
    }
    fn forward_dynamics_unchecked(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        self.vector(self.model.slots.forward_dynamics, &[q, qd, tau])
    }
}

impl<const N: usize> CentreOfMass<N> for JitPlant<N> {
    fn total_mass(&self) -> f64 {
        self.vector::<1>(self.model.slots.total_mass, &[])[0]
    }
    fn centre_of_mass(&self, q: &[f64; N]) -> [f64; 3] {
        self.vector(self.model.slots.centre_of_mass, &[q])
    }
    fn com_jacobian(&self, q: &[f64; N]) -> [[f64; N]; 3] {
        self.matrix(self.model.slots.com_jacobian, &[q])
    }
}

impl<const N: usize> Energy<N> for JitPlant<N> {
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        self.vector::<1>(self.model.slots.kinetic_energy, &[q, qd])[0]
    }
    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        self.vector::<1>(self.model.slots.potential_energy, &[q])[0]
    }
}

impl<const N: usize> Linearisation<N> for JitPlant<N> {
    fn linearisation_pose(&self) -> [f64; N] {
        let mut pose = [f64::NAN; N];
        if self.model.linearisation_pose.len() == N {
            pose.copy_from_slice(&self.model.linearisation_pose);
        }
        pose
    }
    fn linearised_mass_matrix(&self) -> [[f64; N]; N] {
        self.linearisation().0
    }
    fn gravity_stiffness(&self) -> [[f64; N]; N] {
        self.linearisation().1
    }
}

impl<const N: usize> Kinematics<N> for JitPlant<N> {
    fn frame_names(&self) -> &'static [&'static str] {
        self.model.frame_names
    }
    fn jacobian_frame_names(&self) -> &'static [&'static str] {
        self.model.jacobian_frame_names
    }
    fn frame_pose(&self, index: usize, q: &[f64; N]) -> Option<Pose<f64>> {
        let slot = *self.model.slots.poses.get(index)?;
        Some(self.matrix(Some(slot), &[q]))
    }
    fn frame_jacobian(&self, index: usize, q: &[f64; N]) -> Option<[[f64; N]; 6]> {
        let slot = *self.model.slots.jacobians.get(index)?;
        Some(self.matrix(Some(slot), &[q]))
    }
}

impl<const N: usize> Parameters for JitPlant<N> {
    fn parameter_names(&self) -> &'static [&'static str] {
        self.model.parameter_names
    }
    fn parameters(&self) -> &[f64] {
        &self.params
    }
    fn parameters_mut(&mut self) -> &mut [f64] {
        &mut self.params
    }
}

impl<const N: usize> LqrDesign<N> for JitPlant<N> {
    fn lqr_split_stiffness(&self) -> [[f64; N]; N] {
        self.gains(|g| &g.split)
    }
    fn lqr_kp(&self) -> [[f64; N]; N] {
        self.gains(|g| &g.kp)
    }
    fn lqr_kd(&self) -> [[f64; N]; N] {
        self.gains(|g| &g.kd)
    }
    fn lqr_gravity_stiffness(&self) -> [[f64; N]; N] {
        self.gains(|g| &g.gravity_stiffness)
    }
}

impl<const N: usize> Hydrodynamics<N> for JitPlant<N> {
    fn buoyancy(&self, q: &[f64; N], beta_b: f64) -> [f64; N] {
        self.vector(self.model.slots.buoyancy, &[q, &[beta_b]])
    }
    fn drag(&self, q: &[f64; N], qd: &[f64; N], mode: DragMode) -> [f64; N] {
        let slot = match mode {
            DragMode::Exact => self.model.slots.drag,
            DragMode::Published => self.model.slots.drag_published,
        };
        self.vector(slot, &[q, qd])
    }
    fn reynolds_max(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        let Some(i) = self.model.slots.reynolds else {
            return f64::NAN;
        };
        let lines = self.model.functions[i].1.output_lengths()[0];
        let mut r = vec![0.0; lines];
        if !self.call(Some(i), &[q, qd], &mut [&mut r]) {
            return f64::NAN;
        }
        r.iter().fold(0.0, |m: f64, &x| m.max(x))
    }
    fn full_coordinates(&self) -> &'static [Option<usize>] {
        self.model.full_coordinates
    }
    fn base_axes(&self) -> Option<[[f64; 3]; 3]> {
        self.model.base_axes
    }
}

/// `names` as a `'static` list, one copy per distinct list in the process.
fn intern_names(names: &[String]) -> &'static [&'static str] {
    static LISTS: Mutex<BTreeSet<&'static [&'static str]>> = Mutex::new(BTreeSet::new());
    let mut lists = LISTS.lock().unwrap_or_else(|e| e.into_inner());
    let same =
        |l: &&&'static [&'static str]| l.iter().copied().eq(names.iter().map(String::as_str));
    if let Some(found) = lists.iter().find(same) {
        return found;
    }
    let owned: Vec<&'static str> = names
        .iter()
        .map(|n| &*Box::leak(n.clone().into_boxed_str()))
        .collect();
    let list: &'static [&'static str] = Box::leak(owned.into_boxed_slice());
    lists.insert(list);
    list
}

/// `coordinates` as a `'static` list, one copy per distinct list in the process.
fn intern_coordinates(coordinates: &[Option<usize>]) -> &'static [Option<usize>] {
    static LISTS: Mutex<BTreeSet<&'static [Option<usize>]>> = Mutex::new(BTreeSet::new());
    let mut lists = LISTS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(found) = lists.get(coordinates) {
        return found;
    }
    let list: &'static [Option<usize>] = Box::leak(coordinates.to_vec().into_boxed_slice());
    lists.insert(list);
    list
}
