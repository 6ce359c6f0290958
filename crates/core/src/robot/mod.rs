//! A robot's own state: activity (task code), estimates, navigation sub-state and its random
//! stream. Beside it, the controller contract: the engine senses (`percepts.rs`, over
//! `sensing.rs`), the controller decides (`controller.rs`, with `navigation.rs`) and returns
//! an `Action` (`action.rs`), the engine applies it (`actuate.rs`).

mod action;
mod actuate;
mod controller;
mod id;
mod navigation;
mod percepts;
mod sensing;

pub use action::{Action, Body, TamAct};
pub use actuate::Actuators;
pub use controller::{ActivityEnd, Controller, Cycle, EndKind, Steer, StepCx, first_task};
pub use id::{RobotId, node, robot_at};
pub use navigation::levy_run_steps;
pub use percepts::Percepts;
pub use sensing::Sighting;

use forage_decision::{Estimates, Task};

use crate::arena::Region;
use crate::geom::Vec2;
use crate::rng::SimRng;

/// What a robot is doing inside its current activity (the lower level of its state machine).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Searching: a Lévy-like random walk.
    Explore,
    /// Steering toward a seen element.
    Approach {
        /// Element index.
        element: usize,
        /// Last step it was seen.
        last_seen: u64,
    },
    /// Waiting near a busy wanted element.
    Queue {
        /// Element index.
        element: usize,
        /// Step the wait began.
        since: u64,
    },
    /// Inside a TAM (out of the physics world) until `until`, then leaving as soon as the
    /// entrance spot is clear.
    InTam {
        /// Element index.
        element: usize,
        /// Step the TAM's phase ends.
        until: u64,
    },
    /// At a path landmark, turning onto the line (it blocks the landmark meanwhile).
    AtLandmark {
        /// Element index of the landmark.
        element: usize,
        /// Step it enters the path.
        until: u64,
    },
    /// Travelling the path (out of the physics world).
    OnPath {
        /// Entrance index.
        entrance: usize,
        /// Region it arrives in.
        to: Region,
        /// Step it reaches the exit (it leaves as soon as the exit lane is clear).
        until: u64,
    },
}

impl Mode {
    /// A small code per sub-state (0 explore, 1 approach, 2 queue, 3 in a TAM, 4 at a
    /// landmark, 5 on the path), for traces and tallies.
    pub fn code(&self) -> u8 {
        match self {
            Mode::Explore => 0,
            Mode::Approach { .. } => 1,
            Mode::Queue { .. } => 2,
            Mode::InTam { .. } => 3,
            Mode::AtLandmark { .. } => 4,
            Mode::OnPath { .. } => 5,
        }
    }
}

/// One robot's state.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Its id: its index in the team, its body in the physics world (and, as [`node`], its
    /// node of the medium).
    pub id: RobotId,
    /// The region it is in (from the floor colour).
    pub region: Region,
    /// Whether it carries an object.
    pub carrying: bool,
    /// Its current activity.
    pub task: Task,
    /// Step its current activity began (t_M is measured from here).
    pub task_start: u64,
    /// For S and H: whether it has already travelled the path.
    pub path_done: bool,
    /// Its estimates of every activity's cost (MODEL.md §2.3).
    pub est: Estimates,
    /// The same estimates learned from completed activities only (own or heard), for
    /// `gama.pnp_from = "completed"`; they decide nothing else.
    pub measured: Estimates,
    /// The give-up threshold drawn when the current cache activity began.
    pub give_up_u: f64,
    /// Navigation sub-state.
    pub mode: Mode,
    /// Heading (radians).
    pub heading: f32,
    /// Steps left in the current straight run.
    pub run_left: u32,
    /// Step the current search began (for the search timeout).
    pub search_start: u64,
    /// Wrong clues are ignored until this step (one turn per clue).
    pub wrong_clue_until: u64,
    /// Steps it stands still to look (look_pause).
    pub pause_left: u32,
    /// Bit `Task::index` set once it has learned that activity (own or heard).
    pub learned: u8,
    /// Its own random stream.
    pub rng: SimRng,
    /// Its give-up stream: one draw per look without a cache under the per-look reading
    /// (`decision.give_up.draw`), untouched under the threshold reading.
    pub give_up_rng: SimRng,
    /// The unit vector of the last heading asked for, with that heading's bits: a run keeps
    /// its heading for many steps, and cos / sin were a sixth of an allocation episode.
    pub(crate) forward_memo: (u32, Vec2),
}

impl Robot {
    /// The unit vector of its heading, `navigation::dir(heading)`, computed once per heading.
    pub(crate) fn forward(&mut self) -> Vec2 {
        let bits = self.heading.to_bits();
        if self.forward_memo.0 != bits || self.forward_memo.1 == Vec2::ZERO {
            self.forward_memo = (bits, navigation::dir(self.heading));
        }
        self.forward_memo.1
    }
}

/// The wanted element kind of an activity.
pub fn wanted_kind(task: Task, path_done: bool) -> crate::arena::ElementKind {
    use crate::arena::ElementKind as K;
    match task {
        Task::PS => K::Source,
        Task::DC => K::CacheReceiver,
        Task::PC => K::CacheDeliverer,
        Task::DN => K::Nest,
        Task::S => {
            if path_done {
                K::Nest
            } else {
                K::Landmark
            }
        }
        Task::H => {
            if path_done {
                K::Source
            } else {
                K::Landmark
            }
        }
    }
}
