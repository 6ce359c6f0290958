//! forage-core: the model. Scenarios, the arena, TAMs, the robots' hierarchical state machines,
//! episodes and their measures; it composes `forage-physics`, `forage-decision` and
//! `forage-comms`, which do not know each other.

pub mod arena;
pub mod catalog;
pub mod challenge;
pub mod episode;
pub mod error;
pub mod files;
pub mod frame;
pub mod geom;
pub mod limits;
pub mod measures;
pub mod model;
pub mod observer;
pub mod recorders;
pub mod rng;
pub mod robot;
pub mod scenario;
pub mod scratch;
pub mod tam;

pub use challenge::{BUILTIN_CHALLENGES, Schedule};
pub use episode::{Episode, EpisodeConfig, EpisodeResult};
pub use error::{CoreError, Origin, OverrideKind, Refusal};
pub use forage_comms::{Detection, TopologySpec};
pub use forage_decision::{AllocationKind, StrategyKind, StrategySpec};
pub use measures::{LearningRow, Summary, TimeRow};
/// The task-allocation model (its old path).
pub use model::allocation;
pub use observer::{Observer, StepView};
/// A robot's id, the one type of it across the simulator (the physics world's).
pub use robot::RobotId;
pub use scenario::Scenario;
