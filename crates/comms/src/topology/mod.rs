//! Topology plugins: the [`Topology`] trait (who is linked to whom now) and [`build`],
//! which makes one from a [`TopologySpec`].

mod fixed;
mod full;
mod gama;
mod gama_filter;
mod gama_params;
mod gama_rule;
mod none;
mod regular;
mod ring;
mod small_world;

pub use fixed::FixedTopology;
pub use full::Full;
pub use gama::{Gama, GamaSnapshot};
pub use gama_filter::{ChangeMeasure, Detection, GamaFilter};
pub use gama_params::{GamaParams, LinkChoice};
pub use gama_rule::{FilterFeed, GamaRule, PnpSource};

use crate::error::{CommsError, check_n};
use crate::medium::Medium;
use crate::message::{Message, RobotIndex};
use crate::spec::TopologySpec;

/// Who hears whom: a set of undirected links between `n` robots.
///
/// Static topologies never change; [`Gama`] changes its links when the [`Medium`] delivers
/// `Hi` / `Bye` messages ([`apply_link`](Topology::apply_link)) and decides which ones to
/// send at each learning event ([`on_learning_event`](Topology::on_learning_event)).
pub trait Topology: Send + std::fmt::Debug {
    /// Canonical name, e.g. `"ring"`, `"regular:3"`, `"small-world:0.2"`.
    fn name(&self) -> String;

    /// The number of robots.
    fn n(&self) -> usize;

    /// The number of links `robot` holds now (0 for an out-of-range robot).
    fn degree(&self, robot: RobotIndex) -> usize;

    /// Calls `f` on each current neighbour of `robot`, in ascending order.
    fn for_each_neighbour(&self, robot: RobotIndex, f: &mut dyn FnMut(RobotIndex));

    /// Whether `a` and `b` are linked now.
    fn is_linked(&self, a: RobotIndex, b: RobotIndex) -> bool;

    /// The number of undirected links held now (for `full`: `n(n-1)/2`, computed).
    fn links_held(&self) -> u64;

    /// A `Hi` / `Bye` has been delivered by the medium. Static topologies ignore it.
    fn apply_link(&mut self, _msg: &Message) {}

    /// A `Hi` / `Bye` was lost by the medium (never delivered). Static topologies ignore
    /// it; [`Gama`] forgets that it is in flight.
    fn link_lost(&mut self, _msg: &Message) {}

    /// Robot `robot` has had a learning event at `step` and its current `pnp` is given;
    /// `feed` says whether this event feeds its filter (see [`FilterFeed`], [`PnpSource`]).
    /// Static topologies ignore it and return `None`; [`Gama`] updates the robot's filter
    /// when fed, sets its aim, runs its link policy (sending `Hi` / `Bye` through `medium`)
    /// and returns a snapshot.
    fn on_learning_event(
        &mut self,
        _robot: RobotIndex,
        _pnp: f64,
        _feed: bool,
        _step: u64,
        _medium: &mut Medium,
    ) -> Option<GamaSnapshot> {
        None
    }

    /// The degree `robot` aims for now, for adaptive topologies; `None` for static ones.
    fn aimed_degree(&self, _robot: RobotIndex) -> Option<u32> {
        None
    }
}

/// Builds the topology `spec` for `n` robots. `gama` is used (and validated) only for
/// [`TopologySpec::Gama`]; `seed` drives small-world rewiring and gama's random link choice.
pub fn build(
    spec: &TopologySpec,
    n: usize,
    gama: &GamaParams,
    seed: u64,
) -> Result<Box<dyn Topology>, CommsError> {
    check_n(n)?;
    Ok(match *spec {
        TopologySpec::None => Box::new(none::none(n)),
        TopologySpec::Ring => Box::new(ring::ring(n)),
        TopologySpec::Regular(k) => Box::new(regular::regular(n, k)?),
        TopologySpec::SmallWorld(p) => Box::new(small_world::small_world(n, p, seed)?),
        TopologySpec::Full => Box::new(Full::new(n)),
        TopologySpec::Gama => Box::new(Gama::new(n, gama, seed)?),
    })
}

#[cfg(test)]
mod tests;
