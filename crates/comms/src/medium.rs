//! The message medium: per-robot inboxes, in-flight messages keyed by delivery step,
//! seeded loss, and the message cost counters.

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::error::{CommsError, check_n};
use crate::message::{Message, ModelPayload, NoModel, NodeId, Outbox, Payload};
use crate::topology::Topology;

/// Parameters of the medium (`[comms]` section of a scenario).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MediumParams {
    /// Steps between emission and arrival in the inbox (default 1). `0` means same-step
    /// delivery: a message sent at step `t` is delivered by `deliver(t)`. In an episode the
    /// robots send during their control steps, after that step's `deliver`, so their messages
    /// at latency 0 arrive with the next step's delivery, as at latency 1; what a model sends
    /// after a step (a period end) arrives one step sooner at 0.
    pub latency: u32,
    /// Probability that each single delivery is lost, independently (default 0).
    /// Must be in `[0, 1]`.
    pub loss: f64,
}

impl Default for MediumParams {
    fn default() -> MediumParams {
        MediumParams {
            latency: 1,
            loss: 0.0,
        }
    }
}

impl MediumParams {
    /// Checks the parameters; the error names `comms.loss`.
    pub fn validate(&self) -> Result<(), CommsError> {
        if !(0.0..=1.0).contains(&self.loss) {
            return Err(CommsError::InvalidParam {
                key: "comms.loss",
                value: self.loss.to_string(),
                allowed: "a probability in [0, 1]",
            });
        }
        Ok(())
    }
}

/// Message cost counters, cumulative since the medium was created.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MediumCounters {
    /// Messages sent: one per receiver, so a broadcast to `k` neighbours counts `k`.
    pub sent: u64,
    /// Messages delivered into an inbox.
    pub received: u64,
    /// Messages lost (by the loss probability, or addressed to a robot that does not exist).
    pub lost: u64,
    /// Of `sent`, the social-learning `Updating` messages.
    pub updating_sent: u64,
    /// Of `sent`, the link messages (`Hi` / `Bye`).
    pub link_sent: u64,
    /// Of `sent`, the messages between robots and TAMs (task allocation).
    pub tam_sent: u64,
}

/// The medium: carries messages from their emission to their receivers' inboxes; `X` is the
/// model's own message type (none by default).
///
/// Usage per step `t`: robots [`send`](Medium::send) / [`broadcast`](Medium::broadcast)
/// at step `t`; the caller calls [`deliver`](Medium::deliver)`(t, ..)` once, which moves
/// every message due at or before `t` into the inboxes (and applies `Hi` / `Bye` to the
/// topology); each robot [`drain_inbox`](Medium::drain_inbox)es at its next control step.
#[derive(Debug)]
pub struct Medium<X = NoModel> {
    inboxes: Vec<Vec<Message<X>>>,
    /// In-flight messages by delivery step; FIFO within a step.
    queue: BTreeMap<u64, Vec<Message<X>>>,
    in_flight: usize,
    latency: u32,
    loss: f64,
    rng: Pcg64Mcg,
    counters: MediumCounters,
}

impl<X: ModelPayload> Medium<X> {
    /// A medium for `n` robots. Errors if `params.loss` is outside `[0, 1]` (naming
    /// `comms.loss`) or `n` exceeds the [`NodeId`] range.
    pub fn new(n: usize, params: &MediumParams, seed: u64) -> Result<Medium<X>, CommsError> {
        params.validate()?;
        check_n(n)?;
        Ok(Medium {
            inboxes: vec![Vec::new(); n],
            queue: BTreeMap::new(),
            in_flight: 0,
            latency: params.latency,
            loss: params.loss,
            rng: Pcg64Mcg::seed_from_u64(seed),
            counters: MediumCounters::default(),
        })
    }

    /// The number of robots (inboxes).
    pub fn n(&self) -> usize {
        self.inboxes.len()
    }

    /// The latency in steps.
    pub fn latency(&self) -> u32 {
        self.latency
    }

    /// Emits one message at `step`; it is due at `step + latency`. Counts one sent.
    /// A message to a robot that does not exist is counted lost when due.
    pub fn send(&mut self, step: u64, msg: Message<X>) {
        count_sent(&mut self.counters, &msg.payload, 1);
        let due = step.saturating_add(u64::from(self.latency));
        self.queue.entry(due).or_default().push(msg);
        self.in_flight += 1;
    }

    /// Emits every message of `outbox` at `step`, in order, and empties it.
    pub fn send_all(&mut self, step: u64, outbox: &mut Outbox) {
        for msg in outbox.drain() {
            self.send(
                step,
                Message {
                    from: msg.from,
                    to: msg.to,
                    payload: msg.payload.widen(),
                },
            );
        }
    }

    /// Emits `payload` from `from` to each of its current neighbours in `topology`
    /// (ascending order), one message per link: a broadcast to `k` neighbours counts `k`
    /// sent. A robot with no neighbours sends nothing. No neighbour list is allocated.
    pub fn broadcast(
        &mut self,
        step: u64,
        from: NodeId,
        topology: &dyn Topology,
        payload: Payload<X>,
    ) {
        if topology.degree(from) == 0 {
            return;
        }
        let due = step.saturating_add(u64::from(self.latency));
        let bucket = self.queue.entry(due).or_default();
        let before = bucket.len();
        topology.for_each_neighbour(from, &mut |to| {
            bucket.push(Message { from, to, payload });
        });
        let k = bucket.len() - before;
        self.in_flight += k;
        count_sent(&mut self.counters, &payload, k as u64);
    }

    /// Delivers every in-flight message due at or before `step`, in due-step order and FIFO
    /// within a step. Each delivery is lost independently with the loss probability. A
    /// delivered `Hi` / `Bye` is applied to `topology` ([`Topology::apply_link`]) and also
    /// placed in the receiver's inbox; a lost one is reported via
    /// [`Topology::link_lost`].
    pub fn deliver(&mut self, step: u64, topology: &mut dyn Topology) {
        while let Some(entry) = self.queue.first_entry() {
            if *entry.key() > step {
                break;
            }
            let msgs = entry.remove();
            self.in_flight -= msgs.len();
            for msg in msgs {
                let lost = match self.inboxes.get(msg.to as usize) {
                    None => true,
                    Some(_) => self.loss > 0.0 && self.rng.random_bool(self.loss),
                };
                let link = msg.payload.is_link().then_some(Message {
                    from: msg.from,
                    to: msg.to,
                    payload: if matches!(msg.payload, Payload::Hi) {
                        Payload::Hi
                    } else {
                        Payload::Bye
                    },
                });
                if lost {
                    self.counters.lost += 1;
                    if let Some(link) = &link {
                        topology.link_lost(link);
                    }
                    continue;
                }
                if let Some(link) = &link {
                    topology.apply_link(link);
                }
                self.counters.received += 1;
                if let Some(inbox) = self.inboxes.get_mut(msg.to as usize) {
                    inbox.push(msg);
                }
            }
        }
    }

    /// Moves `robot`'s inbox into `out` (cleared first), oldest first. Out-of-range robots
    /// have an empty inbox.
    pub fn drain_inbox(&mut self, robot: NodeId, out: &mut Vec<Message<X>>) {
        out.clear();
        if let Some(inbox) = self.inboxes.get_mut(robot as usize) {
            out.append(inbox);
        }
    }

    /// The cost counters so far.
    pub fn counters(&self) -> MediumCounters {
        self.counters
    }

    /// Messages sent but not yet delivered or lost.
    pub fn in_flight(&self) -> usize {
        self.in_flight
    }
}

fn count_sent<X: ModelPayload>(c: &mut MediumCounters, payload: &Payload<X>, k: u64) {
    c.sent += k;
    if payload.is_link() {
        c.link_sent += k;
    } else if payload.is_tam() {
        c.tam_sent += k;
    } else {
        c.updating_sent += k;
    }
}

#[cfg(test)]
mod tests;
