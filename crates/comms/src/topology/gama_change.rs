//! What a change of PnP is for gama: how the filter measures it between two learning events
//! ([`ChangeMeasure`]) and what the filter reports when it is large enough ([`Detection`]).

use serde::{Deserialize, Serialize};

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
    pub(crate) fn accepts(self, pnp: f64) -> bool {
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
