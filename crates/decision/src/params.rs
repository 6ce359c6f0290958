//! The decision parameters (config section `decision`), their defaults and their validation.

#[cfg(test)]
mod tests;

use crate::InitialEstimates;

/// How Eq. 18-19's P_g turns into a give-up (MODEL.md §2.5, "How P_g is used"); config key
/// `decision.give_up.draw`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GiveUpDraw {
    /// The thesis's words: "If a robot does not find a cache available, it computes its
    /// probability of giving up": a fresh u ~ U(0,1) at each look without a cache in view
    /// (Explore or Queue mode), give up when u < P_g(t_M), unrescaled.
    #[default]
    PerLook,
    /// The earlier reading: P_g rescaled into a CDF G that starts at zero, one u per cache
    /// activity, give up at the first step without a cache where G(t_M) >= u.
    Threshold,
}

impl GiveUpDraw {
    /// The config name (`per-look`, `threshold`).
    pub fn name(self) -> &'static str {
        match self {
            GiveUpDraw::PerLook => "per-look",
            GiveUpDraw::Threshold => "threshold",
        }
    }
}

/// Whether a give-up or an abandon teaches (MODEL.md §2.3); config key
/// `decision.learn_give_ups`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LearnGiveUps {
    /// A give-up or abandon ends the activity for learning: the robot updates that activity's
    /// estimate with the time it spent (a lower bound) and broadcasts it like any activity end.
    #[default]
    AsMeasured,
    /// The thesis's "after finishing an activity": a give-up or abandon updates nothing and is
    /// not broadcast; a robot learns that a cache is slow only from activities completed there.
    Ignored,
}

impl LearnGiveUps {
    /// The config name (`as-measured`, `ignored`).
    pub fn name(self) -> &'static str {
        match self {
            LearnGiveUps::AsMeasured => "as-measured",
            LearnGiveUps::Ignored => "ignored",
        }
    }
}

/// Parameters of Eq. 18-19: `Theta = K (M (t_m - t_hat)/(t_phi1 + t_phi2) + O)`, and how P_g is
/// drawn.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GiveUpParams {
    /// K, the steepness (default -0.6; must be < 0 so that P_g grows with waiting time).
    pub k: f64,
    /// O, the offset (default -5; must be < 0 so that Eq. 20's M is positive).
    pub o: f64,
    /// How P_g is drawn (default `per-look`); strategies whose G? is not Eq. 18-19 (always,
    /// never, m-2013, greedy) are the same under both.
    pub draw: GiveUpDraw,
}

impl Default for GiveUpParams {
    fn default() -> Self {
        GiveUpParams {
            k: -0.6,
            o: -5.0,
            draw: GiveUpDraw::PerLook,
        }
    }
}

/// All parameters of the decision maths. Every field has a default (the spec's values).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DecisionParams {
    /// Learning rate of Eq. 14 (default 0.6), in (0, 1].
    pub alpha: f64,
    /// Steepness S of Eq. 17 (default -2.5), < 0.
    pub s: f64,
    /// K and O of Eq. 18-19.
    pub give_up: GiveUpParams,
    /// Whether a give-up or an abandon teaches (default `as-measured`).
    pub learn_give_ups: LearnGiveUps,
    /// Static M of strategy m-2011 (default 1), >= 0.
    pub m_2011: f64,
    /// Static M of strategy m-sgu (default 5), >= 0.
    pub m_sgu: f64,
    /// Threshold factor of m-2013 and greedy: tau = factor * t_phi (default 3), > 0.
    pub threshold_factor: f64,
    /// Exploration probability of greedy (default 0.1), in [0, 1].
    pub greedy_eps: f64,
    /// Cache delay below which oracle partitions (default 300; set by calibration), >= 0.
    pub oracle_crossover_delay: f64,
    /// Ranges of the initial estimates.
    pub initial: InitialEstimates,
}

impl Default for DecisionParams {
    fn default() -> Self {
        DecisionParams {
            alpha: 0.6,
            s: -2.5,
            give_up: GiveUpParams::default(),
            learn_give_ups: LearnGiveUps::AsMeasured,
            m_2011: 1.0,
            m_sgu: 5.0,
            threshold_factor: 3.0,
            greedy_eps: 0.1,
            oracle_crossover_delay: 300.0,
            initial: InitialEstimates::default(),
        }
    }
}

/// A decision parameter out of its allowed range: names the key and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("invalid {key} = {value}: must be {allowed}")]
pub struct ParamError {
    /// The config key, e.g. `decision.greedy_eps`.
    pub key: &'static str,
    /// The rejected value, as written by `{:?}`.
    pub value: String,
    /// What is allowed, e.g. `a number in [0, 1]`.
    pub allowed: &'static str,
}

/// `Ok` when `ok`, else a [`ParamError`] naming `key`, the value and what is allowed.
pub(crate) fn check(
    ok: bool,
    key: &'static str,
    value: impl std::fmt::Debug,
    allowed: &'static str,
) -> Result<(), ParamError> {
    if ok {
        Ok(())
    } else {
        Err(ParamError {
            key,
            value: format!("{value:?}"),
            allowed,
        })
    }
}

fn check_range(r: (f64, f64), key: &'static str) -> Result<(), ParamError> {
    let (lo, hi) = r;
    check(
        lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi,
        key,
        r,
        "a pair [lo, hi] of finite numbers with 0 < lo <= hi",
    )
}

impl DecisionParams {
    /// Checks every field; the first violation is returned, naming its key.
    pub fn validate(&self) -> Result<(), ParamError> {
        let a = self.alpha;
        check(
            a > 0.0 && a <= 1.0,
            "decision.alpha",
            a,
            "a number in (0, 1]",
        )?;
        let s = self.s;
        check(
            s.is_finite() && s < 0.0,
            "decision.s",
            s,
            "a finite number < 0",
        )?;
        let k = self.give_up.k;
        check(
            k.is_finite() && k < 0.0,
            "decision.give_up.k",
            k,
            "a finite number < 0",
        )?;
        let o = self.give_up.o;
        check(
            o.is_finite() && o < 0.0,
            "decision.give_up.o",
            o,
            "a finite number < 0",
        )?;
        let m = self.m_2011;
        check(
            m.is_finite() && m >= 0.0,
            "decision.m_2011",
            m,
            "a finite number >= 0",
        )?;
        let m = self.m_sgu;
        check(
            m.is_finite() && m >= 0.0,
            "decision.m_sgu",
            m,
            "a finite number >= 0",
        )?;
        let f = self.threshold_factor;
        check(
            f.is_finite() && f > 0.0,
            "decision.threshold_factor",
            f,
            "a finite number > 0",
        )?;
        let e = self.greedy_eps;
        check(
            (0.0..=1.0).contains(&e),
            "decision.greedy_eps",
            e,
            "a number in [0, 1]",
        )?;
        let c = self.oracle_crossover_delay;
        check(
            c >= 0.0 && !c.is_nan(),
            "decision.oracle_crossover_delay",
            c,
            "a number >= 0",
        )?;
        check_range(self.initial.partitioning, "decision.initial.partitioning")?;
        check_range(self.initial.path, "decision.initial.path")?;
        Ok(())
    }
}
