//! The messages robots exchange: social-learning "updating" messages and link "hi"/"bye",
//! and the [`Outbox`] a topology writes its link messages into.

/// Index of a robot in the swarm, `0..n`.
pub type RobotIndex = u32;

/// What a message carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Payload {
    /// Social learning: the emitter's measured task time `t_m` for task `task`.
    Updating {
        /// Task code.
        task: u8,
        /// The emitter's measured time `t_M` for that task.
        t_m: f64,
        /// Whether the activity was completed (false: given up or abandoned, so `t_m` is a
        /// lower bound). Eq. 14 learns from both; `gama.pnp_from = "completed"` reads it.
        completed: bool,
    },
    /// Link request: when delivered, creates the undirected link `from`–`to`
    /// (whatever the receiver aims for). A no-op if the link already exists.
    Hi,
    /// Link removal: when delivered, removes the undirected link `from`–`to`.
    /// A no-op if there is no such link.
    Bye,
    /// Task allocation (MODEL.md §3.3): a robot tells a room's TAMs it has arrived ("Hi" to
    /// the TAMs; no link). The receiver is the room's TAM node.
    RoomHi {
        /// The room.
        room: u8,
    },
    /// Task allocation: a robot tells a room's TAMs it has left through the door ("Bye").
    RoomBye {
        /// The room.
        room: u8,
    },
    /// Task allocation: "Robot-Robot updating" (MODEL.md §3.3): robot `origin`'s estimate of
    /// room `room` at the end of period `period` (and, under SS-TAM, the TAMs' s of that room;
    /// NaN otherwise), `hops` hops from its origin; relayed once per (origin, period).
    Report {
        /// The robot whose estimate it is.
        origin: u32,
        /// The period it closes.
        period: u32,
        /// The room it is about.
        room: u8,
        /// The origin's s^l of that room.
        estimate: f64,
        /// The TAMs' s of that room as the origin knew it (NaN when not relayed).
        tam: f64,
        /// Hops from the origin (1 for its own neighbours).
        hops: u8,
    },
    /// Task allocation: D's "TAM-Robot order to leave" toward room `to`.
    Order {
        /// The room to go to.
        to: u8,
    },
    /// Task allocation: a robot's answer to an order: "Positive" (it leaves) or "Negative"
    /// (it carries an object, or gave the door up).
    Answer {
        /// Whether it accepted.
        positive: bool,
    },
    /// Task allocation: "TAM-Robot updating" at a period end: the room's delivered objects in
    /// the period (U_i) and its marginal utility as the TAMs know it (s_i).
    TamRobot {
        /// The room.
        room: u8,
        /// U_i, objects delivered in the room during the period.
        utility: f64,
        /// s_i, the room's marginal utility (NaN until the TAMs have learned one).
        marginal: f64,
    },
}

impl Payload {
    /// Whether this is a link message (`Hi` or `Bye`).
    pub fn is_link(&self) -> bool {
        matches!(self, Payload::Hi | Payload::Bye)
    }

    /// Whether this is a message between robots and TAMs (task allocation).
    pub fn is_tam(&self) -> bool {
        matches!(
            self,
            Payload::RoomHi { .. }
                | Payload::RoomBye { .. }
                | Payload::TamRobot { .. }
                | Payload::Order { .. }
                | Payload::Answer { .. }
        )
    }
}

/// One message from one robot to one other robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Message {
    /// The emitter.
    pub from: RobotIndex,
    /// The receiver.
    pub to: RobotIndex,
    /// What it carries.
    pub payload: Payload,
}

/// The messages a topology wants sent, in order. A topology writes into it from its
/// learning-event hook; the episode hands it to the medium ([`Medium::send_all`]), so no
/// topology holds the medium.
///
/// [`Medium::send_all`]: crate::Medium::send_all
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outbox {
    msgs: Vec<Message>,
}

impl Outbox {
    /// An empty outbox.
    pub fn new() -> Outbox {
        Outbox::default()
    }

    /// Queues `msg` to be sent at the current step.
    pub fn push(&mut self, msg: Message) {
        self.msgs.push(msg);
    }

    /// The messages queued so far, oldest first.
    pub fn messages(&self) -> &[Message] {
        &self.msgs
    }

    /// Whether nothing is queued.
    pub fn is_empty(&self) -> bool {
        self.msgs.is_empty()
    }

    /// Takes every queued message out, oldest first (the outbox keeps its capacity).
    pub fn drain(&mut self) -> std::vec::Drain<'_, Message> {
        self.msgs.drain(..)
    }
}
