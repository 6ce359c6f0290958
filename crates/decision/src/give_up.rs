//! Eq. 18-19: the give-up probability P_g of a robot waiting at a cache, its rescaling into a
//! give-up CDF G (the threshold reading), and the non-adaptive P_g and G's of the strategies
//! (static M, threshold).

#[cfg(test)]
mod tests;

use crate::sigmoid::logistic;
use crate::{GiveUpCtx, GiveUpParams};

/// Eq. 18-19: `P_g = 1/(1+exp(Theta))`, `Theta = K (M (t_m - t_hat)/t_phi_sum + O)`.
///
/// `t_hat` is t_DC (dropping) or t_PC (picking), `t_phi_sum = t_phi1 + t_phi2`, `t_m` the
/// time since the cache activity began. In [0, 1]; nondecreasing in `t_m` when `K < 0` and
/// `M >= 0` (what `DecisionParams::validate` enforces). A `t_phi_sum <= 0` is treated as the
/// smallest positive number (a step at `t_hat`); `M == 0` gives the constant `1/(1+exp(K O))`.
pub fn give_up_probability(t_m: f64, t_hat: f64, t_phi_sum: f64, m: f64, p: &GiveUpParams) -> f64 {
    let t = if t_phi_sum > 0.0 {
        t_phi_sum
    } else {
        f64::MIN_POSITIVE
    };
    let x = if m == 0.0 {
        0.0
    } else {
        m * ((t_m - t_hat) / t)
    };
    logistic(p.k * (x + p.o))
}

/// The give-up CDF `G = (P_t - P_0) / (1 - P_0)` clamped to [0, 1], where `P_t = P_g(t_m)` and
/// `P_0 = P_g(0)`; `G = 1` when `P_0 >= 1` (or is NaN). Nondecreasing in `p_t`; `G(P_0) = 0`.
pub fn rescale(p_t: f64, p_0: f64) -> f64 {
    if p_0.is_nan() || p_0 >= 1.0 {
        return 1.0;
    }
    let g = (p_t - p_0) / (1.0 - p_0);
    if g.is_nan() { 0.0 } else { g.clamp(0.0, 1.0) }
}

/// P_g of Eq. 18-19 with a fixed `m` (strategies m-2011 and m-sgu) at the context's `t_m`,
/// unrescaled, from its estimates: `t_hat = t_DC` or `t_PC` by side, `t_phi_sum = t_phi1 +
/// t_phi2` (the per-look reading of MODEL.md §2.5).
pub fn static_m_give_up_probability(ctx: &GiveUpCtx<'_>, m: f64, p: &GiveUpParams) -> f64 {
    let t_hat = ctx.est.cache_estimate(ctx.side);
    give_up_probability(ctx.t_m, t_hat, ctx.est.t_phi_sum(), m, p)
}

/// G for Eq. 18-19 with a fixed `m` (strategies m-2011 and m-sgu): the P_g of
/// [`static_m_give_up_probability`] rescaled to start at zero (the threshold reading).
pub fn static_m_give_up_cdf(ctx: &GiveUpCtx<'_>, m: f64, p: &GiveUpParams) -> f64 {
    let p_t = static_m_give_up_probability(ctx, m, p);
    let p_0 = static_m_give_up_probability(&GiveUpCtx { t_m: 0.0, ..*ctx }, m, p);
    rescale(p_t, p_0)
}

/// The threshold G (strategies m-2013 and greedy): 1 when `t_m > factor * t_phi1`
/// (dropping) or `t_m > factor * t_phi2` (picking), else 0.
pub fn threshold_give_up_cdf(ctx: &GiveUpCtx<'_>, factor: f64) -> f64 {
    let tau = factor * ctx.est.t_phi(ctx.side);
    if ctx.t_m > tau { 1.0 } else { 0.0 }
}
