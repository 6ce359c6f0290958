//! Strategy `m-sgu`: Eq. 17, Eq. 18-19 with static M = 5, abandons in every activity.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_every};
use crate::{
    DecisionParams, GiveUpParams, Task, estimated_partition_probability, static_m_give_up_cdf,
    static_m_give_up_probability,
};

/// `m-sgu`: P? by Eq. 17; G by Eq. 18-19 with static M (default 5); abandons DC, PC, S, H.
#[derive(Clone, Debug, PartialEq)]
pub struct MSgu {
    /// S of Eq. 17.
    pub s: f64,
    /// The static M.
    pub m: f64,
    /// K and O.
    pub give_up: GiveUpParams,
}

impl MSgu {
    /// From `params.s`, `params.m_sgu`, `params.give_up`.
    pub fn new(params: &DecisionParams) -> Self {
        MSgu {
            s: params.s,
            m: params.m_sgu,
            give_up: params.give_up.clone(),
        }
    }
}

impl Strategy for MSgu {
    fn name(&self) -> &str {
        StrategyKind::MSgu.name()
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
        abandons_every(task)
    }
}
