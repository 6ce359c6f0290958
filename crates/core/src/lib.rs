//! forage-core: the model. Scenarios, the arena, TAMs, the robots' hierarchical state machines,
//! episodes and their measures; it composes `forage-physics`, `forage-decision` and
//! `forage-comms`, which do not know each other.

pub mod arena;
pub mod batch;
pub mod borda;
pub mod calibrate;
pub mod challenge;
pub mod detection;
pub mod episode;
pub mod error;
pub mod measures;
pub mod output;
pub mod recording;
pub mod rng;
pub mod robot;
pub mod scenario;
pub mod stats;
pub mod sweep;
pub mod tam;

pub use challenge::{BUILTIN_CHALLENGES, Schedule};
pub use episode::{Episode, EpisodeConfig, EpisodeResult};
pub use error::CoreError;
pub use forage_comms::{Detection, TopologySpec};
pub use forage_decision::StrategyKind;
pub use measures::{Summary, TimeRow};
pub use scenario::Scenario;
