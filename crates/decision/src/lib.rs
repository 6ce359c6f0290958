//! forage-decision: the pure mathematics of choices (learning, P?, G?, adaptive M, strategies).
//!
//! Everything here is deterministic arithmetic: no RNG, no physics, no I/O. Exponentials and
//! logarithms go through `libm` so results are bit-identical across machines.

mod adaptive_m;
pub mod allocation;
mod estimates;
mod give_up;
mod initial_estimates;
mod learn;
mod params;
mod partition;
mod sigmoid;
pub mod strategy;
mod task;

pub use adaptive_m::{
    adaptive_give_up_cdf, adaptive_give_up_probability, adaptive_m, eq20_m,
    give_up_probability_adaptive,
};
pub use allocation::{AllocationDecisionParams, AllocationKind, UnknownAllocation};
pub use estimates::Estimates;
pub use give_up::{
    give_up_probability, rescale, static_m_give_up_cdf, static_m_give_up_probability,
    threshold_give_up_cdf,
};
pub use initial_estimates::InitialEstimates;
pub use learn::learn;
pub use params::{DecisionParams, GiveUpDraw, GiveUpParams, LearnGiveUps, ParamError};
pub use partition::{estimated_partition_probability, partition_probability};
pub use strategy::{
    GiveUpCtx, PartitionCtx, Strategy, StrategyFactory, StrategyKind, StrategySpec,
    UnknownStrategy, build,
};
pub use task::{CacheSide, Task};
