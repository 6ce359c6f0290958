//! The static-M strategies: Eq. 17, Eq. 18-19 with a fixed M. Two parameter sets of one
//! strategy: `m-2011` (M = `decision.m_2011`, default 1; abandons in cache activities only)
//! and `m-sgu` (M = `decision.m_sgu`, default 5; abandons in every activity).

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_cache_only, abandons_every};
use crate::{
    DecisionParams, GiveUpParams, Task, estimated_partition_probability, static_m_give_up_cdf,
    static_m_give_up_probability,
};

/// A static-M strategy: P? by Eq. 17; G by Eq. 18-19 with static M.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticM {
    /// Which of the two it is (`m-2011` or `m-sgu`): its name.
    pub kind: StrategyKind,
    /// S of Eq. 17.
    pub s: f64,
    /// The static M.
    pub m: f64,
    /// K and O.
    pub give_up: GiveUpParams,
    /// Whether it abandons in every activity (DC, PC, S, H) or in cache activities only.
    pub abandons_every: bool,
}

impl StaticM {
    /// `m-2011`: from `params.s`, `params.m_2011`, `params.give_up`; abandons DC, PC.
    pub fn m_2011(params: &DecisionParams) -> Self {
        StaticM {
            kind: StrategyKind::M2011,
            s: params.s,
            m: params.m_2011,
            give_up: params.give_up.clone(),
            abandons_every: false,
        }
    }

    /// `m-sgu`: from `params.s`, `params.m_sgu`, `params.give_up`; abandons DC, PC, S, H.
    pub fn m_sgu(params: &DecisionParams) -> Self {
        StaticM {
            kind: StrategyKind::MSgu,
            s: params.s,
            m: params.m_sgu,
            give_up: params.give_up.clone(),
            abandons_every: true,
        }
    }
}

impl Strategy for StaticM {
    fn name(&self) -> &str {
        self.kind.name()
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
        if self.abandons_every {
            abandons_every(task)
        } else {
            abandons_cache_only(task)
        }
    }
}
