//! Unit and property tests for Eq. 18-19, the rescaling, and the static/threshold G's.

use super::*;
use crate::{CacheSide, Estimates};
use proptest::prelude::*;

fn gp() -> GiveUpParams {
    GiveUpParams::default()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// First t_m (to 1e-6 relative) at which `g(t_m) >= 0.5`, by bisection on [0, hi].
fn median(g: impl Fn(f64) -> f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, hi);
    assert!(g(hi) >= 0.5);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) >= 0.5 { hi = mid } else { lo = mid }
    }
    hi
}

// PS, DC, PC, DN, S, H: t_phi1 = 100 + 300 = 400, t_phi2 = 300 + 300 = 600, sum = 1000.
fn est() -> Estimates {
    Estimates {
        t: [100.0, 300.0, 300.0, 300.0, 1500.0, 2500.0],
    }
}

#[test]
fn eq18_m1_hand_computed() {
    // t_hat = 300, T = 1000, M = 1, K = -0.6, O = -5.
    // t_m = 300:  Theta = -0.6 (0 - 5) = 3,   P = 1/(1+e^3)   = 1/21.085536923187668 = 0.04742587317756678
    // t_m = 2300: Theta = -0.6 (2 - 5) = 1.8, P = 1/(1+e^1.8) = 1/7.0496474644129465 = 0.14185106490048777
    // t_m = 5300: Theta = -0.6 (5 - 5) = 0,   P = 1/2
    let p = |t| give_up_probability(t, 300.0, 1000.0, 1.0, &gp());
    assert!(
        close(p(300.0), 0.047_425_873_177_566_78, 1e-12),
        "{}",
        p(300.0)
    );
    assert!(
        close(p(2300.0), 0.141_851_064_900_487_77, 1e-12),
        "{}",
        p(2300.0)
    );
    assert!(close(p(5300.0), 0.5, 1e-12), "{}", p(5300.0));
}

#[test]
fn eq18_m5_hand_computed() {
    // M = 5: t_m = 500: Theta = -0.6 (5 * 0.2 - 5) = 2.4, P = 1/(1+e^2.4) = 1/12.023176380641601
    //        = 0.08317269649392238;  t_m = 1300: Theta = -0.6 (5 - 5) = 0, P = 1/2.
    let p = |t| give_up_probability(t, 300.0, 1000.0, 5.0, &gp());
    assert!(
        close(p(500.0), 0.083_172_696_493_922_38, 1e-12),
        "{}",
        p(500.0)
    );
    assert!(close(p(1300.0), 0.5, 1e-12), "{}", p(1300.0));
    assert!(close(p(300.0), 0.047_425_873_177_566_78, 1e-12));
}

#[test]
fn guards() {
    // M = 0: constant 1/(1+exp(K O)) = 1/(1+e^3)
    let p0 = give_up_probability(1e9, 300.0, 1000.0, 0.0, &gp());
    assert!(close(p0, 0.047_425_873_177_566_78, 1e-12));
    // T <= 0: a step at t_hat
    assert_eq!(give_up_probability(301.0, 300.0, 0.0, 1.0, &gp()), 1.0);
    assert_eq!(give_up_probability(299.0, 300.0, -1.0, 1.0, &gp()), 0.0);
    assert_eq!(
        give_up_probability(1.0, 1.0, f64::NAN, 1.0, &gp()),
        0.047_425_873_177_566_78
    );
}

#[test]
fn rescale_values() {
    assert_eq!(rescale(0.2, 0.2), 0.0);
    assert_eq!(rescale(1.0, 0.2), 1.0);
    assert!(close(rescale(0.6, 0.2), 0.5, 1e-15));
    assert_eq!(rescale(0.1, 0.2), 0.0, "clamped below");
    assert_eq!(rescale(0.5, 1.0), 1.0, "P_0 = 1: leave at once");
    assert_eq!(rescale(0.5, f64::NAN), 1.0);
    assert_eq!(rescale(f64::NAN, 0.5), 0.0);
}

#[test]
fn static_m1_median_near_t_hat_plus_5_sum() {
    let e = est();
    for side in [CacheSide::Dropping, CacheSide::Picking] {
        let g = |t_m| static_m_give_up_cdf(&GiveUpCtx { est: &e, side, t_m }, 1.0, &gp());
        assert_eq!(g(0.0), 0.0);
        let m = median(g, 1e6);
        let want = 300.0 + 5.0 * 1000.0;
        assert!(m >= want, "rescaling can only delay the median: {m}");
        assert!((m - want) / want < 0.05, "median {m} vs {want}");
        // By hand: P_0 = 1/(1+e^3.18) = 0.03992533395281379; G = 1/2 needs
        // P = (1 + P_0)/2, Theta = ln(1/P - 1), t = t_hat + T (Theta/K - O)/M.
        let p0: f64 = 0.039_925_333_952_813_79;
        let theta = libm::log((1.0 - p0) / (1.0 + p0));
        let exact = 300.0 + 1000.0 * (theta / -0.6 + 5.0);
        assert!(close(m, exact, 1e-6), "{m} vs {exact}");
    }
}

#[test]
fn static_m5_median_near_t_hat_plus_sum() {
    let e = est();
    let g = |t_m| {
        static_m_give_up_cdf(
            &GiveUpCtx {
                est: &e,
                side: CacheSide::Picking,
                t_m,
            },
            5.0,
            &gp(),
        )
    };
    assert_eq!(g(0.0), 0.0);
    let m = median(g, 1e6);
    let want = 300.0 + 1000.0;
    assert!(
        m >= want && (m - want) / want < 0.05,
        "median {m} vs {want}"
    );
}

#[test]
fn thresholds() {
    let e = est(); // t_phi1 = 400, t_phi2 = 600
    let g = |side, t_m| threshold_give_up_cdf(&GiveUpCtx { est: &e, side, t_m }, 3.0);
    assert_eq!(g(CacheSide::Dropping, 0.0), 0.0);
    assert_eq!(
        g(CacheSide::Dropping, 1200.0),
        0.0,
        "not yet: t_m must exceed tau = 1200"
    );
    assert_eq!(g(CacheSide::Dropping, 1200.001), 1.0);
    assert_eq!(g(CacheSide::Picking, 1200.001), 0.0);
    assert_eq!(g(CacheSide::Picking, 1800.0), 0.0);
    assert_eq!(g(CacheSide::Picking, 1800.001), 1.0);
}

proptest! {
    #[test]
    fn raw_pg_in_unit_and_nondecreasing(
        t1 in 0.0f64..1e6, t2 in 0.0f64..1e6, t_hat in 1e-6f64..1e6,
        sum in 1e-6f64..2e6, m in 0.0f64..20.0,
    ) {
        let (lo, hi) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        let a = give_up_probability(lo, t_hat, sum, m, &gp());
        let b = give_up_probability(hi, t_hat, sum, m, &gp());
        prop_assert!((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b));
        prop_assert!(a <= b, "{} > {}", a, b);
        let ga = rescale(a, give_up_probability(0.0, t_hat, sum, m, &gp()));
        let gb = rescale(b, give_up_probability(0.0, t_hat, sum, m, &gp()));
        prop_assert!((0.0..=1.0).contains(&ga) && ga <= gb);
    }
}
