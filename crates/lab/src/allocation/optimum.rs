//! The optimal distribution of q robots over k regions (MODEL.md §3.5): maximise
//! sum_i f_i(r_i) subject to sum_i r_i = q, r_i >= 0, by exhaustive enumeration (no concavity
//! needed), with every distribution within one standard error of the best, the marginal
//! utilities at the best, and the Euclidean distance from a distribution to the nearest of a set.
//!
//! Order and ties: distributions are enumerated in lexicographic order of (r_1, ..., r_k),
//! from (0, ..., 0, q) to (q, 0, ..., 0). The best is the lexicographically first of those with
//! the largest total. The distributions within one SE are listed by decreasing total, equal
//! totals in lexicographic order. Totals are summed in region order, so equal inputs give
//! bit-identical totals.
//!
//! The SE of a total: the regions' curves come from separate episodes, so
//! SE(sum_i f_i(r_i)) = sqrt(sum_i SE_i(r_i)²), with SE_i(0) = 0; but regions that read one
//! curve (two rooms at one rate) at one team size hold one estimate twice, whose SEs add
//! linearly before the sum in quadrature. "Within one SE" means a total >= best - SE(best).

use crate::allocation::curves::{Curve, CurveKey, Curves};
use crate::error::LabError;

/// The most distributions [`optimum`] enumerates: every one of them may be within one SE of
/// the best (flat curves) and is then kept. Three regions and 32 robots make 561.
pub const MAX_DISTRIBUTIONS: u128 = 1_000_000;

/// The most regions [`optimum`] takes (with [`MAX_DISTRIBUTIONS`], the list of distributions
/// within one SE stays under about 100 MB).
pub const MAX_REGIONS: usize = 16;

/// Robots per region, in region order.
pub type Distribution = Vec<u32>;

/// One region's curve for the enumeration: f(r) and its SE for r = 0, 1, ..., at least q.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionCurve {
    /// f(r) for r = 0, 1, ...; f(0) = 0.
    pub f: Vec<f64>,
    /// The SE of f(r); SE(0) = 0.
    pub se: Vec<f64>,
}

impl RegionCurve {
    /// The region curve of `curve` up to `robots` robots (f(0) = 0 prepended), or an error
    /// naming the curve when it stops short.
    pub fn from_curve(curve: &Curve, robots: u32) -> Result<RegionCurve, LabError> {
        if curve.max_robots() < robots {
            return Err(LabError::invalid(
                "robots",
                format!(
                    "= {robots}, but the curve of {} reaches {} robots",
                    curve.key,
                    curve.max_robots()
                ),
                format!("at most {} with these curves", curve.max_robots()),
            ));
        }
        let used = curve.points.iter().take(robots as usize);
        Ok(RegionCurve {
            f: std::iter::once(0.0)
                .chain(used.clone().map(|p| p.f_mean))
                .collect(),
            se: std::iter::once(0.0).chain(used.map(|p| p.f_se)).collect(),
        })
    }
}

impl RegionCurve {
    /// The concave envelope of `curve` ([`forage_decision::allocation::concave_envelope`] of
    /// all its points, as `estimator = "curve"` reads it) up to `robots` robots, with the
    /// curve's SEs; refused as [`RegionCurve::from_curve`] refuses. The envelope is taken over
    /// the whole curve before it is cut at `robots`, as the episode's reference curve is.
    pub fn envelope_of(curve: &Curve, robots: u32) -> Result<RegionCurve, LabError> {
        let mut region = RegionCurve::from_curve(curve, robots)?;
        let full: Vec<f64> = curve.points.iter().map(|p| p.f_mean).collect();
        let envelope = forage_decision::allocation::concave_envelope(&full);
        for (f, e) in region.f.iter_mut().skip(1).zip(envelope) {
            *f = e;
        }
        Ok(region)
    }
}

/// The region curves of `keys` (one region each, in order; a key may repeat) from `curves`,
/// each up to `robots` robots. An absent key is an error listing the curves there are.
pub fn regions_for(
    curves: &Curves,
    keys: &[CurveKey],
    robots: u32,
) -> Result<Vec<RegionCurve>, LabError> {
    regions_with(curves, keys, robots, RegionCurve::from_curve)
}

/// [`regions_for`] with each curve read as its concave envelope ([`RegionCurve::envelope_of`]).
pub fn envelope_regions_for(
    curves: &Curves,
    keys: &[CurveKey],
    robots: u32,
) -> Result<Vec<RegionCurve>, LabError> {
    regions_with(curves, keys, robots, RegionCurve::envelope_of)
}

fn regions_with(
    curves: &Curves,
    keys: &[CurveKey],
    robots: u32,
    region: fn(&Curve, u32) -> Result<RegionCurve, LabError>,
) -> Result<Vec<RegionCurve>, LabError> {
    keys.iter()
        .map(|k| {
            let c = curves.get(k).ok_or_else(|| {
                LabError::Invalid(Box::new(forage_core::Refusal::option(
                    "rates",
                    format!("holds {k}, which has no curve"),
                    curves.curves.iter().map(|c| c.key.to_string()).collect(),
                )))
            })?;
            region(c, robots)
        })
        .collect()
}

/// A distribution and its total, sum_i f_i(r_i).
#[derive(Clone, Debug, PartialEq)]
pub struct Scored {
    /// Robots per region.
    pub distribution: Distribution,
    /// Its total.
    pub total: f64,
}

/// One region at the best distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// Its robots, r_i.
    pub robots: u32,
    /// Its marginal utility s_i(r_i) = f_i(r_i) - f_i(r_i - 1); `None` when r_i = 0.
    pub marginal: Option<f64>,
    /// The SE of `marginal`, sqrt(SE_i(r_i)² + SE_i(r_i - 1)²).
    pub marginal_se: Option<f64>,
    /// What one more robot would add, f_i(r_i + 1) - f_i(r_i); `None` when r_i = q.
    pub gain: Option<f64>,
}

/// The optimum of a team over regions.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The best distribution and its total (lexicographically first on ties).
    pub best: Scored,
    /// The SE of the best total (module docs).
    pub se: f64,
    /// Every distribution with a total >= best - SE, the best included, by decreasing total
    /// (equal totals in lexicographic order).
    pub near: Vec<Scored>,
    /// Each region at the best distribution.
    pub margins: Vec<Margin>,
    /// How many distributions were enumerated.
    pub count: u128,
}

/// The number of distributions of `robots` robots over `regions` regions, C(q + k - 1, k - 1)
/// (saturating at `u128::MAX`; 0 for no region).
pub fn count_distributions(robots: u32, regions: usize) -> u128 {
    if regions == 0 {
        return 0;
    }
    // C(q + m, m) with m = k - 1 = min over the symmetric form; each step stays an integer.
    let (q, m) = (u128::from(robots), (regions - 1) as u128);
    let small = q.min(m);
    let mut c: u128 = 1;
    for i in 1..=small {
        c = match c.checked_mul(q + m + 1 - i) {
            Some(x) => x / i,
            None => return u128::MAX,
        };
    }
    c
}

/// The next distribution after `d` in lexicographic order (same sum), or `false` after the
/// last one: the rightmost occupied region p >= 1 gives one robot to region p - 1 and the
/// rest of its robots to the last region.
fn next(d: &mut [u32]) -> bool {
    let k = d.len();
    let Some(p) = (1..k).rev().find(|&p| d[p] > 0) else {
        return false;
    };
    let rest = d[p] - 1;
    d[p - 1] += 1;
    d[p] = 0;
    d[k - 1] = rest;
    true
}

fn invalid(key: &'static str, message: String, allowed: String) -> LabError {
    LabError::invalid(key, message, allowed)
}

/// The optimum of `robots` robots over `regions` (module docs for the order and the SE).
///
/// Refused ([`LabError::Invalid`]): no region, or more than [`MAX_REGIONS`]; more than
/// [`MAX_DISTRIBUTIONS`] distributions;
/// a region whose curve stops short of `robots`, has `f(0) != 0`, a SE list of another length,
/// or a value that is not finite (or a negative SE).
pub fn optimum(regions: &[RegionCurve], robots: u32) -> Result<Optimum, LabError> {
    if regions.is_empty() || regions.len() > MAX_REGIONS {
        return Err(invalid(
            "rates",
            format!("give {} regions", regions.len()),
            format!("1 to {MAX_REGIONS} regions"),
        ));
    }
    let count = count_distributions(robots, regions.len());
    if count > MAX_DISTRIBUTIONS {
        return Err(invalid(
            "robots",
            format!(
                "= {robots} over {} regions makes {count} distributions",
                regions.len()
            ),
            format!("at most {MAX_DISTRIBUTIONS} distributions"),
        ));
    }
    let q = robots as usize;
    for (i, r) in regions.iter().enumerate() {
        let region = i + 1;
        if r.f.len() <= q || r.se.len() != r.f.len() {
            return Err(invalid(
                "regions",
                format!(
                    "region {region} has {} values of f and {} of SE",
                    r.f.len(),
                    r.se.len()
                ),
                format!("f and SE for 0 to {robots} robots, as many of each"),
            ));
        }
        if r.f[0] != 0.0 || r.se[0] != 0.0 {
            return Err(invalid(
                "regions",
                format!("region {region} has f(0) = {} (SE {})", r.f[0], r.se[0]),
                "f(0) = 0 with SE 0".into(),
            ));
        }
        let bad = r.f.iter().chain(&r.se).find(|x| !x.is_finite());
        let negative = r.se.iter().find(|&&x| x < 0.0);
        if let Some(x) = bad.or(negative) {
            return Err(invalid(
                "regions",
                format!("region {region} holds {x}"),
                "finite values, SEs >= 0".into(),
            ));
        }
    }
    let total = |d: &[u32]| -> f64 { regions.iter().zip(d).map(|(r, &n)| r.f[n as usize]).sum() };
    let start = || {
        let mut d = vec![0u32; regions.len()];
        if let Some(last) = d.last_mut() {
            *last = robots;
        }
        d
    };
    // First pass: the best (strictly greater replaces, so the first of equals stays).
    let mut d = start();
    let mut best = Scored {
        total: total(&d),
        distribution: d.clone(),
    };
    while next(&mut d) {
        let t = total(&d);
        if t > best.total {
            best = Scored {
                distribution: d.clone(),
                total: t,
            };
        }
    }
    // One estimate (one curve at one team size) per group: its regions' SEs add linearly.
    let mut groups: Vec<(&RegionCurve, u32, f64)> = Vec::new();
    for (r, &n) in regions.iter().zip(&best.distribution) {
        match groups.iter_mut().find(|(g, m, _)| *g == r && *m == n) {
            Some(g) => g.2 += r.se[n as usize],
            None => groups.push((r, n, r.se[n as usize])),
        }
    }
    let se = libm::sqrt(groups.iter().map(|g| g.2 * g.2).sum());
    // Second pass: every distribution within one SE, in lexicographic order, then sorted
    // (stable) by decreasing total.
    let floor = best.total - se;
    let mut near = Vec::new();
    let mut d = start();
    loop {
        let t = total(&d);
        if t >= floor {
            near.push(Scored {
                distribution: d.clone(),
                total: t,
            });
        }
        if !next(&mut d) {
            break;
        }
    }
    near.sort_by(|a, b| b.total.total_cmp(&a.total));
    let margins = regions
        .iter()
        .zip(&best.distribution)
        .map(|(r, &n)| {
            let i = n as usize;
            let below = i.checked_sub(1);
            Margin {
                robots: n,
                marginal: below.map(|j| r.f[i] - r.f[j]),
                marginal_se: below.map(|j| libm::hypot(r.se[i], r.se[j])),
                gain: (i < q).then(|| r.f[i + 1] - r.f[i]),
            }
        })
        .collect();
    Ok(Optimum {
        best,
        se,
        near,
        margins,
        count,
    })
}

/// Where D's gain rule rests on the envelopes: the best distribution of their [`optimum`],
/// scored on the measured curves (`total`), and whether that is within one SE of the measured
/// best `of`.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvelopeBest {
    /// The envelopes' best distribution and its measured total.
    pub best: Scored,
    /// Whether it is one of `of.near`.
    pub within_one_se: bool,
}

/// The optimum of the `envelopes` ([`envelope_regions_for`]) of the `measured` regions,
/// scored on the measured curves; refused as [`optimum`] refuses.
pub fn envelope_best(
    measured: &[RegionCurve],
    envelopes: &[RegionCurve],
    robots: u32,
    of: &Optimum,
) -> Result<EnvelopeBest, LabError> {
    let e = optimum(envelopes, robots)?;
    let d = e.best.distribution;
    let total = measured.iter().zip(&d).map(|(r, &n)| r.f[n as usize]).sum();
    Ok(EnvelopeBest {
        within_one_se: of.near.iter().any(|s| s.distribution == d),
        best: Scored {
            distribution: d,
            total,
        },
    })
}

/// The Euclidean distance from `distribution` to the nearest distribution of `set`
/// (`f64::INFINITY` for an empty set). A region missing from the shorter of two distributions
/// counts as 0 robots.
pub fn distance(distribution: &[u32], set: &[Distribution]) -> f64 {
    set.iter()
        .map(|other| {
            let k = distribution.len().max(other.len());
            let ss: f64 = (0..k)
                .map(|i| {
                    let a = f64::from(distribution.get(i).copied().unwrap_or(0));
                    let b = f64::from(other.get(i).copied().unwrap_or(0));
                    (a - b) * (a - b)
                })
                .sum();
            libm::sqrt(ss)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests;
