//! forage-comms: who hears whom — topology plugins (none, ring, regular, small-world, full,
//! gama) and the message medium that carries explicit messages between robots.
//!
//! The model in brief:
//!
//! * The medium's endpoints are nodes ([`NodeId`]): robot i is node i; a model's own nodes
//!   (the allocation model's TAMs) follow the team.
//! * Robots talk only through explicit [`Message`]s sent through a [`Medium`]. A message
//!   emitted at step `t` lands in its receiver's inbox at step `t + latency` (default 1) and
//!   may be lost with a fixed probability (default 0).
//! * Every message is a cost: [`MediumCounters`] counts messages sent (a broadcast to `k`
//!   neighbours counts `k` sent, one per link), received and lost; [`Topology::links_held`]
//!   gives the links held at a step.
//! * Links are undirected. Static topologies are built by [`build`] from a [`TopologySpec`];
//!   the adaptive `gama` topology ([`Gama`]) changes links through `Hi` / `Bye` messages that
//!   take effect only when the medium delivers them.
//!
//! Everything is deterministic: randomness comes only from seeded `rand_pcg::Pcg64Mcg`
//! generators and no hash-map iteration order is ever observed.

mod build;
mod error;
mod links;
mod medium;
mod message;
mod spec;
mod topology;

pub use build::build;
pub use error::CommsError;
pub use links::Links;
pub use medium::{Medium, MediumCounters, MediumParams};
pub use message::{Message, ModelPayload, NoModel, NodeId, Outbox, Payload};
pub use spec::TopologySpec;
pub use topology::{
    ChangeMeasure, Detection, EventNote, FilterFeed, FixedTopology, Full, Gama, GamaFilter,
    GamaParams, GamaRule, LearningEvent, LinkChoice, MAX_SWITCHING_ROBOTS, PnpSource, Switching,
    Topology, TopologyFactory,
};
