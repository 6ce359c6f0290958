//! `[allocation]`: the task-allocation model's world (MODEL.md §3.1-3.3): three rooms with their
//! production rates and starting teams, the doors and hallways between them, production and
//! periods. Sizes in metres, times in steps.

use forage_decision::AllocationDecisionParams;
use serde::{Deserialize, Serialize};

use super::Scenario;
use crate::catalog;
use crate::error::CoreError;

/// Which model a scenario runs (MODEL.md §2, §3, or a user crate's), by its name in the
/// model table ([`crate::model::register`], whose cards are [`crate::catalog`]'s); the engine
/// is the same. Only a name of the table makes one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModelKind(&'static str);

impl Serialize for ModelKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0)
    }
}

impl<'de> Deserialize<'de> for ModelKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<ModelKind, D::Error> {
        ModelKind::try_from(String::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl ModelKind {
    /// Task partitioning: two regions, caches, the path (MODEL.md §2).
    pub const PARTITION: ModelKind = ModelKind(catalog::PARTITION.name);
    /// Task allocation: three rooms joined by hallways with doors (MODEL.md §3).
    pub const ALLOCATION: ModelKind = ModelKind(catalog::ALLOCATION.name);

    /// The config name (`partition`, `allocation`, a user model's).
    pub fn name(self) -> &'static str {
        self.0
    }

    /// What the scenario knows of the model (only a card's name makes a `ModelKind`).
    pub fn card(self) -> catalog::Card {
        catalog::card(self.0).unwrap_or(catalog::PARTITION)
    }

    /// Whether the model reads the scenario section `section` (`allocation`).
    pub fn reads(self, section: &str) -> bool {
        self.card().sections.contains(&section)
    }
}

impl Default for ModelKind {
    fn default() -> ModelKind {
        ModelKind::PARTITION
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

impl TryFrom<String> for ModelKind {
    type Error = String;
    fn try_from(s: String) -> Result<ModelKind, String> {
        catalog::card(&s).map(|m| ModelKind(m.name)).ok_or_else(|| {
            let names: Vec<String> = catalog::cards()
                .iter()
                .map(|c| format!("`{}`", c.name))
                .collect();
            // serde's wording, which the scenario's error splits into the names it lists.
            format!("unknown model `{s}`, expected one of {}", names.join(", "))
        })
    }
}

/// A wall of a square room, for the TAM rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RoomWall {
    /// x = x0.
    Left,
    /// x = x1.
    Right,
    /// y = y0.
    Bottom,
    /// y = y1.
    Top,
}

/// The allocation model's world. The rooms are laid out as a triangle of squares: room 0 at
/// the origin, room 1 to its right, room 2 above the hallway between them; the 0-1 hallway is
/// horizontal, the 0-2 and 1-2 hallways vertical (`docs/guide/allocation.md` draws it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllocationParams {
    /// Room names (floor colours), one per room.
    pub rooms: Vec<String>,
    /// Object production rate of each room, percent (Op_i; the thesis uses 20..100 by 20).
    pub rates: Vec<u32>,
    /// Robots in each room at step 0 (they must add up to the team size).
    pub start: Vec<u32>,
    /// Side of each square room (MODEL.md §3.1: "regions have around 100 cm in length").
    pub room_side: f64,
    /// The length kept free of TAMs at each end of a TAM wall: a room's sources (and its
    /// nests) are spread evenly over the rest of their wall, so that the booths of two walls
    /// meeting at a corner do not face each other across it (0: over the whole wall).
    pub tam_margin: f64,
    /// Source TAMs per room.
    pub sources: u32,
    /// Nest TAMs per room.
    pub nests: u32,
    /// The wall each room's sources are on (one per room; not a wall with a door).
    pub source_walls: Vec<RoomWall>,
    /// The wall each room's nests are on (one per room; not a wall with a door).
    pub nest_walls: Vec<RoomWall>,
    /// Hallway length between the two doors.
    pub hallway_length: f64,
    /// Hallway width (two lanes, one per direction).
    pub hallway_width: f64,
    /// Distance along the wall from a door's centre to its switch.
    pub switch_offset: f64,
    /// Steps a door takes to open once a robot is at its switch.
    pub door_open_steps: u64,
    /// Steps a robot may take from its door to the far one before it turns back.
    pub hallway_timeout: u64,
    /// Every this many steps each empty source produces with its room's probability.
    pub production_interval: u64,
    /// Steps of one period (the TAMs' utilities and the decisions).
    pub period: u64,
    /// The search for a door's switch (MODEL.md §3.1).
    pub door_search: DoorSearchParams,
    /// `move` test strategy: robots set off at the end of every this-many-th period.
    pub move_every: u32,
    /// `move` test strategy: robots sent from each room each time.
    pub move_count: u32,
    /// The learning and decision constants (MODEL.md §3.3-3.4): lambda, alpha, phi, phi_l,
    /// rho, relay_hops, d.rule, the dead bands, the estimator, Eq. 13's K, M, O.
    pub decision: AllocationDecisionParams,
    /// `decision.estimator = "curve"`: each room's measured f(1), f(2), ... (objects per
    /// period; MODEL.md §3.5). Empty: filled from the curves file by `sweep` and `run` (the
    /// built-in reference curves unless `--curves` names one).
    pub reference: Vec<Vec<f64>>,
}

/// How a robot searches for the switch of the door toward the room it chose (MODEL.md §3.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DoorSearchParams {
    /// Choice (the wrong-clue rule of MODEL.md §1.2 carried into the door search): a robot
    /// looking for the switch toward room k that sees the switch of another door turns about
    /// 180 degrees and goes on exploring. `false`: it ignores the other switch (the world
    /// before).
    pub wrong_clue: bool,
    /// What a door search is in the robot's learning (MODEL.md §3.3-3.4), config key
    /// `allocation.door_search.learning`.
    pub learning: SearchLearning,
}

impl Default for DoorSearchParams {
    fn default() -> Self {
        DoorSearchParams {
            wrong_clue: true,
            learning: SearchLearning::InRoom,
        }
    }
}

/// What a robot's door search is in its learning (`allocation.door_search.learning`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchLearning {
    /// `in-room` (default, MODEL.md §3.3-3.4 as written): a robot looking for its door has not
    /// left its room ("Bye when the robot passes its door"). Its period stays whole until it
    /// passes its door, so at the period end it learns s_i^l and reports it (it skips T? while
    /// it travels); the steps of a search it gives up, or of a travel it turns back from
    /// before passing its door, are left out of its pick-and-drop time t_hat (Eq. 13).
    #[default]
    InRoom,
    /// `set-off` (the earlier reading): setting off ends the period's wholeness, so a robot
    /// that gives its search up learns no s_i^l, sends no report and skips T? at that period
    /// end; a given-up search runs into the next pick-and-drop time, and a turn-back before
    /// the door starts it again.
    SetOff,
}

impl Default for AllocationParams {
    fn default() -> Self {
        AllocationParams {
            rooms: vec!["red".into(), "gray".into(), "blue".into()],
            rates: vec![20, 40, 80],
            start: vec![5, 5, 6],
            room_side: 1.0,
            tam_margin: 0.1,
            sources: 5,
            nests: 5,
            source_walls: vec![RoomWall::Left, RoomWall::Right, RoomWall::Top],
            nest_walls: vec![RoomWall::Bottom, RoomWall::Bottom, RoomWall::Left],
            hallway_length: 0.35,
            hallway_width: 0.2,
            switch_offset: 0.25,
            door_open_steps: 30,
            hallway_timeout: 600,
            production_interval: 200,
            period: 1000,
            door_search: DoorSearchParams::default(),
            move_every: 1,
            move_count: 1,
            decision: AllocationDecisionParams::default(),
            reference: Vec::new(),
        }
    }
}

/// The number of rooms of the layout.
pub const ROOMS: usize = 3;

/// The walls of each room that hold a door (room 0: right to room 1, top to room 2; room 1:
/// left to room 0, top to room 2; room 2: bottom to both).
pub const DOOR_WALLS: [&[RoomWall]; ROOMS] = [
    &[RoomWall::Right, RoomWall::Top],
    &[RoomWall::Left, RoomWall::Top],
    &[RoomWall::Bottom],
];

impl Scenario {
    /// The `[allocation]` checks of an allocation scenario (nothing for a partition one).
    pub(super) fn validate_allocation(&self, source: &str) -> Result<(), CoreError> {
        if !self.model.reads("allocation") {
            return Ok(());
        }
        let a = &self.allocation;
        let err = |key: &str, m: String, allowed: &str| {
            CoreError::scenario(
                source,
                &format!("allocation.{key}"),
                m,
                vec![allowed.to_string()],
            )
        };
        for (key, len) in [
            ("rooms", a.rooms.len()),
            ("rates", a.rates.len()),
            ("start", a.start.len()),
            ("source_walls", a.source_walls.len()),
            ("nest_walls", a.nest_walls.len()),
        ] {
            if len != ROOMS {
                return Err(err(
                    key,
                    format!("has {len} values"),
                    "exactly 3, one per room",
                ));
            }
        }
        if let Some((i, r)) = a.rates.iter().enumerate().find(|(_, r)| **r > 100) {
            return Err(err(
                &format!("rates[{i}]"),
                format!("= {r}"),
                "a percentage 0 to 100",
            ));
        }
        let total: u64 = a.start.iter().map(|&s| u64::from(s)).sum();
        if total != u64::from(self.robots) {
            return Err(err(
                "start",
                format!(
                    "= {:?} adds up to {total} robots but the team is {}",
                    a.start, self.robots
                ),
                "a start that adds up to the team",
            ));
        }
        for (key, walls) in [
            ("source_walls", &a.source_walls),
            ("nest_walls", &a.nest_walls),
        ] {
            for (i, w) in walls.iter().enumerate() {
                if DOOR_WALLS[i].contains(w) {
                    return Err(err(
                        &format!("{key}[{i}]"),
                        format!("= {w:?} holds a door of room {i}"),
                        &format!("a wall without a door ({})", free_walls(i)),
                    ));
                }
            }
        }
        if a.source_walls
            .iter()
            .zip(&a.nest_walls)
            .any(|(s, n)| s == n)
        {
            return Err(err(
                "nest_walls",
                "puts nests on the sources' wall".into(),
                "a different wall from the sources'",
            ));
        }
        let c = |key: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(err(
                    key,
                    format!("= {v} is outside the allowed range"),
                    &format!("[{lo}, {hi}]"),
                ))
            }
        };
        c("room_side", a.room_side, 0.6, 50.0)?;
        let d = 2.0 * self.robot.radius;
        c(
            "hallway_width",
            a.hallway_width,
            2.0 * d + 0.02,
            a.room_side / 4.0,
        )?;
        // Rooms 0 and 2 (and 1 and 2) overlap by (side - length) / 2 in x: the vertical
        // hallways need that much room.
        c(
            "hallway_length",
            a.hallway_length,
            0.1,
            a.room_side - 2.0 * a.hallway_width - 0.2,
        )?;
        // Robots in front of two neighbouring booths of a wall stand side by side.
        let most = f64::from(a.sources.max(a.nests).max(1));
        c(
            "tam_margin",
            a.tam_margin,
            0.0,
            ((a.room_side - most * (d + 0.01)) / 2.0).max(0.0),
        )?;
        c(
            "switch_offset",
            a.switch_offset,
            a.hallway_width / 2.0 + d,
            a.room_side / 3.0,
        )?;
        for (key, v) in [
            ("sources", u64::from(a.sources)),
            ("nests", u64::from(a.nests)),
            ("move_every", u64::from(a.move_every)),
            ("production_interval", a.production_interval),
            ("period", a.period),
            ("hallway_timeout", a.hallway_timeout),
        ] {
            if v == 0 {
                return Err(err(key, "= 0 must be at least 1".into(), "at least 1"));
            }
        }
        if let Err(e) = a.decision.validate() {
            return Err(CoreError::Parse {
                source_name: source.to_string(),
                message: e.to_string(),
            });
        }
        Ok(())
    }
}

/// The walls of room `i` without a door, for messages.
fn free_walls(i: usize) -> String {
    [
        RoomWall::Left,
        RoomWall::Right,
        RoomWall::Bottom,
        RoomWall::Top,
    ]
    .into_iter()
    .filter(|w| !DOOR_WALLS[i].contains(w))
    .map(|w| format!("{w:?}").to_lowercase())
    .collect::<Vec<_>>()
    .join(", ")
}
