//! Strategy `m-agu`: Eq. 17, Eq. 18-19 with adaptive M (Eq. 20), abandons in every activity.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_every};
use crate::{
    DecisionParams, GiveUpParams, Task, adaptive_give_up_cdf, adaptive_give_up_probability,
    estimated_partition_probability,
};

/// `m-agu`: P? by Eq. 17; G by the closed-form adaptive Eq. 18-20 (median give-up at
/// `(t_Phi + 1)/2`, immediate when `t_hat >= (t_Phi + 1)/2`); abandons DC, PC, S, H.
#[derive(Clone, Debug, PartialEq)]
pub struct MAgu {
    /// S of Eq. 17.
    pub s: f64,
    /// K and O.
    pub give_up: GiveUpParams,
}

impl MAgu {
    /// From `params.s`, `params.give_up`.
    pub fn new(params: &DecisionParams) -> Self {
        MAgu {
            s: params.s,
            give_up: params.give_up.clone(),
        }
    }
}

impl Strategy for MAgu {
    fn name(&self) -> &str {
        StrategyKind::MAgu.name()
    }
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        estimated_partition_probability(ctx.est, self.s)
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
