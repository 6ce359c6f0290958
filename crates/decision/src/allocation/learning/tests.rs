//! Unit and property tests for the allocation learning: EMAs, the TAMs' curve, the reference
//! curve, period counts and r_hat.

use super::*;
use proptest::prelude::*;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn ema_takes_its_first_measurement_as_is_then_averages() {
    assert_eq!(ema(None, 7.0, 0.6), 7.0);
    // 0.4 * 10 + 0.6 * 5 = 4 + 3 = 7
    assert!(close(ema(Some(10.0), 5.0, 0.6), 7.0));
    // rate 1 forgets the past
    assert_eq!(ema(Some(10.0), 5.0, 1.0), 5.0);
}

#[test]
fn ema_of_mean_applies_eq7_once_to_the_mean_and_keeps_the_estimate_without_reports() {
    assert_eq!(ema_of_mean(None, &[], 0.6), None);
    assert_eq!(ema_of_mean(Some(3.0), &[], 0.6), Some(3.0));
    // mean 4, first value as is
    assert_eq!(ema_of_mean(None, &[2.0, 6.0], 0.6), Some(4.0));
    // 0.4 * 1 + 0.6 * 4 = 2.8 (not two successive updates: 0.4 (0.4 + 1.2) + 3.6 = 4.24)
    let got = ema_of_mean(Some(1.0), &[2.0, 6.0], 0.6).expect("reports");
    assert!(close(got, 2.8), "{got}");
}

#[test]
fn production_ceiling_is_25_objects_at_full_rate() {
    assert_eq!(production_ceiling(100), 25.0);
    assert_eq!(production_ceiling(20), 5.0);
    assert_eq!(production_ceiling(0), 0.0);
}

#[test]
fn tam_curve_f0_is_zero_and_observations_learn_with_lambda() {
    let mut c = TamCurve::new(0.6);
    assert_eq!(c.f(0), Some(0.0));
    assert_eq!(c.f(3), None);
    c.observe(3, 9.0);
    assert_eq!(c.f(3), Some(9.0));
    c.observe(3, 4.0);
    // 0.4 * 9 + 0.6 * 4 = 3.6 + 2.4 = 6
    assert!(close(c.f(3).expect("learned"), 6.0));
    assert_eq!(c.f(2), None);
    assert_eq!(c.f(4), None);
    c.observe(0, 5.0);
    assert_eq!(c.f(0), Some(0.0), "f(0) = 0 always");
    assert_eq!(c.lambda(), 0.6);
}

#[test]
fn tam_marginal_with_both_known_is_the_difference_clamped_at_zero() {
    let mut c = TamCurve::new(0.6);
    c.observe(2, 8.0);
    c.observe(3, 11.0);
    assert_eq!(c.marginal(3, 40), 3.0);
    c.observe(4, 10.0);
    assert_eq!(c.marginal(4, 40), 0.0, "a drop is clamped at 0");
    // f(1) - f(0) = f(1)
    c.observe(1, 5.0);
    assert_eq!(c.marginal(1, 40), 5.0);
}

#[test]
fn tam_marginal_with_only_f_r_known_is_the_average() {
    let mut c = TamCurve::new(0.6);
    c.observe(4, 10.0);
    assert_eq!(c.marginal(4, 80), 2.5);
}

#[test]
fn tam_marginal_of_an_empty_region_is_f1_else_25_op() {
    let mut c = TamCurve::new(0.6);
    assert_eq!(c.marginal(0, 40), 10.0, "25 * 0.4");
    assert_eq!(c.marginal(0, 20), 5.0);
    c.observe(1, 3.0);
    assert_eq!(c.marginal(0, 40), 3.0);
}

#[test]
fn tam_marginal_at_an_unknown_count_uses_the_nearest_lower_average_else_the_shared_ceiling() {
    let mut c = TamCurve::new(0.6);
    // nothing known: 25 * Op / r = 20 / 4
    assert_eq!(c.marginal(4, 80), 5.0);
    // a higher count alone does not help
    c.observe(6, 30.0);
    assert_eq!(c.marginal(4, 80), 5.0);
    // nearest lower known count 2: f(2) / 2 (not f(1))
    c.observe(1, 9.0);
    c.observe(2, 12.0);
    assert_eq!(c.marginal(4, 80), 6.0);
    assert_eq!(c.marginal(3, 80), 6.0);
}

#[test]
fn gain_uses_f_above_where_learned_else_the_marginal() {
    let mut c = TamCurve::new(0.6);
    c.observe(2, 8.0);
    c.observe(3, 11.0);
    assert_eq!(c.gain(2, 40), 3.0);
    // f(4) unknown: s(3) = f(3) - f(2) = 3
    assert_eq!(c.gain(3, 40), 3.0);
    // r = 0: f(1) unknown, s(0) = 25 * 0.4
    assert_eq!(c.gain(0, 40), 10.0);
    c.observe(4, 9.0);
    assert_eq!(c.gain(3, 40), 0.0, "clamped");
}

#[test]
fn reference_curve_reads_the_measured_table() {
    let c = ReferenceCurve::new(vec![4.0, 7.0, 9.0, 9.5, 9.25], CurveShape::Measured);
    assert_eq!(c.max_robots(), 5);
    assert_eq!(c.f(0), Some(0.0));
    assert_eq!(c.f(1), Some(4.0));
    assert_eq!(c.f(6), None);
    assert_eq!(c.marginal(0, 40), 4.0, "empty region: f(1)");
    assert_eq!(c.marginal(1, 40), 4.0);
    assert_eq!(c.marginal(3, 40), 2.0);
    assert_eq!(c.marginal(5, 40), 0.0, "clamped");
    // beyond R: f(5) / 5
    assert_eq!(c.marginal(7, 40), 9.25 / 5.0);
    assert_eq!(c.gain(2, 40), 2.0);
    assert_eq!(c.gain(5, 40), 0.0, "no f(6): s(5)");
    let empty = ReferenceCurve::new(Vec::new(), CurveShape::Envelope);
    assert_eq!(empty.marginal(0, 100), 25.0);
}

#[test]
fn the_envelope_bridges_a_dip_and_keeps_the_vertices() {
    // f: 1, 1.5, 3, 3.5, 3.5, whose marginals 1, 0.5, 1.5, 0.5, 0 rise at r = 3. The upper
    // hull of (0,0) (1,1) (2,1.5) (3,3) (4,3.5) (5,3.5) drops (2,1.5), which lies below the
    // chord (1,1)-(3,3), and bridges it at 2.0; (1,1), on the chord (0,0)-(3,3), stays.
    let e = concave_envelope(&[1.0, 1.5, 3.0, 3.5, 3.5]);
    assert_eq!(e, vec![1.0, 2.0, 3.0, 3.5, 3.5]);
    // A rise at the start: (1, 0.2), (2, 2): the chord from (0,0) to (2,2) lifts f(1) to 1.
    assert_eq!(concave_envelope(&[0.2, 2.0, 2.5]), vec![1.0, 2.0, 2.5]);
    // Concave input: unchanged, bit for bit.
    let concave = [4.0, 7.0, 9.0, 9.5, 9.25];
    assert_eq!(concave_envelope(&concave), concave.to_vec());
    assert!(concave_envelope(&[]).is_empty());
    assert_eq!(concave_envelope(&[-1.0]), vec![-1.0]);
    // The reference curve reads the envelope by default: s(2) = 1, g(1) = 1 (measured: 0.5).
    let c = ReferenceCurve::new(vec![1.0, 1.5, 3.0, 3.5, 3.5], CurveShape::Envelope);
    assert_eq!(c.marginal(2, 100), 1.0);
    assert_eq!(c.gain(1, 100), 1.0);
    let m = ReferenceCurve::new(vec![1.0, 1.5, 3.0, 3.5, 3.5], CurveShape::Measured);
    assert_eq!(m.gain(1, 100), 0.5);
}

#[test]
fn period_count_is_the_count_held_longest_ties_to_the_lower() {
    assert_eq!(period_count(&[(5, 600), (6, 400)]), 5);
    assert_eq!(period_count(&[(5, 400), (6, 600)]), 6);
    assert_eq!(period_count(&[(6, 500), (5, 500)]), 5, "tie: the lower");
    // spans of one count add up: 4 held 300 + 300 = 600 > 400
    assert_eq!(period_count(&[(4, 300), (5, 400), (4, 300)]), 4);
    assert_eq!(period_count(&[(7, 1000)]), 7);
    assert_eq!(period_count(&[]), 0);
}

#[test]
fn r_hat_rules() {
    // SS-TAM: U / max(s^l, 0.5)
    assert_eq!(r_hat_ss_tam(12.0, 3.0), 4.0);
    assert_eq!(r_hat_ss_tam(3.0, 0.1), 6.0, "s^l floored at 0.5");
    assert_eq!(r_hat_ss_tam(0.0, 2.0), 0.0);
    // SS: 1 + distinct robots heard
    assert_eq!(r_hat_ss(0), 1.0);
    assert_eq!(r_hat_ss(4), 5.0);
}

proptest! {
    #[test]
    fn marginals_are_non_negative_and_finite(
        obs in proptest::collection::vec((0u32..12, 0.0f64..30.0), 0..20),
        r in 0u32..15,
        rate in 0u32..=100,
    ) {
        let mut c = TamCurve::new(0.6);
        for (count, u) in obs {
            c.observe(count, u);
        }
        for s in [c.marginal(r, rate), c.gain(r, rate)] {
            prop_assert!(s.is_finite() && s >= 0.0, "{s}");
        }
    }

    #[test]
    fn the_average_bounds_the_marginal_on_a_concave_curve(
        increments in proptest::collection::vec(0.0f64..10.0, 1..12),
    ) {
        // A concave curve from decreasing increments; every f known.
        let mut inc = increments;
        inc.sort_by(|a, b| b.total_cmp(a));
        let f: Vec<f64> = inc
            .iter()
            .scan(0.0, |acc, d| {
                *acc += d;
                Some(*acc)
            })
            .collect();
        let reference = ReferenceCurve::new(f.clone(), CurveShape::Measured);
        for r in 1..=reference.max_robots() {
            let avg = f[(r - 1) as usize] / f64::from(r);
            prop_assert!(reference.marginal(r, 100) <= avg + 1e-9);
        }
    }

    #[test]
    fn the_envelope_is_the_least_concave_majorant(
        f in proptest::collection::vec(-5.0f64..20.0, 0..40),
    ) {
        let e = concave_envelope(&f);
        prop_assert_eq!(e.len(), f.len());
        let at = |v: &[f64], r: usize| if r == 0 { 0.0 } else { v[r - 1] };
        for r in 1..=f.len() {
            // on or above every measured point
            prop_assert!(e[r - 1] >= f[r - 1] - 1e-9, "r = {r}");
            // concave: non-increasing marginals (f(0) = 0 included)
            if r >= 2 {
                let (s_prev, s) = (at(&e, r - 1) - at(&e, r - 2), at(&e, r) - at(&e, r - 1));
                prop_assert!(s <= s_prev + 1e-9, "r = {r}: {s} > {s_prev}");
            }
        }
        if let Some(last) = f.last() {
            prop_assert_eq!(e.last(), Some(last), "the last point is a vertex");
        }
        // least: the envelope of the envelope is itself, and the envelope touches the
        // measured curve at every vertex (a point where its marginal drops).
        let again = concave_envelope(&e);
        for (a, b) in again.iter().zip(&e) {
            prop_assert!((a - b).abs() <= 1e-9);
        }
        for r in 1..f.len() {
            let (s, s_next) = (at(&e, r) - at(&e, r - 1), at(&e, r + 1) - at(&e, r));
            if s_next < s - 1e-9 {
                prop_assert!((e[r - 1] - f[r - 1]).abs() <= 1e-9, "a kink at r = {r} is measured");
            }
        }
    }

    #[test]
    fn ema_stays_between_the_old_value_and_the_measurement(
        old in -100.0f64..100.0, x in -100.0f64..100.0, rate in 0.0f64..=1.0,
    ) {
        let e = ema(Some(old), x, rate);
        prop_assert!(e >= old.min(x) - 1e-9 && e <= old.max(x) + 1e-9);
    }

    #[test]
    fn period_count_is_one_of_the_counts_held_longest(
        held in proptest::collection::vec((0u32..8, 0u64..1000), 1..10),
    ) {
        let c = period_count(&held);
        let total = |k: u32| held.iter().filter(|h| h.0 == k).map(|h| h.1).sum::<u64>();
        let best = held.iter().map(|h| total(h.0)).max().unwrap_or(0);
        prop_assert_eq!(total(c), best);
        prop_assert!(held.iter().all(|h| total(h.0) < best || h.0 >= c));
    }
}
