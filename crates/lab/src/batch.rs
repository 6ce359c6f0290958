//! Running many episodes in parallel (rayon): results come back in the order of the inputs,
//! and each episode depends on its own seed only, so the thread count changes nothing.
//! Observers can watch every episode of a batch or a sweep: a factory makes each episode's own
//! (on the worker thread that runs it), and observing does not change the run.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::LabError;
use crate::folder::grid::SweepKey;
use forage_core::Observer;
use forage_core::episode::{Episode, EpisodeConfig, EpisodeResult};

/// Makes the observers of one episode, given what identifies it (its index in a batch, its
/// key in a sweep) and its configuration; called on the worker thread that runs it.
pub type ObserverFactory<'a, K> = dyn Fn(&K, &EpisodeConfig) -> Vec<Box<dyn Observer>> + Sync + 'a;

/// Runs `cfg` with the observers `observe` makes for `id`.
fn run_observed<K>(
    id: &K,
    cfg: EpisodeConfig,
    observe: Option<&ObserverFactory<'_, K>>,
) -> Result<EpisodeResult, LabError> {
    let mut mine = observe.map_or_else(Vec::new, |f| f(id, &cfg));
    let mut refs: Vec<&mut dyn Observer> = mine.iter_mut().map(|o| &mut **o as _).collect();
    Ok(Episode::new(cfg)?.run_with(&mut refs))
}

/// Runs `work` on `jobs` threads (0: rayon's global pool, all cores).
fn on_threads<T: Send>(
    jobs: usize,
    work: impl FnOnce() -> Result<T, LabError> + Send,
) -> Result<T, LabError> {
    crate::limits::check_jobs(jobs)?;
    if jobs == 0 {
        return work();
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| LabError::Threads(e.to_string()))?
        .install(work)
}

/// Runs every configuration with the observers `observe` makes for each (by its index), on
/// `jobs` threads; results in the order of the inputs.
pub fn run_all_observed(
    configs: Vec<EpisodeConfig>,
    jobs: usize,
    observe: &ObserverFactory<'_, usize>,
) -> Result<Vec<EpisodeResult>, LabError> {
    on_threads(jobs, || {
        configs
            .into_par_iter()
            .enumerate()
            .map(|(i, c)| run_observed(&i, c, Some(observe)))
            .collect()
    })
}

/// Runs the episodes of a sweep on `jobs` threads (0 = all cores), each with the observers
/// `observe` makes for its key, calling `done` as each one finishes (from the worker thread).
/// Stops at the first error.
pub fn run_streaming<F>(
    episodes: impl IntoParallelIterator<Item = (SweepKey, EpisodeConfig)> + Send,
    jobs: usize,
    observe: Option<&ObserverFactory<'_, SweepKey>>,
    done: F,
) -> Result<(), LabError>
where
    F: Fn(&SweepKey, &EpisodeResult) + Sync,
{
    run_streaming_while(episodes, jobs, observe, &|| true, done)
}

/// [`run_streaming`], starting an episode only while `go()` holds: once it turns false (an
/// interrupt), the episodes running finish and are handed to `done`, the rest never start.
/// `episodes` may be a list, or a folder's pending episodes made one at a time on the threads
/// that run them (`Episodes::par_iter`).
pub fn run_streaming_while<F>(
    episodes: impl IntoParallelIterator<Item = (SweepKey, EpisodeConfig)> + Send,
    jobs: usize,
    observe: Option<&ObserverFactory<'_, SweepKey>>,
    go: &(dyn Fn() -> bool + Sync),
    done: F,
) -> Result<(), LabError>
where
    F: Fn(&SweepKey, &EpisodeResult) + Sync,
{
    on_threads(jobs, || {
        episodes
            .into_par_iter()
            .try_for_each(|(key, cfg)| -> Result<(), LabError> {
                if !go() {
                    return Ok(());
                }
                let r = run_observed(&key, cfg, observe)?;
                done(&key, &r);
                Ok(())
            })
    })
}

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
    let finished = AtomicUsize::new(0);
    on_threads(jobs, || {
        configs
            .into_par_iter()
            .map(|c| {
                let r = Episode::new(c)?.run();
                done(finished.fetch_add(1, Ordering::Relaxed) + 1);
                Ok(r)
            })
            .collect()
    })
}

/// [`run_all_with`], starting an episode only while `go()` holds; `None` when it stopped
/// before every episode ran (an interrupt).
pub fn run_all_while<F>(
    configs: Vec<EpisodeConfig>,
    jobs: usize,
    go: &(dyn Fn() -> bool + Sync),
    done: F,
) -> Result<Option<Vec<EpisodeResult>>, LabError>
where
    F: Fn(usize) + Sync,
{
    let finished = AtomicUsize::new(0);
    let results: Vec<Option<EpisodeResult>> = on_threads(jobs, || {
        configs
            .into_par_iter()
            .map(|c| {
                if !go() {
                    return Ok(None);
                }
                let r = Episode::new(c)?.run();
                done(finished.fetch_add(1, Ordering::Relaxed) + 1);
                Ok(Some(r))
            })
            .collect()
    })?;
    Ok(results.into_iter().collect())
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

#[cfg(test)]
mod observer_tests {
    use std::collections::BTreeMap;
    use std::sync::{Arc, Mutex};

    use forage_core::{Observer, StepView};

    use super::*;

    /// Counts the steps it sees into a shared map under its episode's name.
    struct Steps {
        name: String,
        n: u64,
        into: Arc<Mutex<BTreeMap<String, u64>>>,
    }

    impl Observer for Steps {
        fn on_step(&mut self, _view: &StepView<'_>) {
            self.n += 1;
        }
        fn on_finish(&mut self, _view: &StepView<'_>) {
            if let Ok(mut m) = self.into.lock() {
                m.insert(self.name.clone(), self.n);
            }
        }
    }

    fn configs() -> Vec<EpisodeConfig> {
        (1..=3)
            .map(|seed| {
                let sc = forage_core::Scenario::load("partition-small", &[]).expect("scenario");
                let mut c = EpisodeConfig::new(
                    sc,
                    "m-agu"
                        .parse::<forage_core::StrategySpec>()
                        .expect("strategy"),
                    "constant-short",
                    seed,
                );
                c.steps = Some(100 * seed);
                c
            })
            .collect()
    }

    /// Each episode of a batch gets its own observers, which see all its steps; the results
    /// are those of the batch without them.
    #[test]
    fn a_batch_gives_each_episode_its_observers_and_they_change_nothing() {
        let seen = Arc::new(Mutex::new(BTreeMap::new()));
        let observe: &ObserverFactory<'_, usize> = &|i, _| {
            vec![Box::new(Steps {
                name: i.to_string(),
                n: 0,
                into: Arc::clone(&seen),
            })]
        };
        let watched = run_all_observed(configs(), 2, observe).expect("batch");
        let plain = run_all(configs(), 1).expect("batch");
        let m = seen.lock().expect("lock");
        assert_eq!(
            m.iter().map(|(k, v)| (k.as_str(), *v)).collect::<Vec<_>>(),
            [("0", 100), ("1", 200), ("2", 300)]
        );
        for (a, b) in watched.iter().zip(&plain) {
            assert_eq!(a.trace_digest, b.trace_digest);
            assert_eq!(a.summary.delivered, b.summary.delivered);
        }
    }
}
