//! A robot's per-task time estimates and the sums derived from them (t_phi1, t_phi2, t_Phi).

#[cfg(test)]
mod tests;

use crate::{CacheSide, InitialEstimates, Task};

/// One estimate per task, indexed by [`Task::index`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimates {
    /// The estimates, `t[task.index()]`.
    pub t: [f64; 6],
}

impl Estimates {
    /// The estimate for `task`.
    pub fn get(&self, task: Task) -> f64 {
        self.t[task.index()]
    }

    /// Replaces the estimate for `task`.
    pub fn set(&mut self, task: Task, v: f64) {
        self.t[task.index()] = v;
    }

    /// Eq. 14 on `task`'s estimate with measured time `t_m`.
    pub fn learn(&mut self, task: Task, t_m: f64, alpha: f64) {
        let i = task.index();
        self.t[i] = crate::learn(self.t[i], t_m, alpha);
    }

    /// `t_phi1 = t_PS + t_DC` (the source-side partition).
    pub fn t_phi1(&self) -> f64 {
        self.get(Task::PS) + self.get(Task::DC)
    }

    /// `t_phi2 = t_PC + t_DN` (the nest-side partition).
    pub fn t_phi2(&self) -> f64 {
        self.get(Task::PC) + self.get(Task::DN)
    }

    /// `t_phi1 + t_phi2`: the estimated time of a partitioned round trip (A in Eq. 17).
    pub fn t_phi_sum(&self) -> f64 {
        self.t_phi1() + self.t_phi2()
    }

    /// `t_Phi = t_H + t_S`: the estimated time of a non-partitioned round trip (B in Eq. 17).
    pub fn t_big_phi(&self) -> f64 {
        self.get(Task::H) + self.get(Task::S)
    }

    /// The partition on the given cache side: t_phi1 for `Dropping`, t_phi2 for `Picking`.
    pub fn t_phi(&self, side: CacheSide) -> f64 {
        match side {
            CacheSide::Dropping => self.t_phi1(),
            CacheSide::Picking => self.t_phi2(),
        }
    }

    /// The estimate of the cache task on `side`: t_DC for `Dropping`, t_PC for `Picking`.
    pub fn cache_estimate(&self, side: CacheSide) -> f64 {
        self.get(side.task())
    }

    /// Eq. 15: `(t_phi1 + t_phi2) / t_Phi`. Infinite or NaN if `t_Phi` is zero.
    pub fn pnp(&self) -> f64 {
        self.t_phi_sum() / self.t_big_phi()
    }

    /// A copy with `task`'s estimate replaced by `value` (used when an abandon transition
    /// re-evaluates a decision with the measured time in place of the estimate).
    pub fn with_override(&self, task: Task, value: f64) -> Estimates {
        let mut e = *self;
        e.set(task, value);
        e
    }

    /// Maps six U(0,1) draws (in task index order) to the initial ranges:
    /// `lo + u * (hi - lo)`. Draws are clamped to [0, 1]; a NaN draw counts as 0.
    pub fn from_unit_draws(u: [f64; 6], init: &InitialEstimates) -> Estimates {
        let mut t = [0.0; 6];
        for task in Task::ALL {
            let (lo, hi) = init.range(task);
            let ui = u[task.index()];
            let ui = if ui.is_nan() { 0.0 } else { ui.clamp(0.0, 1.0) };
            t[task.index()] = lo + ui * (hi - lo);
        }
        Estimates { t }
    }
}
