//! TAMs (Task Abstraction Modules, MODEL.md §1.3): small state machines a robot enters.
//!
//! Each TAM is busy from the moment a robot enters until that robot has left; the phase's
//! delay is fixed when it starts (a cache keeps the delay in force when each phase began).

mod cache;
mod nest;
mod source;

pub use cache::{Cache, CacheState};
pub use nest::Nest;
pub use source::Source;

use crate::RobotId;
use crate::arena::{Arena, ElementKind};

/// All the TAMs of an arena, plus who stands at each landmark.
#[derive(Clone, Debug)]
pub struct Tams {
    /// Source TAMs.
    pub sources: Vec<Source>,
    /// Nest TAMs.
    pub nests: Vec<Nest>,
    /// Caches.
    pub caches: Vec<Cache>,
    /// The robot occupying each landmark or door-switch element (indexed by element), if any.
    pub landmark_occupant: Vec<Option<RobotId>>,
    /// Whether a source is emptied by each pick and waits for production (task allocation,
    /// MODEL.md §3.2); task partitioning's sources are endless.
    pub finite_sources: bool,
}

impl Tams {
    /// Fresh TAMs for an arena: sources available, nests free, caches empty.
    pub fn new(arena: &Arena) -> Tams {
        Tams {
            sources: vec![Source::default(); arena.sources.len()],
            nests: vec![Nest::default(); arena.nests.len()],
            caches: vec![Cache::default(); arena.caches.len()],
            landmark_occupant: vec![None; arena.elements.len()],
            finite_sources: false,
        }
    }

    /// The displayed state of element `e` as a robot reads it: can a robot use it now?
    pub fn is_available(&self, arena: &Arena, e: usize) -> bool {
        let el = &arena.elements[e];
        match el.kind {
            ElementKind::Source => self.sources[el.index].is_available(),
            ElementKind::Nest => self.nests[el.index].is_free(),
            ElementKind::CacheReceiver => self.caches[el.index].receiver_free(),
            ElementKind::CacheDeliverer => self.caches[el.index].object_ready(),
            ElementKind::Landmark | ElementKind::DoorSwitch => self.landmark_occupant[e].is_none(),
        }
    }

    /// Whether TAM element `e` would admit a robot at step `now`, and then the step its phase
    /// would end: the test [`Tams::enter`] makes, asked without entering (a robot's percepts).
    pub fn admits(&self, arena: &Arena, e: usize, now: u64, delays: TamDelays) -> Option<u64> {
        let el = &arena.elements[e];
        let delay = match el.kind {
            ElementKind::Source => delays.source,
            ElementKind::Nest => delays.nest,
            ElementKind::CacheReceiver | ElementKind::CacheDeliverer => delays.cache,
            ElementKind::Landmark | ElementKind::DoorSwitch => return None,
        };
        self.is_available(arena, e).then_some(now + delay)
    }

    /// Robot `robot` enters TAM element `e` at step `now`; returns the step its phase ends,
    /// or `None` if the TAM is not available (nothing changes then).
    pub fn enter(
        &mut self,
        arena: &Arena,
        e: usize,
        robot: RobotId,
        now: u64,
        delays: TamDelays,
    ) -> Option<u64> {
        self.admits(arena, e, now, delays)?;
        let el = &arena.elements[e];
        match el.kind {
            ElementKind::Source => self.sources[el.index].enter(robot, now, delays.source),
            ElementKind::Nest => self.nests[el.index].enter(robot, now, delays.nest),
            ElementKind::CacheReceiver => {
                self.caches[el.index].enter_receiver(robot, now, delays.cache)
            }
            ElementKind::CacheDeliverer => {
                self.caches[el.index].enter_deliverer(robot, now, delays.cache)
            }
            ElementKind::Landmark | ElementKind::DoorSwitch => None,
        }
    }

    /// The robot inside TAM element `e` has left it.
    pub fn leave(&mut self, arena: &Arena, e: usize) {
        let el = &arena.elements[e];
        match el.kind {
            ElementKind::Source => self.sources[el.index].leave(self.finite_sources),
            ElementKind::Nest => self.nests[el.index].leave(),
            ElementKind::CacheReceiver => self.caches[el.index].leave_receiver(),
            ElementKind::CacheDeliverer => self.caches[el.index].leave_deliverer(),
            ElementKind::Landmark | ElementKind::DoorSwitch => {}
        }
    }

    /// Objects waiting in sources (task allocation: full sources, including one being
    /// served, whose object leaves with the robot).
    pub fn objects_in_sources(&self) -> u64 {
        self.sources.iter().filter(|s| !s.empty).count() as u64
    }

    /// Objects held by caches (ready, or being delivered).
    pub fn objects_in_caches(&self) -> u64 {
        self.caches
            .iter()
            .map(|c| u64::from(c.holds_object()))
            .sum()
    }
}

/// The delays a TAM phase starts with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TamDelays {
    /// Source service delay.
    pub source: u64,
    /// Nest service delay.
    pub nest: u64,
    /// The cache delay in force now.
    pub cache: u64,
}

#[cfg(test)]
mod tests;
