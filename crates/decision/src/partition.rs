//! Eq. 17: the probability P? of partitioning (using the cache) given the two round-trip costs.

#[cfg(test)]
mod tests;

use crate::Estimates;
use crate::sigmoid::logistic;

/// Eq. 17 with `a = t_phi1 + t_phi2` (partitioning) and `b = t_Phi` (path):
/// `1/(1+exp(s (b/a - 1)))` if `b > a`, else `1/(1+exp(s (1 - a/b)))`.
///
/// With `s < 0` the result exceeds 1/2 when partitioning is cheaper (`a < b`) and is exactly
/// 1/2 at `a == b`. Guards: a cost `<= 0` is taken as "free" (the ratio against it is
/// infinite): `a <= 0 < b` gives the `b/a -> inf` limit, `b <= 0 < a` the `a/b -> inf` limit,
/// both `<= 0` give 1/2; any NaN gives 1/2. Always in [0, 1].
pub fn partition_probability(a: f64, b: f64, s: f64) -> f64 {
    if a.is_nan() || b.is_nan() || s.is_nan() {
        return 0.5;
    }
    let x = match (a > 0.0, b > 0.0) {
        (false, false) => 0.0,
        (false, true) => f64::INFINITY,
        (true, false) => f64::NEG_INFINITY,
        (true, true) => {
            if b > a {
                b / a - 1.0
            } else {
                1.0 - a / b
            }
        }
    };
    // 0 * inf (s == 0) is NaN, which `logistic` maps to 1/2: the flat sigmoid.
    logistic(s * x)
}

/// Eq. 17 on a robot's estimates: `partition_probability(t_phi1 + t_phi2, t_Phi, s)`.
pub fn estimated_partition_probability(est: &Estimates, s: f64) -> f64 {
    partition_probability(est.t_phi_sum(), est.t_big_phi(), s)
}
