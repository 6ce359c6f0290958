//! The topology sweep of task partitioning (MODEL.md §4): its grid with paired seeds and its
//! rows (`grid`), its episodes made by index (`cells`), the Borda count and report (`borda`,
//! `borda_files`), and what the extra grid dimensions change (`grid_effects`).

pub mod borda;
pub mod borda_files;
pub mod cells;
pub mod grid;
pub mod grid_effects;
pub mod rows;

use std::path::{Path, PathBuf};

use crate::error::LabError;
use crate::folder::{Folder, join};
use crate::plugins::Plugins;
use borda_files::rank_and_write;
use grid::GridSpec;

/// The topology sweep's folder.
pub type SweepFolder = Folder<GridSpec>;

impl SweepFolder {
    /// The same folder with `plugins` to resolve its strategy and topology names (a folder
    /// opened from disk knows only forage's own; a plugin sweep is resumed with its plugins).
    pub fn with_plugins(mut self, plugins: Plugins) -> SweepFolder {
        self.spec.plugins = plugins;
        self
    }
}

impl SweepFolder {
    /// Ranks the finished sweep and writes the Borda files; returns the Markdown.
    pub fn rank(&self, bootstrap: usize, points: Option<&[f64]>) -> Result<String, LabError> {
        rank_and_write(self.dir(), self.spec(), bootstrap, points)
    }

    /// Ranks with the points and resamples the folder was made with.
    pub fn rank_recorded(&self) -> Result<String, LabError> {
        self.write_report()
    }
}

/// Joins the finished shard folders `dirs` of one sweep into the sweep folder `out` and ranks
/// it; returns the Borda Markdown. Refused, before anything is written: a folder given twice,
/// an output that is one of the inputs or already holds a sweep, shards of different grids or
/// journals, a file with a foreign header, a row that is not a cell of the recorded grid
/// (named by file and line), a cell held twice, a shard missing. A failure leaves no output.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
) -> Result<String, LabError> {
    merge_with(dirs, out, bootstrap, points, &Plugins::new())
}

/// [`merge`] of the shards of a sweep that names a user crate's strategies or topologies
/// (`plugins` resolves them, as [`SweepFolder::with_plugins`] does).
pub fn merge_with(
    dirs: &[PathBuf],
    out: &Path,
    bootstrap: usize,
    points: Option<&[f64]>,
    plugins: &Plugins,
) -> Result<String, LabError> {
    crate::limits::check_bootstrap(bootstrap)?;
    crate::limits::check_points(points)?;
    join(
        dirs,
        out,
        |d| Ok(SweepFolder::open(d, None)?.with_plugins(plugins.clone())),
        |merged| rank_and_write(merged.dir(), merged.spec(), bootstrap, points),
    )
}
