//! Running many episodes in parallel (rayon): results come back in the order of the inputs,
//! and each episode depends on its own seed only, so the thread count changes nothing.

use rayon::prelude::*;

use crate::error::LabError;
use forage_core::episode::{Episode, EpisodeConfig, EpisodeResult};

/// Runs every configuration; `jobs` worker threads (0 = all cores).
pub fn run_all(configs: Vec<EpisodeConfig>, jobs: usize) -> Result<Vec<EpisodeResult>, LabError> {
    crate::limits::check_jobs(jobs)?;
    let work = || -> Result<Vec<EpisodeResult>, LabError> {
        configs
            .into_par_iter()
            .map(|c| Ok(Episode::new(c)?.run()))
            .collect()
    };
    if jobs == 0 {
        return work();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| LabError::Threads(e.to_string()))?;
    pool.install(work)
}

/// Mean and sample standard deviation.
pub fn mean_sd(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (0.0, 0.0);
    }
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    if xs.len() < 2 {
        return (m, 0.0);
    }
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}
