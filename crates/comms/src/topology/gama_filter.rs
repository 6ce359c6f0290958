//! The per-robot gama change filter (Eq 16): `gamma(t) = lambda * (gamma(t-1) + d(t))`,
//! with a detection when `|gamma|` exceeds `beta`.

use super::gama_change::{ChangeMeasure, Detection};
use super::gama_params::GamaParams;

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
