//! The task-allocation model (MODEL.md §3) on the shared engine: the episode keeps the world,
//! the arena (three rooms, built by `rooms.rs`), the TAMs, the robots and their foraging
//! controller (`Cycle::Direct`: pick, then drop in a nest of the same room), the medium and
//! the topology; this module adds what the second model has and the first has not:
//! production (§3.2), the periods and the TAMs' bookkeeping from "Hi" / "Bye" (§3.3), the
//! robots' travels between rooms through doors and hallways (`travel.rs`), and the
//! allocation strategy that sends them.
//!
//! Order within a step (after the episode has delivered the messages due): the TAMs read their
//! inboxes (Hi / Bye); every robot's control step in id order (a travelling robot's
//! door-and-hallway step, else its foraging step); the physics step; then, with the clock at
//! t: a production tick (t = 200 j, j >= 1), and at a period end (t = 1000 k) the TAMs close
//! the period (U_i, the robot count) and send "TAM-Robot updating" to the robots they count,
//! then the strategy decides.

mod learn;
pub mod messages;
pub(crate) mod rooms;
mod seen;
pub mod summary;
mod travel;

#[cfg(test)]
mod tests;

use std::any::Any;
use std::sync::Arc;

use forage_comms::{CommsError, Medium, Message, NodeId, Payload, Topology};
use forage_decision::allocation::{AllocationSetup, AllocationStrategy};
use forage_decision::{AllocationKind, Strategy, Task};
use rand::Rng;

use super::{AfterStep, Controls, Model, ModelView, Placed, Setup, StrategyFamily};
use crate::arena::{Arena, Region};
use crate::challenge::Schedule;
use crate::episode::{Episode, EpisodeResult, ModelOutcome};
use crate::error::CoreError;
use crate::frame::FrameRooms;
use crate::measures::RoomsRow;
use crate::observer::StepView;
use crate::rng::SimRng;
use crate::robot::{Action, Cycle, Mode, Percepts, Robot, RobotId, StepCx, node, robot_at};
use crate::scenario::validate::check_allocation_team;
use crate::scenario::{AllocationParams, ROOMS, Scenario};
use crate::tam::Tams;

pub use learn::{RobotLearning, TamLearning};
pub use messages::RoomMsg;
pub use summary::{AllocationSummary, PeriodRow};
pub use travel::{Stage, Travel};

/// Eq. 7's EMA on a defined estimate (t_hat starts defined).
fn learn_ema(prev: f64, x: f64, rate: f64) -> f64 {
    forage_decision::allocation::ema(Some(prev), x, rate)
}

/// The allocation model's state in one episode.
#[derive(Clone, Debug)]
pub struct Allocation {
    strategy: Arc<dyn AllocationStrategy>,
    params: AllocationParams,
    /// The team's size: the TAM node of room i in the medium is `n + i` ([`Self::tam_node`]).
    n: u32,
    production_rng: SimRng,
    /// Each robot's travel, if it is on its way to another room.
    pub(crate) travel: Vec<Option<Travel>>,
    /// A robot told to move that first delivers what it carries: the room it goes to.
    ordered: Vec<Option<Region>>,
    /// The robot passing through each door, if any (one robot per opening).
    pub(crate) door_holder: Vec<Option<RobotId>>,
    /// Each room's robot count from Hi / Bye.
    tam_count: [i64; ROOMS],
    /// Each room's TAMs' roster (robot ids they count), for TAM-Robot updating.
    roster: [Vec<bool>; ROOMS],
    /// This period's deliveries and production per room.
    period_delivered: [u64; ROOMS],
    pub(crate) period_produced: [u64; ROOMS],
    /// Every delivery per room.
    delivered: [u64; ROOMS],
    produced: u64,
    pub(crate) travels: u64,
    pub(crate) failed_travels: u64,
    /// Travels begun (door searches started), whatever their end.
    pub(crate) set_offs: u64,
    periods: Vec<PeriodRow>,
    inbox: Vec<Message<RoomMsg>>,
    /// What each robot has learned and heard.
    pub(crate) learn: Vec<learn::RobotLearning>,
    /// The TAMs' learning.
    pub(crate) tams_learning: learn::TamLearning,
    /// Each robot's decision stream (T? draws, Eq. 13 draws).
    pub(crate) decision_rng: Vec<SimRng>,
    /// The step of the robots' next T?.
    pub(crate) decide_at: Option<u64>,
    /// The medium's latency, in steps.
    pub(crate) latency: u64,
    /// Door searches given up (Eq. 13).
    pub(crate) door_give_ups: u64,
    /// Turns from another door's switch in the door search (`door_search.wrong_clue`).
    pub(crate) wrong_clue_turns: u64,
    /// The steps of each door search that reached its switch, in the order they did.
    pub(crate) door_searches: Vec<u64>,
    /// `estimator = "curve"`: the rooms' reference curves.
    pub(crate) reference: Option<[forage_decision::allocation::ReferenceCurve; ROOMS]>,
    /// The `-s` variants: robots that arrived this step, with their new room.
    pub(crate) arrived: Vec<(RobotId, Region)>,
    /// The `-s` variants: links a robot makes in its new room (the structure's degree).
    pub(crate) nominal_degree: usize,
    /// phi and phi_l as the strategies read them (`range-max` resolved; `None` without curves),
    /// for the summary: the model resolves them once and sets them here.
    pub(crate) cooperation: (Option<f64>, Option<f64>),
    /// D: orders to leave sent, and the answers.
    pub(crate) orders: u64,
    pub(crate) accepted: u64,
    pub(crate) refusals: u64,
}

impl Allocation {
    /// The model for a team of `n` robots whose rooms at step 0 are `rooms` (the TAMs know
    /// them from the start): `doors` doors, the episode's `seed` (production and decision
    /// streams), the medium's `latency` and the robots' first t_hat (Eq. 13).
    pub fn new(
        strategy: Arc<dyn AllocationStrategy>,
        params: &AllocationParams,
        rooms: &[Region],
        doors: usize,
        seed: u64,
        latency: u64,
        t_hat: f64,
    ) -> Allocation {
        let n = rooms.len();
        let mut roster: [Vec<bool>; ROOMS] = std::array::from_fn(|_| vec![false; n]);
        let mut tam_count = [0i64; ROOMS];
        for (i, r) in rooms.iter().enumerate() {
            roster[r.index()][i] = true;
            tam_count[r.index()] += 1;
        }
        Allocation {
            strategy,
            params: params.clone(),
            n: n as u32,
            production_rng: crate::rng::stream_rng(seed, crate::rng::stream::PRODUCTION),
            travel: vec![None; n],
            ordered: vec![None; n],
            door_holder: vec![None; doors],
            tam_count,
            roster,
            period_delivered: [0; ROOMS],
            period_produced: [0; ROOMS],
            delivered: [0; ROOMS],
            produced: 0,
            travels: 0,
            failed_travels: 0,
            set_offs: 0,
            periods: Vec::new(),
            inbox: Vec::new(),
            learn: rooms
                .iter()
                .map(|&r| learn::RobotLearning {
                    whole_period_in: Some(r),
                    t_hat,
                    ..learn::RobotLearning::default()
                })
                .collect(),
            tams_learning: learn::TamLearning::new(params.decision.lambda, &params.rates, n),
            decision_rng: (0..n as u64)
                .map(|i| crate::rng::stream_rng(seed, crate::rng::stream::DECIDE + i))
                .collect(),
            decide_at: None,
            latency,
            door_give_ups: 0,
            wrong_clue_turns: 0,
            door_searches: Vec::new(),
            arrived: Vec::new(),
            reference: (params.decision.estimator == forage_decision::allocation::Estimator::Curve
                && params.reference.len() == ROOMS)
                .then(|| {
                    std::array::from_fn(|i| {
                        forage_decision::allocation::ReferenceCurve::new(
                            params.reference[i].clone(),
                            params.decision.curve_shape,
                        )
                    })
                }),
            nominal_degree: 0,
            cooperation: (None, None),
            orders: 0,
            accepted: 0,
            refusals: 0,
        }
    }

    /// The room of robot `robot` at step 0 under `start` (robots 0.. fill room 0 first).
    pub fn start_room(start: &[u32], robot: RobotId) -> Region {
        let i = u32::from(robot);
        let mut acc = 0u32;
        for (k, &s) in start.iter().enumerate() {
            acc += s;
            if i < acc {
                return Region(k as u16);
            }
        }
        Region((start.len().saturating_sub(1)) as u16)
    }

    /// Medium nodes the model needs besides the robots: one per room's TAMs.
    pub const TAM_NODES: usize = ROOMS;

    /// The medium's node of room `room`'s TAMs (after the team's: `n + room`).
    pub fn tam_node(&self, room: usize) -> NodeId {
        self.n + room as NodeId
    }

    /// A production tick when the clock reaches `t` (t = 200 j, j >= 1, after the step
    /// `t - 1`: a tick at 1000 k belongs to the period it ends, MODEL.md §3.3).
    pub(crate) fn produce(&mut self, t: u64, tams: &mut Tams, arena: &Arena) {
        if t == 0 || !t.is_multiple_of(self.params.production_interval) {
            return;
        }
        for (s, &e) in tams.sources.iter_mut().zip(&arena.sources) {
            let room = arena.elements[e].region.index();
            let rate = f64::from(self.params.rates[room]) / 100.0;
            // One draw per source per tick, empty or not, so a source's draws do not depend
            // on the others' state.
            let u = self.production_rng.random::<f64>();
            if s.produce(u, rate) {
                self.period_produced[room] += 1;
                self.produced += 1;
            }
        }
    }

    /// Before the control steps: the TAMs read their inboxes (Hi / Bye).
    pub fn before_controls(&mut self, t: u64, medium: &mut Medium<RoomMsg>) {
        for room in 0..ROOMS {
            medium.drain_inbox(self.tam_node(room), &mut self.inbox);
            for m in &self.inbox {
                let robot = robot_at(m.from);
                match m.payload {
                    Payload::Model(RoomMsg::RoomHi { room }) => {
                        let k = usize::from(room);
                        self.tam_count[k] += 1;
                        self.tams_learning.flight_ended(robot);
                        if let Some(x) = self.roster[k].get_mut(robot.index()) {
                            *x = true;
                        }
                    }
                    Payload::Model(RoomMsg::RoomBye { room }) => {
                        let k = usize::from(room);
                        self.tam_count[k] -= 1;
                        self.tams_learning.heard_bye(robot, k);
                        if let Some(x) = self.roster[k].get_mut(robot.index()) {
                            *x = false;
                        }
                    }
                    _ => {}
                }
            }
            let inbox = std::mem::take(&mut self.inbox);
            for m in &inbox {
                self.tam_hears(room, m, t, medium);
            }
            self.inbox = inbox;
        }
        self.note_counts();
    }

    /// Robot `r`'s control step: its travel if it is travelling (or may now set off), else
    /// its foraging step. Deliveries are counted for the room it is in.
    pub fn step_robot(
        &mut self,
        cx: &mut StepCx<'_>,
        percepts: &Percepts<'_>,
        r: &mut Robot,
        medium: &mut Medium<RoomMsg>,
    ) -> Action {
        let i = r.id.index();
        if self.travel[i].is_none()
            && let Some(to) = self.ordered[i]
            && !r.carrying
            && matches!(
                r.mode,
                Mode::Explore | Mode::Approach { .. } | Mode::Queue { .. }
            )
        {
            self.ordered[i] = None;
            if to != r.region {
                self.set_off(cx, r, to);
            }
        }
        if self.travel[i].is_some() {
            return self.travel_step(cx, percepts, r, medium);
        }
        let before = cx.counters.delivered;
        let action = cx.step(r, percepts);
        let got = cx.counters.delivered - before;
        if got > 0 {
            let room = r.region.index();
            self.delivered[room] += got;
            self.period_delivered[room] += got;
            let l = &mut self.learn[i];
            l.delivered_in_period += got;
            let took = (cx.t + 1 - l.cycle_start) as f64;
            l.t_hat = learn_ema(l.t_hat, took, self.params.decision.alpha);
            l.cycle_start = cx.t + 1;
        }
        action
    }

    /// After the physics step, with the clock at `t` (the step just simulated is `t - 1`): a
    /// production tick; at a period end, close the period, send TAM-Robot updating, and let
    /// the strategy decide.
    pub fn after_step(
        &mut self,
        t: u64,
        robots: &[Robot],
        tams: &mut Tams,
        arena: &Arena,
        medium: &mut Medium<RoomMsg>,
        topology: &dyn forage_comms::Topology,
    ) {
        self.produce(t, tams, arena);
        if !self.arrived.is_empty() {
            self.switch_links(t, medium, topology);
        }
        if self.decide_at == Some(t) {
            self.decide_at = None;
            self.robots_decide(robots);
        }
        if t == 0 || !t.is_multiple_of(self.params.period) {
            return;
        }
        let mut count = [0u32; ROOMS];
        let mut in_hallways = 0;
        for (i, r) in robots.iter().enumerate() {
            if self.travel[i].as_ref().is_some_and(Travel::left_room) {
                in_hallways += 1;
            } else {
                count[r.region.index()] += 1;
            }
        }
        let period = t / self.params.period;
        self.periods.push(PeriodRow {
            period,
            end_step: t,
            delivered: self.period_delivered,
            robots: count,
            tam_robots: self.tam_count,
            in_hallways,
            produced: self.period_produced,
            marginal: None,
        });
        // TAM-Robot updating (the robots' payday): U_i and s_i (no s_i is learned yet in this
        // part of the model: NaN).
        for room in 0..ROOMS {
            let payload = Payload::Model(RoomMsg::TamRobot {
                room: room as u8,
                utility: self.period_delivered[room] as f64,
                marginal: f64::NAN,
            });
            for (i, &here) in self.roster[room].iter().enumerate() {
                if here {
                    medium.send(
                        t,
                        Message {
                            from: self.tam_node(room),
                            to: node(RobotId::from_index(i)),
                            payload,
                        },
                    );
                }
            }
        }
        let delivered = self.period_delivered;
        self.period_delivered = [0; ROOMS];
        self.period_produced = [0; ROOMS];
        if self.learns() {
            self.period_learning(t, period, delivered, robots, medium, topology);
            if let Some(row) = self.periods.last_mut() {
                row.marginal = Some(self.tams_learning.marginal);
            }
        }
        self.decide(period, robots);
    }

    /// The strategy's schedule at the end of period `period` (the learning strategies decide
    /// in `learn.rs`).
    fn decide(&mut self, period: u64, robots: &[Robot]) {
        for room in 0..ROOMS {
            let Some((to, count)) = self.strategy.scheduled_move(period, room, ROOMS) else {
                continue;
            };
            let to = Region(to as u16);
            let movers = robots
                .iter()
                .filter(|r| {
                    let i = r.id.index();
                    r.region.index() == room
                        && self.travel[i].is_none()
                        && self.ordered[i].is_none()
                })
                .take(count as usize)
                .map(|r| r.id.index())
                .collect::<Vec<_>>();
            for i in movers {
                self.ordered[i] = Some(to);
            }
        }
    }

    /// The robot counts of the rooms now, from the floor (robots in a hallway not counted).
    pub fn true_counts(&self, robots: &[Robot]) -> [u32; ROOMS] {
        let mut count = [0u32; ROOMS];
        for (i, r) in robots.iter().enumerate() {
            if !self.travel[i].as_ref().is_some_and(Travel::left_room) {
                count[r.region.index()] += 1;
            }
        }
        count
    }

    /// The TAMs' counts now.
    pub fn tam_counts(&self) -> [i64; ROOMS] {
        self.tam_count
    }

    /// The `-s` variants: set the number of links a robot makes in its new room.
    pub fn set_nominal_degree(&mut self, k: usize) {
        self.nominal_degree = k;
    }

    /// Whether robot `robot` is travelling.
    pub fn is_travelling(&self, robot: RobotId) -> bool {
        self.travel[robot.index()].is_some()
    }

    /// Robot `robot`'s travel, if any.
    pub fn travel_of(&self, robot: RobotId) -> Option<&Travel> {
        self.travel[robot.index()].as_ref()
    }

    /// The robot passing each door, if any.
    pub fn door_holders(&self) -> &[Option<RobotId>] {
        &self.door_holder
    }

    /// Objects produced so far.
    pub fn produced(&self) -> u64 {
        self.produced
    }

    /// The summary at the end of the episode.
    pub fn summary(&self, arena: &Arena, robots: &[Robot]) -> AllocationSummary {
        AllocationSummary {
            door_give_ups: self.door_give_ups,
            phi: self.cooperation.0,
            phi_l: self.cooperation.1,
            wrong_clue_turns: self.wrong_clue_turns,
            door_searches: self.door_searches.clone(),
            orders: self.orders,
            accepted: self.accepted,
            refusals: self.refusals,
            rooms: arena.region_names.clone(),
            rates: self.params.rates.clone(),
            delivered_per_room: self.delivered.to_vec(),
            travels: self.travels,
            failed_travels: self.failed_travels,
            set_offs: self.set_offs,
            produced: self.produced,
            final_robots: self.true_counts(robots).to_vec(),
            periods: self.periods.clone(),
        }
    }

    /// Sends a robot-TAM message from robot `from` to room `room`'s TAMs.
    fn tell_tams(
        &self,
        medium: &mut Medium<RoomMsg>,
        t: u64,
        from: RobotId,
        room: Region,
        hi: bool,
    ) {
        let room8 = room.0 as u8;
        let payload = if hi {
            Payload::Model(RoomMsg::RoomHi { room: room8 })
        } else {
            Payload::Model(RoomMsg::RoomBye { room: room8 })
        };
        medium.send(
            t,
            Message {
                from: node(from),
                to: self.tam_node(usize::from(room8)),
                payload,
            },
        );
    }

    /// What robot `robot` has learned and heard.
    pub fn learning_of(&self, robot: RobotId) -> &learn::RobotLearning {
        &self.learn[robot.index()]
    }

    /// The TAMs' learning.
    pub fn tams_learning(&self) -> &learn::TamLearning {
        &self.tams_learning
    }
}

/// The task-allocation model over the engine: its strategy and its state.
#[derive(Clone, Debug)]
pub struct AllocationModel {
    strategy: Arc<dyn AllocationStrategy>,
    /// phi and phi_l as resolved for the strategy (summarised by the state).
    cooperation: (Option<f64>, Option<f64>),
    /// The model's state (made again once the team is placed).
    pub(crate) state: Box<Allocation>,
}

impl ModelView for AllocationModel {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn rooms_row(&self, view: &StepView<'_>) -> Option<RoomsRow> {
        let al = &self.state;
        let mut full_sources = [0u32; ROOMS];
        for (s, &e) in view.tams.sources.iter().zip(&view.arena.sources) {
            if !s.empty {
                full_sources[view.arena.elements[e].region.index()] += 1;
            }
        }
        let robots = al.true_counts(view.robots);
        Some(RoomsRow {
            robots: robots.to_vec(),
            tam_robots: al.tam_counts().to_vec(),
            in_hallways: view.robots.len() as u32 - robots.iter().sum::<u32>(),
            full_sources: full_sources.to_vec(),
        })
    }

    fn frame_rooms(&self, view: &StepView<'_>) -> Option<FrameRooms> {
        let al = &self.state;
        Some(FrameRooms {
            counts: self.rooms_row(view)?,
            robot_room: view.robots.iter().map(|r| r.region.0 as u8).collect(),
            travel: view
                .robots
                .iter()
                .map(|r| {
                    al.travel_of(r.id)
                        .map_or("", |t| t.stage_name())
                        .to_string()
                })
                .collect(),
            door_holder: al.door_holders().iter().map(|h| h.map(u32::from)).collect(),
        })
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// phi = 1/a off the rooms' reference curves up to the team size (MODEL.md §3.4's
/// `range-max`), `None` without curves or when they never bend.
pub fn range_max(sc: &Scenario, robots: u32) -> Option<f64> {
    forage_decision::allocation::fastest_decrease(&sc.allocation.reference, robots)
        .and_then(|d| d.range_max())
}

/// The refusal of a `"range-max"` phi or phi_l (`key`) that the scenario's curves cannot
/// resolve.
fn unresolved_range_max(sc: &Scenario, src: &str, key: &str) -> CoreError {
    let why = if sc.allocation.reference.is_empty() {
        "reads phi = 1/a off the reference curves (allocation.reference), which this scenario \
         does not hold: forage-cli and forage fill them from the built-in curves when those \
         hold every room's rate"
    } else {
        "reads phi = 1/a off the reference curves (allocation.reference), which never bend \
         here (a = 0), so the range has no top"
    };
    CoreError::scenario(
        src,
        key,
        format!("= \"range-max\" {why}"),
        vec![
            "a finite number > 0".into(),
            "\"range-max\" with allocation.reference (one curve per room)".into(),
        ],
    )
}

impl Model for AllocationModel {
    type Msg = RoomMsg;
    const NAME: &'static str = crate::catalog::ALLOCATION.name;
    const STRATEGIES: StrategyFamily = crate::catalog::ALLOCATION.strategies;
    const SECTIONS: &'static [&'static str] = crate::catalog::ALLOCATION.sections;

    fn new(setup: &Setup<'_>) -> Result<Self, CoreError> {
        let sc = setup.scenario;
        check_allocation_team(sc, setup.src, setup.robots)?;
        let allocation_setup = AllocationSetup {
            decision: &sc.allocation.decision,
            move_every: sc.allocation.move_every,
            move_count: sc.allocation.move_count,
            range_max: range_max(sc, setup.robots),
        };
        let d = &sc.allocation.decision;
        let cooperation = (
            d.phi.resolve(allocation_setup.range_max),
            d.phi_l.resolve(allocation_setup.range_max),
        );
        if let Some(key) = setup
            .strategy
            .allocation()
            .and_then(|k| k.unresolved(&allocation_setup))
        {
            return Err(unresolved_range_max(sc, setup.src, key));
        }
        let built = setup.strategy.build_allocation(&allocation_setup);
        let strategy: Arc<dyn AllocationStrategy> = built
            .ok_or_else(|| {
                CoreError::option(
                    "strategy",
                    format!(
                        "= {} is not a task-allocation strategy",
                        setup.strategy.name()
                    ),
                    AllocationKind::ALL.map(|k| k.name().to_string()).into(),
                )
            })?
            .into();
        let state = Box::new(Allocation::new(
            strategy.clone(),
            &sc.allocation,
            &[],
            0,
            setup.seed,
            u64::from(sc.comms.latency),
            0.0,
        ));
        Ok(AllocationModel {
            strategy,
            cooperation,
            state,
        })
    }

    fn arena(scenario: &Scenario, _n: u32) -> Result<Arena, CoreError> {
        Ok(rooms::build(scenario))
    }

    fn start_region(&self, sc: &Scenario, _n: u32, robot: RobotId) -> Region {
        Allocation::start_room(&sc.allocation.start, robot)
    }

    fn first_task(&self, _region: Region, _strategy: &dyn Strategy) -> Task {
        Task::PS
    }

    fn finite_sources(&self) -> bool {
        true
    }

    fn topology(&self, base: Box<dyn Topology>) -> Result<Box<dyn Topology>, CommsError> {
        // The `-s` strategies: the structure's links change on arrival.
        if self.strategy.switching() {
            Ok(Box::new(forage_comms::Switching::from_base(base.as_ref())?))
        } else {
            Ok(base)
        }
    }

    fn extra_nodes(&self) -> usize {
        Allocation::TAM_NODES
    }

    fn placed(&mut self, p: &Placed<'_>) {
        let sc = p.scenario;
        let rooms: Vec<Region> = p.robots.iter().map(|r| r.region).collect();
        let mut al = Box::new(Allocation::new(
            self.strategy.clone(),
            &sc.allocation,
            &rooms,
            p.arena.doors.len(),
            p.seed,
            u64::from(sc.comms.latency),
            forage_decision::allocation::initial_door_t_hat(
                sc.delays.source as f64,
                sc.delays.nest as f64,
            ),
        ));
        al.set_nominal_degree(p.nominal_degree);
        al.cooperation = self.cooperation;
        self.state = al;
    }

    fn controls(&self, _schedule: &Schedule, _t: u64, _per_look: bool) -> Controls {
        Controls {
            cycle: Cycle::Direct,
            cache_delay: 0,
            per_look_give_up: false,
        }
    }

    fn before_controls(&mut self, t: u64, medium: &mut Medium<RoomMsg>) {
        self.state.before_controls(t, medium);
    }

    fn robot_hears(
        &mut self,
        r: &Robot,
        m: &Message<RoomMsg>,
        t: u64,
        medium: &mut Medium<RoomMsg>,
        topology: &dyn Topology,
    ) {
        self.state.robot_hears(r, m, t, medium, topology);
    }

    fn step_robot(
        &mut self,
        cx: &mut StepCx<'_>,
        percepts: &Percepts<'_>,
        r: &mut Robot,
        medium: &mut Medium<RoomMsg>,
    ) -> Action {
        self.state.step_robot(cx, percepts, r, medium)
    }

    fn after_step(&mut self, cx: AfterStep<'_, RoomMsg>) {
        self.state
            .after_step(cx.t, cx.robots, cx.tams, cx.arena, cx.medium, cx.topology);
    }

    fn complete(&self, result: &mut EpisodeResult, arena: &Arena, robots: &[Robot]) {
        result.model = Some(ModelOutcome::new(self.state.summary(arena, robots)));
    }
}

impl EpisodeResult {
    /// The task-allocation model's rooms, travels and periods (`None` for another model).
    pub fn allocation(&self) -> Option<&AllocationSummary> {
        self.model.as_ref()?.get()
    }
}

impl Episode {
    /// The task-allocation model's state (`None` for another model).
    pub fn allocation(&self) -> Option<&Allocation> {
        self.model()
            .as_any()
            .downcast_ref::<AllocationModel>()
            .map(|m| &*m.state)
    }

    /// The task-allocation model's state, to change (tests).
    #[cfg(test)]
    pub(crate) fn allocation_mut(&mut self) -> Option<&mut Allocation> {
        self.model_mut()
            .as_any_mut()
            .downcast_mut::<AllocationModel>()
            .map(|m| &mut *m.state)
    }
}
