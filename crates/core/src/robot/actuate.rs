//! The engine's side of the controller contract: it applies a robot's [`Action`] to the
//! physics world and the TAMs, in the action's order (velocity, body, TAM), before the next
//! robot senses.

use forage_physics::{RobotId, World};

use super::action::{Action, Body, TamAct};
use crate::arena::Arena;
use crate::tam::{TamDelays, Tams};

/// Where an action lands: the world and the TAMs, at step `t` with the delays in force.
pub struct Actuators<'a> {
    /// The physics world.
    pub world: &'a mut World,
    /// The TAMs.
    pub tams: &'a mut Tams,
    /// The arena.
    pub arena: &'a Arena,
    /// The current step.
    pub t: u64,
    /// The TAM delays in force.
    pub delays: TamDelays,
}

impl Actuators<'_> {
    /// Applies robot `id`'s action.
    #[inline]
    pub fn apply(&mut self, id: RobotId, action: &Action) {
        if let Some(v) = action.velocity {
            self.world.set_velocity(id, v);
        }
        match action.body {
            Some(Body::Park) => self.world.park(id),
            Some(Body::Unpark(at)) => {
                let out = self.world.unpark(id, at);
                debug_assert!(
                    out,
                    "robot {id} asked to unpark where its percepts saw no room"
                );
            }
            Some(Body::Teleport(to)) => self.world.teleport(id, to),
            Some(Body::Crossing(on)) => self.world.set_crossing(id, on),
            None => {}
        }
        match action.tam {
            Some(TamAct::Enter(e)) => {
                let until = self.tams.enter(self.arena, e, id, self.t, self.delays);
                debug_assert!(
                    until.is_some(),
                    "robot {id} entered a TAM that admits nobody"
                );
            }
            Some(TamAct::Leave(e)) => self.tams.leave(self.arena, e),
            Some(TamAct::TakeLandmark(e)) => self.tams.landmark_occupant[e] = Some(id),
            Some(TamAct::FreeLandmark(e)) => self.tams.landmark_occupant[e] = None,
            None => {}
        }
    }
}
