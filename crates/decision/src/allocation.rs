//! The task-allocation model's strategies (MODEL.md §3.4): how robots move between rooms once
//! per period. A strategy is an [`AllocationStrategy`] (`strategy.rs`: what it decides, for the
//! TAMs and for the robots); [`AllocationKind`] names forage's own and builds them
//! (`builtin.rs`), among them the two reference strategies that take no decision from
//! utilities: `stay` (nobody moves) and `move` (a fixed schedule sends robots round the rooms,
//! for tests of the doors and the TAMs' bookkeeping); a user crate adds one through an
//! [`AllocationFactory`]. The pure mathematics lives beside them: the learning of §3.3
//! (`learning.rs`: EMAs, the TAMs' f_i(r) and s_i, r_hat), the rules of §3.4 (`strategies.rs`:
//! D, SS / SS-TAM, P, Eq. 13's door give-up) and their parameters (`params.rs`).

mod builtin;
mod cooperation;
mod learning;
mod params;
mod strategies;
mod strategy;

pub use cooperation::{Decrease, decrease_weights, fastest_decrease};
pub use learning::{
    FULL_RATE_OBJECTS, ReferenceCurve, TamCurve, concave_envelope, ema, ema_of_mean,
    envelope_vertices, envelope_weights, period_count, production_ceiling, r_hat_ss, r_hat_ss_tam,
};
pub use params::{
    AllocationDecisionParams, Cooperation, CurveShape, DParams, DPending, DRule, DoorGiveUpParams,
    Estimator, GiveUpDraw, PParams, PThresholds,
};
pub use strategies::{
    Departure, Order, d_gain_order, d_thesis_order, door_give_up, door_give_up_probability,
    initial_door_t_hat, p_choice, p_printed_thresholds, p_ratio, p_stay_closes_below, p_theta_1,
    p_theta_2, ss_departure,
};
pub use strategy::{AllocationFactory, AllocationSetup, AllocationStrategy, RobotView, TamView};

use std::fmt;
use std::str::FromStr;

/// An allocation strategy by name.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Deserialize, serde::Serialize,
)]
#[serde(try_from = "String", into = "&'static str")]
pub enum AllocationKind {
    /// `stay`: every robot keeps its room (the doors are never used).
    Stay,
    /// `move`: a test schedule. At the end of every `allocation.move_every`-th period, the
    /// `allocation.move_count` lowest-numbered robots of each room that are not already
    /// travelling set off for the next room (room i to room i + 1, cyclically).
    Move,
    /// `d`: deterministic, the rooms' TAMs order robots out (MODEL.md §3.4, `d.rule`).
    D,
    /// `ss`: semi-stochastic on the robots' own and heard estimates.
    Ss,
    /// `ss-tam`: semi-stochastic on the TAMs' marginal utilities.
    SsTam,
    /// `p`: probabilistic, three options at once (Bonabeau-style thresholds).
    P,
    /// `ss-s`: `ss` with switching links (on arrival a robot drops its links and links to
    /// robots of its new room).
    SsS,
    /// `ss-tam-s`: `ss-tam` with switching links.
    SsTamS,
    /// `p-s`: `p` with switching links (`PSwitching`, not to be read as the task `Task::PS`).
    PSwitching,
}

impl AllocationKind {
    /// All kinds, in declaration order.
    pub const ALL: [AllocationKind; 9] = [
        AllocationKind::Stay,
        AllocationKind::Move,
        AllocationKind::D,
        AllocationKind::Ss,
        AllocationKind::SsS,
        AllocationKind::SsTam,
        AllocationKind::SsTamS,
        AllocationKind::P,
        AllocationKind::PSwitching,
    ];

    /// Whether robots re-draw their links on arrival in a room (the `-s` variants).
    pub fn switching(self) -> bool {
        matches!(
            self,
            AllocationKind::SsS | AllocationKind::SsTamS | AllocationKind::PSwitching
        )
    }

    /// The decision rule, without the switching property (`ss-s` decides as `ss`).
    pub fn rule(self) -> AllocationKind {
        match self {
            AllocationKind::SsS => AllocationKind::Ss,
            AllocationKind::SsTamS => AllocationKind::SsTam,
            AllocationKind::PSwitching => AllocationKind::P,
            k => k,
        }
    }

    /// The name used in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            AllocationKind::Stay => "stay",
            AllocationKind::Move => "move",
            AllocationKind::D => "d",
            AllocationKind::Ss => "ss",
            AllocationKind::SsTam => "ss-tam",
            AllocationKind::P => "p",
            AllocationKind::SsS => "ss-s",
            AllocationKind::SsTamS => "ss-tam-s",
            AllocationKind::PSwitching => "p-s",
        }
    }

    /// The allowed names, comma-separated, for error messages.
    pub fn allowed() -> String {
        AllocationKind::ALL.map(AllocationKind::name).join(", ")
    }
}

impl fmt::Display for AllocationKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not one of [`AllocationKind::ALL`]'s names.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown allocation strategy \"{0}\"; allowed: {allowed}", allowed = AllocationKind::allowed())]
pub struct UnknownAllocation(pub String);

impl FromStr for AllocationKind {
    type Err = UnknownAllocation;

    /// Exact (case-sensitive) match on [`AllocationKind::name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        AllocationKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownAllocation(s.to_string()))
    }
}

impl TryFrom<String> for AllocationKind {
    type Error = UnknownAllocation;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<AllocationKind> for &'static str {
    fn from(k: AllocationKind) -> &'static str {
        k.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_allowed_ones() {
        for k in AllocationKind::ALL {
            assert_eq!(k.name().parse::<AllocationKind>(), Ok(k));
        }
        let e = "m-agu"
            .parse::<AllocationKind>()
            .expect_err("a partition strategy is not an allocation one");
        assert_eq!(
            e.to_string(),
            "unknown allocation strategy \"m-agu\"; allowed: stay, move, d, ss, ss-s, ss-tam, ss-tam-s, p, p-s"
        );
    }
}
