//! Whether an adaptive structure follows the condition (MODEL.md §2.8: few links while
//! transfers are cheap, many while they are costly): per piece of the schedule the
//! time-averaged aimed and realised degree as shares of n - 1, measured from
//! [`SETTLE_STEPS`] after the piece begins; aim flips per robot per 5,000 steps; after each
//! change, the steps until half the team aims the right way.

use forage_comms::Detection;

use forage_core::challenge::Schedule;
use forage_core::measures::{DegreeSample, RobotTraceRow};

/// Steps after a change (and after the start) that the piece averages leave out.
pub const SETTLE_STEPS: u64 = 1500;

/// Sums of one piece's window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PieceTrack {
    /// Sum over sampled steps of the mean aimed degree / (n - 1).
    pub aimed: f64,
    /// Sum over sampled steps of the mean realised degree / (n - 1).
    pub realised: f64,
    /// Steps sampled.
    pub samples: u64,
}

/// One change of the schedule and how fast the team turned to it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChangeTrack {
    /// The direction of the change (a rise of the delay: aim high).
    pub direction: Option<Detection>,
    /// Per episode: steps from the change until at least half the team aims right (high
    /// after a rise, low after a fall); `None` when that never happened before the next
    /// change or the end.
    pub half_right: Vec<Option<u64>>,
}

/// Tracking over a set of episodes of one schedule.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracking {
    /// Per piece of the schedule.
    pub pieces: Vec<PieceTrack>,
    /// Per change of the schedule.
    pub changes: Vec<ChangeTrack>,
    /// Changes of aim (high <-> low) seen in the robot traces.
    pub flips: u64,
    /// Robot-steps observed (the denominator of the flip rate).
    pub robot_steps: u64,
}

impl Tracking {
    /// Adds one episode: its degree series (one sample per step), its robot trace (every
    /// robot, every learning event, in step order), team size and schedule.
    pub fn add(
        &mut self,
        series: &[DegreeSample],
        trace: &[RobotTraceRow],
        robots: u32,
        schedule: &Schedule,
    ) {
        let pieces = &schedule.pieces;
        let end = series.len() as u64;
        if self.pieces.len() < pieces.len() {
            self.pieces.resize(pieces.len(), PieceTrack::default());
        }
        if self.changes.len() + 1 < pieces.len() {
            self.changes
                .resize(pieces.len() - 1, ChangeTrack::default());
        }
        let span = f64::from(robots.saturating_sub(1).max(1));
        for (k, &(start, _)) in pieces.iter().enumerate() {
            let stop = pieces.get(k + 1).map_or(end, |p| p.0).min(end);
            let from = (start + SETTLE_STEPS).min(stop);
            let p = &mut self.pieces[k];
            for s in &series[from as usize..stop as usize] {
                p.aimed += f64::from(s.aimed) / span;
                p.realised += f64::from(s.realised) / span;
                p.samples += 1;
            }
            if k == 0 {
                continue;
            }
            let dir = if pieces[k].1 > pieces[k - 1].1 {
                Detection::Up
            } else {
                Detection::Down
            };
            let right = |s: &DegreeSample| match dir {
                Detection::Up => s.aims_high >= 0.5,
                Detection::Down => s.aims_low >= 0.5,
            };
            let first = series
                .get(start.min(end) as usize..stop as usize)
                .and_then(|w| w.iter().position(right))
                .map(|i| i as u64);
            let c = &mut self.changes[k - 1];
            c.direction = Some(dir);
            c.half_right.push(first);
        }
        let mut last: Vec<Option<u32>> = vec![None; robots as usize];
        for row in trace {
            let (Some(aim), Some(prev)) = (row.aimed_degree, last.get_mut(row.robot.index()))
            else {
                continue;
            };
            if prev.is_some_and(|p| p != aim) {
                self.flips += 1;
            }
            *prev = Some(aim);
        }
        self.robot_steps += u64::from(robots) * end;
    }

    /// Per piece: (mean aimed share, mean realised share) of n - 1; 0 for an empty window.
    pub fn piece_means(&self) -> Vec<(f64, f64)> {
        self.pieces
            .iter()
            .map(|p| {
                if p.samples == 0 {
                    (0.0, 0.0)
                } else {
                    let n = p.samples as f64;
                    (p.aimed / n, p.realised / n)
                }
            })
            .collect()
    }

    /// Aim flips per robot per 5,000 steps.
    pub fn flips_per_robot_per_5000(&self) -> f64 {
        if self.robot_steps == 0 {
            0.0
        } else {
            self.flips as f64 * 5000.0 / self.robot_steps as f64
        }
    }
}

impl ChangeTrack {
    /// The median steps until half the team aims right, counting an episode that never got
    /// there as infinitely late (`None` when more than half never did).
    pub fn median_half_right(&self) -> Option<u64> {
        let mut v: Vec<u64> = self
            .half_right
            .iter()
            .map(|x| x.unwrap_or(u64::MAX))
            .collect();
        v.sort_unstable();
        let m = *v.get(v.len().checked_sub(1)? / 2)?;
        (m != u64::MAX).then_some(m)
    }

    /// Share of episodes in which half the team aimed right within `steps` of the change.
    pub fn share_within(&self, steps: u64) -> f64 {
        if self.half_right.is_empty() {
            return 0.0;
        }
        let k = self
            .half_right
            .iter()
            .filter(|x| x.is_some_and(|s| s <= steps))
            .count();
        k as f64 / self.half_right.len() as f64
    }
}

#[cfg(test)]
mod tests;
