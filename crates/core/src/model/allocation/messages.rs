//! The task-allocation model's own messages (MODEL.md §3.3), carried by the medium as
//! `Payload::Model`: robot-TAM "Hi" / "Bye", relayed Robot-Robot reports, D's order and its
//! answer, and the TAM-Robot updating of a period end.

use forage_comms::ModelPayload;

use crate::RobotId;

/// A task-allocation message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RoomMsg {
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
        origin: RobotId,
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

impl ModelPayload for RoomMsg {
    /// Every message but the relayed Robot-Robot report is between robots and TAMs.
    fn is_tam(&self) -> bool {
        !matches!(self, RoomMsg::Report { .. })
    }
}
