//! Strategy `never`: never partition (P? = 0), start nest robots on H, never abandon.

use super::{GiveUpCtx, PartitionCtx, Strategy, StrategyKind};
use crate::Task;

/// `never`: P? = 0, G = 0, no abandons; a nest-region robot starts with H.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Never;

impl Strategy for Never {
    fn name(&self) -> &str {
        StrategyKind::Never.name()
    }
    fn partition_probability(&self, _ctx: &PartitionCtx<'_>) -> f64 {
        0.0
    }
    fn give_up_cdf(&self, _ctx: &GiveUpCtx<'_>) -> f64 {
        0.0
    }
    fn abandons(&self, _task: Task) -> bool {
        false
    }
    fn first_nest_task(&self) -> Task {
        Task::H
    }
}
