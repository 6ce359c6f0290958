//! Running many episodes in parallel (rayon): results come back in the order of the inputs,
//! and each episode depends on its own seed only, so the thread count changes nothing.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::LabError;
use forage_core::episode::{Episode, EpisodeConfig, EpisodeResult};

/// Runs every configuration; `jobs` worker threads (0 = all cores).
pub fn run_all(configs: Vec<EpisodeConfig>, jobs: usize) -> Result<Vec<EpisodeResult>, LabError> {
    run_all_with(configs, jobs, |_| {})
}

/// [`run_all`], calling `done(n)` (from a worker thread) as the n-th episode finishes.
pub fn run_all_with<F>(
    configs: Vec<EpisodeConfig>,
    jobs: usize,
    done: F,
) -> Result<Vec<EpisodeResult>, LabError>
where
    F: Fn(usize) + Sync,
{
    crate::limits::check_jobs(jobs)?;
    let finished = AtomicUsize::new(0);
    let work = || -> Result<Vec<EpisodeResult>, LabError> {
        configs
            .into_par_iter()
            .map(|c| {
                let r = Episode::new(c)?.run();
                done(finished.fetch_add(1, Ordering::Relaxed) + 1);
                Ok(r)
            })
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
