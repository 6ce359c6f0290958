//! Bounds on what a batch or a sweep may ask for, checked before anything is created or
//! allocated. Each error names the option in the library's words (`jobs`, `bootstrap`,
//! `points`, ...); a front end shows it its own way (`--jobs`, `jobs=`).

use crate::error::LabError;

/// Worker threads allowed per available core.
pub const JOBS_PER_CORE: usize = 4;

/// The most bootstrap resamples of a ranking.
pub const MAX_BOOTSTRAP: usize = 100_000;

/// The most replicates per cell of a grid.
pub const MAX_REPS: u64 = 100_000;

/// The most episodes in one grid (each configuration takes a few kilobytes before it runs).
pub const MAX_GRID_EPISODES: usize = 1_000_000;

fn invalid(key: &str, message: String, allowed: String) -> LabError {
    LabError::invalid(key, message, allowed)
}

/// The cores this process may use (1 when unknown).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Checks a thread count (0 = all cores): at most [`JOBS_PER_CORE`] per core.
pub fn check_jobs(jobs: usize) -> Result<(), LabError> {
    let most = JOBS_PER_CORE * cores();
    if jobs > most {
        return Err(invalid(
            "jobs",
            format!(
                "= {jobs} is more than {JOBS_PER_CORE} threads per core ({} cores here)",
                cores()
            ),
            format!("0 (all cores) to {most}"),
        ));
    }
    Ok(())
}

/// Checks a number of bootstrap resamples.
pub fn check_bootstrap(resamples: usize) -> Result<(), LabError> {
    if resamples == 0 || resamples > MAX_BOOTSTRAP {
        return Err(invalid(
            "bootstrap",
            format!("= {resamples} is outside 1 to {MAX_BOOTSTRAP} resamples"),
            format!("1 to {MAX_BOOTSTRAP}"),
        ));
    }
    Ok(())
}

/// Checks Borda points by rank: at least one, every one finite.
pub fn check_points(points: Option<&[f64]>) -> Result<(), LabError> {
    let Some(points) = points else {
        return Ok(());
    };
    if points.is_empty() {
        return Err(invalid(
            "points",
            "is empty".into(),
            "finite numbers by rank, e.g. 4,3,2,0,0".into(),
        ));
    }
    if let Some(p) = points.iter().find(|p| !p.is_finite()) {
        return Err(invalid(
            "points",
            format!("holds {p}"),
            "finite numbers by rank, e.g. 4,3,2,0,0".into(),
        ));
    }
    Ok(())
}

/// The most time-series rows a sweep folder keeps (`timeseries.csv.gz`; at up to about
/// 250 bytes a row, within the 1 GiB a result file may be read back as).
pub const MAX_SERIES_ROWS: u64 = 4_000_000;

/// Checks a sweep's time series: `rows` in all, a row every `every` steps.
pub fn check_series_rows(rows: u64, every: u64) -> Result<(), LabError> {
    if rows > MAX_SERIES_ROWS {
        return Err(invalid(
            "timeseries_every",
            format!(
                "= {every} keeps {rows} time-series rows over the sweep, more than the \
                 {MAX_SERIES_ROWS} a sweep folder holds"
            ),
            format!(
                "at least {} steps between rows, or fewer episodes",
                every.saturating_mul(rows.div_ceil(MAX_SERIES_ROWS))
            ),
        ));
    }
    Ok(())
}

/// Checks a replicate count.
pub fn check_reps(reps: u64) -> Result<(), LabError> {
    if reps == 0 || reps > MAX_REPS {
        return Err(invalid(
            "reps",
            format!("= {reps} is outside 1 to {MAX_REPS} replicates"),
            format!("1 to {MAX_REPS}"),
        ));
    }
    Ok(())
}

/// Checks the size of a grid before its episodes are listed: `cells` configurations per
/// replicate, `reps` replicates.
pub fn check_grid_size(cells: u128, reps: u64) -> Result<(), LabError> {
    let episodes = cells.saturating_mul(u128::from(reps));
    if episodes == 0 {
        return Err(invalid(
            "grid",
            "has no episodes (a list is empty)".into(),
            "at least one value in every list".into(),
        ));
    }
    if episodes > MAX_GRID_EPISODES as u128 {
        return Err(invalid(
            "grid",
            format!(
                "has {episodes} episodes (about {} of configurations before the first runs)",
                forage_core::limits::memory(
                    u64::try_from(episodes)
                        .unwrap_or(u64::MAX)
                        .saturating_mul(4_000)
                )
            ),
            format!("at most {MAX_GRID_EPISODES} episodes; split it into shards or sweeps"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_name_the_option_and_what_is_allowed() {
        let e = check_jobs(100_000).expect_err("jobs");
        assert!(matches!(&e, LabError::Invalid(r) if r.key == "jobs"), "{e}");
        check_jobs(0).expect("all cores");
        check_jobs(JOBS_PER_CORE * cores()).expect("the bound itself");
        for b in [0, MAX_BOOTSTRAP + 1, usize::MAX] {
            assert!(check_bootstrap(b).is_err(), "{b}");
        }
        check_bootstrap(1000).expect("bootstrap");
        assert!(check_points(Some(&[4.0, f64::NAN])).is_err());
        assert!(check_points(Some(&[f64::INFINITY])).is_err());
        assert!(check_points(Some(&[])).is_err());
        check_points(Some(&[3.0, 2.0, 1.0, 0.0])).expect("points");
        check_points(None).expect("default points");
        assert!(check_reps(0).is_err() && check_reps(u64::MAX).is_err());
        assert!(check_grid_size(0, 20).is_err());
        let e = check_grid_size(1_000, u64::MAX)
            .expect_err("huge")
            .to_string();
        assert!(e.contains("grid") && e.contains("at most"), "{e}");
        check_grid_size(75, 20).expect("the default sweep");
    }
}
