//! What a task-allocation episode adds to its result: the rooms' deliveries, the travels, D's
//! orders and every closed period (MODEL.md §3.5).

use serde::Serialize;

use crate::scenario::ROOMS;

/// One closed period (MODEL.md §3.3, §3.5).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PeriodRow {
    /// Period number, from 1.
    pub period: u64,
    /// Its last step (1000 k).
    pub end_step: u64,
    /// U_i: objects delivered in each room during the period.
    pub delivered: [u64; ROOMS],
    /// Robots in each room at the period end (their floor; robots in a hallway not counted).
    pub robots: [u32; ROOMS],
    /// Robots in each room as the TAMs count them from Hi / Bye.
    pub tam_robots: [i64; ROOMS],
    /// Robots in a hallway (or at a door) at the period end.
    pub in_hallways: u32,
    /// Objects produced in each room during the period.
    pub produced: [u64; ROOMS],
    /// Each room's marginal utility s_i as its TAMs learned it at the period end (`None`
    /// under `stay` and `move`, which learn nothing).
    pub marginal: Option<[f64; ROOMS]>,
}

/// What an allocation episode adds to the summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AllocationSummary {
    /// The rooms' names.
    pub rooms: Vec<String>,
    /// The rooms' production rates, percent.
    pub rates: Vec<u32>,
    /// Objects delivered in each room.
    pub delivered_per_room: Vec<u64>,
    /// Completed travels (arrivals in another room).
    pub travels: u64,
    /// Travels that turned back in a hallway (`allocation.hallway_timeout`).
    pub failed_travels: u64,
    /// Travels begun (a robot set off on its door search), whatever their end: arrived
    /// (`travels`), turned back (`failed_travels`), given up (`door_give_ups`) or unfinished.
    pub set_offs: u64,
    /// Door searches given up (Eq. 13; the learning strategies).
    pub door_give_ups: u64,
    /// Turns from another door's switch in the door search (`door_search.wrong_clue`).
    pub wrong_clue_turns: u64,
    /// The steps of each door search that reached its switch (from setting off to standing at
    /// the switch), in the order they did; searches given up are in `door_give_ups` only.
    pub door_searches: Vec<u64>,
    /// phi as D's thesis rule read it (`range-max` resolved off the reference curves; `None`
    /// for `range-max` without curves).
    pub phi: Option<f64>,
    /// phi_l as SS and SS-TAM read it (the same).
    pub phi_l: Option<f64>,
    /// D: orders to leave the TAMs sent.
    pub orders: u64,
    /// D: orders accepted ("Positive").
    pub accepted: u64,
    /// D: orders refused ("Negative": carrying, or the door given up).
    pub refusals: u64,
    /// Objects produced (sources start full: their first objects are not counted).
    pub produced: u64,
    /// Robots in each room at the end.
    pub final_robots: Vec<u32>,
    /// Every closed period.
    pub periods: Vec<PeriodRow>,
}
