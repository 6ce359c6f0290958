//! The six activities (tasks) a robot can be doing, and which cache side a cache task is on.

#[cfg(test)]
mod tests;

/// A robot activity, by its code in the spec. `repr(u8)`; the discriminant is [`Task::index`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Task {
    /// Pick an item from the source.
    PS = 0,
    /// Drop the item in the cache.
    DC = 1,
    /// Pick an item from the cache.
    PC = 2,
    /// Drop the item in the nest.
    DN = 3,
    /// Store in the nest through the path (non-partitioning, nest-bound leg).
    S = 4,
    /// Harvest from the source through the path (non-partitioning, source-bound leg).
    H = 5,
}

/// Which side of the cache a cache activity is on: DC is `Dropping`, PC is `Picking`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CacheSide {
    /// Dropping an item in the cache (task DC).
    Dropping,
    /// Picking an item from the cache (task PC).
    Picking,
}

impl Task {
    /// All tasks, in index order.
    pub const ALL: [Task; 6] = [Task::PS, Task::DC, Task::PC, Task::DN, Task::S, Task::H];

    /// Position of this task in [`Task::ALL`] and in `Estimates::t`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The activity code: "PS", "DC", "PC", "DN", "S" or "H".
    pub fn code(self) -> &'static str {
        match self {
            Task::PS => "PS",
            Task::DC => "DC",
            Task::PC => "PC",
            Task::DN => "DN",
            Task::S => "S",
            Task::H => "H",
        }
    }

    /// The task with this index, or `None` if `i >= 6`.
    pub fn from_index(i: u8) -> Option<Task> {
        Task::ALL.get(usize::from(i)).copied()
    }

    /// True for the partitioning tasks PS, DC, PC, DN.
    pub fn is_partitioning(self) -> bool {
        matches!(self, Task::PS | Task::DC | Task::PC | Task::DN)
    }

    /// True for the cache tasks DC and PC.
    pub fn is_cache(self) -> bool {
        matches!(self, Task::DC | Task::PC)
    }

    /// True for the path (non-partitioning) tasks S and H.
    pub fn is_path(self) -> bool {
        matches!(self, Task::S | Task::H)
    }

    /// The cache side of a cache task (DC: Dropping, PC: Picking); `None` for the others.
    pub fn cache_side(self) -> Option<CacheSide> {
        match self {
            Task::DC => Some(CacheSide::Dropping),
            Task::PC => Some(CacheSide::Picking),
            _ => None,
        }
    }
}

impl CacheSide {
    /// The cache task on this side: DC for `Dropping`, PC for `Picking`.
    pub fn task(self) -> Task {
        match self {
            CacheSide::Dropping => Task::DC,
            CacheSide::Picking => Task::PC,
        }
    }
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.code())
    }
}
