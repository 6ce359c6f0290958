//! An example user crate for forage: a decision strategy, a communication structure, a
//! task-allocation strategy and a whole model that forage does not have, plugged into sweeps
//! through [`forage_lab::Plugins`] and forage's model table without editing forage.
//!
//! * `proportional` (strategy): partitions with probability `1 / (1 + PnP)` (even odds when
//!   the two routes are estimated alike), gives up a cache activity once it has lasted
//!   twice the robot's estimate of it, and abandons nothing.
//! * `star` (topology): robot 0 is a hub linked to every other robot, and no one else is
//!   linked.
//! * `richest` (task-allocation strategy, [`richest`]): a robot leaves for the room it heard
//!   is the richest when that room is clearly richer than its own, half the time.
//! * `one-room` (model, [`one_room`]): one room, sources on one wall and nests on the other,
//!   no partitioning possible.
//!
//! [`sweep`] runs `proportional` and `star` beside built-in ones in a sweep folder and ranks
//! it (the binary `forage-example-plugins DIR` does the same); [`allocation_sweep`] runs
//! `richest` beside `ss` in the allocation comparison's sweep folder; [`one_room_sweep`] runs
//! the `one-room` model in a sweep folder.

pub mod one_room;
pub mod richest;

use std::path::Path;

use forage_comms::{CommsError, FixedTopology, Links, Topology, TopologyFactory};
use forage_decision::{DecisionParams, GiveUpCtx, PartitionCtx, Strategy, StrategyFactory, Task};
use forage_lab::allocation::{AllocationFolder, ComparePlan, Comparison};
use forage_lab::partition::grid::GridSpec;
use forage_lab::{LabError, Plugins, SweepFolder};

/// The `proportional` strategy (see the crate docs).
#[derive(Debug, Clone, Copy)]
pub struct Proportional;

impl Strategy for Proportional {
    fn name(&self) -> &str {
        "proportional"
    }

    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64 {
        let pnp = ctx.est.pnp();
        if pnp.is_finite() && pnp >= 0.0 {
            1.0 / (1.0 + pnp)
        } else {
            0.5
        }
    }

    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64 {
        if ctx.t_m >= 2.0 * ctx.est.cache_estimate(ctx.side) {
            1.0
        } else {
            0.0
        }
    }

    fn abandons(&self, _task: Task) -> bool {
        false
    }
}

/// Makes [`Proportional`].
#[derive(Debug, Clone, Copy)]
pub struct ProportionalFactory;

impl StrategyFactory for ProportionalFactory {
    fn name(&self) -> &str {
        "proportional"
    }

    fn build(&self, _params: &DecisionParams) -> Box<dyn Strategy> {
        Box::new(Proportional)
    }
}

/// Makes the `star` topology: robot 0 linked to every other robot.
#[derive(Debug, Clone, Copy)]
pub struct StarFactory;

impl TopologyFactory for StarFactory {
    fn name(&self) -> String {
        "star".to_string()
    }

    fn build(&self, n: usize, _seed: u64) -> Result<Box<dyn Topology>, CommsError> {
        let mut links = Links::new(n);
        for i in 1..n {
            links.add(0, i as u32);
        }
        Ok(Box::new(FixedTopology::new(self.name(), links)))
    }
}

/// The plugins of this crate.
pub fn plugins() -> Plugins {
    let mut p = Plugins::new();
    // Neither name is a built-in's or taken: these cannot fail.
    let added = p
        .add_strategy(ProportionalFactory)
        .and_then(|()| p.add_topology(StarFactory))
        .and_then(|()| p.add_allocation_strategy(richest::RichestFactory));
    debug_assert!(added.is_ok());
    p
}

/// The example grid: `proportional` and `greedy` under `star`, `ring` and `full`, 10 robots,
/// `constant-long` and `step-up`, `reps` replicates of `steps` steps.
pub fn grid(reps: u64, steps: u64) -> GridSpec {
    GridSpec {
        scenario: "partition-sweep".into(),
        set: Vec::new(),
        strategies: vec!["proportional".into(), "greedy".into()],
        topologies: vec!["star".into(), "ring".into(), "full".into()],
        robots: vec![10],
        challenges: vec!["constant-long".into(), "step-up".into()],
        reps,
        steps: Some(steps),
        seed: 1,
        grid: Vec::new(),
        baselines: false,
        timeseries_every: None,
        plugins: plugins(),
        scenario_text: None,
    }
}

/// Runs the example grid into the sweep folder `dir` on `jobs` threads (0: all cores) and
/// ranks it; returns the Borda Markdown.
pub fn sweep(dir: &Path, reps: u64, steps: u64, jobs: usize) -> Result<String, LabError> {
    run_and_rank(dir, grid(reps, steps), jobs)
}

/// Runs `grid` into a new sweep folder `dir` on `jobs` threads and ranks it.
fn run_and_rank(dir: &Path, grid: GridSpec, jobs: usize) -> Result<String, LabError> {
    let folder = SweepFolder::create(
        dir,
        grid,
        None,
        "forage-example-plugins",
        &forage_lab::folder::provenance(),
    )?;
    folder.run(jobs, |_| {})?;
    folder.rank(200, None)
}

/// The allocation grid: `richest` beside `ss` under `ring`, in `allocation-small`, `reps`
/// replicates of `steps` steps, against the built-in reference curves.
pub fn allocation_plan(reps: u64, steps: u64) -> ComparePlan {
    ComparePlan {
        strategies: vec!["richest".into(), "ss".into()],
        topologies: vec!["ring".into()],
        reps,
        steps: Some(steps),
        plugins: plugins(),
        ..ComparePlan::thesis("allocation-small")
    }
}

/// Runs the allocation grid into the sweep folder `dir` on `jobs` threads and reads the
/// comparison back from its rows.
pub fn allocation_sweep(
    dir: &Path,
    reps: u64,
    steps: u64,
    jobs: usize,
) -> Result<Comparison, LabError> {
    let folder = AllocationFolder::create(
        dir,
        allocation_plan(reps, steps),
        None,
        "forage-example-plugins",
        &forage_lab::folder::provenance(),
    )?;
    folder.run(jobs, |_| {})?;
    folder.report()
}

/// The `one-room` scenario: `partition-sweep`'s robots, sensing, physics and delays, with
/// `model = "one-room"`.
pub fn one_room_scenario() -> Result<(String, String), LabError> {
    let (_, text) = forage_core::scenario::resolve("partition-sweep")?;
    let text = text.replace("name = \"partition-sweep\"", "name = \"one-room\"");
    Ok((
        "one-room (forage-example-plugins)".into(),
        format!("model = \"one-room\"\n{text}"),
    ))
}

/// The `one-room` grid: `m-agu`, `greedy` and `proportional` under `none` and `star`, 10
/// and 20 robots, `reps` replicates of `steps` steps.
pub fn one_room_grid(reps: u64, steps: u64) -> Result<GridSpec, LabError> {
    Ok(GridSpec {
        scenario: "one-room".into(),
        strategies: vec!["m-agu".into(), "greedy".into(), "proportional".into()],
        topologies: vec!["none".into(), "star".into()],
        robots: vec![10, 20],
        challenges: vec!["constant-long".into()],
        scenario_text: Some(one_room_scenario()?),
        ..grid(reps, steps)
    })
}

/// Adds the `one-room` model to forage's table and runs its grid into the sweep folder `dir`;
/// returns the Borda Markdown.
pub fn one_room_sweep(dir: &Path, reps: u64, steps: u64, jobs: usize) -> Result<String, LabError> {
    one_room::register()?;
    run_and_rank(dir, one_room_grid(reps, steps)?, jobs)
}
