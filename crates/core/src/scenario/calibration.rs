//! The calibration rows of a scenario (`[[calibration_rows]]`): what `forage-cli calibrate`
//! runs on it and the target each row must land on (CALIBRATION.md).

use serde::{Deserialize, Serialize};

use forage_comms::TopologySpec;
use forage_decision::StrategyKind;

/// One row of the calibration table: a strategy under a challenge, with a team size, a
/// structure and a target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationRow {
    /// The strategy.
    pub strategy: StrategyKind,
    /// The challenge: a built-in one or a schedule of the scenario.
    pub challenge: String,
    /// Team size; the scenario's `robots` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robots: Option<u32>,
    /// The communication structure (default `none`).
    #[serde(default = "no_links")]
    pub topology: TopologySpec,
    /// What the row must land on (default: printed for the record only).
    #[serde(default)]
    pub target: CalibrationTarget,
}

fn no_links() -> TopologySpec {
    TopologySpec::None
}

/// What a calibration row must land on: `{ kind = "per-robot", value = 23.0, tolerance = 0.2 }`,
/// `{ kind = "total", value = 78.0, tolerance = 0.2 }`,
/// `{ kind = "per-robot-range", lo = 7.6, hi = 10.6 }` or `{ kind = "record" }`.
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
            CalibrationTarget::Record => None,
        }
    }
}
