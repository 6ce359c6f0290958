//! Detection quality of the Gama filter (MODEL.md §2.8): after each change of the cache delay,
//! the share of robots that detect it, in the right direction, within their next K learning
//! events; under constant delays, false detections per robot per 5,000 steps.

use forage_comms::Detection;

use crate::challenge::Schedule;
use crate::measures::RobotTraceRow;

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
    /// Learning events until the detection, summed over detected cases.
    pub events_to_detection: u64,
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
    /// False detections per robot per 5,000 steps.
    pub fn false_per_robot_per_5000(&self) -> f64 {
        if self.quiet_robot_steps == 0 {
            0.0
        } else {
            self.false_detections as f64 * 5000.0 / self.quiet_robot_steps as f64
        }
    }

    /// Adds one episode: its robots' traces (all robots, every learning event), its schedule.
    /// A change's window for a robot closes after `window` of its learning events; a detection
    /// counts as false when it falls in no window, or is the wrong direction.
    pub fn add(
        &mut self,
        trace: &[RobotTraceRow],
        robots: u32,
        steps: u64,
        schedule: &Schedule,
        window: usize,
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
        for robot in 0..robots {
            let events: Vec<&RobotTraceRow> = trace.iter().filter(|r| r.robot == robot).collect();
            let mut in_window = vec![false; events.len()];
            let mut window_steps = 0u64;
            for &(at, dir) in &changes {
                let after: Vec<usize> = (0..events.len())
                    .filter(|&i| events[i].step >= at)
                    .take(window)
                    .collect();
                match dir {
                    Detection::Up => self.up_cases += 1,
                    Detection::Down => self.down_cases += 1,
                }
                if let Some(&last) = after.last() {
                    window_steps += events[last].step - at + 1;
                }
                let mut found = false;
                for (k, &i) in after.iter().enumerate() {
                    in_window[i] = true;
                    if !found && events[i].detection == Some(dir) {
                        found = true;
                        self.events_to_detection += k as u64 + 1;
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

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}
