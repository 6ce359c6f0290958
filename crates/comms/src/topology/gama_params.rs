//! Parameters of the adaptive `gama` topology and its link-choice policy.

use serde::{Deserialize, Serialize};

use super::gama_change::ChangeMeasure;
use super::gama_rule::{FilterFeed, GamaRule, PnpSource};
use crate::error::CommsError;

/// Which links a gama robot keeps when it has too many, and whom it greets when it has
/// too few.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinkChoice {
    /// Surplus: keep the ring neighbours `i ± 1` if linked, drop the others in ascending
    /// id order. Shortfall: greet non-neighbours in ascending id order from `i + 1`,
    /// wrapping round.
    #[default]
    Ring,
    /// Surplus and shortfall: a seeded random subset of the candidates.
    Random,
}

/// Parameters of the `gama` topology (`[gama]` section of a scenario).
///
/// The defaults (`lambda = 0.9`, `beta = 0.15`) are a starting point to be tuned.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GamaParams {
    /// Forgetting factor of the filter `gamma(t) = lambda * (gamma(t-1) + d(t))`,
    /// in `(0, 1]` (default 0.9).
    pub lambda: f64,
    /// Detection threshold: `gamma > beta` is "up", `gamma < -beta` is "down"; `> 0`
    /// (default 0.15).
    pub beta: f64,
    /// How `d(t)` measures the change of PnP (default log ratio).
    pub change: ChangeMeasure,
    /// Degree aimed for after a "down" detection, and at the start (default 2). Clamped to
    /// `n - 1`.
    pub low_degree: u32,
    /// Degree aimed for after an "up" detection; `None` (default) means `n - 1`. Clamped
    /// to `n - 1`.
    pub high_degree: Option<u32>,
    /// Which links to drop / whom to greet (default `ring`).
    pub keep: LinkChoice,
    /// How the aim is set from the filter and the level (default `banded`; `thesis` is the
    /// reference; docs/notes/detection.md says why).
    pub rule: GamaRule,
    /// The level band of the `agree`, `agree-rise`, `banded` and `level` rules, in ln PnP
    /// (default 0.4: PnP above e^0.4 = 1.49 is "dearer", below e^-0.4 = 0.67 "cheaper"); >= 0.
    pub margin: f64,
    /// Which estimates feed the filter (default `completed`; `estimates` is the thesis's).
    pub pnp_from: PnpSource,
    /// Which learning events feed the filter (default `all`).
    pub feed: FilterFeed,
    /// Filter updates a robot must make after a change of aim before the next (default 5;
    /// 0 = none).
    pub min_dwell: u32,
}

impl Default for GamaParams {
    fn default() -> GamaParams {
        GamaParams {
            lambda: 0.9,
            beta: 0.15,
            change: ChangeMeasure::default(),
            low_degree: 2,
            high_degree: None,
            keep: LinkChoice::default(),
            rule: GamaRule::Banded,
            margin: 0.4,
            pnp_from: PnpSource::Completed,
            feed: FilterFeed::default(),
            min_dwell: 5,
        }
    }
}

impl GamaParams {
    /// Checks the parameters: `lambda` in `(0, 1]`, `beta > 0` (finite), and
    /// `low_degree <= high_degree` when the latter is given. Errors name `gama.lambda`,
    /// `gama.beta`, `gama.margin` or `gama.low_degree`.
    pub fn validate(&self) -> Result<(), CommsError> {
        if !(self.lambda > 0.0 && self.lambda <= 1.0) {
            return Err(CommsError::InvalidParam {
                key: "gama.lambda",
                value: self.lambda.to_string(),
                allowed: "a number in (0, 1]",
            });
        }
        if !(self.beta > 0.0 && self.beta.is_finite()) {
            return Err(CommsError::InvalidParam {
                key: "gama.beta",
                value: self.beta.to_string(),
                allowed: "a finite number > 0",
            });
        }
        if !(self.margin >= 0.0 && self.margin.is_finite()) {
            return Err(CommsError::InvalidParam {
                key: "gama.margin",
                value: self.margin.to_string(),
                allowed: "a finite number >= 0",
            });
        }
        if let Some(high) = self.high_degree
            && self.low_degree > high
        {
            return Err(CommsError::InvalidParam {
                key: "gama.low_degree",
                value: self.low_degree.to_string(),
                allowed: "an integer <= gama.high_degree",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
