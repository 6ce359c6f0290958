//! The task-partitioning model (MODEL.md §2) on the engine: two regions per tile with caches
//! and the path, a team started half in each source region, the partitioned foraging cycle
//! (P? after a pick and a nest drop, G? at the caches), activity ends shared with the
//! neighbours, the schedule's cache delay, and the partition measures of the summary
//! (estimate spread, partitioning share, re-adaptation).

use std::any::Any;

use forage_comms::NoModel;
use forage_decision::{Strategy, Task};

use super::{Controls, Model, ModelView, Setup, Shares, StrategyFamily};
use crate::arena::{Arena, Region};
use crate::challenge::Schedule;
use crate::error::CoreError;
use crate::robot::{Cycle, Robot, RobotId, first_task};
use crate::scenario::Scenario;

/// Steps between two samples of the estimate spread.
const SPREAD_EVERY: u64 = 10;

/// The task-partitioning model's state: the partition measures it keeps.
#[derive(Clone, Debug, Default)]
pub struct Partition {
    partitioning_sum: u64,
    /// Share of the team partitioning after each step (re-adaptation).
    partitioning_series: Vec<f32>,
    spread_sum: f64,
    spread_samples: u64,
}

impl ModelView for Partition {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Model for Partition {
    type Msg = NoModel;
    const NAME: &'static str = crate::catalog::PARTITION.name;
    const STRATEGIES: StrategyFamily = crate::catalog::PARTITION.strategies;
    const SECTIONS: &'static [&'static str] = crate::catalog::PARTITION.sections;

    fn new(setup: &Setup<'_>) -> Result<Self, CoreError> {
        Ok(Partition {
            partitioning_series: Vec::with_capacity(setup.steps as usize),
            ..Partition::default()
        })
    }

    fn arena(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
        Arena::build_partition(scenario, n)
    }

    fn start_region(&self, sc: &Scenario, n: u32, robot: RobotId) -> Region {
        // A tile's first ceil(k / 2) robots start in its source region (one arena: the
        // team's first ceil(n / 2)).
        let (tile, k) = Arena::tile_of(sc, n, robot);
        let first = tile * sc.arena.tile_robots;
        let i = u32::from(robot);
        let side = u16::from(i - first >= k.div_ceil(2));
        Region(2 * tile as u16 + side)
    }

    fn first_task(&self, region: Region, strategy: &dyn Strategy) -> Task {
        first_task(region, strategy)
    }

    fn controls(&self, schedule: &Schedule, t: u64, per_look: bool) -> Controls {
        Controls {
            cycle: Cycle::Partitioned,
            cache_delay: schedule.delay_at(t),
            per_look_give_up: per_look,
        }
    }

    fn shares_activity_ends(&self) -> bool {
        true
    }

    fn after_physics(&mut self, t: u64, robots: &[Robot]) {
        if t.is_multiple_of(SPREAD_EVERY) {
            self.spread_sum += crate::measures::dc_estimate_spread(robots);
            self.spread_samples += 1;
        }
        let partitioning = robots.iter().filter(|r| r.task.is_partitioning()).count() as u64;
        self.partitioning_sum += partitioning;
        self.partitioning_series
            .push(partitioning as f32 / robots.len() as f32);
    }

    fn shares(&self) -> Shares<'_> {
        Shares {
            spread: (self.spread_sum, self.spread_samples),
            partitioning_sum: self.partitioning_sum,
            partitioning_series: &self.partitioning_series,
        }
    }
}
