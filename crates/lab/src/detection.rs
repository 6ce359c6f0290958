//! Detection quality of the Gama filter (MODEL.md §2.8): after each change of the cache delay,
//! the share of robots that detect it, in the right direction, within K learning events;
//! under constant delays, false detections per robot per 5,000 steps.
//!
//! Where the K events are counted from is a [`WindowStart`]: from the change itself, or
//! from the robot's first learning event that carries evidence of the new delay (a cache
//! activity, DC or PC, own or heard, that began at or after the change). The second is the
//! detector's own delay; the first adds the time the swarm takes to produce any evidence,
//! which no detector can shorten.

use forage_comms::Detection;
use forage_decision::Task;

mod tracking;
pub use tracking::{ChangeTrack, PieceTrack, SETTLE_STEPS, Tracking};

use forage_core::RobotId;
use forage_core::challenge::Schedule;
use forage_core::measures::RobotTraceRow;

/// Where a change's window of learning events starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowStart {
    /// At the robot's first learning event at or after the change step.
    Change,
    /// At the robot's first learning event on a cache activity (DC or PC) that began at or
    /// after the change step: the first evidence of the new delay.
    Evidence,
}

/// Whether a learning event is evidence of the cache delay in force since step `since`.
pub fn is_evidence(row: &RobotTraceRow, since: u64) -> bool {
    matches!(row.task, Task::DC | Task::PC) && row.began >= since
}

/// Detection quality over a set of episodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DetectionQuality {
    /// (robot, change) cases after a rise of the delay.
    pub up_cases: u64,
    /// Of those, detected "up" within the window.
    pub up_detected: u64,
    /// Cases after a fall of the delay.
    pub down_cases: u64,
    /// Of those, detected "down" within the window.
    pub down_detected: u64,
    /// Learning events from the window's start to the detection (1 = at its first event),
    /// summed over detected cases.
    pub events_to_detection: u64,
    /// Steps from the change to the detection, summed over detected cases.
    pub steps_to_detection: u64,
    /// Cases in which the robot had a first evidence event before the next change.
    pub evidence_cases: u64,
    /// Learning events from the change to the first evidence event (1 = the first event
    /// after the change is evidence), summed over the cases with evidence.
    pub events_to_evidence: u64,
    /// Cases whose first evidence came within the first `window` events after the change.
    pub evidence_in_first_window: u64,
    /// Detections that were not the first right one inside a window after a change.
    pub false_detections: u64,
    /// Robot-steps observed outside the windows (the denominator of the false rate).
    pub quiet_robot_steps: u64,
}

impl DetectionQuality {
    /// Share of rises detected.
    pub fn up_share(&self) -> f64 {
        ratio(self.up_detected, self.up_cases)
    }
    /// Share of falls detected.
    pub fn down_share(&self) -> f64 {
        ratio(self.down_detected, self.down_cases)
    }
    /// Mean learning events until a detection.
    pub fn mean_events_to_detection(&self) -> f64 {
        ratio(
            self.events_to_detection,
            self.up_detected + self.down_detected,
        )
    }
    /// Mean steps from the change to a detection.
    pub fn mean_steps_to_detection(&self) -> f64 {
        ratio(
            self.steps_to_detection,
            self.up_detected + self.down_detected,
        )
    }
    /// Mean learning events from a change to the first evidence of it.
    pub fn mean_events_to_evidence(&self) -> f64 {
        ratio(self.events_to_evidence, self.evidence_cases)
    }
    /// Share of cases whose first evidence came within the first `window` events after the
    /// change: an upper bound on the share any detector can catch counting from the change.
    pub fn evidence_in_first_window_share(&self) -> f64 {
        ratio(
            self.evidence_in_first_window,
            self.up_cases + self.down_cases,
        )
    }
    /// False detections per robot per 5,000 steps.
    pub fn false_per_robot_per_5000(&self) -> f64 {
        if self.quiet_robot_steps == 0 {
            0.0
        } else {
            self.false_detections as f64 * 5000.0 / self.quiet_robot_steps as f64
        }
    }

    /// Adds one episode: its robots' traces (all robots, every learning event, in step
    /// order), its schedule. A change's window for a robot opens at its first event after
    /// the change and closes `window` events after `start` (the change, or the first
    /// evidence); a detection counts as false when it falls in no window, or is the wrong
    /// direction (repeats of the right one inside the window are not counted as false). A
    /// right detection between the change and the first evidence counts as detected at the
    /// window's first event. Without evidence before the next change, an `Evidence` window is the
    /// events up to that change and the case counts as missed unless detected in it.
    pub fn add(
        &mut self,
        trace: &[RobotTraceRow],
        robots: u32,
        steps: u64,
        schedule: &Schedule,
        window: usize,
        start: WindowStart,
    ) {
        let changes: Vec<(u64, Detection)> = schedule
            .pieces
            .windows(2)
            .map(|w| {
                (
                    w[1].0,
                    if w[1].1 > w[0].1 {
                        Detection::Up
                    } else {
                        Detection::Down
                    },
                )
            })
            .collect();
        for robot in RobotId::all(robots) {
            let events: Vec<&RobotTraceRow> = trace.iter().filter(|r| r.robot == robot).collect();
            let mut in_window = vec![false; events.len()];
            let mut window_steps = 0u64;
            for (c, &(at, dir)) in changes.iter().enumerate() {
                let next = changes.get(c + 1).map_or(u64::MAX, |n| n.0);
                let first = events.partition_point(|e| e.step < at);
                let before_next = events.partition_point(|e| e.step < next);
                match dir {
                    Detection::Up => self.up_cases += 1,
                    Detection::Down => self.down_cases += 1,
                }
                let evidence = (first..before_next).find(|&i| is_evidence(events[i], at));
                if let Some(e) = evidence {
                    self.evidence_cases += 1;
                    self.events_to_evidence += (e - first + 1) as u64;
                    if e - first < window {
                        self.evidence_in_first_window += 1;
                    }
                }
                let from = match start {
                    WindowStart::Change => first,
                    WindowStart::Evidence => evidence.unwrap_or(first),
                };
                let end = match (start, evidence) {
                    (WindowStart::Evidence, None) => before_next,
                    _ => from.saturating_add(window).min(events.len()),
                };
                if end > first {
                    window_steps += events[end - 1].step - at + 1;
                }
                let mut found = false;
                for i in first..end {
                    // A detection against the change's direction stays false.
                    in_window[i] |= events[i].detection.is_none_or(|d| d == dir);
                    if !found && events[i].detection == Some(dir) {
                        found = true;
                        self.events_to_detection += i.saturating_sub(from) as u64 + 1;
                        self.steps_to_detection += events[i].step - at;
                        match dir {
                            Detection::Up => self.up_detected += 1,
                            Detection::Down => self.down_detected += 1,
                        }
                    }
                }
            }
            for (i, e) in events.iter().enumerate() {
                if e.detection.is_some() && !in_window[i] {
                    self.false_detections += 1;
                }
            }
            self.quiet_robot_steps += steps.saturating_sub(window_steps);
        }
    }
}

/// Mean degree aimed for and held, per piece of a schedule, sampled at learning events
/// (the thesis's Fig. 33 read as one number per piece).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DegreeByPiece {
    /// Per piece: (sum of aimed degrees, sum of degrees held, learning events).
    pub pieces: Vec<(f64, f64, u64)>,
}

impl DegreeByPiece {
    /// Adds one episode's trace (gama rows only carry an aimed degree; others are skipped).
    pub fn add(&mut self, trace: &[RobotTraceRow], schedule: &Schedule) {
        if self.pieces.len() < schedule.pieces.len() {
            self.pieces.resize(schedule.pieces.len(), (0.0, 0.0, 0));
        }
        for r in trace {
            let Some(aimed) = r.aimed_degree else {
                continue;
            };
            let k = schedule.pieces.partition_point(|p| p.0 <= r.step).max(1) - 1;
            let p = &mut self.pieces[k];
            p.0 += f64::from(aimed);
            p.1 += r.degree as f64;
            p.2 += 1;
        }
    }

    /// Per piece: (mean aimed degree, mean degree held); 0 for a piece without events.
    pub fn means(&self) -> Vec<(f64, f64)> {
        self.pieces
            .iter()
            .map(|&(a, d, n)| {
                if n == 0 {
                    (0.0, 0.0)
                } else {
                    (a / n as f64, d / n as f64)
                }
            })
            .collect()
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

#[cfg(test)]
mod tests;
