//! The messages robots exchange: social-learning "updating" messages, link "hi"/"bye", a
//! model's own messages (a type comms is generic over), and the [`Outbox`] a topology writes its link messages into.

/// A node of the medium: robot i is node i (`0..n`); a model's own nodes (the allocation
/// model's TAMs) follow the team (`n..`). Comms knows nodes, not robots: the model converts a
/// robot's id to its node where it hands a robot to comms, and back where a message's
/// `from` / `to` is a robot. A plain index (`u32`): the topologies do arithmetic on it (ring
/// offsets, `(i + d) % n`, ranges `0..n`).
pub type NodeId = u32;

/// What a message carries: the engine's own messages (social learning, links), or a model's
/// (`X`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Payload<X = NoModel> {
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
    /// A model's own message (the engine's models: `forage_core::model`); comms carries it
    /// and counts it, and knows nothing else of it.
    Model(X),
}

/// The model payload of a medium that carries no model messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoModel {}

/// What a model's own messages tell the medium about themselves (for its counters).
pub trait ModelPayload: Copy + std::fmt::Debug + PartialEq {
    /// Whether this is a message between robots and TAMs ([`MediumCounters::tam_sent`]);
    /// otherwise it counts as an updating message.
    ///
    /// [`MediumCounters::tam_sent`]: crate::MediumCounters::tam_sent
    fn is_tam(&self) -> bool {
        false
    }
}

impl ModelPayload for NoModel {}

impl<X: ModelPayload> Payload<X> {
    /// Whether this is a link message (`Hi` or `Bye`).
    pub fn is_link(&self) -> bool {
        matches!(self, Payload::Hi | Payload::Bye)
    }

    /// Whether this is a message between robots and TAMs (a model's, by its own word).
    pub fn is_tam(&self) -> bool {
        match self {
            Payload::Model(x) => x.is_tam(),
            _ => false,
        }
    }

    /// The engine's part of this payload (`None` for a model's message).
    pub fn engine(&self) -> Option<Payload> {
        match *self {
            Payload::Updating {
                task,
                t_m,
                completed,
            } => Some(Payload::Updating {
                task,
                t_m,
                completed,
            }),
            Payload::Hi => Some(Payload::Hi),
            Payload::Bye => Some(Payload::Bye),
            Payload::Model(_) => None,
        }
    }
}

impl Payload {
    /// The same payload in a medium that carries model messages `X`.
    pub fn widen<X>(self) -> Payload<X> {
        match self {
            Payload::Updating {
                task,
                t_m,
                completed,
            } => Payload::Updating {
                task,
                t_m,
                completed,
            },
            Payload::Hi => Payload::Hi,
            Payload::Bye => Payload::Bye,
            Payload::Model(never) => match never {},
        }
    }
}

/// One message from one robot (or another node of the medium) to one other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Message<X = NoModel> {
    /// The emitter.
    pub from: NodeId,
    /// The receiver.
    pub to: NodeId,
    /// What it carries.
    pub payload: Payload<X>,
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
