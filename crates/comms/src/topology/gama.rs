//! The adaptive `gama` topology: each robot changes its own degree from the detected
//! changes of its PnP, by writing `Hi` / `Bye` link messages into the [`Outbox`] that the
//! episode hands to the medium.
//!
//! * Start: the ring's links; every robot aims for the low degree.
//! * At each learning event of robot `i` the caller passes its PnP; the robot's
//!   [`GamaFilter`] may detect "up" (aim for the high degree, default `n - 1`) or "down"
//!   (aim for the low degree, default 2).
//! * Then the link policy compares the robot's *projected* degree — links held, plus its
//!   `Hi` in flight to robots it is not linked to, minus its `Bye` in flight over links it
//!   holds — with the aimed degree. Above it, it sends `Bye` over that many surplus links
//!   (not already being byed); below it, `Hi` to that many robots it is not linked to (not
//!   already being greeted). Which ones: [`LinkChoice`]. Nothing already in flight from
//!   this robot for the same pair and kind is ever sent again.
//! * Links change only when the medium delivers a `Hi` (always creates the link, whatever
//!   the receiver aims for) or a `Bye` (removes it). Either end may create or remove a link,
//!   so a robot's degree can differ from what it aims for.

use std::collections::BTreeSet;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::gama_filter::GamaFilter;
use super::gama_params::{GamaParams, LinkChoice};
use super::gama_rule::GamaRule;
use super::ring::ring_links;
use super::{EventNote, LearningEvent, Topology};
use crate::error::{CommsError, check_n};
use crate::links::Links;
use crate::message::{Message, NodeId, Outbox, Payload};

/// Kind codes in the pending set (ordered so a robot's pending messages are one range).
const HI: u8 = 0;
const BYE: u8 = 1;

/// The adaptive gama topology (see the module docs).
#[derive(Clone, Debug)]
pub struct Gama {
    links: Links,
    keep: LinkChoice,
    low: u32,
    high: u32,
    filters: Vec<GamaFilter>,
    aimed: Vec<u32>,
    rule: GamaRule,
    margin: f64,
    min_dwell: u32,
    /// Filter updates of each robot since its aim last changed.
    since_flip: Vec<u32>,
    /// Link messages in flight from this topology's policy: `(from, to, HI | BYE)`.
    pending: BTreeSet<(NodeId, NodeId, u8)>,
    rng: Pcg64Mcg,
    scratch: Vec<NodeId>,
}

impl Gama {
    /// Gama on `n` robots, starting from the ring, every robot aiming low. Errors if
    /// `params` is invalid ([`GamaParams::validate`]) or `n` is too large. The low and high
    /// degrees are clamped to `n - 1`; `seed` drives the `random` link choice.
    pub fn new(n: usize, params: &GamaParams, seed: u64) -> Result<Gama, CommsError> {
        params.validate()?;
        check_n(n)?;
        let max = n.saturating_sub(1) as u32;
        let low = params.low_degree.min(max);
        let high = params.high_degree.unwrap_or(max).min(max);
        Ok(Gama {
            links: ring_links(n),
            keep: params.keep,
            low,
            high,
            filters: vec![GamaFilter::new(params); n],
            aimed: vec![low; n],
            rule: params.rule,
            margin: params.margin,
            min_dwell: params.min_dwell,
            since_flip: vec![params.min_dwell; n],
            pending: BTreeSet::new(),
            rng: Pcg64Mcg::seed_from_u64(seed),
            scratch: Vec::new(),
        })
    }

    /// The current links.
    pub fn links(&self) -> &Links {
        &self.links
    }

    /// `robot`'s filter (`None` when out of range).
    pub fn filter(&self, robot: NodeId) -> Option<&GamaFilter> {
        self.filters.get(robot as usize)
    }

    /// The low and high degrees in use (after clamping to `n - 1`).
    pub fn degree_bounds(&self) -> (u32, u32) {
        (self.low, self.high)
    }

    /// Link messages from `robot`'s policy still in flight.
    pub fn pending_from(&self, robot: NodeId) -> usize {
        self.pending_range(robot).count()
    }

    fn pending_range(&self, robot: NodeId) -> impl Iterator<Item = &(NodeId, NodeId, u8)> {
        self.pending
            .range((robot, 0, HI)..=(robot, NodeId::MAX, BYE))
    }

    fn forget(&mut self, msg: &Message) {
        let kind = match msg.payload {
            Payload::Hi => HI,
            Payload::Bye => BYE,
            _ => return,
        };
        self.pending.remove(&(msg.from, msg.to, kind));
    }

    /// The link policy for `robot` at `step` (see the module docs).
    fn run_policy(&mut self, robot: NodeId, outbox: &mut Outbox) {
        let n = self.links.n();
        let mut projected = self.links.degree(robot) as i64;
        for &(_, to, kind) in self.pending_range(robot) {
            let linked = self.links.contains(robot, to);
            if kind == HI && !linked {
                projected += 1;
            } else if kind == BYE && linked {
                projected -= 1;
            }
        }
        let aim = i64::from(self.aimed[robot as usize]);
        let mut chosen = std::mem::take(&mut self.scratch);
        chosen.clear();
        let (payload, kind, want) = if projected > aim {
            // Candidates: held links not already being byed.
            let ring = ring_neighbours(robot, n);
            let free = |to: NodeId| !self.pending.contains(&(robot, to, BYE));
            let neighbours = self.links.neighbours(robot);
            match self.keep {
                LinkChoice::Ring => {
                    chosen.extend(
                        neighbours
                            .iter()
                            .copied()
                            .filter(|&to| free(to) && !ring.contains(&to)),
                    );
                    chosen.extend(
                        neighbours
                            .iter()
                            .copied()
                            .filter(|&to| free(to) && ring.contains(&to)),
                    );
                }
                LinkChoice::Random => {
                    chosen.extend(neighbours.iter().copied().filter(|&to| free(to)));
                }
            }
            (Payload::Bye, BYE, (projected - aim) as usize)
        } else if projected < aim {
            // Candidates: robots not linked and not already being greeted.
            let free = |to: NodeId| {
                to != robot
                    && !self.links.contains(robot, to)
                    && !self.pending.contains(&(robot, to, HI))
            };
            chosen.extend(
                (1..n)
                    .map(|off| ((robot as usize + off) % n) as NodeId)
                    .filter(|&to| free(to)),
            );
            (Payload::Hi, HI, (aim - projected) as usize)
        } else {
            self.scratch = chosen;
            return;
        };
        let take = want.min(chosen.len());
        if self.keep == LinkChoice::Random {
            for k in 0..take {
                let j = self.rng.random_range(k as u32..chosen.len() as u32) as usize;
                chosen.swap(k, j);
            }
            chosen[..take].sort_unstable();
        }
        for &to in &chosen[..take] {
            self.pending.insert((robot, to, kind));
            outbox.push(Message {
                from: robot,
                to,
                payload,
            });
        }
        self.scratch = chosen;
    }
}

/// The ring neighbours `i ± 1 mod n` of `robot` (duplicates / self for tiny `n` are harmless).
fn ring_neighbours(robot: NodeId, n: usize) -> [NodeId; 2] {
    if n == 0 {
        return [robot, robot];
    }
    let i = robot as usize;
    [((i + 1) % n) as NodeId, ((i + n - 1) % n) as NodeId]
}

impl Topology for Gama {
    fn name(&self) -> String {
        "gama".to_string()
    }

    fn n(&self) -> usize {
        self.links.n()
    }

    fn degree(&self, robot: NodeId) -> usize {
        self.links.degree(robot)
    }

    fn for_each_neighbour(&self, robot: NodeId, f: &mut dyn FnMut(NodeId)) {
        self.links.neighbours(robot).iter().for_each(|&m| f(m));
    }

    fn is_linked(&self, a: NodeId, b: NodeId) -> bool {
        self.links.contains(a, b)
    }

    fn links_held(&self) -> u64 {
        self.links.count()
    }

    /// `Hi` creates the link `from`–`to` (a no-op if it exists), `Bye` removes it.
    fn apply_link(&mut self, msg: &Message) {
        match msg.payload {
            Payload::Hi => {
                self.links.add(msg.from, msg.to);
            }
            Payload::Bye => {
                self.links.remove(msg.from, msg.to);
            }
            _ => return,
        }
        self.forget(msg);
    }

    fn link_lost(&mut self, msg: &Message) {
        self.forget(msg);
    }

    /// Updates the robot's filter with the event's PnP when it feeds it, sets its aim by the
    /// rule (a change of aim needs `min_dwell` filter updates since the last one), runs the
    /// link policy (its `Hi` / `Bye` go into `outbox`) and reports gamma and the detection.
    /// An out-of-range robot is ignored.
    fn on_learning_event(&mut self, event: &LearningEvent, outbox: &mut Outbox) -> EventNote {
        let &LearningEvent {
            robot, pnp, feed, ..
        } = event;
        let i = robot as usize;
        let Some(filter) = self.filters.get_mut(i) else {
            return EventNote::default();
        };
        let detection = if feed { filter.update(pnp) } else { None };
        let gamma = filter.gamma();
        if feed {
            self.since_flip[i] = self.since_flip[i].saturating_add(1);
            let before = self.aimed[i] == self.high && self.high != self.low;
            let high = self.rule.aims_high(before, detection, pnp, self.margin);
            if high != before && self.since_flip[i] > self.min_dwell {
                self.aimed[i] = if high { self.high } else { self.low };
                self.since_flip[i] = 0;
            }
        }
        self.run_policy(robot, outbox);
        EventNote {
            gamma: Some(gamma),
            detection,
        }
    }

    /// The degree `robot` aims for now (`None` when out of range).
    fn aimed_degree(&self, robot: NodeId) -> Option<u32> {
        self.aimed.get(robot as usize).copied()
    }
}

#[cfg(test)]
mod tests;
