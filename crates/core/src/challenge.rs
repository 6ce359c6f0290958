//! Challenges (MODEL.md §2.7): piecewise-constant schedules of the cache delay over an episode.

use crate::error::CoreError;
use crate::scenario::Scenario;

/// The built-in challenge names.
pub const BUILTIN_CHALLENGES: &[&str] = &[
    "constant-short",
    "constant-long",
    "step-up",
    "step-down",
    "reoccurring",
    "reoccurring-sls",
];

/// A cache-delay schedule: (start step, delay) pieces, the first at step 0, starts increasing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// The challenge's name.
    pub name: String,
    /// (start step, delay in steps).
    pub pieces: Vec<(u64, u64)>,
}

impl Schedule {
    /// Builds the schedule of a built-in challenge, or of one written in the scenario file.
    pub fn from_name(name: &str, scenario: &Scenario, steps: u64) -> Result<Schedule, CoreError> {
        let d = &scenario.delays;
        let (short, long) = (d.short, d.long);
        let change = if d.change_step > 0 {
            d.change_step
        } else {
            steps / 2
        };
        let third = steps / 3;
        let pieces = match name {
            "constant-short" => vec![(0, short)],
            "constant-long" => vec![(0, long)],
            "step-up" => vec![(0, short), (change, long)],
            "step-down" => vec![(0, long), (change, short)],
            "reoccurring" => vec![(0, long), (third, short), (2 * third, long)],
            "reoccurring-sls" => vec![(0, short), (third, long), (2 * third, short)],
            other => match scenario.schedules.get(other) {
                Some(s) => s.clone(),
                None => {
                    let mut allowed: Vec<String> = BUILTIN_CHALLENGES
                        .iter()
                        .map(|s| (*s).to_string())
                        .collect();
                    allowed.extend(scenario.schedules.keys().cloned());
                    // The scenario's own challenge was checked when it was loaded: this
                    // one is a run's or a sweep's option.
                    return Err(CoreError::option(
                        "challenge",
                        format!("= {other:?} is not a known challenge"),
                        allowed,
                    ));
                }
            },
        };
        let mut pieces = pieces;
        if pieces.first().map(|p| p.0) != Some(0) {
            let first = pieces.first().map(|p| p.1).unwrap_or(short);
            pieces.insert(0, (0, first));
        }
        Ok(Schedule {
            name: name.to_string(),
            pieces,
        })
    }

    /// The delay in force at `step`.
    pub fn delay_at(&self, step: u64) -> u64 {
        let mut d = self.pieces.first().map(|p| p.1).unwrap_or(0);
        for &(start, delay) in &self.pieces {
            if start <= step {
                d = delay;
            } else {
                break;
            }
        }
        d
    }

    /// The steps at which the delay changes (after step 0).
    pub fn change_steps(&self) -> Vec<u64> {
        self.pieces.iter().skip(1).map(|p| p.0).collect()
    }

    /// Steps each delay holds within an episode of `steps` steps: (delay, steps held).
    pub fn time_shares(&self, steps: u64) -> Vec<(u64, u64)> {
        let mut out = Vec::new();
        for (i, &(start, delay)) in self.pieces.iter().enumerate() {
            let end = self
                .pieces
                .get(i + 1)
                .map(|p| p.0)
                .unwrap_or(steps)
                .min(steps);
            if end > start {
                out.push((delay, end - start));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
