//! A crash at a chosen moment of a sweep, for the kill-and-resume tests: the environment
//! variable `FORAGE_FAULT` (never set in use) makes the process stop at once with exit code
//! [`EXIT`], as a kill would leave it (no destructor runs: the lock file keeps its text and
//! the partial files what was flushed), at a moment named by rows rather than by time, so that
//! the tests are free of chance:
//! - `after-digest:K`: right after the K-th row of this run has its digest on disk, before the
//!   row itself (the torn moment: a digest without its row);
//! - `after-row:K`: right after the K-th row of this run is on disk (digest, row and timing).
//!
//! Any other value is no fault.

use std::sync::OnceLock;

/// Where in the writing of a row the fault may strike.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Point {
    /// The row's digest is written and flushed; the row is not.
    AfterDigest,
    /// The row, its digest and its timing are written and flushed.
    AfterRow,
}

/// The fault asked for, read once.
fn planned() -> Option<(Point, usize)> {
    static PLAN: OnceLock<Option<(Point, usize)>> = OnceLock::new();
    *PLAN.get_or_init(|| {
        let v = std::env::var("FORAGE_FAULT").ok()?;
        let (point, k) = v.split_once(':')?;
        let point = match point {
            "after-digest" => Point::AfterDigest,
            "after-row" => Point::AfterRow,
            _ => return None,
        };
        Some((point, k.parse().ok()?))
    })
}

/// The exit code of a process the fault stopped.
pub const EXIT: i32 = 86;

/// Stops the process if the fault planned is `point` at the `k`-th row (from 1).
pub(crate) fn strike(point: Point, k: usize) {
    if planned() == Some((point, k)) {
        std::process::exit(EXIT);
    }
}
