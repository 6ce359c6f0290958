//! Eq. 20: the adaptive M of strategy m-agu, and Eq. 18-19 with it substituted in closed form.

#[cfg(test)]
mod tests;

use crate::give_up::rescale;
use crate::sigmoid::logistic;
use crate::{CacheSide, Estimates, GiveUpCtx, GiveUpParams};

/// Eq. 20 as written: `M = -2 O t_phi_sum / (t_big_phi - 2 t_hat + 1)`.
///
/// No guard: the pole at `t_hat = (t_big_phi + 1)/2` gives an infinite or NaN value, and past
/// it the value is negative. Use [`adaptive_m`] for a guarded value, or
/// [`give_up_probability_adaptive`] for the probability itself.
pub fn eq20_m(t_phi_sum: f64, t_big_phi: f64, t_hat: f64, o: f64) -> f64 {
    -2.0 * o * t_phi_sum / (t_big_phi - 2.0 * t_hat + 1.0)
}

/// Eq. 20's M for a robot's estimates on a cache side (`t_hat` = t_DC or t_PC), or `None`
/// where the denominator `t_Phi - 2 t_hat + 1` is `<= 0` (the robot leaves at once).
pub fn adaptive_m(est: &Estimates, side: CacheSide, p: &GiveUpParams) -> Option<f64> {
    let t_hat = est.cache_estimate(side);
    let d = est.t_big_phi() - 2.0 * t_hat + 1.0;
    if d > 0.0 {
        Some(eq20_m(est.t_phi_sum(), est.t_big_phi(), t_hat, p.o))
    } else {
        None
    }
}

/// Eq. 18-19 with Eq. 20's M substituted, in closed form (no pole):
/// `Theta = K O (t_Phi + 1 - 2 t_m) / (t_Phi + 1 - 2 t_hat)`, `P_g = 1/(1+exp(Theta))`.
///
/// The median is at `t_m = (t_Phi + 1)/2`. When `t_hat >= (t_Phi + 1)/2` (denominator `<= 0`,
/// or NaN) the robot leaves at once: `P_g = 1`. Nondecreasing in `t_m` when `K O > 0`.
pub fn give_up_probability_adaptive(t_m: f64, t_hat: f64, t_big_phi: f64, p: &GiveUpParams) -> f64 {
    let c = t_big_phi + 1.0;
    let d = c - 2.0 * t_hat;
    if d.is_nan() || d <= 0.0 {
        return 1.0;
    }
    logistic((p.k * p.o) * ((c - 2.0 * t_m) / d))
}

/// P_g for m-agu (and oracle) at the context's `t_m`: the closed-form adaptive Eq. 18-20 on
/// the context's side, unrescaled (the per-look reading of MODEL.md §2.5).
pub fn adaptive_give_up_probability(ctx: &GiveUpCtx<'_>, p: &GiveUpParams) -> f64 {
    let t_hat = ctx.est.cache_estimate(ctx.side);
    give_up_probability_adaptive(ctx.t_m, t_hat, ctx.est.t_big_phi(), p)
}

/// G for m-agu (and oracle): the P_g of [`adaptive_give_up_probability`] rescaled to start at
/// zero (the threshold reading).
pub fn adaptive_give_up_cdf(ctx: &GiveUpCtx<'_>, p: &GiveUpParams) -> f64 {
    let p_t = adaptive_give_up_probability(ctx, p);
    let p_0 = adaptive_give_up_probability(&GiveUpCtx { t_m: 0.0, ..*ctx }, p);
    rescale(p_t, p_0)
}
