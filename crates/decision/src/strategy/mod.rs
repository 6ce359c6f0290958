//! The `Strategy` trait (P?, G?, abandon rule, first nest task), its contexts, `build`, and
//! the [`StrategySpec`] through which a user crate adds a strategy of its own.

#[cfg(test)]
mod tests;

mod always;
mod greedy;
mod kind;
mod m_2013;
mod m_agu;
mod never;
mod oracle;
mod spec;
mod static_m;

pub use always::Always;
pub use greedy::Greedy;
pub use kind::{StrategyKind, UnknownStrategy};
pub use m_2013::M2013;
pub use m_agu::MAgu;
pub use never::Never;
pub use oracle::Oracle;
pub use spec::{StrategyFactory, StrategySpec};
pub use static_m::StaticM;

use crate::{CacheSide, DecisionParams, Estimates, Task};

/// What P? may look at. For an abandon re-evaluation in S or H, pass
/// `est.with_override(Task::S /* or H */, t_m)` as `est`.
#[derive(Clone, Copy, Debug)]
pub struct PartitionCtx<'a> {
    /// The robot's estimates (possibly with one overridden).
    pub est: &'a Estimates,
    /// The true cache delay in force: what no robot can perceive, handed to P? for the
    /// `oracle` strategy alone (`oracle.rs`). Every other strategy must ignore it
    /// (`strategy::tests::only_the_oracle_reads_the_true_cache_delay`).
    pub oracle_cache_delay: f64,
}

/// What G? may look at: a robot in a cache activity that has not yet got a cache.
#[derive(Clone, Copy, Debug)]
pub struct GiveUpCtx<'a> {
    /// The robot's estimates.
    pub est: &'a Estimates,
    /// Which cache activity: DC (dropping) or PC (picking).
    pub side: CacheSide,
    /// Time since the cache activity began.
    pub t_m: f64,
}

/// A decision strategy. A user crate may implement it and make it buildable through a
/// [`StrategyFactory`] in [`StrategySpec::Custom`].
pub trait Strategy: Send + Sync + std::fmt::Debug {
    /// The strategy's name, as it appears in result files (a built-in's is its
    /// [`StrategyKind::name`]).
    fn name(&self) -> &str;
    /// P?: the probability of partitioning (using the cache); in [0, 1].
    fn partition_probability(&self, ctx: &PartitionCtx<'_>) -> f64;
    /// G(t_m): the probability of having given up by `ctx.t_m`; in [0, 1], nondecreasing in
    /// `t_m`. The caller draws u ~ U(0,1) when the cache activity begins and gives up at the
    /// first step with `G >= u`.
    fn give_up_cdf(&self, ctx: &GiveUpCtx<'_>) -> f64;
    /// P_g(t_m) of Eq. 18-19, unrescaled (in [0, 1], nondecreasing in `t_m`), for strategies
    /// whose G? is Eq. 18-19; `None` for the others (thresholds, never giving up), which keep
    /// the per-activity draw of [`Strategy::give_up_cdf`] under every `decision.give_up.draw`.
    /// `Some` for every context or for none (callers decide the draw once per episode).
    /// Under `per-look` the caller draws a fresh u at each look without a cache and gives up
    /// when `u < P_g`.
    fn give_up_probability(&self, _ctx: &GiveUpCtx<'_>) -> Option<f64> {
        None
    }
    /// May `task` be abandoned after a failed search? (PS and DN never are.)
    fn abandons(&self, task: Task) -> bool;
    /// The first activity of a robot starting in the nest region: PC, or H if the strategy
    /// never partitions. (A source-region robot always starts with PS.)
    fn first_nest_task(&self) -> Task {
        Task::PC
    }
}

/// Builds the strategy `kind` with `params`' constants.
pub fn build(kind: StrategyKind, params: &DecisionParams) -> Box<dyn Strategy> {
    match kind {
        StrategyKind::Always => Box::new(Always),
        StrategyKind::Never => Box::new(Never),
        StrategyKind::M2011 => Box::new(StaticM::m_2011(params)),
        StrategyKind::M2013 => Box::new(M2013::new(params)),
        StrategyKind::MSgu => Box::new(StaticM::m_sgu(params)),
        StrategyKind::MAgu => Box::new(MAgu::new(params)),
        StrategyKind::Greedy => Box::new(Greedy::new(params)),
        StrategyKind::Oracle => Box::new(Oracle::new(params)),
    }
}

/// The abandon rule "cache activities only" (DC, PC).
pub(crate) fn abandons_cache_only(task: Task) -> bool {
    task.is_cache()
}

/// The abandon rule "every activity": cache (DC, PC) and path (S, H); never PS or DN.
pub(crate) fn abandons_every(task: Task) -> bool {
    task.is_cache() || task.is_path()
}
