//! The built-in observers an `EpisodeConfig` asks for: the time series, the robot trace, the
//! trace digest (golden tests), the recorded frames and the degree series.

use crate::frame::Frame;
use crate::measures::{DegreeSample, LearningRow, RobotTraceRow, TimeRow};
use crate::observer::{Observer, StepView};
use crate::robot::RobotId;

/// Whether a sample taken every `every` steps is due after step `t` (1-based): at the first
/// step and at every multiple.
pub fn sample_due(every: u64, t: u64) -> bool {
    every > 0 && (t.is_multiple_of(every) || t == 1)
}

/// How many samples an episode of `steps` steps takes every `every` steps ([`sample_due`]).
pub fn samples(every: u64, steps: u64) -> u64 {
    match (every, steps) {
        (0, _) | (_, 0) => 0,
        (1, s) => s,
        (e, s) => s / e + 1,
    }
}

/// Which of `n` robots a `robot_trace` option traces: none for `None`, every robot for an
/// empty list, else the listed ones; `Err(id)` names the first id that is not a robot.
pub fn traced_mask(ids: Option<&[u32]>, n: u32) -> Result<Vec<bool>, u32> {
    let n = n as usize;
    match ids {
        None => Ok(vec![false; n]),
        Some([]) => Ok(vec![true; n]),
        Some(ids) => {
            let mut t = vec![false; n];
            for &i in ids {
                *t.get_mut(i as usize).ok_or(i)? = true;
            }
            Ok(t)
        }
    }
}

/// A time-series row, and the team's learning beside it, after the first step and every
/// `every` steps.
#[derive(Clone, Debug, Default)]
pub struct TimeSeries {
    /// Steps between rows.
    pub every: u64,
    /// The rows so far.
    pub rows: Vec<TimeRow>,
    /// The learning rows so far, one per row.
    pub learning: Vec<LearningRow>,
}

impl Observer for TimeSeries {
    fn on_step(&mut self, v: &StepView<'_>) {
        if sample_due(self.every, v.t) {
            self.rows.push(v.time_row());
            self.learning.push(v.learning_row());
        }
    }
}

/// A frame (poses, sub-states, caches) after the first step and every `every` steps.
#[derive(Clone, Debug, Default)]
pub struct FrameRecorder {
    /// Steps between frames.
    pub every: u64,
    /// The frames so far.
    pub frames: Vec<Frame>,
}

impl Observer for FrameRecorder {
    fn on_step(&mut self, v: &StepView<'_>) {
        if sample_due(self.every, v.t) {
            self.frames.push(v.frame());
        }
    }
}

/// Every learning event of the traced robots.
#[derive(Clone, Debug, Default)]
pub struct RobotTrace {
    /// `traced[i]`: robot i is traced.
    pub traced: Vec<bool>,
    /// The events so far, in the order they happened.
    pub rows: Vec<RobotTraceRow>,
}

impl Observer for RobotTrace {
    fn traces(&self, robot: RobotId) -> bool {
        self.traced.get(robot.index()).copied().unwrap_or(false)
    }
    fn on_learning_event(&mut self, row: &RobotTraceRow) {
        self.rows.push(row.clone());
    }
}

/// The team's degrees after every step.
#[derive(Clone, Debug, Default)]
pub struct DegreeSeries {
    /// One sample per step.
    pub samples: Vec<DegreeSample>,
}

impl Observer for DegreeSeries {
    fn on_step(&mut self, v: &StepView<'_>) {
        self.samples.push(v.degree_sample());
    }
}

const FNV_PRIME: u64 = 0x0000_0100_0000_01B3;

fn fnv(h: u64, x: u64) -> u64 {
    let mut h = h;
    for b in x.to_le_bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// The digest of a state trace: every `every` steps each robot's position (bit for bit),
/// activity, sub-state and load; at the end the event counts (golden digests).
#[derive(Clone, Debug)]
pub struct TraceDigest {
    /// Steps between hashed states.
    pub every: u64,
    /// The digest so far.
    pub value: u64,
}

impl TraceDigest {
    /// A fresh digest hashing every `every` steps.
    pub fn new(every: u64) -> TraceDigest {
        TraceDigest {
            every,
            value: 0xcbf2_9ce4_8422_2325,
        }
    }
}

impl Observer for TraceDigest {
    fn on_step(&mut self, v: &StepView<'_>) {
        if self.every == 0 || !v.t.is_multiple_of(self.every) {
            return;
        }
        let mut h = fnv(self.value, v.t);
        for r in v.robots {
            let p = v.world.position(r.id);
            h = fnv(h, u64::from(p.x.to_bits()) << 32 | u64::from(p.y.to_bits()));
            h = fnv(
                h,
                r.task.index() as u64
                    | (u64::from(r.mode.code()) << 8)
                    | (u64::from(r.carrying) << 16),
            );
        }
        self.value = h;
    }
    fn on_finish(&mut self, v: &StepView<'_>) {
        let c = v.counters;
        for x in [
            c.delivered,
            c.picked,
            c.give_ups,
            c.abandons,
            c.path_trips,
            c.cache_transfers,
            c.blocked_sightings,
            v.world.contacts_started(),
        ] {
            self.value = fnv(self.value, x);
        }
    }
}

/// The built-in observers of one episode (each present when its `EpisodeConfig` option is
/// set).
#[derive(Clone, Debug, Default)]
pub struct Recorders {
    /// `timeseries_every`.
    pub timeseries: Option<TimeSeries>,
    /// `record_every`.
    pub frames: Option<FrameRecorder>,
    /// `robot_trace`.
    pub robot_trace: Option<RobotTrace>,
    /// `degree_series`.
    pub degrees: Option<DegreeSeries>,
    /// `trace_every`.
    pub digest: Option<TraceDigest>,
}

impl Recorders {
    /// Calls `f` on every recorder present.
    pub fn each(&mut self, mut f: impl FnMut(&mut dyn Observer)) {
        if let Some(o) = self.timeseries.as_mut() {
            f(o);
        }
        if let Some(o) = self.frames.as_mut() {
            f(o);
        }
        if let Some(o) = self.robot_trace.as_mut() {
            f(o);
        }
        if let Some(o) = self.degrees.as_mut() {
            f(o);
        }
        if let Some(o) = self.digest.as_mut() {
            f(o);
        }
    }

    /// Whether the robot trace wants robot `robot`'s learning events.
    pub fn traces(&self, robot: RobotId) -> bool {
        self.robot_trace.as_ref().is_some_and(|t| t.traces(robot))
    }
}

#[cfg(test)]
mod tests;
