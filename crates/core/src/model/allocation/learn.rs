//! Learning and the decision strategies of the allocation model (MODEL.md §3.3-3.4) on the
//! engine: the TAMs' f_i(r) and s_i (Eq. 8), the robots' own and heard estimates (Eq. 7),
//! "Robot-Robot updating" reports relayed hop by hop (each (origin, period) applied and relayed
//! once), the TAM-Robot payday, D's order / answer protocol, and the robots' T? (SS, SS-TAM,
//! P) once the last hop has been read ([`decide_step`]: 1000 k + relay_hops * latency + 1 with
//! a latency of at least one step). The rules themselves are
//! `forage_decision::allocation`'s.

use std::collections::BTreeSet;

use forage_comms::{Medium, Message, Payload, Topology};
use forage_decision::allocation::{
    DPending, ReferenceCurve, RobotView, TamCurve, TamView, ema, ema_of_mean, period_count,
};
use rand::Rng;

use super::seen::SeenReports;
use super::{Allocation, RoomMsg};
use crate::arena::Region;
use crate::robot::{Robot, RobotId, node, robot_at};
use crate::scenario::ROOMS;

/// What one robot has learned and heard.
#[derive(Clone, Debug, Default)]
pub struct RobotLearning {
    /// s^l of each room: its own objects per period while wholly in it (Eq. 7), and the
    /// heard estimates of the others.
    pub estimate: [Option<f64>; ROOMS],
    /// The TAMs' s of each room as it heard them (SS-TAM's relayed values).
    pub tam_heard: [Option<f64>; ROOMS],
    /// The last TAM-Robot updating of its room: (U_i, s_i).
    pub payday: Option<(f64, f64)>,
    /// The room it was in for the whole of this period so far (`None` once it set off).
    pub(crate) whole_period_in: Option<Region>,
    /// Whether it may take T? after this period end (it spent the whole period in its room).
    pub(crate) eligible: bool,
    /// Objects it delivered in this period.
    pub(crate) delivered_in_period: u64,
    /// Reports received in this window, per room (the origins' estimates; the TAMs' values).
    pub(crate) reports: [Vec<f64>; ROOMS],
    pub(crate) tam_reports: [Vec<f64>; ROOMS],
    /// (origin, period) of every report applied (and relayed) already.
    pub(crate) seen: SeenReports,
    /// Origins of its own room it heard from in this window (SS's r_hat).
    pub(crate) heard_here: BTreeSet<RobotId>,
    /// t_hat (Eq. 13): its EMA of the time to pick and drop one object here.
    pub t_hat: f64,
    /// The step its current pick-and-drop cycle began.
    pub(crate) cycle_start: u64,
    /// Steps of door search without the switch in view (Eq. 13's t_i).
    pub(crate) door_search: u64,
    /// `give_up.draw = "once"`: this search's one uniform draw, once drawn.
    pub(crate) give_up_draw: Option<f64>,
}

/// The TAMs' learning of each room.
#[derive(Clone, Debug)]
pub struct TamLearning {
    /// f_i(r) per room.
    pub curve: [TamCurve; ROOMS],
    /// s_i per room, as of the last period end (25 Op_i before the first).
    pub marginal: [f64; ROOMS],
    /// (count, steps) held in this period, per room.
    held: [Vec<(u32, u64)>; ROOMS],
    /// D: per room, the target room and the orders still to give this period.
    orders: [Option<(Region, u32)>; ROOMS],
    /// D: robots already asked this period.
    asked: Vec<bool>,
    /// D: the room each robot was last ordered to.
    offered: Vec<Option<usize>>,
    /// D: the robots that accepted an order and have not arrived (nor answered "Negative").
    committed: Vec<Option<Commitment>>,
}

/// The curves the rooms' s_i and D's gains are read from: the reference curves under
/// `estimator = "curve"`, else the TAMs' learned ones.
struct RoomCurves<'a> {
    reference: &'a Option<[ReferenceCurve; ROOMS]>,
    learned: &'a [TamCurve; ROOMS],
    rates: &'a [u32],
}

impl RoomCurves<'_> {
    /// s_k at `r` robots.
    fn marginal(&self, k: usize, r: u32) -> f64 {
        match self.reference {
            Some(refs) => refs[k].marginal(r, self.rates[k]),
            None => self.learned[k].marginal(r, self.rates[k]),
        }
    }

    /// g_k = f_k(r + 1) - f_k(r).
    fn gain(&self, k: usize, r: u32) -> f64 {
        match self.reference {
            Some(refs) => refs[k].gain(r, self.rates[k]),
            None => self.learned[k].gain(r, self.rates[k]),
        }
    }
}

/// D: a robot that accepted an order to leave, as its TAMs know it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Commitment {
    /// The room that ordered it.
    from: usize,
    /// The room it was sent to.
    to: usize,
    /// Whether it has said "Bye" to `from`.
    left: bool,
}

impl TamLearning {
    /// Fresh TAMs for `n` robots.
    pub fn new(lambda: f64, rates: &[u32], n: usize) -> TamLearning {
        TamLearning {
            curve: std::array::from_fn(|_| TamCurve::new(lambda)),
            marginal: std::array::from_fn(|i| {
                forage_decision::allocation::production_ceiling(rates[i])
            }),
            held: std::array::from_fn(|_| Vec::new()),
            orders: [None; ROOMS],
            asked: vec![false; n],
            offered: vec![None; n],
            committed: vec![None; n],
        }
    }

    /// D: a robot's "Hi" (it arrived, or came back) or "Negative" (it refused, or gave its
    /// door up): it is no longer in flight.
    pub(super) fn flight_ended(&mut self, robot: RobotId) {
        if let Some(c) = self.committed.get_mut(robot.index()) {
            *c = None;
        }
    }

    /// D: a robot's "Bye" to `room`: it has left the room that ordered it.
    pub(super) fn heard_bye(&mut self, robot: RobotId, room: usize) {
        if let Some(Some(c)) = self.committed.get_mut(robot.index())
            && c.from == room
        {
            c.left = true;
        }
    }

    /// D: the robot counts the rules read. `counted`: the TAMs' counts with every robot in
    /// flight moved from the room that ordered it (unless it has said "Bye" there already) to
    /// the room it was sent to; `ignored`: the TAMs' counts.
    fn d_counts(&self, tam_count: &[i64; ROOMS], pending: DPending) -> [u32; ROOMS] {
        let mut c: [i64; ROOMS] = *tam_count;
        if pending == DPending::Counted {
            for m in self.committed.iter().flatten() {
                if !m.left {
                    c[m.from] -= 1;
                }
                c[m.to] += 1;
            }
        }
        c.map(|x| u32::try_from(x.max(0)).unwrap_or(u32::MAX))
    }
}

impl Allocation {
    /// Whether the strategy learns (and so reports, decides and may give a door up).
    pub(crate) fn learns(&self) -> bool {
        self.strategy.learns()
    }

    /// Each step, after the TAMs read their inboxes: the count they hold now.
    pub(super) fn note_counts(&mut self) {
        for room in 0..ROOMS {
            let c = self.tam_count[room].max(0) as u32;
            let held = &mut self.tams_learning.held[room];
            match held.last_mut() {
                Some((k, steps)) if *k == c => *steps += 1,
                _ => held.push((c, 1)),
            }
        }
    }

    /// A TAM-node message: D's answers.
    pub(super) fn tam_hears(
        &mut self,
        room: usize,
        m: &Message<RoomMsg>,
        t: u64,
        medium: &mut Medium<RoomMsg>,
    ) {
        match m.payload {
            Payload::Model(RoomMsg::Answer { positive: false }) => {
                // "Negative": order another robot (each at most once per period).
                self.refusals += 1;
                self.tams_learning.flight_ended(robot_at(m.from));
                self.d_ask(room, 1, t, medium);
            }
            Payload::Model(RoomMsg::Answer { positive: true }) => {
                self.accepted += 1;
                let tl = &mut self.tams_learning;
                let robot = robot_at(m.from);
                if let Some(&Some(to)) = tl.offered.get(robot.index()) {
                    tl.committed[robot.index()] = Some(Commitment {
                        from: room,
                        to,
                        left: false,
                    });
                }
            }
            _ => {}
        }
    }

    /// Robot `r` reads one message of its inbox.
    pub fn robot_hears(
        &mut self,
        r: &Robot,
        m: &Message<RoomMsg>,
        t: u64,
        medium: &mut Medium<RoomMsg>,
        topology: &dyn Topology,
    ) {
        let i = r.id.index();
        match m.payload {
            Payload::Model(RoomMsg::Report {
                origin,
                period,
                room,
                estimate,
                tam,
                hops,
            }) => {
                let l = &mut self.learn[i];
                if origin == r.id || !l.seen.insert(origin, period) {
                    return;
                }
                let k = usize::from(room);
                if k == r.region.index() {
                    l.heard_here.insert(origin);
                } else {
                    l.reports[k].push(estimate);
                    if tam.is_finite() {
                        l.tam_reports[k].push(tam);
                    }
                }
                if u32::from(hops) < self.params.decision.relay_hops {
                    let payload = Payload::Model(RoomMsg::Report {
                        origin,
                        period,
                        room,
                        estimate,
                        tam,
                        hops: hops.saturating_add(1),
                    });
                    medium.broadcast(t, node(r.id), topology, payload);
                }
            }
            Payload::Model(RoomMsg::Order { to }) => {
                let positive = !r.carrying && self.travel[i].is_none();
                if positive {
                    self.ordered[i] = Some(Region(u16::from(to)));
                }
                medium.send(
                    t,
                    Message {
                        from: node(r.id),
                        to: m.from,
                        payload: Payload::Model(RoomMsg::Answer { positive }),
                    },
                );
            }
            _ => {}
        }
    }

    /// D: the TAMs of `room` order `k` more robots of their roster (lowest ids first, each
    /// robot at most once per period) toward their order's room.
    fn d_ask(&mut self, room: usize, k: u32, t: u64, medium: &mut Medium<RoomMsg>) {
        let Some((to, _)) = self.tams_learning.orders[room] else {
            return;
        };
        let skip_in_flight = self.strategy.skips_robots_in_flight();
        let mut left = k;
        for i in 0..self.roster[room].len() {
            if left == 0 {
                break;
            }
            let tl = &mut self.tams_learning;
            let in_flight = skip_in_flight && tl.committed[i].is_some();
            if self.roster[room][i] && !tl.asked[i] && !in_flight {
                tl.asked[i] = true;
                tl.offered[i] = Some(to.index());
                self.orders += 1;
                medium.send(
                    t,
                    Message {
                        from: self.tam_node(room),
                        to: node(RobotId::from_index(i)),
                        payload: Payload::Model(RoomMsg::Order { to: to.0 as u8 }),
                    },
                );
                left -= 1;
            }
        }
    }

    /// At a period end (step `t`, period `period`): the TAMs learn and send the payday, the
    /// robots learn their own room and report it, D's TAMs give their orders.
    pub(super) fn period_learning(
        &mut self,
        t: u64,
        period: u64,
        delivered: [u64; ROOMS],
        robots: &[Robot],
        medium: &mut Medium<RoomMsg>,
        topology: &dyn Topology,
    ) {
        let dp = self.params.decision.clone();
        let set_off_leaves = self.set_off_leaves();
        let tl = &mut self.tams_learning;
        for (room, &u) in delivered.iter().enumerate() {
            let held = std::mem::take(&mut tl.held[room]);
            let r = period_count(&held);
            tl.curve[room].observe(r, u as f64);
        }
        let curves = RoomCurves {
            reference: &self.reference,
            learned: &tl.curve,
            rates: &self.params.rates,
        };
        for room in 0..ROOMS {
            let now = self.tam_count[room].max(0) as u32;
            tl.marginal[room] = curves.marginal(room, now);
        }
        tl.asked.iter_mut().for_each(|a| *a = false);
        for (i, r) in robots.iter().enumerate() {
            let room = r.region.index();
            let l = &mut self.learn[i];
            if self.roster[room][i] {
                l.payday = Some((delivered[room] as f64, tl.marginal[room]));
            }
            // A robot looking for its door is still in its room, except under the earlier
            // reading (`door_search.learning = "set-off"`); T? checks the travel itself.
            l.eligible = l.whole_period_in == Some(r.region)
                && (!set_off_leaves || self.travel[i].is_none());
            if l.eligible {
                l.estimate[room] = Some(ema(
                    l.estimate[room],
                    l.delivered_in_period as f64,
                    dp.alpha,
                ));
                let tam = if self.strategy.reports_tam_values() {
                    tl.marginal[room]
                } else {
                    f64::NAN
                };
                let p32 = period as u32;
                l.seen.insert(r.id, p32);
                if let Some(estimate) = l.estimate[room] {
                    medium.broadcast(
                        t,
                        node(r.id),
                        topology,
                        Payload::Model(RoomMsg::Report {
                            origin: r.id,
                            period: p32,
                            room: r.region.0 as u8,
                            estimate,
                            tam,
                            hops: 1,
                        }),
                    );
                }
            }
            l.seen.retain_periods(|p| u64::from(p) + 1 >= period);
            l.delivered_in_period = 0;
            l.heard_here.clear();
            let in_room = match &self.travel[i] {
                None => true,
                Some(tr) => !set_off_leaves && !tr.left_room(),
            };
            l.whole_period_in = in_room.then_some(r.region);
        }
        if self.strategy.tams_order() {
            let counts = tl.d_counts(&self.tam_count, DPending::Ignored);
            let counts_in_flight = tl.d_counts(&self.tam_count, DPending::Counted);
            let curves = RoomCurves {
                reference: &self.reference,
                learned: &tl.curve,
                rates: &self.params.rates,
            };
            let marginal = |k: usize, r: u32| curves.marginal(k, r);
            let gain = |k: usize, r: u32| curves.gain(k, r);
            let mut orders = [None; ROOMS];
            for (room, order) in orders.iter_mut().enumerate() {
                let others: Vec<usize> = (0..ROOMS).filter(|&k| k != room).collect();
                let view = TamView {
                    room,
                    others: &others,
                    counts: &counts,
                    counts_in_flight: &counts_in_flight,
                    marginal: &marginal,
                    gain: &gain,
                };
                *order = self
                    .strategy
                    .tam_order(&view)
                    .filter(|o| o.to < ROOMS && o.to != room && o.robots > 0)
                    .map(|o| (Region(o.to as u16), o.robots));
            }
            tl.orders = orders;
            for room in 0..ROOMS {
                if let Some((_, k)) = self.tams_learning.orders[room] {
                    self.d_ask(room, k, t, medium);
                }
            }
        }
        self.decide_at = Some(decide_step(t, dp.relay_hops, self.latency));
    }

    /// T? of the robot strategies (SS, SS-TAM, P), after the reports have arrived: Eq. 7 on
    /// the mean of each room's reports, then the rule.
    pub(super) fn robots_decide(&mut self, robots: &[Robot]) {
        let dp = self.params.decision.clone();
        for (i, r) in robots.iter().enumerate() {
            let room = r.region.index();
            let l = &mut self.learn[i];
            for k in 0..ROOMS {
                if k == room {
                    continue;
                }
                l.estimate[k] = ema_of_mean(l.estimate[k], &l.reports[k], dp.alpha);
                l.tam_heard[k] = ema_of_mean(l.tam_heard[k], &l.tam_reports[k], dp.alpha);
                l.reports[k].clear();
                l.tam_reports[k].clear();
            }
            if !l.eligible || self.travel[i].is_some() || self.ordered[i].is_some() {
                continue;
            }
            let others: Vec<usize> = (0..ROOMS).filter(|&k| k != room).collect();
            let view = RobotView {
                room,
                others: &others,
                estimate: &l.estimate,
                tam_heard: &l.tam_heard,
                payday: l.payday,
                heard_here: l.heard_here.len(),
            };
            let rng = &mut self.decision_rng[i];
            let go = self
                .strategy
                .robot_choice(&view, &mut || rng.random::<f64>())
                .filter(|&k| k < ROOMS && k != room);
            if let Some(k) = go {
                self.ordered[i] = Some(Region(k as u16));
            }
        }
    }
}

impl Allocation {
    /// The `-s` variants: robots that arrived in a room this step say "bye" over all their
    /// links and "hi" to up to the structure's nominal degree robots of the new room, chosen at
    /// random (their own decision stream) from the TAMs' roster (MODEL.md §3.4).
    pub(super) fn switch_links(
        &mut self,
        t: u64,
        medium: &mut Medium<RoomMsg>,
        topology: &dyn Topology,
    ) {
        for (robot, room) in std::mem::take(&mut self.arrived) {
            let from = node(robot);
            let mut old = Vec::new();
            topology.for_each_neighbour(from, &mut |m| old.push(m));
            for m in old {
                medium.send(
                    t,
                    Message {
                        from,
                        to: m,
                        payload: Payload::Bye,
                    },
                );
            }
            let mut pool: Vec<RobotId> = self.roster[room.index()]
                .iter()
                .enumerate()
                .map(|(i, &here)| (RobotId::from_index(i), here))
                .filter(|&(i, here)| here && i != robot)
                .map(|(i, _)| i)
                .collect();
            let rng = &mut self.decision_rng[robot.index()];
            let want = self.nominal_degree.min(pool.len());
            for k in 0..want {
                let j = k + rng.random_range(0..pool.len() - k);
                pool.swap(k, j);
                medium.send(
                    t,
                    Message {
                        from,
                        to: node(pool[k]),
                        payload: Payload::Hi,
                    },
                );
            }
        }
    }
}

/// The step of T? after the period end `t`: right after the last hop of the reports has been
/// read (MODEL.md §3.3: 1000 k + relay_hops * latency + 1). The origin's own broadcast is the
/// first hop and is always sent (`relay_hops` 0 and 1 alike: only the origin's neighbours hear
/// it), read `latency` steps on; a relay is sent as its receiver reads its inbox, after that
/// step's deliveries, so each further hop takes at least one step even at latency 0.
pub(super) fn decide_step(t: u64, relay_hops: u32, latency: u64) -> u64 {
    let further = u64::from(relay_hops.max(1) - 1);
    t.saturating_add(latency)
        .saturating_add(further.saturating_mul(latency.max(1)))
        .saturating_add(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_in_flight_move_robots_between_the_counts() {
        let mut tl = TamLearning::new(0.6, &[20, 40, 80], 4);
        // Robot 0 accepted room 0's order to room 2 and is still looking for its door; robot
        // 1 accepted room 1's order to room 2 and has said "Bye" (the TAMs' count of room 1
        // already dropped to 4).
        tl.committed[0] = Some(Commitment {
            from: 0,
            to: 2,
            left: false,
        });
        tl.committed[1] = Some(Commitment {
            from: 1,
            to: 2,
            left: false,
        });
        tl.heard_bye(RobotId(1), 0);
        assert_eq!(
            tl.committed[1].map(|c| c.left),
            Some(false),
            "Bye to another room"
        );
        tl.heard_bye(RobotId(1), 1);
        let counts = [5, 4, 6];
        assert_eq!(tl.d_counts(&counts, DPending::Counted), [4, 4, 8]);
        assert_eq!(tl.d_counts(&counts, DPending::Ignored), [5, 4, 6]);
        // Robot 1 arrives ("Hi" in room 2: the TAMs' count of room 2 is now 7).
        tl.flight_ended(RobotId(1));
        assert_eq!(tl.d_counts(&[5, 4, 7], DPending::Counted), [4, 4, 8]);
        // Robot 0 gives its door up ("Negative").
        tl.flight_ended(RobotId(0));
        assert_eq!(tl.d_counts(&[5, 4, 7], DPending::Counted), [5, 4, 7]);
        // Counts never go below 0.
        tl.committed[2] = Some(Commitment {
            from: 0,
            to: 1,
            left: false,
        });
        assert_eq!(tl.d_counts(&[0, 4, 7], DPending::Counted), [0, 5, 7]);
    }
}
