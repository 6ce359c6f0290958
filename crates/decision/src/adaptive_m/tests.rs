//! Unit and property tests for Eq. 20 and the closed-form adaptive give-up.

use super::*;
use crate::give_up_probability;
use proptest::prelude::*;

fn gp() -> GiveUpParams {
    GiveUpParams::default()
}

// PS, DC, PC, DN, S, H: sum = 1000, t_Phi = 4000, t_DC = t_PC = 300.
fn est() -> Estimates {
    Estimates {
        t: [100.0, 300.0, 300.0, 300.0, 1500.0, 2500.0],
    }
}

#[test]
fn eq20_hand_computed() {
    // M = -2 (-5) 1000 / (4000 - 600 + 1) = 10000 / 3401 = 2.940311673037342
    let m = eq20_m(1000.0, 4000.0, 300.0, -5.0);
    assert!((m - 10000.0 / 3401.0).abs() < 1e-12, "{m}");
    assert_eq!(adaptive_m(&est(), CacheSide::Dropping, &gp()), Some(m));
    // Leave at once: t_hat = 2000.5 makes the denominator 0.
    let mut e = est();
    e.set(crate::Task::PC, 2000.5);
    assert_eq!(adaptive_m(&e, CacheSide::Picking, &gp()), None);
    assert!(adaptive_m(&e, CacheSide::Dropping, &gp()).is_some());
}

#[test]
fn closed_form_hand_computed() {
    // Theta = K O (t_Phi + 1 - 2 t_m)/(t_Phi + 1 - 2 t_hat) = 3 (4001 - 2 t_m)/3401.
    // t_m = 2000.5: Theta = 0, P = 1/2.  t_m = 300: Theta = 3, P = 1/(1+e^3) = 0.04742587317756678.
    let p = |t| give_up_probability_adaptive(t, 300.0, 4000.0, &gp());
    assert_eq!(p(2000.5), 0.5);
    assert!(
        (p(300.0) - 0.047_425_873_177_566_78).abs() < 1e-12,
        "{}",
        p(300.0)
    );
}

#[test]
fn leave_at_once() {
    // t_hat >= (t_Phi + 1)/2 = 2000.5: P_g = 1 at every t_m, so G = 1 from the start.
    for t_hat in [2000.5, 2500.0, 1e6] {
        assert_eq!(give_up_probability_adaptive(0.0, t_hat, 4000.0, &gp()), 1.0);
        assert_eq!(give_up_probability_adaptive(1e6, t_hat, 4000.0, &gp()), 1.0);
        let mut e = est();
        e.set(crate::Task::DC, t_hat);
        let ctx = GiveUpCtx {
            est: &e,
            side: CacheSide::Dropping,
            t_m: 0.0,
        };
        assert_eq!(adaptive_give_up_cdf(&ctx, &gp()), 1.0);
    }
    // just below the edge it does not leave at once
    let mut e = est();
    e.set(crate::Task::DC, 2000.0);
    let ctx = GiveUpCtx {
        est: &e,
        side: CacheSide::Dropping,
        t_m: 0.0,
    };
    assert_eq!(adaptive_give_up_cdf(&ctx, &gp()), 0.0);
}

#[test]
fn median_near_half_t_big_phi() {
    let e = est();
    for side in [CacheSide::Dropping, CacheSide::Picking] {
        let g = |t_m| adaptive_give_up_cdf(&GiveUpCtx { est: &e, side, t_m }, &gp());
        assert_eq!(g(0.0), 0.0);
        let (mut lo, mut hi) = (0.0, 1e6);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) >= 0.5 { hi = mid } else { lo = mid }
        }
        let want = (4000.0 + 1.0) / 2.0;
        assert!(
            hi >= want && (hi - want) / want < 0.05,
            "median {hi} vs {want}"
        );
    }
}

proptest! {
    #[test]
    fn closed_form_equals_eq18_with_eq20(
        t_m in 0.0f64..1e6, t_hat in 1e-3f64..1e6, sum in 1e-3f64..2e6, big in 1e-3f64..2e6,
    ) {
        let d = big - 2.0 * t_hat + 1.0;
        prop_assume!(d > 1e-3 * (big + 1.0));
        let m = eq20_m(sum, big, t_hat, gp().o);
        let a = give_up_probability_adaptive(t_m, t_hat, big, &gp());
        let b = give_up_probability(t_m, t_hat, sum, m, &gp());
        prop_assert!((a - b).abs() < 1e-9, "closed {} vs eq18 {} (M = {})", a, b, m);
    }

    #[test]
    fn adaptive_in_unit_and_nondecreasing(
        t1 in 0.0f64..1e6, t2 in 0.0f64..1e6, t_hat in 1e-6f64..1e6, big in 1e-6f64..2e6,
    ) {
        let (lo, hi) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        let a = give_up_probability_adaptive(lo, t_hat, big, &gp());
        let b = give_up_probability_adaptive(hi, t_hat, big, &gp());
        prop_assert!((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b));
        prop_assert!(a <= b, "{} > {}", a, b);
    }
}
