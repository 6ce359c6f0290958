//! The cache: a pair of TAMs through the separating wall holding at most one object.
//! `receiver free` -> `receiving` (cache delay) -> `object ready` -> `delivering` (cache delay)
//! -> `receiver free`. Each phase keeps the delay in force when it started.

use crate::RobotId;

/// The state of a cache.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CacheState {
    /// Empty; the receiver side accepts a robot.
    #[default]
    ReceiverFree,
    /// A robot is inside the receiver side (it still carries the object until it leaves).
    Receiving {
        /// The robot inside.
        robot: RobotId,
        /// The step the phase ends.
        until: u64,
    },
    /// The cache holds an object; the deliverer side shows it.
    ObjectReady,
    /// A robot is inside the deliverer side (the object is the cache's until it leaves).
    Delivering {
        /// The robot inside.
        robot: RobotId,
        /// The step the phase ends.
        until: u64,
    },
}

/// A cache.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cache {
    /// Its state.
    pub state: CacheState,
}

impl Cache {
    /// The receiver side shows "free".
    pub fn receiver_free(&self) -> bool {
        self.state == CacheState::ReceiverFree
    }
    /// The deliverer side shows "holding an object".
    pub fn object_ready(&self) -> bool {
        self.state == CacheState::ObjectReady
    }
    /// Whether the cache itself holds an object now.
    pub fn holds_object(&self) -> bool {
        matches!(
            self.state,
            CacheState::ObjectReady | CacheState::Delivering { .. }
        )
    }
    /// A carrying robot enters the receiver side.
    pub fn enter_receiver(&mut self, robot: RobotId, now: u64, delay: u64) -> Option<u64> {
        if !self.receiver_free() {
            return None;
        }
        self.state = CacheState::Receiving {
            robot,
            until: now + delay,
        };
        Some(now + delay)
    }
    /// The receiving robot leaves empty: the object is now in the cache.
    pub fn leave_receiver(&mut self) {
        if matches!(self.state, CacheState::Receiving { .. }) {
            self.state = CacheState::ObjectReady;
        }
    }
    /// An empty robot enters the deliverer side.
    pub fn enter_deliverer(&mut self, robot: RobotId, now: u64, delay: u64) -> Option<u64> {
        if !self.object_ready() {
            return None;
        }
        self.state = CacheState::Delivering {
            robot,
            until: now + delay,
        };
        Some(now + delay)
    }
    /// The delivering robot leaves with the object: the cache is empty again.
    pub fn leave_deliverer(&mut self) {
        if matches!(self.state, CacheState::Delivering { .. }) {
            self.state = CacheState::ReceiverFree;
        }
    }
}
