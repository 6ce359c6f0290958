//! The calibration rows of a scenario (`[[calibration_rows]]`): what `forage-cli calibrate`
//! runs on it and the target each row must land on (CALIBRATION.md).

use serde::{Deserialize, Serialize};

use forage_comms::TopologySpec;
use forage_decision::StrategyKind;

/// One row of the calibration table. Task partitioning: a strategy under a challenge, with a
/// team size, a structure and a target on delivered objects. Task allocation (MODEL.md §3.5):
/// a team over rooms of given rates, its optimum on forage's measured curves (doors shut, no
/// strategy running) against the thesis's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationRow {
    /// Task partitioning: the strategy (required there; absent in an allocation row).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strategy: Option<StrategyKind>,
    /// Task partitioning: the challenge, a built-in one or a schedule of the scenario.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub challenge: Option<String>,
    /// Team size; the scenario's `robots` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robots: Option<u32>,
    /// Task partitioning: the communication structure (default `none`).
    #[serde(default = "no_links")]
    pub topology: TopologySpec,
    /// Task allocation: each room's production rate, percent (the scenario's when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rates: Option<Vec<u32>>,
    /// Task allocation: a distribution whose total per period is printed beside the optimum's
    /// (the set-up's start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<u32>>,
    /// What the row must land on (default: printed for the record only).
    #[serde(default)]
    pub target: CalibrationTarget,
}

impl CalibrationRow {
    /// The row's challenge (`constant-short` for a row without one: an allocation row).
    pub fn challenge_name(&self) -> &str {
        self.challenge.as_deref().unwrap_or("constant-short")
    }
}

fn no_links() -> TopologySpec {
    TopologySpec::None
}

/// What a calibration row must land on: `{ kind = "per-robot", value = 23.0, tolerance = 0.2 }`,
/// `{ kind = "total", value = 78.0, tolerance = 0.2 }`,
/// `{ kind = "per-robot-range", lo = 7.6, hi = 10.6 }`, `{ kind = "record" }`, or for task
/// allocation `{ kind = "optimum", thesis = [2, 5, 9], distance = 1.5, max_near = 5 }`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum CalibrationTarget {
    /// Delivered objects per robot, within a relative tolerance.
    PerRobot {
        /// Target value (> 0).
        value: f64,
        /// Relative tolerance in [0, 1] (0.2 = 20%).
        tolerance: f64,
    },
    /// Delivered objects per episode, within a relative tolerance.
    Total {
        /// Target value (> 0).
        value: f64,
        /// Relative tolerance in [0, 1].
        tolerance: f64,
    },
    /// Delivered objects per robot inside [lo, hi].
    PerRobotRange {
        /// Lower bound (>= 0).
        lo: f64,
        /// Upper bound (>= lo).
        hi: f64,
    },
    /// Task allocation: the optimum of the measured curves within Euclidean `distance` of the
    /// thesis's distribution, with at most `max_near` distributions within one SE of the best.
    /// Without `distance` and `max_near` the row is reported beside the thesis's, not a target.
    Optimum {
        /// The thesis's optimal distribution, one count per room.
        thesis: [u32; 3],
        /// The largest distance from the measured best to `thesis` (`None`: reported only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        distance: Option<f64>,
        /// The most distributions within one SE of the best (`None`: reported only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max_near: Option<u32>,
    },
    /// Printed for the record only.
    #[default]
    Record,
}

impl CalibrationTarget {
    /// Whether a row that delivered `mean` objects per episode, `per_robot` per robot, is on
    /// target (`None` for a record row).
    pub fn pass(self, mean: f64, per_robot: f64) -> Option<bool> {
        match self {
            CalibrationTarget::PerRobot { value, tolerance } => {
                Some((per_robot - value).abs() <= tolerance * value)
            }
            CalibrationTarget::Total { value, tolerance } => {
                Some((mean - value).abs() <= tolerance * value)
            }
            CalibrationTarget::PerRobotRange { lo, hi } => Some(per_robot >= lo && per_robot <= hi),
            CalibrationTarget::Record | CalibrationTarget::Optimum { .. } => None,
        }
    }

    /// Task allocation: whether an optimum at `distance` from the thesis's with `near`
    /// distributions within one SE is on target (`None` for a row reported only, or not an
    /// optimum row).
    pub fn pass_optimum(self, distance: f64, near: usize) -> Option<bool> {
        match self {
            CalibrationTarget::Optimum {
                distance: Some(d),
                max_near: Some(m),
                ..
            } => Some(distance <= d && near <= m as usize),
            _ => None,
        }
    }
}
