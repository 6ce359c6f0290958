//! An example user crate for forage: a decision strategy and a communication structure that
//! forage does not have, plugged into a sweep through [`forage_lab::Plugins`] without editing
//! forage.
//!
//! * `proportional` (strategy): partitions with probability `1 / (1 + PnP)` (even odds when
//!   the two routes are estimated alike), gives up a cache activity once it has lasted
//!   twice the robot's estimate of it, and abandons nothing.
//! * `star` (topology): robot 0 is a hub linked to every other robot, and no one else is
//!   linked.
//!
//! [`sweep`] runs both beside built-in ones in a sweep folder and ranks it (the binary
//! `forage-example-plugins DIR` does the same).

use std::path::Path;

use forage_comms::{CommsError, FixedTopology, Links, Topology, TopologyFactory};
use forage_decision::{DecisionParams, GiveUpCtx, PartitionCtx, Strategy, StrategyFactory, Task};
use forage_lab::sweep::GridSpec;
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
        .and_then(|()| p.add_topology(StarFactory));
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
        plugins: plugins(),
        scenario_text: None,
    }
}

/// Runs the example grid into the sweep folder `dir` on `jobs` threads (0: all cores) and
/// ranks it; returns the Borda Markdown.
pub fn sweep(dir: &Path, reps: u64, steps: u64, jobs: usize) -> Result<String, LabError> {
    let folder = SweepFolder::create(
        dir,
        grid(reps, steps),
        None,
        "forage-example-plugins",
        &forage_lab::sweep_folder::provenance(),
    )?;
    folder.run(jobs, |_| {})?;
    folder.rank(200, None)
}
