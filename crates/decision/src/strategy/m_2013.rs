//! Strategy `m-2013`: Eq. 17, threshold give-up at 3 t_phi, abandons in cache activities only.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_cache_only};
use crate::{DecisionParams, Task, estimated_partition_probability, threshold_give_up_cdf};

/// `m-2013`: P? by Eq. 17; G = 1 once `t_m > factor * t_phi1` (dropping) or
/// `factor * t_phi2` (picking), else 0; abandons DC, PC.
#[derive(Clone, Debug, PartialEq)]
pub struct M2013 {
    /// S of Eq. 17.
    pub s: f64,
    /// The threshold factor (default 3).
    pub threshold_factor: f64,
}

impl M2013 {
    /// From `params.s`, `params.threshold_factor`.
    pub fn new(params: &DecisionParams) -> Self {
        M2013 {
            s: params.s,
            threshold_factor: params.threshold_factor,
        }
    }
}

impl Strategy for M2013 {
    fn name(&self) -> &str {
        StrategyKind::M2013.name()
    }
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        estimated_partition_probability(ctx.est, self.s)
    }
    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64 {
        threshold_give_up_cdf(ctx, self.threshold_factor)
    }
    fn abandons(&self, task: Task) -> bool {
        abandons_cache_only(task)
    }
}
