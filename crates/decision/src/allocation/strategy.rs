//! The allocation strategy as a plugin (MODEL.md §3.4): what a task-allocation strategy decides,
//! and nothing of how the rooms, the doors, the TAMs' bookkeeping or the messages work (the
//! model's). A strategy answers at a period end, for each room's TAMs ([`TamView`]: D's
//! orders) and, once the reports have arrived, for each eligible robot ([`RobotView`]: SS,
//! SS-TAM and P's T?); a schedule that moves robots whatever is learned (`move`) answers
//! [`AllocationStrategy::scheduled_move`].
//!
//! forage's strategies are [`AllocationKind`](super::AllocationKind)'s, made by
//! [`AllocationKind::build`](super::AllocationKind::build); a user crate adds one through an
//! [`AllocationFactory`] (`StrategySpec::AllocationCustom`). A strategy draws no random number
//! of its own: a robot's draws come from its decision stream through the `draw` it is handed.

use std::fmt;

use super::params::AllocationDecisionParams;
use super::strategies::Order;

/// What a room's TAMs know at a period end, for a rule of theirs (D-R1/D-R2).
pub struct TamView<'a> {
    /// The deciding room.
    pub room: usize,
    /// The other rooms, in index order.
    pub others: &'a [usize],
    /// The TAMs' robot counts of each room (from Hi / Bye).
    pub counts: &'a [u32],
    /// The counts with every robot that accepted an order and has not arrived moved from the
    /// room that ordered it (unless it said "Bye" there) to the room it was sent to.
    pub counts_in_flight: &'a [u32],
    /// s_k at r robots: the marginal utility of room k's curve (`estimator`'s curves).
    pub marginal: &'a dyn Fn(usize, u32) -> f64,
    /// g_k at r robots: f_k(r + 1) - f_k(r) of room k's curve.
    pub gain: &'a dyn Fn(usize, u32) -> f64,
}

/// What one eligible robot knows when it takes T? (it spent the whole period in its room).
pub struct RobotView<'a> {
    /// Its room.
    pub room: usize,
    /// The other rooms, in index order.
    pub others: &'a [usize],
    /// s^l of each room: its own estimate of its room and the heard ones of the others
    /// (`None`: none yet).
    pub estimate: &'a [Option<f64>],
    /// The TAMs' s of each room as relayed to it (SS-TAM's values).
    pub tam_heard: &'a [Option<f64>],
    /// The last TAM-Robot updating of its room: (U_i, s_i).
    pub payday: Option<(f64, f64)>,
    /// How many robots of its own room it heard from in this window.
    pub heard_here: usize,
}

/// A task-allocation strategy. Every method has the default of a strategy that never moves
/// anyone.
pub trait AllocationStrategy: Send + Sync + fmt::Debug {
    /// The name, as in result files (no comma).
    fn name(&self) -> &str;
    /// Whether the robots and the TAMs learn (estimates, reports, the payday, Eq. 13's door
    /// give-up). `stay` and `move` do not.
    fn learns(&self) -> bool {
        true
    }
    /// Whether a robot re-draws its links on arrival in a room (the `-s` variants).
    fn switching(&self) -> bool {
        false
    }
    /// Whether a robot's report carries its TAMs' s_i besides its own estimate (SS-TAM).
    fn reports_tam_values(&self) -> bool {
        false
    }
    /// Whether the TAMs order robots out ([`AllocationStrategy::tam_order`]): the robots
    /// answer orders, and one that gives its door up (or never left) says "Negative".
    fn tams_order(&self) -> bool {
        false
    }
    /// Whether the TAMs pass over robots still in flight when they order (D's `pending =
    /// "counted"`).
    fn skips_robots_in_flight(&self) -> bool {
        false
    }
    /// The TAMs of `view.room`'s order at a period end (`None`: nobody is ordered out), asked
    /// only of a strategy whose [`AllocationStrategy::tams_order`] is true. An order to a room
    /// that does not exist, to its own room or of no robot is read as no order.
    fn tam_order(&self, _view: &TamView<'_>) -> Option<Order> {
        None
    }
    /// An eligible robot's T?: the room it leaves for, or `None` to stay. `draw` gives its
    /// next uniform draw in [0, 1) from its decision stream (draw only what the rule needs). A
    /// room that does not exist, or its own, is read as staying.
    fn robot_choice(&self, _view: &RobotView<'_>, _draw: &mut dyn FnMut() -> f64) -> Option<usize> {
        None
    }
    /// A schedule that moves robots whatever is learned: at the end of period `period`, room
    /// `room` (of `rooms`) sends this many of its lowest-numbered robots that are neither
    /// travelling nor ordered already to the room given.
    fn scheduled_move(&self, _period: u64, _room: usize, _rooms: usize) -> Option<(usize, u32)> {
        None
    }
}

/// What an allocation strategy is built from: the scenario's decision constants and the test
/// schedule's (`allocation.move_every`, `allocation.move_count`).
#[derive(Clone, Copy, Debug)]
pub struct AllocationSetup<'a> {
    /// `allocation.decision`.
    pub decision: &'a AllocationDecisionParams,
    /// `allocation.move_every`: `move` sends robots at every this many periods.
    pub move_every: u32,
    /// `allocation.move_count`: how many robots of each room `move` sends.
    pub move_count: u32,
    /// phi = 1/a off the scenario's reference curves, what `phi = "range-max"` and
    /// `phi_l = "range-max"` read ([`fastest_decrease`](super::fastest_decrease) over the
    /// rooms' curves up to the team size); `None` when the scenario has no curves.
    pub range_max: Option<f64>,
}

/// Makes a user's allocation strategy: the plugin point of a strategy that is not built into
/// forage.
pub trait AllocationFactory: Send + Sync + fmt::Debug {
    /// The strategy's name, as it appears in result files (no comma; not a built-in's).
    fn name(&self) -> &str;
    /// Builds the strategy with the scenario's constants.
    fn build(&self, setup: &AllocationSetup<'_>) -> Box<dyn AllocationStrategy>;
}
