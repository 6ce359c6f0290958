//! Strategy `oracle`: partition iff the true cache delay is below the crossover; m-agu give-up.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_every};
use crate::{
    DecisionParams, GiveUpParams, Task, adaptive_give_up_cdf, adaptive_give_up_probability,
};

/// `oracle`: P? = 1 if `oracle_cache_delay < crossover_delay` else 0; G as m-agu; abandons
/// DC, PC, S, H.
#[derive(Clone, Debug, PartialEq)]
pub struct Oracle {
    /// The cache delay at which partitioning stops paying (default 300; from calibration).
    pub crossover_delay: f64,
    /// K and O.
    pub give_up: GiveUpParams,
}

impl Oracle {
    /// From `params.oracle_crossover_delay`, `params.give_up`.
    pub fn new(params: &DecisionParams) -> Self {
        Oracle {
            crossover_delay: params.oracle_crossover_delay,
            give_up: params.give_up.clone(),
        }
    }
}

impl Strategy for Oracle {
    fn name(&self) -> &str {
        StrategyKind::Oracle.name()
    }
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        if ctx.oracle_cache_delay < self.crossover_delay {
            1.0
        } else {
            0.0
        }
    }
    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64 {
        adaptive_give_up_cdf(ctx, &self.give_up)
    }
    fn give_up_probability(&self, ctx: &GiveUpCtx<'_>) -> Option<f64> {
        Some(adaptive_give_up_probability(ctx, &self.give_up))
    }
    fn abandons(&self, task: Task) -> bool {
        abandons_every(task)
    }
}
