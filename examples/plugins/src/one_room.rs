//! `one-room`: a third model over forage's engine, from outside forage. One room, its sources
//! on the left wall and its nests on the right wall, no caches, no path, no doors: a robot
//! picks an object at a source and drops it at a nest of the same room, again and again (the
//! allocation model's foraging cycle, `Cycle::Direct`). It is the baseline a partitioning
//! study lacks: the same robots, sensing and physics, with no partitioning possible.
//!
//! The room is `arena.region_depth` wide and `arena.height_per_source` x ceil(n / 2) high,
//! with ceil(n / 2) sources and as many nests, spaced evenly along their walls: the partition
//! arena's two regions as one.
//!
//! It runs task-partitioning strategies (whose P? is never asked here) and any structure;
//! [`register`] adds it to forage's model table, after which a scenario with `model =
//! "one-room"` runs in `Episode::new` and in a sweep folder as the built-in models do.

use std::any::Any;

use forage_comms::NoModel;
use forage_core::arena::{Arena, Element, ElementKind, Region};
use forage_core::challenge::Schedule;
use forage_core::model::{Controls, Model, ModelView, Setup, StrategyFamily};
use forage_core::robot::Cycle;
use forage_core::scenario::Scenario;
use forage_core::{CoreError, RobotId};
use forage_decision::{Strategy, Task};
use forage_physics::{Vec2, WallRect};

/// The `one-room` model (see the module docs). It keeps no state of its own.
#[derive(Clone, Copy, Debug, Default)]
pub struct OneRoom;

/// Adds `one-room` to forage's model table (again: nothing happens).
pub fn register() -> Result<(), CoreError> {
    forage_core::model::register::<OneRoom>()
}

impl ModelView for OneRoom {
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

impl Model for OneRoom {
    type Msg = NoModel;
    const NAME: &'static str = "one-room";
    const STRATEGIES: StrategyFamily = StrategyFamily::Partition;

    fn new(_setup: &Setup<'_>) -> Result<OneRoom, CoreError> {
        Ok(OneRoom)
    }

    fn arena(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
        Ok(room(scenario, n))
    }

    fn start_region(&self, _scenario: &Scenario, _n: u32, _robot: RobotId) -> Region {
        Region(0)
    }

    fn first_task(&self, _region: Region, _strategy: &dyn Strategy) -> Task {
        Task::PS
    }

    fn controls(&self, _schedule: &Schedule, _t: u64, _per_look: bool) -> Controls {
        Controls {
            cycle: Cycle::Direct,
            cache_delay: 0,
            per_look_give_up: false,
        }
    }
}

/// Distance from a TAM's entrance spot to its wall, besides the robot's radius.
const GAP: f64 = 0.004;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x as f32, y as f32)
}

/// The room for a team of `n`.
fn room(scenario: &Scenario, n: u32) -> Arena {
    let k = n.div_ceil(2).max(1);
    let w = scenario.arena.region_depth;
    let h = scenario.arena.height_per_source * f64::from(k);
    let t = scenario.arena.wall_thickness;
    let r = scenario.robot.radius;
    let walls = [
        (-t, -t, 0.0, h + t),
        (w, -t, w + t, h + t),
        (-t, -t, w + t, 0.0),
        (-t, h, w + t, h + t),
    ]
    .map(|(x0, y0, x1, y1)| WallRect::from_corners(v(x0, y0), v(x1, y1)))
    .to_vec();
    let mut elements = Vec::new();
    let (mut sources, mut nests) = (Vec::new(), Vec::new());
    for i in 0..k {
        let y = (f64::from(i) + 0.5) / f64::from(k) * h;
        for (kind, x_spot, x_view, out, list) in [
            (ElementKind::Source, r + GAP, 0.002, 1.0, &mut sources),
            (ElementKind::Nest, w - r - GAP, w - 0.002, -1.0, &mut nests),
        ] {
            list.push(elements.len());
            elements.push(Element {
                kind,
                region: Region(0),
                spot: v(x_spot, y),
                view_point: v(x_view, y),
                outward: v(out, 0.0),
                index: list.len() - 1,
            });
        }
    }
    Arena {
        walls,
        by_region: vec![(0..elements.len()).collect()],
        elements,
        region_names: vec!["Room".to_string()],
        sources,
        nests,
        caches: Vec::new(),
        entrances: Vec::new(),
        bounds: vec![(0.0, w as f32, 0.0, h as f32)],
        path_steps: 0,
        doors: Vec::new(),
        hallways: Vec::new(),
    }
}
