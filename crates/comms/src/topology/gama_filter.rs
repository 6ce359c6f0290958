//! The per-robot gama change filter (Eq 16): `gamma(t) = lambda * (gamma(t-1) + d(t))`,
//! with a detection when `|gamma|` exceeds `beta`.

use serde::{Deserialize, Serialize};

use super::gama_params::GamaParams;

/// How the change `d(t)` of PnP between two learning events is measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChangeMeasure {
    /// `ln(PnP(t) / PnP(t-1))` (default). Symmetric: a fall by a factor is detected as
    /// fast as a rise by the same factor. Needs positive PnP values.
    #[default]
    LogRatio,
    /// `(PnP(t) - PnP(t-1)) / PnP(t-1)`. Needs a positive previous PnP.
    Relative,
    /// `PnP(t) - PnP(t-1)`.
    Difference,
}

impl ChangeMeasure {
    /// `d` from `prev` to `cur`, or `None` when the measure is undefined for them
    /// (non-finite input, or non-positive values where a ratio is taken).
    pub fn measure(self, prev: f64, cur: f64) -> Option<f64> {
        if !prev.is_finite() || !cur.is_finite() {
            return None;
        }
        match self {
            ChangeMeasure::LogRatio => {
                (prev > 0.0 && cur > 0.0).then(|| libm::log(cur) - libm::log(prev))
            }
            ChangeMeasure::Relative => (prev > 0.0).then(|| (cur - prev) / prev),
            ChangeMeasure::Difference => Some(cur - prev),
        }
    }

    /// Whether `pnp` is a value this measure accepts at all.
    fn accepts(self, pnp: f64) -> bool {
        match self {
            ChangeMeasure::LogRatio => pnp.is_finite() && pnp > 0.0,
            ChangeMeasure::Relative | ChangeMeasure::Difference => pnp.is_finite(),
        }
    }
}

/// A detected change of PnP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detection {
    /// `gamma > beta`: transfers became costlier; aim for the high degree.
    Up,
    /// `gamma < -beta`: transfers became cheaper; aim for the low degree.
    Down,
}

/// One robot's change filter: `gamma(t) = lambda * (gamma(t-1) + d(t))`, starting at 0.
///
/// At each update, `d(t)` is the change of PnP since the previous update (0 at the first
/// update, which only stores the value). When `gamma > beta` the filter reports
/// [`Detection::Up`], when `gamma < -beta` [`Detection::Down`]; after a detection `gamma`
/// is reset to 0.
#[derive(Clone, Debug, PartialEq)]
pub struct GamaFilter {
    lambda: f64,
    beta: f64,
    change: ChangeMeasure,
    gamma: f64,
    prev: Option<f64>,
}

impl GamaFilter {
    /// A fresh filter (`gamma = 0`, no previous PnP) with `params`' lambda, beta and
    /// change measure.
    pub fn new(params: &GamaParams) -> GamaFilter {
        GamaFilter {
            lambda: params.lambda,
            beta: params.beta,
            change: params.change,
            gamma: 0.0,
            prev: None,
        }
    }

    /// Feeds the robot's PnP at a learning event; returns the detection, if any.
    ///
    /// A value the change measure cannot use (non-finite, or non-positive for the log
    /// ratio) is ignored: the filter is left unchanged and `None` returned.
    pub fn update(&mut self, pnp: f64) -> Option<Detection> {
        if !self.change.accepts(pnp) {
            return None;
        }
        let d = match self.prev {
            None => 0.0,
            Some(prev) => self.change.measure(prev, pnp).unwrap_or(0.0),
        };
        self.prev = Some(pnp);
        self.gamma = self.lambda * (self.gamma + d);
        let detection = if self.gamma > self.beta {
            Some(Detection::Up)
        } else if self.gamma < -self.beta {
            Some(Detection::Down)
        } else {
            None
        };
        if detection.is_some() {
            self.gamma = 0.0;
        }
        detection
    }

    /// The current `gamma` (0 right after a detection).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The last PnP accepted, if any.
    pub fn last_pnp(&self) -> Option<f64> {
        self.prev
    }
}

#[cfg(test)]
mod tests;
