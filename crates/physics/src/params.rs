//! Physics parameters: robot size, substep policy and the rapier integration settings derived from them.

use rapier2d::prelude::IntegrationParameters;

/// How a model step is split into physics substeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum SubstepMode {
    /// One pipeline step per model step, with `substeps` rapier solver substeps
    /// (`num_solver_iterations`) and a prediction distance covering a whole step of approach.
    #[default]
    Solver,
    /// `substeps` full pipeline steps of `dt = 1 / substeps`, one solver iteration each
    /// (slower; the fidelity reference).
    Pipeline,
}

/// Who resolves robot-robot contacts (`physics.contacts`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Contacts {
    /// Rapier's pipeline steps every active robot and resolves all contacts (the reference).
    #[default]
    Rapier,
    /// forage's own disc solver: robots that can touch nothing this step (no wall and no
    /// other robot within a step's reach) move by their velocity with no solver work; the
    /// others are resolved as frictionless discs by position projection in every substep.
    Discs,
    /// Robots pass through one another; walls (and doors) still stop them. The NetLogo-like
    /// reference of the thesis's sweeps.
    None,
}

/// Which structures answer the sensing queries (`physics.queries`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Queries {
    /// Rapier's BVH query pipeline over the colliders (the reference; needs
    /// [`Contacts::Rapier`], since the BVH moves with rapier's step).
    #[default]
    Rapier,
    /// A uniform grid of robots and an analytic test of the axis-aligned walls.
    Grid,
}

/// Parameters of the physics world.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsParams {
    /// Robot disc radius (m); e-puck: 0.037.
    pub robot_radius: f32,
    /// Largest distance a robot may travel in one physics substep (m); default 0.005.
    pub max_substep_travel: f32,
    /// Substepping strategy.
    pub mode: SubstepMode,
    /// Physics substeps per model step, set by the caller with [`PhysicsParams::substeps_for`].
    pub substeps: u32,
    /// Who resolves robot-robot contacts.
    pub contacts: Contacts,
    /// Which structures answer the sensing queries.
    pub queries: Queries,
    /// Whether robots block lines of sight (walls always do).
    pub robots_block_sight: bool,
}

impl Default for PhysicsParams {
    fn default() -> Self {
        PhysicsParams {
            robot_radius: 0.037,
            max_substep_travel: 0.005,
            mode: SubstepMode::Solver,
            substeps: 1,
            contacts: Contacts::Rapier,
            queries: Queries::Rapier,
            robots_block_sight: true,
        }
    }
}

/// An invalid [`PhysicsParams`] field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// `robot_radius` is not a positive finite number.
    #[error("robot_radius must be positive and finite, got {0}")]
    RobotRadius(f32),
    /// `max_substep_travel` is not a positive finite number.
    #[error("max_substep_travel must be positive and finite, got {0}")]
    SubstepTravel(f32),
    /// `substeps` is zero.
    #[error("substeps must be at least 1")]
    Substeps,
    /// Rapier's queries without rapier's contacts: its BVH follows the robots only when rapier
    /// steps them.
    #[error("queries = rapier needs contacts = rapier (the BVH moves with rapier's step)")]
    QueriesWithoutRapier,
}

/// Penetration recovery speed cap (m per model step).
const MAX_CORRECTIVE_VELOCITY: f32 = 0.01;
/// Extra contact prediction margin on top of the relative approach per (sub)step (m).
const PREDICTION_MARGIN: f32 = 0.005;

impl PhysicsParams {
    /// Substeps needed so no substep moves a robot more than `max_substep_travel`:
    /// `ceil(max_speed_per_step / max_substep_travel)`, at least 1 (also for bad input).
    pub fn substeps_for(max_speed_per_step: f32, max_substep_travel: f32) -> u32 {
        let exact = max_speed_per_step.abs() / max_substep_travel;
        if !exact.is_finite() {
            return 1;
        }
        // The small tolerance keeps ratios such as 0.02 / 0.005 (4.0000005 in f32) at 4.
        (exact - 1e-4).ceil().clamp(1.0, 10_000.0) as u32
    }

    /// Checks that every field is usable.
    pub fn validate(&self) -> Result<(), ParamsError> {
        if !(self.robot_radius.is_finite() && self.robot_radius > 0.0) {
            return Err(ParamsError::RobotRadius(self.robot_radius));
        }
        if !(self.max_substep_travel.is_finite() && self.max_substep_travel > 0.0) {
            return Err(ParamsError::SubstepTravel(self.max_substep_travel));
        }
        if self.substeps == 0 {
            return Err(ParamsError::Substeps);
        }
        if self.queries == Queries::Rapier && self.contacts != Contacts::Rapier {
            return Err(ParamsError::QueriesWithoutRapier);
        }
        Ok(())
    }

    /// Pipeline steps per model step (1 in [`SubstepMode::Solver`]).
    pub(crate) fn pipeline_steps(&self) -> u32 {
        match self.mode {
            SubstepMode::Solver => 1,
            SubstepMode::Pipeline => self.substeps.max(1),
        }
    }

    /// The rapier integration parameters for this configuration.
    pub(crate) fn integration_parameters(&self, max_speed_per_step: f32) -> IntegrationParameters {
        let substeps = self.substeps.max(1);
        let speed = if max_speed_per_step.is_finite() {
            max_speed_per_step.abs()
        } else {
            0.0
        };
        let (dt, iterations) = match self.mode {
            SubstepMode::Solver => (1.0, substeps as usize),
            SubstepMode::Pipeline => (1.0 / substeps as f32, 1),
        };
        // Two robots closing head-on approach at 2 * speed per pipeline step: contacts
        // must exist before they touch, i.e. at the start of that pipeline step.
        let prediction = 2.0 * speed * dt + PREDICTION_MARGIN;
        IntegrationParameters {
            dt,
            length_unit: 1.0,
            num_solver_iterations: iterations,
            num_internal_pgs_iterations: 1,
            num_internal_stabilization_iterations: 0,
            max_ccd_substeps: 0,
            normalized_prediction_distance: prediction,
            normalized_max_corrective_velocity: MAX_CORRECTIVE_VELOCITY,
            // Robots keep moving; frozen (recycled) contact normals would be wrong for sliding discs.
            contact_recycling: false,
            ..IntegrationParameters::default()
        }
    }
}
