//! Strategy `always`: always partition (P? = 1), never give up, never abandon.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind};
use crate::Task;

/// `always`: P? = 1, G = 0, no abandons.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Always;

impl Strategy for Always {
    fn name(&self) -> &str {
        StrategyKind::Always.name()
    }
    fn partition_probability(&self, _ctx: &PartitionCtx<'_>) -> f64 {
        1.0
    }
    fn give_up_cdf(&self, _ctx: &GiveUpCtx<'_>) -> f64 {
        0.0
    }
    fn abandons(&self, _task: Task) -> bool {
        false
    }
}
