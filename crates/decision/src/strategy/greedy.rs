//! Strategy `greedy`: take the cheaper option with probability 1 - eps; threshold give-up.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind, abandons_cache_only};
use crate::{DecisionParams, Task, threshold_give_up_cdf};

/// `greedy`: P? = 1 - eps if `t_phi1 + t_phi2 < t_Phi`, eps if greater, 1/2 if equal
/// (or incomparable); G as m-2013; abandons DC, PC.
#[derive(Clone, Debug, PartialEq)]
pub struct Greedy {
    /// Exploration probability (default 0.1).
    pub eps: f64,
    /// The threshold factor (default 3).
    pub threshold_factor: f64,
}

impl Greedy {
    /// From `params.greedy_eps`, `params.threshold_factor`.
    pub fn new(params: &DecisionParams) -> Self {
        Greedy {
            eps: params.greedy_eps,
            threshold_factor: params.threshold_factor,
        }
    }
}

impl Strategy for Greedy {
    fn name(&self) -> &str {
        StrategyKind::Greedy.name()
    }
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        let a = ctx.est.t_phi_sum();
        let b = ctx.est.t_big_phi();
        let eps = if self.eps.is_nan() {
            0.0
        } else {
            self.eps.clamp(0.0, 1.0)
        };
        if a < b {
            1.0 - eps
        } else if a > b {
            eps
        } else {
            0.5
        }
    }
    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64 {
        threshold_give_up_cdf(ctx, self.threshold_factor)
    }
    fn abandons(&self, task: Task) -> bool {
        abandons_cache_only(task)
    }
}
