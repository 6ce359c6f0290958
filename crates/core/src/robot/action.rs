//! What a robot's controller asks of the engine in one control step (its actuators, in
//! ARGoS's words): a velocity, something done to its body (park, unpark, teleport, pass doors)
//! and something done to a TAM or a landmark (enter, leave, take, free). The controller
//! returns one [`Action`]; the engine applies it (`robot/actuate.rs`) before the next robot
//! senses.
//!
//! The three parts are applied in a fixed order: the velocity, then the body, then the TAM.
//! Every step of the controller writes each part at most once; where the controller of old
//! set a velocity and then parked or moved the body, the world ends the same either way (a
//! parked body keeps velocity zero; teleporting keeps the velocity; passing doors does not
//! touch it).

use crate::geom::Vec2;

/// One control step's output.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Action {
    /// The velocity to command (m per step), held until changed; `None` keeps the last one.
    /// Ignored while the body is parked.
    pub velocity: Option<Vec2>,
    /// What happens to the body, after the velocity.
    pub body: Option<Body>,
    /// What the robot does to a TAM or a landmark, after the body.
    pub tam: Option<TamAct>,
}

/// What a controller may do to its robot's body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Body {
    /// Leave the physics world (inside a TAM, or riding the path).
    Park,
    /// Come back into the world at this point. The controller asks it only when its
    /// percepts said the point is free for it ([`super::Percepts::can_unpark`]).
    Unpark(Vec2),
    /// Be moved to this point at once (the start or the end of a physical path lane).
    Teleport(Vec2),
    /// Pass through the doors (`true`: its disc no longer meets the door leaves) or not.
    Crossing(bool),
}

/// What a controller may do to a TAM or a landmark (an element's index).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TamAct {
    /// Enter this TAM. Asked only when the percepts said it admits the robot
    /// ([`super::Percepts::tam_admits`]); the TAM's phase then ends at the step they gave.
    Enter(usize),
    /// Leave the TAM it is in.
    Leave(usize),
    /// Stand at this landmark (a path landmark or a door switch), holding it.
    TakeLandmark(usize),
    /// Free the landmark it held.
    FreeLandmark(usize),
}
