//! The rules of the task-allocation strategies (MODEL.md §3.4), one pure function per rule:
//! D's thesis rule (D-R1/D-R2) and gain rule, SS / SS-TAM's departure (S-R1 and the leaving
//! probability), P's three-way thresholds, and Eq. 13's door give-up.
//!
//! Regions are named by the caller's index (`usize`); a rule that picks "the best neighbour"
//! takes the highest value and, on a tie, the lowest index. NaN values are never a candidate.
//! Draws are the caller's, uniform in [0, 1).

#[cfg(test)]
mod tests;

use crate::allocation::params::{DoorGiveUpParams, GiveUpDraw, PThresholds};
use crate::sigmoid::logistic;

/// The neighbour with the highest value (ties: the lowest index), NaN values skipped.
fn best(options: &[(usize, f64)]) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for &(k, v) in options {
        if v.is_nan() {
            continue;
        }
        let better = match best {
            None => true,
            Some((bk, bv)) => v > bv || (v == bv && k < bk),
        };
        if better {
            best = Some((k, v));
        }
    }
    best
}

/// A D order: `robots` robots of the room are told to go to region `to` ("TAM-Robot order to
/// leave"). Always at least 1 robot, never the room's last one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Order {
    /// The region the robots are ordered to.
    pub to: usize,
    /// How many robots, in 1..=r_i - 1.
    pub robots: u32,
}

/// `x` robots (a whole number by `as`: truncation toward zero, saturating; NaN gives 0), at
/// least 1 and at most `r_i - 1`; the caller has checked `r_i >= 2`.
fn order_size(x: f64, r_i: u32) -> u32 {
    // Precision: `as` is the floor for x >= 0 and saturates; anything below 1 becomes 1.
    (x as u32).clamp(1, r_i - 1)
}

/// D's thesis rule (D-R1/D-R2), `d.rule = "thesis"`. MODEL.md §3.4: "if s_i >= s_j for every
/// neighbour j, nobody leaves; otherwise u_i = floor((1/2) * phi * (s_k - s_i)) robots, at most
/// r_i - 1, are ordered to the best neighbour k". Eq. 9 asks 0 < u_i <= (1/2) phi (s_k - s_i):
/// with `min_one = false` (`d.min_one`, the default) a gap that makes no whole robot orders
/// nobody; `min_one = true` (the earlier reading) orders at least 1.
///
/// `neighbours` are (region, s_j). `None`: nobody leaves (no neighbour is better, no whole
/// robot satisfies Eq. 9 under `min_one = false`, or `r_i <= 1`: a room never loses its last
/// robot).
pub fn d_thesis_order(
    s_i: f64,
    r_i: u32,
    neighbours: &[(usize, f64)],
    phi: f64,
    min_one: bool,
) -> Option<Order> {
    let (k, s_k) = best(neighbours)?;
    if r_i <= 1 || s_k <= s_i || s_i.is_nan() {
        return None;
    }
    let u = 0.5 * phi * (s_k - s_i);
    // A NaN gap (from NaN estimates) is no whole robot either.
    if !min_one && u.partial_cmp(&1.0).is_none_or(|o| o.is_lt()) {
        return None;
    }
    Some(Order {
        to: k,
        robots: order_size(u, r_i),
    })
}

/// D's gain rule, `d.rule = "gain"`. MODEL.md §3.4: "compare the loss s_i(r_i) with the gain
/// g_k = f_k(r_k + 1) - f_k(r_k) of the best neighbour, move only if g_k > s_i(r_i) +
/// `d.dead_band` [...] u_i = max(1, floor(phi * (g_k - s_i) / 2)), at most r_i - 1: it rests at
/// the optimum."
///
/// `gains` are (region, g_k) (from [`TamCurve::gain`](super::TamCurve::gain) or
/// [`ReferenceCurve::gain`](super::ReferenceCurve::gain)); the best neighbour is the one with
/// the highest gain. `None`: nobody leaves (no gain clears the dead band, or `r_i <= 1`).
pub fn d_gain_order(
    s_i: f64,
    r_i: u32,
    gains: &[(usize, f64)],
    dead_band: f64,
    phi: f64,
) -> Option<Order> {
    let (k, g_k) = best(gains)?;
    let clears = g_k > s_i + dead_band;
    if r_i <= 1 || !clears {
        return None;
    }
    Some(Order {
        to: k,
        robots: order_size(phi * (g_k - s_i) / 2.0, r_i),
    })
}

/// An SS / SS-TAM robot's intention: leave for region `to` with probability `p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Departure {
    /// The best better neighbour k.
    pub to: usize,
    /// The probability of leaving, in [0, 1].
    pub p: f64,
}

impl Departure {
    /// With the robot's uniform draw in [0, 1): `Some(to)` (it leaves) when `draw < p`, else
    /// `None` (it stays). p = 0 never leaves; p = 1 always does.
    pub fn decide(&self, draw: f64) -> Option<usize> {
        (draw < self.p).then_some(self.to)
    }
}

/// SS and SS-TAM's robot rule. MODEL.md §3.4: "If r_hat < 1.5 the robot stays (it believes it
/// is alone: S-R1); otherwise it leaves toward the best neighbour k with s_k > s_i with
/// probability p = (1/2) * phi_l * (s_k - s_i) / r_hat, clamped to [0, 1] (phi_l = 1)."
///
/// `neighbours` are (region, s_k): under SS-TAM `s_i` is the TAMs' and s_k the relayed TAM
/// values, under SS the robot's own s_i^l and the heard s_k^l. `r_hat` from
/// [`r_hat_ss_tam`](super::r_hat_ss_tam) or [`r_hat_ss`](super::r_hat_ss). `None`: the robot
/// stays whatever its draw (S-R1, a NaN r_hat, or no better neighbour). A NaN p counts as 0.
pub fn ss_departure(
    r_hat: f64,
    s_i: f64,
    neighbours: &[(usize, f64)],
    phi_l: f64,
) -> Option<Departure> {
    if r_hat.is_nan() || r_hat < 1.5 {
        return None;
    }
    let (k, s_k) = best(neighbours)?;
    if s_i.is_nan() || s_k <= s_i {
        return None;
    }
    let p = 0.5 * phi_l * (s_k - s_i) / r_hat;
    let p = if p.is_nan() { 0.0 } else { p.clamp(0.0, 1.0) };
    Some(Departure { to: k, p })
}

/// P's ratio x = s_i^l / s_j^l, with MODEL.md §3.4's "max(., 0.5) on both estimates".
pub fn p_ratio(s_i: f64, s_j: f64) -> f64 {
    s_i.max(0.5) / s_j.max(0.5)
}

/// P's theta_1 = (2/3) / (1 + exp(rho * (x_j - 1))), the upper end of "go to j" (MODEL.md
/// §3.4). In [0, 2/3]; 1/3 at x_j = 1; decreasing in x_j for rho > 0.
pub fn p_theta_1(x_j: f64, rho: f64) -> f64 {
    (2.0 / 3.0) * logistic(rho * (x_j - 1.0))
}

/// P's theta_2 = 1 - (2/3) / (1 + exp(rho * (x_k - 1))), the lower end of "go to k" (MODEL.md
/// §3.4). In [1/3, 1]; 2/3 at x_k = 1; increasing in x_k for rho > 0.
pub fn p_theta_2(x_k: f64, rho: f64) -> f64 {
    1.0 - (2.0 / 3.0) * logistic(rho * (x_k - 1.0))
}

/// x* = 1 - ln(3) / rho (0.176 at rho = 4/3): the ratio below which one candidate's share
/// (2/3) / (1 + exp(rho (x - 1))) of the unit interval exceeds 1/2. Both x below x* close
/// "stay" (theta_2 < theta_1); a closed "stay" has at least one x below x*; with x_j = x_k = x,
/// "stay" closes exactly when x < x*. (MODEL.md's "only when both x are below" holds for equal
/// x, not in general: x_j = 0.3 and x_k = 0.01 close it at rho = 4/3.)
pub fn p_stay_closes_below(rho: f64) -> f64 {
    1.0 - libm::log(3.0) / rho
}

/// P's three-way choice for a robot in region i. MODEL.md §3.4: "with x_j = s_i^l / s_j^l and
/// x_k = s_i^l / s_k^l for the two other regions (own estimate over heard estimates; a region
/// with no estimate yet is not a candidate), draw p ~ U(0,1): go to j if p < theta_1, go to k
/// if p > theta_2, stay otherwise [...] a draw satisfying both rules goes to the better of j
/// and k".
///
/// `j` and `k` are the two other regions (region, estimate), `None` where there is no estimate
/// yet; the caller passes them in a fixed order (e.g. the lower-numbered as `j`). Returns the
/// region to go to, or `None` to stay. Our choices where MODEL.md is silent:
/// - one candidate: only its own threshold applies (j: go if `draw < theta_1`; k: go if
///   `draw > theta_2`), so its chance of being chosen is what it would be beside the other;
/// - no candidate: stay;
/// - "the better of j and k" is the higher estimate; on a tie, `j`.
///
/// `thresholds = printed` reads Eq. 11-12 exactly as printed ([`p_printed_thresholds`]); a
/// region without an estimate is not a candidate there either, and a printed threshold that
/// reads its ratio takes x = 1 (no information: as good as the robot's own).
pub fn p_choice(
    s_i: f64,
    j: Option<(usize, f64)>,
    k: Option<(usize, f64)>,
    rho: f64,
    thresholds: PThresholds,
    draw: f64,
) -> Option<usize> {
    let (theta_1, theta_2) = match thresholds {
        PThresholds::Properties => (
            j.map_or(0.0, |(_, s_j)| p_theta_1(p_ratio(s_i, s_j), rho)),
            k.map_or(1.0, |(_, s_k)| p_theta_2(p_ratio(s_i, s_k), rho)),
        ),
        PThresholds::Printed => {
            let x = |c: Option<(usize, f64)>| {
                c.map_or((1.0, false), |(_, s)| (p_ratio(s_i, s), s_i > s))
            };
            p_printed_thresholds(x(j), x(k))
        }
    };
    let to_j = j.filter(|_| draw < theta_1);
    let to_k = k.filter(|_| draw > theta_2);
    match (to_j, to_k) {
        (Some((rj, s_j)), Some((rk, s_k))) => Some(if s_k > s_j { rk } else { rj }),
        (Some((rj, _)), None) => Some(rj),
        (None, Some((rk, _))) => Some(rk),
        (None, None) => None,
    }
}

/// P's thresholds as Eq. 11-12 print them (MODEL.md §3.4, `p.thresholds = "printed"`), with
/// R1 = 2/3 and R2 = 4/3: theta_1 = R2 / (1 + exp(R1 (1 - x_k))) if s_i^l > s_k^l, else
/// R2 / (1 + exp(R1 (x_k - 1))); theta_2 = R1 / (1 + exp(R2 (x_j - 1))) if s_i^l > s_j^l, else
/// R1 / (1 + exp(R2 (1 - x_j))). Each argument is (x, whether s_i^l is the larger). theta_1 lies
/// in (2/3, 4/3] and theta_2 in (0, 1/3]: every draw goes somewhere (P-R2: below theta_1, to j;
/// P-R3: above theta_2, to k).
pub fn p_printed_thresholds(j: (f64, bool), k: (f64, bool)) -> (f64, f64) {
    const R1: f64 = 2.0 / 3.0;
    const R2: f64 = 4.0 / 3.0;
    let (x_j, i_above_j) = j;
    let (x_k, i_above_k) = k;
    let e1 = if i_above_k {
        R1 * (1.0 - x_k)
    } else {
        R1 * (x_k - 1.0)
    };
    let e2 = if i_above_j {
        R2 * (x_j - 1.0)
    } else {
        R2 * (1.0 - x_j)
    };
    (R2 * logistic(e1), R1 * logistic(e2))
}

/// Eq. 13's draw (`give_up.draw`): whether a search at give-up probability `pg` is given up at
/// this look. `per-look` compares a fresh `draw()` with `pg`; `once` draws u once per search
/// (kept in `once`, which the caller empties when a search starts) and gives up when
/// `pg >= u`.
pub fn door_give_up(
    mode: GiveUpDraw,
    pg: f64,
    once: &mut Option<f64>,
    draw: &mut dyn FnMut() -> f64,
) -> bool {
    match mode {
        GiveUpDraw::PerLook => draw() < pg,
        GiveUpDraw::Once => pg >= *once.get_or_insert_with(draw),
    }
}

/// Eq. 13, a robot's give-up probability while it looks for a door. MODEL.md §3.4: "P_g = 1 /
/// (1 + exp(K * (M * (t_i - t_hat) / t_hat + O))), K = -0.6, M = 5, O = -5 [...] where t_i is
/// the time spent looking for the door [...] and t_hat the robot's EMA (alpha) of the time to
/// pick and drop one object in this region".
///
/// In [0, 1]; nondecreasing in `t_i` when K < 0 and M >= 0 (what
/// [`AllocationDecisionParams::validate`](super::AllocationDecisionParams::validate) enforces).
/// P_g(0) = 1/(1+exp(K (O - M))) whatever t_hat. A `t_hat <= 0` (or NaN) is treated as the
/// smallest positive number: a step from P_g(0) to 1 as soon as `t_i > 0`.
pub fn door_give_up_probability(t_i: f64, t_hat: f64, p: &DoorGiveUpParams) -> f64 {
    let t = if t_hat > 0.0 {
        t_hat
    } else {
        f64::MIN_POSITIVE
    };
    let x = if p.m == 0.0 {
        0.0
    } else {
        p.m * ((t_i - t) / t)
    };
    logistic(p.k * (x + p.o))
}

/// Eq. 13's t_hat before any object has been picked and dropped in the region. MODEL.md §3.4:
/// "starting at 2 * (source delay + nest delay) + 200 steps".
pub fn initial_door_t_hat(source_delay: f64, nest_delay: f64) -> f64 {
    2.0 * (source_delay + nest_delay) + 200.0
}
