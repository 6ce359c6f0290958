//! `richest`: a task-allocation strategy from outside forage. At T? an eligible robot looks at
//! the heard estimates of the other rooms; if the best of them is at least `RICHER` times its
//! own estimate of its room (its own taken as at least half an object per period), it leaves
//! for that room with probability `LEAVE`, one draw from its decision stream. The TAMs give no
//! orders, and the robots' reports carry no TAM values: the rest (learning, reports, doors,
//! Eq. 13's give-up) is the allocation model's, as for forage's own strategies.

use forage_decision::allocation::{
    AllocationFactory, AllocationSetup, AllocationStrategy, RobotView,
};

/// How much richer a room must be heard to be worth the trip.
pub const RICHER: f64 = 1.25;
/// The chance that a robot that would gain leaves at this T?.
pub const LEAVE: f64 = 0.5;

/// The `richest` strategy (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct Richest;

impl AllocationStrategy for Richest {
    fn name(&self) -> &str {
        "richest"
    }

    fn robot_choice(&self, v: &RobotView<'_>, draw: &mut dyn FnMut() -> f64) -> Option<usize> {
        let own = v.estimate[v.room]?.max(0.5);
        let mut best: Option<(usize, f64)> = None;
        for &k in v.others {
            if let Some(s) = v.estimate[k]
                && best.is_none_or(|(_, b)| s > b)
            {
                best = Some((k, s));
            }
        }
        let (k, s_k) = best?;
        (s_k >= RICHER * own && draw() < LEAVE).then_some(k)
    }
}

/// Makes [`Richest`].
#[derive(Clone, Copy, Debug)]
pub struct RichestFactory;

impl AllocationFactory for RichestFactory {
    fn name(&self) -> &str {
        "richest"
    }

    fn build(&self, _setup: &AllocationSetup<'_>) -> Box<dyn AllocationStrategy> {
        Box::new(Richest)
    }
}
