//! Statistics for comparing strategies: Student-t distribution, paired and Welch t-tests, and a bootstrap of a Borda winner's stability.

use rand::Rng;

use forage_core::rng::stream_rng;

/// Stream label of the bootstrap's random generator (see [`bootstrap_share`]).
pub const BOOTSTRAP_STREAM: u64 = 0xB007;

/// Relative convergence threshold of the continued fraction.
const CF_EPS: f64 = 1e-15;
/// Smallest magnitude allowed for a continued-fraction denominator (Lentz's method).
const CF_FPMIN: f64 = 1e-300;
/// Iteration cap of the continued fraction (it needs about `sqrt(max(a, b))` iterations).
const CF_MAXIT: usize = 200_000;
/// Degrees of freedom above which the Student-t tail comes from its asymptotic expansion around
/// the normal: the continued fraction loses precision there (cancellation with `x` near 1).
const ASYMPTOTIC_DF: f64 = 1e8;

/// Modified Lentz evaluation of the continued fraction of the incomplete beta function
/// (Numerical Recipes `betacf`). Returns the last convergent if the cap is reached.
fn betacf(a: f64, b: f64, x: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let guard = |v: f64| {
        if libm::fabs(v) < CF_FPMIN {
            CF_FPMIN
        } else {
            v
        }
    };
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=CF_MAXIT {
        let m = m as f64;
        let m2 = 2.0 * m;
        // Even step.
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        h *= d * c;
        // Odd step.
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        let del = d * c;
        h *= del;
        if libm::fabs(del - 1.0) < CF_EPS {
            break;
        }
    }
    h
}

/// The regularized incomplete beta function from its parts: `x` and `y = 1 - x` (both in (0, 1)),
/// their logarithms, and `ln B(a, b)`; passing them separately keeps precision near 0 and 1.
fn betai_parts(a: f64, b: f64, x: f64, y: f64, ln_x: f64, ln_y: f64, ln_beta: f64) -> f64 {
    let front = libm::exp(a * ln_x + b * ln_y - ln_beta);
    let value = if x < (a + 1.0) / (a + b + 2.0) {
        front * betacf(a, b, x) / a
    } else {
        1.0 - front * betacf(b, a, y) / b
    };
    value.clamp(0.0, 1.0)
}

/// `ln B(a, b) = lgamma(a) + lgamma(b) - lgamma(a + b)`.
fn ln_beta(a: f64, b: f64) -> f64 {
    libm::lgamma(a) + libm::lgamma(b) - libm::lgamma(a + b)
}

/// The regularized incomplete beta function `I_x(a, b)` (Numerical Recipes `betai`: a continued
/// fraction, evaluated directly or through the symmetry `I_x(a, b) = 1 - I_{1-x}(b, a)`).
///
/// `x` is clamped to [0, 1]. Returns NaN only when an argument is NaN or `a` or `b` is not
/// positive (outside the function's domain).
pub fn betai(a: f64, b: f64, x: f64) -> f64 {
    if a.is_nan() || b.is_nan() || x.is_nan() || a <= 0.0 || b <= 0.0 {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let y = 1.0 - x;
    betai_parts(a, b, x, y, libm::log(x), libm::log1p(-x), ln_beta(a, b))
}

/// `ln B(df/2, 1/2)`, with an asymptotic series for large `df` where the difference of two
/// large `lgamma` values would lose precision.
fn ln_beta_half(a: f64) -> f64 {
    // ln Γ(1/2) = ln sqrt(π).
    const LN_SQRT_PI: f64 = 0.572_364_942_924_700_1;
    if a < 100.0 {
        return ln_beta(a, 0.5);
    }
    // ln Γ(a + 1/2) - ln Γ(a) = ln(a)/2 - 1/(8a) + 1/(192a³) + 1/(640a⁵) - 17/(14336a⁷) + …
    let inv = 1.0 / a;
    let inv2 = inv * inv;
    let diff = 0.5 * libm::log(a)
        + inv * (-1.0 / 8.0 + inv2 * (1.0 / 192.0 + inv2 * (1.0 / 640.0 - inv2 * 17.0 / 14336.0)));
    LN_SQRT_PI - diff
}

/// `P(T > t)` for `t >= 0` and large `df`: the normal tail plus the first two terms of the
/// expansion in `1/df`, `φ(t) [(t³ + t)/(4 df) + (3t⁷ - 7t⁵ - 5t³ - 3t)/(96 df²)]`.
fn asymptotic_tail(t: f64, df: f64) -> f64 {
    let t2 = t * t;
    let density = libm::exp(-0.5 * t2) / libm::sqrt(2.0 * core::f64::consts::PI);
    let g1 = t * (t2 + 1.0) / 4.0;
    let g2 = t * (((3.0 * t2 - 7.0) * t2 - 5.0) * t2 - 3.0) / 96.0;
    let normal = 0.5 * libm::erfc(t / core::f64::consts::SQRT_2);
    (normal + density * (g1 + g2 / df) / df).clamp(0.0, 0.5)
}

/// `P(T > |t|)` for Student's t with `df` degrees of freedom; `t` and `df` must be non-NaN and
/// `df > 0`.
fn upper_tail(t: f64, df: f64) -> f64 {
    let t_abs = libm::fabs(t);
    if t_abs == f64::INFINITY {
        return 0.0;
    }
    if t_abs == 0.0 {
        return 0.5;
    }
    if df > ASYMPTOTIC_DF {
        return asymptotic_tail(t_abs, df);
    }
    let t2 = t_abs * t_abs;
    let r = t2 / df; // x = 1/(1 + r), y = r/(1 + r)
    if r == f64::INFINITY {
        return 0.0;
    }
    let x = 1.0 / (1.0 + r);
    let y = r / (1.0 + r);
    let ln_x = -libm::log1p(r);
    let ln_y = libm::log(r) + ln_x;
    let a = 0.5 * df;
    0.5 * betai_parts(a, 0.5, x, y, ln_x, ln_y, ln_beta_half(a))
}

/// Cumulative distribution function of Student's t with `df` degrees of freedom (`df` need not
/// be an integer): `P(T <= t) = 1 - I_x(df/2, 1/2)/2` for `t > 0`, with `x = df/(df + t²)`.
///
/// `t = ±∞` gives 1 or 0; `df > 1e8` uses an asymptotic expansion around the
/// normal, which `df = ∞` reduces to the standard normal. Returns NaN
/// only when `t` or `df` is NaN or `df <= 0` (outside the distribution's domain).
pub fn student_t_cdf(t: f64, df: f64) -> f64 {
    if t.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    let tail = upper_tail(t, df);
    if t > 0.0 { 1.0 - tail } else { tail }
}

/// Two-sided p-value of a t statistic: `P(|T| >= |t|)` with `df` degrees of freedom, computed
/// from the tail directly (no cancellation for small p). Same domain as [`student_t_cdf`].
pub fn two_sided_p(t: f64, df: f64) -> f64 {
    if t.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    (2.0 * upper_tail(t, df)).min(1.0)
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

#[cfg(test)]
mod tests;
