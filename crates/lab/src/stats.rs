//! Statistics for comparing strategies: the Student-t distribution (`statrs`), paired and Welch
//! t-tests, and a bootstrap of a Borda winner's stability.

use rand::Rng;
use statrs::distribution::{ContinuousCDF, StudentsT};
use statrs::function::beta::checked_beta_reg;

use forage_core::rng::stream_rng;

/// Stream label of the bootstrap's random generator (see [`bootstrap_share`]).
pub const BOOTSTRAP_STREAM: u64 = 0xB007;

/// The median, mean and 90th percentile of `xs` (nearest rank: the smallest value with at
/// least that share of `xs` at or below it); `None` for no values.
pub fn median_mean_p90(xs: &[u64]) -> Option<(u64, f64, u64)> {
    if xs.is_empty() {
        return None;
    }
    let mut v = xs.to_vec();
    v.sort_unstable();
    let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    let mean = v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    Some((rank(0.5), mean, rank(0.9)))
}

/// The regularized incomplete beta function `I_x(a, b)` (`statrs`).
///
/// `x` is clamped to [0, 1]. Returns NaN only when an argument is NaN or `a` or `b` is not
/// positive (outside the function's domain).
pub fn betai(a: f64, b: f64, x: f64) -> f64 {
    if a.is_nan() || b.is_nan() || x.is_nan() || a <= 0.0 || b <= 0.0 {
        return f64::NAN;
    }
    checked_beta_reg(a, b, x.clamp(0.0, 1.0)).unwrap_or(f64::NAN)
}

/// Student's t with `df` degrees of freedom (`statrs`); `None` when `df` is NaN or not positive.
fn t_distribution(df: f64) -> Option<StudentsT> {
    StudentsT::new(0.0, 1.0, df).ok()
}

/// Cumulative distribution function of Student's t with `df` degrees of freedom (`df` need not
/// be an integer): `P(T <= t)`, from `statrs`'s `StudentsT`
/// (`1 - I_x(df/2, 1/2)/2` for `t > 0`, with `x = df/(df + t²)`).
///
/// `t = ±∞` gives 1 or 0; `df = ∞` is the standard normal. Returns NaN only when `t` or `df`
/// is NaN or `df <= 0` (outside the distribution's domain).
pub fn student_t_cdf(t: f64, df: f64) -> f64 {
    if t.is_nan() {
        return f64::NAN;
    }
    t_distribution(df).map_or(f64::NAN, |d| d.cdf(t))
}

/// Two-sided p-value of a t statistic: `P(|T| >= |t|)` with `df` degrees of freedom, from the
/// upper tail directly (`statrs`'s survival function: no cancellation for small p). Same domain
/// as [`student_t_cdf`].
pub fn two_sided_p(t: f64, df: f64) -> f64 {
    if t.is_nan() {
        return f64::NAN;
    }
    t_distribution(df).map_or(f64::NAN, |d| (2.0 * d.sf(libm::fabs(t))).min(1.0))
}

/// The result of a t-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TTest {
    /// The t statistic (`±∞` when the samples have no spread but the means differ).
    pub t: f64,
    /// Degrees of freedom.
    pub df: f64,
    /// Two-sided p-value.
    pub p: f64,
}

/// Mean and unbiased (n − 1) variance of a sample of at least two values (two-pass).
fn mean_var(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let ss: f64 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
    (mean, ss / (n - 1.0))
}

/// Whether every value equals the first one exactly.
fn constant(xs: &[f64]) -> bool {
    xs.first().is_none_or(|&x0| xs.iter().all(|&x| x == x0))
}

/// A test for samples without spread: p = 1 and t = 0 when `diff == 0`, else p = 0 and t = ±∞.
fn degenerate(diff: f64, df: f64) -> TTest {
    if diff == 0.0 {
        TTest { t: 0.0, df, p: 1.0 }
    } else {
        TTest {
            t: f64::INFINITY.copysign(diff),
            df,
            p: 0.0,
        }
    }
}

/// A test from a finite statistic, or `None` if anything turned out non-finite.
fn finish(t: f64, df: f64) -> Option<TTest> {
    if t.is_nan() || !df.is_finite() || df <= 0.0 {
        return None;
    }
    let p = two_sided_p(t, df);
    if p.is_nan() {
        return None;
    }
    Some(TTest { t, df, p })
}

/// Paired (dependent-samples) t-test of `a` against `b`: the one-sample test of the differences
/// `a[i] - b[i]` against 0, with `n - 1` degrees of freedom (as `scipy.stats.ttest_rel`).
///
/// Returns `None` unless the lengths are equal and at least 2 and every value is finite. If all
/// differences are equal, `p = 1` (t = 0) when they are 0, else `p = 0` with `t = ±∞`.
pub fn paired_t(a: &[f64], b: &[f64]) -> Option<TTest> {
    if a.len() != b.len() || a.len() < 2 || !a.iter().chain(b).all(|x| x.is_finite()) {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    if !d.iter().all(|x| x.is_finite()) {
        return None;
    }
    let df = (d.len() - 1) as f64;
    if constant(&d) {
        return Some(degenerate(d[0], df));
    }
    let (mean, var) = mean_var(&d);
    let t = mean / libm::sqrt(var / d.len() as f64);
    finish(t, df)
}

/// Welch's unequal-variances t-test of `a` against `b`, with the Welch–Satterthwaite degrees of
/// freedom (as `scipy.stats.ttest_ind(a, b, equal_var=False)`).
///
/// Returns `None` unless both samples have at least 2 values and every value is finite. If both
/// samples are constant, `df = na + nb - 2` and `p = 1` (t = 0) when their values are equal,
/// else `p = 0` with `t = ±∞`.
pub fn welch_t(a: &[f64], b: &[f64]) -> Option<TTest> {
    if a.len() < 2 || b.len() < 2 || !a.iter().chain(b).all(|x| x.is_finite()) {
        return None;
    }
    let (na, nb) = (a.len() as f64, b.len() as f64);
    if constant(a) && constant(b) {
        return Some(degenerate(a[0] - b[0], na + nb - 2.0));
    }
    let (ma, va) = mean_var(a);
    let (mb, vb) = mean_var(b);
    let (sa, sb) = (va / na, vb / nb);
    let se2 = sa + sb;
    let df = se2 * se2 / (sa * sa / (na - 1.0) + sb * sb / (nb - 1.0));
    let t = (ma - mb) / libm::sqrt(se2);
    finish(t, df)
}

/// Bootstrap estimate of how stable a Borda winner is: the share of `resamples` resamples on
/// which `winner_of` reports that the original winner still wins.
///
/// Each resample draws `reps` replicate indices in `0..reps` with replacement, into one vector
/// that the caller should apply to every cell (so replicates stay paired across strategies and
/// challenges). The indices come from `stream_rng(seed, BOOTSTRAP_STREAM)`, so the result is
/// deterministic for a seed. Returns 0.0 when `reps` or `resamples` is 0 (`winner_of` is not
/// called).
pub fn bootstrap_share<F>(reps: usize, resamples: usize, seed: u64, mut winner_of: F) -> f64
where
    F: FnMut(&[usize]) -> bool,
{
    if reps == 0 || resamples == 0 {
        return 0.0;
    }
    let mut rng = stream_rng(seed, BOOTSTRAP_STREAM);
    let mut indices = vec![0usize; reps];
    let mut wins = 0usize;
    for _ in 0..resamples {
        for slot in indices.iter_mut() {
            *slot = rng.random_range(0..reps);
        }
        if winner_of(&indices) {
            wins += 1;
        }
    }
    wins as f64 / resamples as f64
}

/// [`bootstrap_share`] of `k` winners on the same resamples at once: `winners_of(indices,
/// won)` sets `won[j]` when winner j still wins on that resample. The resamples are those of
/// [`bootstrap_share`] for the seed, so share j is what `bootstrap_share` gives for winner j
/// alone; whatever each resample costs to rank is paid once for all `k`.
pub fn bootstrap_shares<F>(
    reps: usize,
    resamples: usize,
    seed: u64,
    k: usize,
    mut winners_of: F,
) -> Vec<f64>
where
    F: FnMut(&[usize], &mut [bool]),
{
    let mut wins = vec![0usize; k];
    let mut won = vec![false; k];
    if reps == 0 || resamples == 0 {
        return vec![0.0; k];
    }
    let mut rng = stream_rng(seed, BOOTSTRAP_STREAM);
    let mut indices = vec![0usize; reps];
    for _ in 0..resamples {
        for slot in indices.iter_mut() {
            *slot = rng.random_range(0..reps);
        }
        won.fill(false);
        winners_of(&indices, &mut won);
        for (w, &b) in wins.iter_mut().zip(&won) {
            *w += usize::from(b);
        }
    }
    wins.iter().map(|&w| w as f64 / resamples as f64).collect()
}

#[cfg(test)]
mod tests;
