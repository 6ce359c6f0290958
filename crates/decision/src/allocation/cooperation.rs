//! phi's range (MODEL.md §3.4): the thesis gives phi in (0, 1/a], where a is "the fastest change
//! in the marginal utility functions" (Eq. 4: -a <= (s(x) - s(y)) / (x - y) <= -b), and runs
//! with "full cooperation". `range-max` reads a off the scenario's reference curves: the
//! largest decrease of s between consecutive robot counts on their concave envelopes.

#[cfg(test)]
mod tests;

use super::learning::{ReferenceCurve, envelope_weights};
use super::params::CurveShape;

/// The fastest decrease of the marginal utility on a set of curves, and where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decrease {
    /// Which curve (its index in the input).
    pub curve: usize,
    /// From r to r + 1 robots.
    pub r: u32,
    /// a = s(r) - s(r + 1), objects per period per robot (>= 0 on an envelope).
    pub a: f64,
}

impl Decrease {
    /// phi = 1/a, the top of the thesis's range; `None` when a = 0 (the curves never bend, so
    /// the range has no top).
    pub fn range_max(&self) -> Option<f64> {
        (self.a > 0.0).then(|| 1.0 / self.a)
    }
}

/// Eq. 4's a on `curves` (each the measured f(1), f(2), ..., as `allocation.reference` holds
/// them): the largest s(r) - s(r + 1) over every curve and every r with r + 1 <= `up_to` (the
/// team size) and r + 1 <= the curve's length, where s(r) = E(r) - E(r - 1), clamped at 0, on
/// the curve's concave envelope E: the marginal D reads under `estimator = "curve"`
/// ([`ReferenceCurve::marginal`]). Ties go to the first curve and the lowest r. `None` when no
/// curve has two robot counts within `up_to`.
pub fn fastest_decrease(curves: &[Vec<f64>], up_to: u32) -> Option<Decrease> {
    let mut best: Option<Decrease> = None;
    for (curve, f) in curves.iter().enumerate() {
        let reference = ReferenceCurve::new(f.clone(), CurveShape::Envelope);
        let top = up_to.min(reference.max_robots());
        for r in 1..top {
            // Rate 0: no fallback is read for r + 1 <= R.
            let a = reference.marginal(r, 0) - reference.marginal(r + 1, 0);
            if best.is_none_or(|b| a > b.a) {
                best = Some(Decrease { curve, r, a });
            }
        }
    }
    best
}

/// a at `r` on the curve `f_from_one` as a combination of its measured points: the pairs (j, w)
/// with a = s(r) - s(r + 1) = sum of w f(j), the envelope's vertices held fixed and a marginal
/// clamped at 0 carrying no weight. What the SE of a (and of phi = 1/a) propagates through.
pub fn decrease_weights(f_from_one: &[f64], r: u32) -> Vec<(usize, f64)> {
    let reference = ReferenceCurve::new(f_from_one.to_vec(), CurveShape::Envelope);
    let r = r as usize;
    let mut w = vec![0.0; f_from_one.len() + 1];
    // s(k) = E(k) - E(k - 1), or nothing when clamped; a = s(r) - s(r + 1).
    for (k, sign) in [(r, 1.0), (r + 1, -1.0)] {
        let unclamped =
            reference.f(k as u32).unwrap_or(0.0) - reference.f(k as u32 - 1).unwrap_or(0.0);
        if unclamped <= 0.0 {
            continue;
        }
        for (j, x) in envelope_weights(f_from_one, k) {
            w[j] += sign * x;
        }
        for (j, x) in envelope_weights(f_from_one, k - 1) {
            w[j] -= sign * x;
        }
    }
    w.into_iter()
        .enumerate()
        .filter(|&(j, x)| j >= 1 && x != 0.0)
        .collect()
}
