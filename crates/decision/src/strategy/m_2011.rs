//! Strategy `m-2011`: Eq. 17, Eq. 18-19 with M = 1, abandons in cache activities only.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_cache_only};
use crate::{
    DecisionParams, GiveUpParams, Task, estimated_partition_probability, static_m_give_up_cdf,
    static_m_give_up_probability,
};

/// `m-2011`: P? by Eq. 17; G by Eq. 18-19 with static M (default 1); abandons DC, PC.
#[derive(Clone, Debug, PartialEq)]
pub struct M2011 {
    /// S of Eq. 17.
    pub s: f64,
    /// The static M.
    pub m: f64,
    /// K and O.
    pub give_up: GiveUpParams,
}

impl M2011 {
    /// From `params.s`, `params.m_2011`, `params.give_up`.
    pub fn new(params: &DecisionParams) -> Self {
        M2011 {
            s: params.s,
            m: params.m_2011,
            give_up: params.give_up.clone(),
        }
    }
}

impl Strategy for M2011 {
    fn name(&self) -> &str {
        StrategyKind::M2011.name()
    }
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        estimated_partition_probability(ctx.est, self.s)
    }
    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64 {
        static_m_give_up_cdf(ctx, self.m, &self.give_up)
    }
    fn give_up_probability(&self, ctx: &GiveUpCtx<'_>) -> Option<f64> {
        Some(static_m_give_up_probability(ctx, self.m, &self.give_up))
    }
    fn abandons(&self, task: Task) -> bool {
        abandons_cache_only(task)
    }
}
