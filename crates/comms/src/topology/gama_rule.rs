//! How a gama robot sets the degree it aims for (MODEL.md §2.8): the thesis's change filter,
//! or rules that follow the condition, and what feeds them.

use serde::{Deserialize, Serialize};

use super::gama_change::Detection;

/// The aim rule (`gama.rule`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GamaRule {
    /// The thesis as specified: the filter of Eq. 16 on every learning event; the direction
    /// of a detection sets the aim ("up": high, "down": low). The reference (with
    /// `gama.min_dwell = 0`: the dwell applies under every rule).
    Thesis,
    /// A detection takes effect only when the level agrees: "up" sets high only while
    /// ln PnP > `gama.margin` (partitioning estimated dearer than the path), "down" sets
    /// low only while ln PnP < -`gama.margin`.
    Agree,
    /// A rise takes effect only when the level agrees (as `agree`), a fall always (as
    /// `thesis`): links cost messages, so the costly aim needs the level's confirmation and
    /// the cheap one does not.
    AgreeRise,
    /// The thesis's detections inside the level band, the level outside it: aim high whenever
    /// ln PnP > `gama.margin`, low whenever ln PnP < -`gama.margin`, and in between as the
    /// last detection said. A false rise while transfers are clearly cheap is undone at the
    /// next event; a real one holds while the level catches up. The default.
    #[default]
    Banded,
    /// The level alone, with hysteresis: aim high once ln PnP > `gama.margin`, low once
    /// ln PnP < -`gama.margin`, unchanged in between (the filter still runs for the trace).
    Level,
}

impl GamaRule {
    /// Whether the robot aims high after this event, from whether it aimed high before, the
    /// filter's detection and the PnP the filter was fed.
    pub fn aims_high(
        self,
        before: bool,
        detection: Option<Detection>,
        pnp: f64,
        margin: f64,
    ) -> bool {
        let ln = if pnp.is_finite() && pnp > 0.0 {
            libm::log(pnp)
        } else {
            0.0
        };
        match (self, detection) {
            (GamaRule::Thesis, Some(Detection::Up)) => true,
            (GamaRule::Thesis, Some(Detection::Down)) => false,
            (GamaRule::Agree, Some(Detection::Up)) if ln > margin => true,
            (GamaRule::Agree, Some(Detection::Down)) if ln < -margin => false,
            (GamaRule::AgreeRise, Some(Detection::Up)) if ln > margin => true,
            (GamaRule::AgreeRise, Some(Detection::Down)) => false,
            (GamaRule::Banded, _) if ln > margin => true,
            (GamaRule::Banded, _) if ln < -margin => false,
            (GamaRule::Banded, Some(d)) => d == Detection::Up,
            (GamaRule::Level, _) if ln > margin => true,
            (GamaRule::Level, _) if ln < -margin => false,
            _ => before,
        }
    }
}

/// Which estimates the PnP fed to the filter comes from (`gama.pnp_from`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PnpSource {
    /// The robot's Eq. 14 estimates, give-ups included (the thesis).
    Estimates,
    /// Estimates that learn (Eq. 14, same alpha) only from completed activities, own or heard:
    /// the "updating" message says whether the activity was completed or given up, so a
    /// give-up (a lower bound) is not taken as a measured time. The filter is fed only at
    /// completed events. Eq. 14 learning itself is unchanged. The default.
    #[default]
    Completed,
}

/// Which learning events feed the filter (`gama.feed`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterFeed {
    /// Every learning event, own or heard (the thesis).
    #[default]
    All,
    /// Only the robot's own activity ends (heard events still run the link policy).
    Own,
}

#[cfg(test)]
mod tests;
