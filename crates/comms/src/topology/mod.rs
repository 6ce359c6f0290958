//! Topology plugins: the [`Topology`] trait (who is linked to whom now), what it sees of a
//! learning event, and the [`TopologyFactory`] through which a user crate adds its own.
//!
//! [`TopologySpec`]: crate::TopologySpec

mod fixed;
mod full;
mod gama;
mod gama_change;
mod gama_filter;
mod gama_params;
mod gama_rule;
mod none;
mod regular;
mod ring;
mod small_world;
mod switching;

pub use fixed::FixedTopology;
pub use full::Full;
pub use gama::Gama;
pub use gama_change::{ChangeMeasure, Detection};
pub use gama_filter::GamaFilter;
pub use gama_params::{GamaParams, LinkChoice};
pub use gama_rule::{FilterFeed, GamaRule, PnpSource};
pub(crate) use none::none;
pub(crate) use regular::regular;
pub(crate) use ring::ring;
pub(crate) use small_world::small_world;
pub use switching::{MAX_SWITCHING_ROBOTS, Switching};

use crate::error::CommsError;
use crate::message::{Message, NodeId, Outbox};

/// Who hears whom: a set of undirected links between `n` robots.
///
/// Static topologies never change; [`Gama`] changes its links when the medium delivers
/// `Hi` / `Bye` messages ([`apply_link`](Topology::apply_link)) and decides which ones to
/// send at each learning event ([`on_learning_event`](Topology::on_learning_event)), by
/// writing them into an [`Outbox`] that the episode hands to the medium.
///
/// A user crate may implement it for a topology of its own and make it buildable by name
/// through a [`TopologyFactory`] in [`TopologySpec::Custom`].
pub trait Topology: Send + std::fmt::Debug {
    /// Canonical name, e.g. `"ring"`, `"regular:3"`, `"small-world:0.2"`.
    fn name(&self) -> String;

    /// The number of robots.
    fn n(&self) -> usize;

    /// The number of links `robot` holds now (0 for an out-of-range robot).
    fn degree(&self, robot: NodeId) -> usize;

    /// Calls `f` on each current neighbour of `robot`, in ascending order.
    fn for_each_neighbour(&self, robot: NodeId, f: &mut dyn FnMut(NodeId));

    /// Whether `a` and `b` are linked now.
    fn is_linked(&self, a: NodeId, b: NodeId) -> bool;

    /// The number of undirected links held now (for `full`: `n(n-1)/2`, computed).
    fn links_held(&self) -> u64;

    /// A `Hi` / `Bye` has been delivered by the medium. Static topologies ignore it.
    fn apply_link(&mut self, _msg: &Message) {}

    /// A `Hi` / `Bye` was lost by the medium (never delivered). Static topologies ignore
    /// it; [`Gama`] forgets that it is in flight.
    fn link_lost(&mut self, _msg: &Message) {}

    /// A robot has had a learning event (`event`). Static topologies ignore it; an adaptive
    /// one ([`Gama`]) updates the robot's filter when `event.feed`, sets its aim, writes the
    /// link messages it wants sent into `outbox`, and reports what it did for the trace.
    fn on_learning_event(&mut self, _event: &LearningEvent, _outbox: &mut Outbox) -> EventNote {
        EventNote::default()
    }

    /// The degree `robot` aims for now, for adaptive topologies; `None` for static ones.
    fn aimed_degree(&self, _robot: NodeId) -> Option<u32> {
        None
    }
}

/// A learning event of one robot, as a topology sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearningEvent {
    /// The robot that learned.
    pub robot: NodeId,
    /// Its PnP now (from the source `gama.pnp_from` names).
    pub pnp: f64,
    /// Whether this event feeds its filter (see [`FilterFeed`], [`PnpSource`]).
    pub feed: bool,
    /// The step.
    pub step: u64,
}

/// What a topology did with a learning event, for the robot trace and the counters. Every
/// field is empty for a topology that does not filter (the default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventNote {
    /// The robot's filter statistic after the event (Gama's gamma: 0 right after a detection).
    pub gamma: Option<f64>,
    /// A change detected at this event.
    pub detection: Option<Detection>,
}

/// Makes a user-defined topology for a team, by name: the plugin point for a topology that
/// is not built into forage ([`TopologySpec::Custom`]). It must be deterministic in `seed`.
pub trait TopologyFactory: Send + Sync + std::fmt::Debug {
    /// The topology's name, as it appears in result files (must not contain a comma).
    fn name(&self) -> String;

    /// Builds the topology for `n` robots.
    fn build(&self, n: usize, seed: u64) -> Result<Box<dyn Topology>, CommsError>;
}

#[cfg(test)]
mod tests;
