//! The CSV files of one run (`forage-cli run --timeseries`, `--robot-trace`): the rows of
//! `forage-core`'s recorders as pre-formatted fields, through the `csv` crate.

use forage_core::Detection;
use forage_core::measures::{RobotTraceRow, TimeRow};

use crate::io::table::to_csv;

/// The header of the time-series CSV.
pub const TIMESERIES_COLUMNS: [&str; 10] = [
    "step",
    "cache_delay",
    "delivered",
    "partitioning",
    "PS",
    "DC",
    "PC",
    "DN",
    "S",
    "H",
];

/// The header of the robot-trace CSV.
pub const ROBOT_TRACE_COLUMNS: [&str; 12] = [
    "step",
    "robot",
    "pnp",
    "gamma",
    "detection",
    "aimed_degree",
    "degree",
    "task",
    "t_m",
    "emitter",
    "began",
    "completed",
];

/// The time series as CSV: one row every `--every` steps, robots per task by task code.
pub fn timeseries_csv(rows: &[TimeRow]) -> Result<Vec<u8>, csv::Error> {
    let mut header = TIMESERIES_COLUMNS.map(String::from).to_vec();
    // A model with rooms: the rooms' counts after the common columns.
    if let Some(x) = rows.iter().find_map(|r| r.rooms.as_ref()) {
        header.extend(room_columns(x.robots.len()));
    }
    to_csv(std::iter::once(header).chain(rows.iter().map(|r| {
        let mut f = time_fields(r);
        if let Some(x) = &r.rooms {
            f.extend(x.robots.iter().map(u32::to_string));
            f.extend(x.tam_robots.iter().map(i64::to_string));
            f.push(x.in_hallways.to_string());
            f.extend(x.full_sources.iter().map(u32::to_string));
        }
        f
    })))
}

/// A time-series row's fields of [`TIMESERIES_COLUMNS`].
pub fn time_fields(r: &TimeRow) -> Vec<String> {
    let mut f = vec![
        r.step.to_string(),
        r.cache_delay.to_string(),
        r.delivered.to_string(),
        r.partitioning.to_string(),
    ];
    f.extend(r.by_task.iter().map(u32::to_string));
    f
}

/// The rooms' columns of a time series of a model with `rooms` rooms, after
/// [`TIMESERIES_COLUMNS`]: robots in each room (floor), the TAMs' counts, robots in hallways,
/// full sources per room (task allocation: `robots_0` to `full_sources_2`).
pub fn room_columns(rooms: usize) -> Vec<String> {
    let each = |name: &'static str| (0..rooms).map(move |k| format!("{name}_{k}"));
    each("robots")
        .chain(each("tam_robots"))
        .chain(std::iter::once("in_hallways".to_string()))
        .chain(each("full_sources"))
        .collect()
}

/// The robot trace as CSV: one row per learning event; empty fields where a value does not
/// apply (no Gama filter, no detection, no aimed degree).
pub fn robot_trace_csv(rows: &[RobotTraceRow]) -> Result<Vec<u8>, csv::Error> {
    let header = ROBOT_TRACE_COLUMNS.map(String::from).to_vec();
    to_csv(std::iter::once(header).chain(rows.iter().map(|r| {
        let detection = match r.detection {
            Some(Detection::Up) => "up",
            Some(Detection::Down) => "down",
            None => "",
        };
        vec![
            r.step.to_string(),
            r.robot.to_string(),
            r.pnp.to_string(),
            r.gamma.map(|g| g.to_string()).unwrap_or_default(),
            detection.to_string(),
            r.aimed_degree.map(|d| d.to_string()).unwrap_or_default(),
            r.degree.to_string(),
            r.task.code().to_string(),
            r.t_m.to_string(),
            r.emitter.to_string(),
            r.began.to_string(),
            u8::from(r.completed).to_string(),
        ]
    })))
}

#[cfg(test)]
mod room_column_tests {
    #[test]
    fn three_rooms_keep_the_allocation_columns_and_one_room_has_its_own() {
        assert_eq!(
            super::room_columns(3),
            [
                "robots_0",
                "robots_1",
                "robots_2",
                "tam_robots_0",
                "tam_robots_1",
                "tam_robots_2",
                "in_hallways",
                "full_sources_0",
                "full_sources_1",
                "full_sources_2",
            ]
        );
        assert_eq!(
            super::room_columns(1),
            ["robots_0", "tam_robots_0", "in_hallways", "full_sources_0"]
        );
    }
}
