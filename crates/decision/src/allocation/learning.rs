//! The learning of the task-allocation model (MODEL.md §3.3): Eq. 7-8's EMAs, the TAMs' curve
//! f_i(r) and marginal utility s_i, the reference curve of `estimator = "curve"`, which robot
//! count a period belongs to, and the robots' guesses r_hat of their room's head count.

use super::params::CurveShape;

#[cfg(test)]
mod tests;

/// Expected objects one room produces per period at a 100% rate when its sources are always
/// emptied at once: 5 sources x 5 production ticks (every 200 steps of a 1,000-step period).
/// MODEL.md §3.2: "a region [...] produces an expected 25 * Op_i objects per 1,000 steps".
pub const FULL_RATE_OBJECTS: f64 = 25.0;

/// `25 * Op_i`: a room's expected production per period at `rate_percent` (Op_i as a
/// fraction is `rate_percent / 100`), the empty region's s_i when f_i(1) is not known.
pub fn production_ceiling(rate_percent: u32) -> f64 {
    FULL_RATE_OBJECTS * f64::from(rate_percent) / 100.0
}

/// Eq. 7 (robots, rate alpha) and Eq. 8 (TAMs, rate Lambda): `(1 - rate) * prev + rate * x`.
///
/// MODEL.md §3.3: "all EMAs start undefined and take their first measurement as is", so
/// `prev = None` gives `x`. Pure arithmetic: rates are checked by
/// [`AllocationDecisionParams::validate`](super::AllocationDecisionParams::validate).
pub fn ema(prev: Option<f64>, x: f64, rate: f64) -> f64 {
    match prev {
        None => x,
        Some(p) => crate::learn(p, x, rate),
    }
}

/// A robot's estimate of another region after one period's relayed reports: MODEL.md §3.3,
/// "Eq. 7 applied once per region per period, to the mean of the reports received". No
/// reports leave the estimate as it was (`prev`, possibly still undefined).
pub fn ema_of_mean(prev: Option<f64>, reports: &[f64], rate: f64) -> Option<f64> {
    if reports.is_empty() {
        return prev;
    }
    // Precision: a count of reports (at most the team size) is exact in an f64.
    let mean = reports.iter().sum::<f64>() / reports.len() as f64;
    Some(ema(prev, mean, rate))
}

/// The robot count a period's U_i belongs to. MODEL.md §3.3: "A period's U_i belongs to the
/// robot count held longest in it (ties: the lower)".
///
/// `held` lists (robot count, steps held) spans in any order; spans of the same count add up.
/// An empty list (no span recorded) gives 0.
pub fn period_count(held: &[(u32, u64)]) -> u32 {
    let mut total = std::collections::BTreeMap::<u32, u64>::new();
    for &(count, steps) in held {
        let t = total.entry(count).or_insert(0);
        *t = t.saturating_add(steps);
    }
    // BTreeMap iterates counts upwards; a strict `>` keeps the lower count on a tie.
    let mut best: Option<(u32, u64)> = None;
    for (count, steps) in total {
        if best.is_none_or(|(_, b)| steps > b) {
            best = Some((count, steps));
        }
    }
    best.map_or(0, |(count, _)| count)
}

/// SS-TAM's guess of its room's head count. MODEL.md §3.3: "under SS-TAM
/// r_hat = U_i / max(s_i^l, 0.5)".
pub fn r_hat_ss_tam(u_i: f64, s_il: f64) -> f64 {
    u_i / s_il.max(0.5)
}

/// SS's guess of its room's head count. MODEL.md §3.3: "under SS (no TAM information)
/// r_hat = 1 + the number of distinct robots of region i it heard from during the period".
pub fn r_hat_ss(distinct_heard: usize) -> f64 {
    // Precision: a head count is exact in an f64.
    1.0 + distinct_heard as f64
}

/// s_i(r_i) from a curve `f` (f(0) = 0 is known), by the rules of MODEL.md §3.3, clamped at 0:
/// - `r_i = 0` (empty region): f(1) where known, else `25 * Op_i`;
/// - f(r_i) and f(r_i - 1) known: f(r_i) - f(r_i - 1);
/// - only f(r_i) known: the average f(r_i) / r_i;
/// - f(r_i) unknown (MODEL.md leaves it open; our choice): the average f(k) / k at the nearest
///   lower count k >= 1 where f is known, else `25 * Op_i / r_i`, the room's production shared
///   by r_i robots. Like the average rule, both bound the marginal from above on a concave
///   curve, so an unexplored count looks no worse than the evidence allows.
fn marginal_of(f: impl Fn(u32) -> Option<f64>, r_i: u32, rate_percent: u32) -> f64 {
    let s = if r_i == 0 {
        f(1).unwrap_or_else(|| production_ceiling(rate_percent))
    } else if let Some(here) = f(r_i) {
        match f(r_i - 1) {
            Some(below) => here - below,
            None => here / f64::from(r_i),
        }
    } else {
        (1..r_i)
            .rev()
            .find_map(|k| f(k).map(|fk| fk / f64::from(k)))
            .unwrap_or_else(|| production_ceiling(rate_percent) / f64::from(r_i))
    };
    s.max(0.0)
}

/// g(r) = f(r + 1) - f(r) where both are known (clamped at 0), else s(r) by [`marginal_of`].
/// MODEL.md §3.4 (D's gain rule): "using f_k(r_k+1) where learned, else s_k(r_k)".
fn gain_of(f: impl Fn(u32) -> Option<f64>, r: u32, rate_percent: u32) -> f64 {
    match (f(r.saturating_add(1)), f(r)) {
        (Some(above), Some(here)) => (above - here).max(0.0),
        _ => marginal_of(f, r, rate_percent),
    }
}

/// A room's TAMs' learned curve f_i(r): MODEL.md §3.3, "the TAMs keep f_i(r), an EMA (Lambda)
/// of U_i observed at each robot count r", with f_i(0) = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct TamCurve {
    lambda: f64,
    /// `f[r - 1]` is f(r) for r >= 1; `None` until a period at count r is observed.
    f: Vec<Option<f64>>,
}

impl TamCurve {
    /// An empty curve (only f(0) = 0 known) learning at rate `lambda` (Eq. 8's Lambda).
    pub fn new(lambda: f64) -> Self {
        TamCurve {
            lambda,
            f: Vec::new(),
        }
    }

    /// Eq. 8's Lambda.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// One closed period: U_i = `u` objects at robot count `r` (see [`period_count`]). f(r)
    /// takes `u` as is the first time, then the EMA. A count of 0 is ignored: f(0) = 0 always
    /// (an empty room delivers nothing of its own).
    pub fn observe(&mut self, r: u32, u: f64) {
        let Some(i) = (r as usize).checked_sub(1) else {
            return;
        };
        if self.f.len() <= i {
            self.f.resize(i + 1, None);
        }
        self.f[i] = Some(ema(self.f[i], u, self.lambda));
    }

    /// f(r): `Some(0.0)` at r = 0, the learned value where a period at count r was observed,
    /// else `None`.
    pub fn f(&self, r: u32) -> Option<f64> {
        match (r as usize).checked_sub(1) {
            None => Some(0.0),
            Some(i) => self.f.get(i).copied().flatten(),
        }
    }

    /// s_i(r_i), the room's marginal utility at `r_i` robots and rate `rate_percent`, >= 0.
    /// MODEL.md §3.3: "s_i(r_i) = f_i(r_i) - f_i(r_i - 1) where both are known, else
    /// f_i(r_i) / r_i [...] Clamp at >= 0", and "an empty region's s_i is f_i(1) where known,
    /// else 25 * Op_i". When f(r_i) itself is unknown (MODEL.md leaves it open), the average
    /// f(k) / k at the nearest lower known count k >= 1, else `25 * Op_i / r_i`.
    pub fn marginal(&self, r_i: u32, rate_percent: u32) -> f64 {
        marginal_of(|r| self.f(r), r_i, rate_percent)
    }

    /// D's gain g(r) = f(r + 1) - f(r) where both are learned (clamped at 0), else
    /// [`TamCurve::marginal`]`(r)`: MODEL.md §3.4, "using f_k(r_k+1) where learned, else
    /// s_k(r_k)".
    pub fn gain(&self, r: u32, rate_percent: u32) -> f64 {
        gain_of(|r| self.f(r), r, rate_percent)
    }
}

/// A measured reference curve for `estimator = "curve"`: MODEL.md §3.3, "s_i is read from the
/// measured curves of §3.5 (the deterministic model with perfect knowledge)", with
/// s(r) = f(r) - f(r - 1) clamped at 0. Under [`CurveShape::Envelope`] (the default) the curve
/// read is the measured one's [`concave_envelope`].
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceCurve {
    /// `f[r - 1]` is f(r) for r = 1..=len.
    f: Vec<f64>,
}

impl ReferenceCurve {
    /// A curve from the measured f(1), f(2), ..., f(R) (the mean objects per period of §3.5 at
    /// 1..R robots; f(0) = 0 is implied and must not be included), read as `shape` says.
    pub fn new(f_from_one: Vec<f64>, shape: CurveShape) -> Self {
        let f = match shape {
            CurveShape::Measured => f_from_one,
            CurveShape::Envelope => concave_envelope(&f_from_one),
        };
        ReferenceCurve { f }
    }

    /// The largest robot count R the curve covers.
    pub fn max_robots(&self) -> u32 {
        u32::try_from(self.f.len()).unwrap_or(u32::MAX)
    }

    /// f(r): 0 at r = 0, the table's value for 1 <= r <= R, `None` beyond.
    pub fn f(&self, r: u32) -> Option<f64> {
        match (r as usize).checked_sub(1) {
            None => Some(0.0),
            Some(i) => self.f.get(i).copied(),
        }
    }

    /// s(r_i) = f(r_i) - f(r_i - 1), clamped at 0; the empty region's s is f(1) (else
    /// `25 * Op_i` for an empty table). Beyond R, the same fallback as
    /// [`TamCurve::marginal`]: the average f(R) / R.
    pub fn marginal(&self, r_i: u32, rate_percent: u32) -> f64 {
        marginal_of(|r| self.f(r), r_i, rate_percent)
    }

    /// g(r) = f(r + 1) - f(r), clamped at 0; at r = R (no f(R + 1)), s(R).
    pub fn gain(&self, r: u32, rate_percent: u32) -> f64 {
        gain_of(|r| self.f(r), r, rate_percent)
    }
}

/// The least concave majorant of the measured points (0, 0), (1, f(1)), ..., (R, f(R)): the
/// smallest concave curve on or above every one of them, evaluated at r = 1..=R (the upper
/// convex hull of the points, linear between its vertices).
///
/// Why (docs/notes/allocation-measurements.md, "The gain rule at rest"): MODEL.md §3.5 measures curves of
/// diminishing returns, but 30 replicates leave rises of a few SE in the measured marginals,
/// and on such a curve a one-robot hill climb (D's gain rule) can stop at a local optimum.
/// On the envelope, the marginals s(r) are non-increasing, so a move that gains nothing proves
/// the optimum of the envelopes; the envelope keeps every measured point that is a vertex
/// exactly (the points an allocation by marginal prices can select) and bridges the others
/// with a chord. Its marginals are the antitonic (pool-adjacent-violators) regression of the
/// measured ones. A concave input is returned unchanged; the first and last points are always
/// vertices.
///
/// Non-finite values make no sense here (callers validate); the result then is unspecified
/// but the function does not panic.
pub fn concave_envelope(f_from_one: &[f64]) -> Vec<f64> {
    let y = |r: usize| if r == 0 { 0.0 } else { f_from_one[r - 1] };
    let x = |r: usize| r as f64;
    let hull = envelope_vertices(f_from_one);
    let mut out = Vec::with_capacity(f_from_one.len());
    for w in hull.windows(2) {
        let (a, b) = (w[0], w[1]);
        let slope = (y(b) - y(a)) / (x(b) - x(a));
        out.extend((a + 1..b).map(|r| y(a) + slope * (x(r) - x(a))));
        out.push(y(b));
    }
    out
}

/// The envelope's vertices: the r (0 = the implied (0, 0), then 1..=R) of the measured points
/// the least concave majorant passes through, in increasing order; 0 and R are always among
/// them.
pub fn envelope_vertices(f_from_one: &[f64]) -> Vec<usize> {
    let y = |r: usize| if r == 0 { 0.0 } else { f_from_one[r - 1] };
    // Precision: r <= R, far below 2^53, so the abscissae are exact in an f64.
    let x = |r: usize| r as f64;
    let mut hull: Vec<usize> = vec![0];
    for r in 1..=f_from_one.len() {
        while let [.., a, b] = hull[..] {
            // b lies strictly below the chord from a to r: it is no vertex.
            if (y(b) - y(a)) * (x(r) - x(a)) < (y(r) - y(a)) * (x(b) - x(a)) {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(r);
    }
    hull
}

/// The envelope at r (1 <= r <= R) as a combination of measured points: the pairs (j, w) with
/// E(r) = sum of w f(j), j >= 1 (the implied f(0) = 0 carries no weight). A vertex is itself
/// (weight 1); a point between vertices a < r < b is the chord's (b - r)/(b - a) f(a) +
/// (r - a)/(b - a) f(b). What an SE of a quantity read off the envelope propagates through,
/// with the vertices held fixed.
pub fn envelope_weights(f_from_one: &[f64], r: usize) -> Vec<(usize, f64)> {
    let hull = envelope_vertices(f_from_one);
    let Some(i) = hull.iter().position(|&v| v >= r) else {
        return Vec::new();
    };
    let b = hull[i];
    if b == r || i == 0 {
        return if r == 0 { Vec::new() } else { vec![(r, 1.0)] };
    }
    let a = hull[i - 1];
    let span = (b - a) as f64;
    let wa = (b - r) as f64 / span;
    let wb = (r - a) as f64 / span;
    [(a, wa), (b, wb)]
        .into_iter()
        .filter(|&(j, _)| j >= 1)
        .collect()
}
