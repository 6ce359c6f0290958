//! `forage-cli borda` (the ranking recomputed from an `episodes.csv`) and `forage-cli merge`
//! (shard folders of one sweep, of either kind, joined into one).

use std::path::PathBuf;

use clap::Args;
use forage_lab::partition::borda_files::borda_of_file;
use forage_lab::sweep::merge_any;

/// Arguments of `borda`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct BordaArgs {
    /// An episodes.csv written by `forage-cli sweep` (finished or partial).
    episodes: PathBuf,
    /// Bootstrap resamples.
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Borda points by rank.
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
}

/// Arguments of `merge`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MergeArgs {
    /// Shard folders of one sweep.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Folder of the merged sweep.
    #[arg(long)]
    out: PathBuf,
    /// Bootstrap resamples.
    #[arg(long, default_value_t = 1000)]
    bootstrap: usize,
    /// Borda points by rank.
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<f64>>,
}

/// Runs `borda`.
pub fn run_borda(a: BordaArgs) -> anyhow::Result<()> {
    let md = borda_of_file(&a.episodes, a.bootstrap, a.points.as_deref())?;
    crate::output::emit(&md)?;
    Ok(())
}

/// Runs `merge`.
pub fn run_merge(a: MergeArgs) -> anyhow::Result<()> {
    let msg = merge_any(&a.dirs, &a.out, a.bootstrap, a.points.as_deref())?;
    crate::output::emit(&msg)?;
    Ok(())
}
