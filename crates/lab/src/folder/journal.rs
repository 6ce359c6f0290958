//! What defines a sweep's result beyond its grid, recorded when its folder is made
//! (`journal.json`, beside `grid.json`), and the checks a resume makes against it.
//!
//! Recorded: the shard, the Borda points and bootstrap resamples of the ranking, the
//! scenario text the sweep runs (its source, its hash, and a copy, `scenario.source.toml`)
//! and, for the task-allocation comparison, the curves its distances are measured against
//! (source, hash, and a copy, `curves.source.csv`). A resume runs from the recorded copies and
//! ranks with the recorded values; a value given again must agree, and a scenario or curves
//! file edited since the sweep began is refused, naming what differs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::LabError;

/// The journal's file name in a sweep folder.
pub const JOURNAL: &str = "journal.json";

/// The copy of the scenario text a sweep runs.
pub const SCENARIO_COPY: &str = "scenario.source.toml";

/// The copy of the curves an allocation sweep measures against.
pub const CURVES_COPY: &str = "curves.source.csv";

/// How the finished sweep is ranked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ranking {
    /// Bootstrap resamples of the winner's share.
    pub bootstrap: usize,
    /// Borda points by rank (the thesis's for the number of candidates when `None`).
    pub points: Option<Vec<f64>>,
}

impl Default for Ranking {
    fn default() -> Ranking {
        Ranking {
            bootstrap: 1000,
            points: None,
        }
    }
}

/// The journal format this version writes: 2 adds `grid_hash` and the per-row digests
/// (`digests.csv`); a version-1 folder is upgraded when it is resumed.
pub const VERSION: u32 = 2;

/// The journal of one sweep folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Journal {
    /// Format version ([`VERSION`]; 1 for a folder of an older forage, upgraded on resume).
    pub version: u32,
    /// The shard `[K, N]` this folder runs, or none.
    pub shard: Option<(usize, usize)>,
    /// How it is ranked.
    pub ranking: Ranking,
    /// The scenario's source as the grid names it resolved (`built-in:NAME` or the file).
    pub scenario_source: String,
    /// FNV-1a hash of the scenario text, `fnv1a64:` and 16 hex digits.
    pub scenario_hash: String,
    /// The curves' source (`built-in:allocation-curves` or the file), for a grid that has
    /// them (the task-allocation comparison); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curves_source: Option<String>,
    /// FNV-1a hash of the curves text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curves_hash: Option<String>,
    /// FNV-1a hash of `grid.json`'s text as the folder was made (version 2): an edit of the
    /// grid is named, never run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid_hash: Option<String>,
}

/// The digest of one result row (its fields, as written): what `digests.csv` records of
/// each row of `episodes.csv`, and what `sweep --verify` checks.
pub fn row_digest<S: AsRef<str>>(fields: impl IntoIterator<Item = S>) -> String {
    let mut text = String::new();
    for (i, f) in fields.into_iter().enumerate() {
        if i > 0 {
            text.push('\u{1f}');
        }
        text.push_str(f.as_ref());
    }
    text_hash(&text)
}

/// Whether `h` has the form of a [`text_hash`].
fn is_hash(h: &str) -> bool {
    h.strip_prefix("fnv1a64:")
        .is_some_and(|x| x.len() == 16 && x.bytes().all(|b| b.is_ascii_hexdigit()))
}

/// The hash the journal records of a text.
pub fn text_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// What a resume was asked with; each value given must agree with the journal.
#[derive(Clone, Debug, Default)]
pub struct ResumeRequest<'a> {
    /// The shard given again.
    pub shard: Option<(usize, usize)>,
    /// An output folder given beside the folder resumed.
    pub out: Option<&'a Path>,
    /// Bootstrap resamples given again.
    pub bootstrap: Option<usize>,
    /// Borda points given again.
    pub points: Option<&'a [f64]>,
    /// A curves file given again (the task-allocation comparison).
    pub curves: Option<&'a Path>,
}

fn differs(key: &'static str, given: String, recorded: String) -> LabError {
    LabError::invalid(
        key,
        format!("= {given} differs from the {recorded} this sweep folder was made with"),
        format!("{recorded} (the recorded value), or leave it out"),
    )
}

/// Refuses a resume whose `key`'s file (`source`, unless built in) is still there and no
/// longer holds the text of `hash`.
fn edited(key: &'static str, source: &str, hash: &str, copy: &str) -> Result<(), LabError> {
    let file = Path::new(source);
    if !source.starts_with("built-in:")
        && file.is_file()
        && let Ok(text) = forage_core::files::read_text(file, forage_core::files::TABLE_CAP)
        && text_hash(&text) != hash
    {
        return Err(LabError::invalid(
            key,
            format!(
                "file {} was edited since the sweep began (hash {hash} then, {} now)",
                file.display(),
                text_hash(&text)
            ),
            format!("the file as it was (a copy is {copy} in the sweep folder), or a new sweep"),
        ));
    }
    Ok(())
}

fn shard_text(s: Option<(usize, usize)>) -> String {
    s.map_or_else(|| "no shard".to_string(), |(k, n)| format!("{k}/{n}"))
}

impl Journal {
    /// Reads the journal of the folder `dir` and checks every value in it: the version (1 or
    /// 2), the shard (1 <= K <= N), the ranking (as `--bootstrap` and `--points` are checked),
    /// the hashes' form. A journal that fails is refused, naming its file and key.
    pub fn read(dir: &Path) -> Result<Journal, LabError> {
        let p = dir.join(JOURNAL);
        let text = match forage_core::files::read_text(&p, forage_core::files::TEXT_CAP) {
            Ok(t) => t,
            Err(forage_core::files::ReadError::NotFound) => {
                return Err(LabError::folder(
                    &p,
                    "missing: the folder was made by an older forage or is not a sweep folder; \
                     start the sweep again in a new folder",
                ));
            }
            Err(e) => return Err(LabError::read(&p, e)),
        };
        let j: Journal = serde_json::from_str(&text)
            .map_err(|e| LabError::folder(&p, format!("not a forage journal: {e}")))?;
        j.check(&p)?;
        Ok(j)
    }

    /// The checks of [`Journal::read`] (`p` names the file in errors).
    pub fn check(&self, p: &Path) -> Result<(), LabError> {
        let bad = |key: &str, why: String| {
            LabError::folder(
                p,
                format!("`{key}` {why}; the folder was altered or is not this forage's"),
            )
        };
        if self.version != 1 && self.version != VERSION {
            return Err(bad(
                "version",
                format!(
                    "= {} is not a version this forage reads (1 or {VERSION})",
                    self.version
                ),
            ));
        }
        if let Some((k, n)) = self.shard
            && (n == 0 || k == 0 || k > n || n > crate::limits::MAX_GRID_EPISODES)
        {
            return Err(bad(
                "shard",
                format!(
                    "= [{k}, {n}] is not K/N with 1 <= K <= N <= {}",
                    crate::limits::MAX_GRID_EPISODES
                ),
            ));
        }
        crate::limits::check_bootstrap(self.ranking.bootstrap)
            .map_err(|e| bad("ranking.bootstrap", format!("is refused: {e}")))?;
        crate::limits::check_points(self.ranking.points.as_deref())
            .map_err(|e| bad("ranking.points", format!("is refused: {e}")))?;
        for (key, h) in [
            ("scenario_hash", Some(&self.scenario_hash)),
            ("curves_hash", self.curves_hash.as_ref()),
            ("grid_hash", self.grid_hash.as_ref()),
        ] {
            if let Some(h) = h
                && !is_hash(h)
            {
                return Err(bad(
                    key,
                    format!("= {h:?} is not a hash this forage writes"),
                ));
            }
        }
        if self.curves_source.is_some() != self.curves_hash.is_some() {
            return Err(bad(
                "curves_hash",
                "goes with `curves_source`, and only with it".into(),
            ));
        }
        if self.version == VERSION && self.grid_hash.is_none() {
            return Err(bad(
                "grid_hash",
                format!("is missing from a version-{VERSION} journal"),
            ));
        }
        Ok(())
    }

    /// Checks a resume of the folder `dir` against the journal: every value given must agree,
    /// and a scenario file that is still there must hold the recorded text.
    pub fn check_resume(&self, dir: &Path, req: &ResumeRequest<'_>) -> Result<(), LabError> {
        if let Some(out) = req.out {
            let same = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
            if same(out) != same(dir) {
                return Err(LabError::invalid(
                    "out",
                    format!(
                        "= {} is not the folder resumed ({}); a resume writes into its own folder",
                        out.display(),
                        dir.display()
                    ),
                    "the resumed folder itself, or leave it out",
                ));
            }
        }
        if let Some(s) = req.shard
            && Some(s) != self.shard
        {
            return Err(differs(
                "shard",
                shard_text(Some(s)),
                shard_text(self.shard),
            ));
        }
        if let Some(b) = req.bootstrap
            && b != self.ranking.bootstrap
        {
            return Err(differs(
                "bootstrap",
                b.to_string(),
                self.ranking.bootstrap.to_string(),
            ));
        }
        if let Some(p) = req.points
            && Some(p) != self.ranking.points.as_deref()
        {
            let show = |p: &[f64]| p.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
            let recorded = self
                .ranking
                .points
                .as_deref()
                .map_or_else(|| "default points".to_string(), show);
            return Err(differs("points", show(p), recorded));
        }
        if let Some(c) = req.curves {
            let text = forage_core::files::read_text(c, forage_core::files::TABLE_CAP)
                .map_err(|e| LabError::read(c, e))?;
            let recorded = self.curves_source.as_deref().unwrap_or("no curves");
            if self.curves_hash.as_deref() != Some(text_hash(&text).as_str()) {
                return Err(differs(
                    "curves",
                    format!("{} (hash {})", c.display(), text_hash(&text)),
                    format!(
                        "{recorded} (hash {})",
                        self.curves_hash.as_deref().unwrap_or("none")
                    ),
                ));
            }
        }
        edited(
            "scenario",
            &self.scenario_source,
            &self.scenario_hash,
            SCENARIO_COPY,
        )?;
        if let (Some(source), Some(hash)) = (&self.curves_source, &self.curves_hash) {
            edited("curves", source, hash, CURVES_COPY)?;
        }
        Ok(())
    }
}
