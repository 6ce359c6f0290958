//! The diminishing-returns curves of MODEL.md §3.5 (Fig. 22 of the thesis): from the objects
//! delivered per period by r robots in each replicate, f(r) (mean objects per period over the
//! periods from `first_period` on), the marginal utility s(r) = f(r) - f(r - 1), both with
//! their standard errors over replicates; the concavity check, the optimal team size at a level
//! and the inflection.
//!
//! The same statistics serve any curve of "performance against team size": a region alone at
//! a production rate ([`CurveKey::Rate`]) or any other scenario ([`CurveKey::Label`]), e.g. a
//! partition scenario whose measure is the objects delivered per episode (give each replicate
//! one "period", the episode's total, and `first_period` = 1: f is then delivered per episode
//! and s the marginal delivered per robot added).
//!
//! Standard errors: SE_f(r) = sd / sqrt(n) over the n replicates at r (sd with n - 1). Replicates
//! at different team sizes are separate episodes, so the f(r) are independent:
//! SE_s(r) = sqrt(SE_f(r)² + SE_f(r - 1)²), with f(0) = 0 exactly (SE_f(0) = 0).

use std::collections::BTreeMap;
use std::fmt;

use crate::error::LabError;

/// Which curve: a region's production rate, or a label for any other scenario. Curves are
/// ordered rates first (by rate), then labels (by text).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CurveKey {
    /// One region alone at production rate Op_i, in percent (20 = 20%: MODEL.md §3.2).
    Rate(u32),
    /// Any other curve, named by its label (e.g. `partition-small delivered per episode`).
    Label(String),
}

impl CurveKey {
    /// The key as a curves CSV writes it: (`kind`, `curve`), `("rate", "20")` or
    /// `("label", text)`.
    pub fn csv_fields(&self) -> (&'static str, String) {
        match self {
            CurveKey::Rate(r) => ("rate", r.to_string()),
            CurveKey::Label(l) => ("label", l.clone()),
        }
    }
}

impl fmt::Display for CurveKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CurveKey::Rate(r) => write!(f, "rate {r}%"),
            CurveKey::Label(l) => f.write_str(l),
        }
    }
}

/// The raw material of the curves: per (curve, team size), the objects delivered per period
/// in each replicate (for the thesis, 10 periods of 1,000 steps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PeriodCounts {
    cells: BTreeMap<CurveKey, BTreeMap<u32, Vec<Vec<u64>>>>,
}

impl PeriodCounts {
    /// No replicates yet.
    pub fn new() -> PeriodCounts {
        PeriodCounts::default()
    }

    /// Adds one replicate of `robots` robots on curve `key`: the objects delivered in each
    /// period, in period order (period 1 first).
    pub fn add(&mut self, key: CurveKey, robots: u32, periods: Vec<u64>) {
        self.cells
            .entry(key)
            .or_default()
            .entry(robots)
            .or_default()
            .push(periods);
    }

    /// The replicates added for (`key`, `robots`), in the order they were added.
    pub fn replicates(&self, key: &CurveKey, robots: u32) -> &[Vec<u64>] {
        self.cells
            .get(key)
            .and_then(|c| c.get(&robots))
            .map_or(&[], Vec::as_slice)
    }
}

/// One team size of a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// Team size r (at least 1).
    pub robots: u32,
    /// f(r): the mean over replicates of the objects per period.
    pub f_mean: f64,
    /// The standard error of `f_mean` (sd / sqrt(n)).
    pub f_se: f64,
    /// s(r) = f(r) - f(r - 1), with f(0) = 0.
    pub s_mean: f64,
    /// The standard error of `s_mean`: sqrt(SE_f(r)² + SE_f(r - 1)²) (module docs).
    pub s_se: f64,
    /// Replicates at this team size.
    pub n: usize,
}

/// A rise of the marginal utility that breaks concavity: s(r + 1) > s(r) + 2 SE.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bump {
    /// The r at which s(r + 1) rises above s(r).
    pub robots: u32,
    /// s(r + 1) - s(r).
    pub rise: f64,
    /// Its standard error, sqrt(SE_f(r + 1)² + 4 SE_f(r)² + SE_f(r - 1)²): the rise is the
    /// second difference f(r + 1) - 2 f(r) + f(r - 1) of independent means (s(r + 1) and s(r)
    /// share f(r), so their SEs do not add in quadrature).
    pub se: f64,
}

/// One curve: its key and its points for team sizes 1, 2, ..., R in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Which curve.
    pub key: CurveKey,
    /// The points, `points[i].robots == i + 1`.
    pub points: Vec<CurvePoint>,
}

/// Every curve of an analysis, ordered by key.
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// The first period averaged into f (1-based; MODEL.md §3.5 uses 2: periods 2..=10).
    pub first_period: usize,
    /// The curves, ordered by key, one per key.
    pub curves: Vec<Curve>,
}

impl Curves {
    /// The curve of `key`.
    pub fn get(&self, key: &CurveKey) -> Option<&Curve> {
        self.curves.iter().find(|c| &c.key == key)
    }
}

impl Curve {
    /// A curve from f(r) for r = 1, 2, ...: each (f_mean, f_se, n) in team-size order; s and
    /// its SE are computed (module docs).
    pub fn from_f(key: CurveKey, f: &[(f64, f64, usize)]) -> Curve {
        let mut points = Vec::with_capacity(f.len());
        let (mut prev_mean, mut prev_se) = (0.0, 0.0);
        for (i, &(f_mean, f_se, n)) in f.iter().enumerate() {
            points.push(CurvePoint {
                robots: u32::try_from(i + 1).unwrap_or(u32::MAX),
                f_mean,
                f_se,
                s_mean: f_mean - prev_mean,
                s_se: libm::hypot(f_se, prev_se),
                n,
            });
            (prev_mean, prev_se) = (f_mean, f_se);
        }
        Curve { key, points }
    }

    /// The point of team size `robots`.
    pub fn point(&self, robots: u32) -> Option<&CurvePoint> {
        let i = usize::try_from(robots).ok()?.checked_sub(1)?;
        self.points.get(i)
    }

    /// The largest team size of the curve (0 when it has no points).
    pub fn max_robots(&self) -> u32 {
        self.points.last().map_or(0, |p| p.robots)
    }

    /// Every r where s(r + 1) > s(r) + 2 SE, SE that of the difference ([`Bump::se`]), in
    /// increasing r. Empty for a curve concave within error.
    pub fn concavity_exceptions(&self) -> Vec<Bump> {
        let se_f = |i: usize| self.points.get(i).map_or(0.0, |p| p.f_se);
        let mut out = Vec::new();
        for (i, w) in self.points.windows(2).enumerate() {
            let (here, next) = (&w[0], &w[1]);
            let rise = next.s_mean - here.s_mean;
            let below = if i == 0 { 0.0 } else { se_f(i - 1) };
            let se =
                libm::sqrt(next.f_se * next.f_se + 4.0 * here.f_se * here.f_se + below * below);
            if rise > 2.0 * se {
                out.push(Bump {
                    robots: here.robots,
                    rise,
                    se,
                });
            }
        }
        out
    }

    /// The optimal team size at `level` (objects per period; MODEL.md's default 1.0): the
    /// largest r with s(r) >= `level`, or `None` when no s(r) reaches it.
    pub fn optimal_size(&self, level: f64) -> Option<u32> {
        self.points
            .iter()
            .rev()
            .find(|p| p.s_mean >= level)
            .map(|p| p.robots)
    }

    /// The inflection: the r of the largest s(r) (the smallest such r on ties), or `None` for
    /// a curve without points.
    pub fn inflection(&self) -> Option<u32> {
        let mut best: Option<&CurvePoint> = None;
        for p in &self.points {
            if best.is_none_or(|b| p.s_mean > b.s_mean) {
                best = Some(p);
            }
        }
        best.map(|p| p.robots)
    }
}

/// Checks a level for the optimal team size: a finite number (objects per period).
pub fn check_level(level: f64) -> Result<(), LabError> {
    if level.is_finite() {
        return Ok(());
    }
    Err(invalid(
        "level",
        format!("= {level} is not a finite number"),
        "a finite number of objects per period, e.g. 1.0",
    ))
}

fn invalid(key: &'static str, message: String, allowed: &str) -> LabError {
    LabError::invalid(key, message, allowed)
}

/// The curves of `counts`: for each replicate, the mean of its periods `first_period..` (1-based,
/// so 2 drops the first period as MODEL.md §3.5 does); then per team size the mean over
/// replicates, its SE, and s with its SE (module docs).
///
/// Refused ([`LabError::Invalid`]): no replicates; `first_period` 0; a replicate with no period
/// from `first_period` on, or with another number of periods than the first replicate (one
/// design for all); a curve whose team sizes are not 1, 2, ..., R (s(r) needs f(r - 1)); fewer
/// than 2 replicates at a team size (no standard error).
pub fn curves(counts: &PeriodCounts, first_period: usize) -> Result<Curves, LabError> {
    if first_period == 0 {
        return Err(invalid(
            "first_period",
            "= 0 (periods are counted from 1)".into(),
            "1 to the number of periods",
        ));
    }
    let periods = counts
        .cells
        .values()
        .flat_map(BTreeMap::values)
        .flatten()
        .map(Vec::len)
        .next()
        .ok_or_else(|| invalid("replicates", "are none".into(), "at least 2 per team size"))?;
    if periods < first_period {
        return Err(invalid(
            "first_period",
            format!("= {first_period}, but the replicates have {periods} periods"),
            "1 to the number of periods",
        ));
    }
    let mut out = Vec::with_capacity(counts.cells.len());
    for (key, sizes) in &counts.cells {
        let mut f = Vec::with_capacity(sizes.len());
        for (i, (&robots, reps)) in sizes.iter().enumerate() {
            if usize::try_from(robots).ok() != Some(i + 1) {
                return Err(invalid(
                    "robots",
                    format!("of {key}: team size {robots} where {} was expected", i + 1),
                    "team sizes 1, 2, ..., R with none missing",
                ));
            }
            if reps.len() < 2 {
                return Err(invalid(
                    "replicates",
                    format!(
                        "of {key} at {robots} robots: {} (no standard error)",
                        reps.len()
                    ),
                    "at least 2 per team size",
                ));
            }
            let mut means = Vec::with_capacity(reps.len());
            for (rep, p) in reps.iter().enumerate() {
                if p.len() != periods {
                    return Err(invalid(
                        "replicates",
                        format!(
                            "of {key} at {robots} robots: replicate {rep} has {} periods, the first replicate {periods}",
                            p.len()
                        ),
                        "the same number of periods in every replicate",
                    ));
                }
                let used = &p[first_period - 1..];
                let total: u128 = used.iter().map(|&x| u128::from(x)).sum();
                means.push(total as f64 / used.len() as f64);
            }
            let (mean, se) = mean_se(&means);
            f.push((mean, se, reps.len()));
        }
        out.push(Curve::from_f(key.clone(), &f));
    }
    Ok(Curves {
        first_period,
        curves: out,
    })
}

/// Mean and standard error (sd with n - 1, over sqrt(n)) of at least two values (two-pass).
fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let ss: f64 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
    (mean, libm::sqrt(ss / (n - 1.0) / n))
}

#[cfg(test)]
mod tests;
