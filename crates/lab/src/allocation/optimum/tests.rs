//! The optimum against a brute-force reference on random (often non-concave, often tied)
//! curves, and against hand-made cases: a convex region greedy allocation would miss, ties,
//! the one-SE set, the margins, the bounds and the distance.

use proptest::prelude::*;

use super::*;
use crate::allocation::curves::Curve;

fn region(f: &[f64], se: &[f64]) -> RegionCurve {
    RegionCurve {
        f: f.to_vec(),
        se: se.to_vec(),
    }
}

/// Every distribution of `q` robots over `k` regions, built region by region (not through
/// `next`), in lexicographic order.
fn all_distributions(q: u32, k: usize) -> Vec<Vec<u32>> {
    if k == 1 {
        return vec![vec![q]];
    }
    let mut out = Vec::new();
    for first in 0..=q {
        for mut rest in all_distributions(q - first, k - 1) {
            rest.insert(0, first);
            out.push(rest);
        }
    }
    out
}

/// The reference: score them all, keep the first of the largest, filter and sort the rest.
fn brute_force(regions: &[RegionCurve], q: u32) -> (Scored, f64, Vec<Scored>) {
    let scored: Vec<Scored> = all_distributions(q, regions.len())
        .into_iter()
        .map(|d| Scored {
            total: regions.iter().zip(&d).map(|(r, &n)| r.f[n as usize]).sum(),
            distribution: d,
        })
        .collect();
    let mut best = scored[0].clone();
    for s in &scored {
        if s.total > best.total {
            best = s.clone();
        }
    }
    let se = regions
        .iter()
        .zip(&best.distribution)
        .map(|(r, &n)| r.se[n as usize].powi(2))
        .sum::<f64>()
        .sqrt();
    let mut near: Vec<Scored> = scored
        .into_iter()
        .filter(|s| s.total >= best.total - se)
        .collect();
    near.sort_by(|a, b| {
        b.total
            .total_cmp(&a.total)
            .then_with(|| a.distribution.cmp(&b.distribution))
    });
    (best, se, near)
}

/// A random region curve for up to `q` robots: f(r) anything in [0, 30) (non-monotone and
/// non-concave), or whole numbers in 0..6 (many ties); SEs in [0, 2).
fn region_strategy(q: u32) -> impl Strategy<Value = RegionCurve> {
    let n = q as usize;
    let values = prop_oneof![
        prop::collection::vec(0.0..30.0f64, n),
        prop::collection::vec((0u8..6).prop_map(f64::from), n),
    ];
    (values, prop::collection::vec(0.0..2.0f64, n)).prop_map(|(f, se)| RegionCurve {
        f: std::iter::once(0.0).chain(f).collect(),
        se: std::iter::once(0.0).chain(se).collect(),
    })
}

fn case() -> impl Strategy<Value = (Vec<RegionCurve>, u32)> {
    (0u32..=12, 1usize..=4)
        .prop_flat_map(|(q, k)| (prop::collection::vec(region_strategy(q), k), Just(q)))
}

proptest! {
    #[test]
    fn the_optimum_is_the_brute_force_one((regions, q) in case()) {
        let o = optimum(&regions, q).expect("optimum");
        let (best, se, near) = brute_force(&regions, q);
        prop_assert_eq!(&o.best, &best);
        prop_assert_eq!(o.se.to_bits(), se.to_bits());
        prop_assert_eq!(&o.near, &near);
        prop_assert_eq!(o.count, all_distributions(q, regions.len()).len() as u128);
        prop_assert!(o.near.iter().all(|s| s.distribution.iter().sum::<u32>() == q));
        prop_assert_eq!(distance(&o.best.distribution, &[best.distribution]), 0.0);
    }
}

#[test]
fn a_convex_region_gets_the_pair_that_greedy_allocation_misses() {
    // One robot at a time to the best marginal gives B first (3 > 1), then either: total 4.
    // Both robots in A give 10.
    let a = region(&[0.0, 1.0, 10.0], &[0.0; 3]);
    let b = region(&[0.0, 3.0, 4.0], &[0.0; 3]);
    let o = optimum(&[a, b], 2).expect("optimum");
    assert_eq!(o.best.distribution, [2, 0]);
    assert_eq!(o.best.total, 10.0);
    assert_eq!(o.near.len(), 1, "SE 0: only the best");
}

#[test]
fn the_envelopes_best_is_scored_on_the_measured_curves() {
    // Region A's envelope is 0, 5, 10 (its measured 1 lies below the chord to 10).
    let key = CurveKey::Rate(20);
    let curve_a = Curve::from_f(key.clone(), &[(1.0, 0.0, 2), (10.0, 0.0, 2)]);
    let env_a = RegionCurve::envelope_of(&curve_a, 2).expect("envelope");
    assert_eq!(env_a.f, [0.0, 5.0, 10.0]);
    let a = RegionCurve::from_curve(&curve_a, 2).expect("measured");
    let b = region(&[0.0, 3.0, 4.0], &[0.0; 3]);
    // Two robots: both agree on (2, 0), a vertex of A's envelope (B is concave: its own).
    let (measured, env) = ([a.clone(), b.clone()], [env_a.clone(), b.clone()]);
    let o = optimum(&measured, 2).expect("optimum");
    let best = envelope_best(&measured, &env, 2, &o).expect("envelopes");
    assert_eq!(best.best.distribution, [2, 0]);
    assert_eq!(best.best.total, 10.0);
    assert!(best.within_one_se);
    // One robot: the envelopes say A (5 > 3), the measured curves B (3 > 1): the envelopes'
    // best scores 1 there, outside the one-SE set.
    let one = |r: &RegionCurve| region(&r.f[..2], &r.se[..2]);
    let (measured, env) = ([one(&a), one(&b)], [one(&env_a), one(&b)]);
    let o = optimum(&measured, 1).expect("optimum");
    assert_eq!(o.best.distribution, [0, 1]);
    let best = envelope_best(&measured, &env, 1, &o).expect("envelopes");
    assert_eq!(best.best.distribution, [1, 0]);
    assert_eq!(best.best.total, 1.0);
    assert!(!best.within_one_se);
    // The envelope is taken over the whole curve before the cut: a later point that lifts the
    // chord, (3, 9) after (1, 1), (2, 2), gives f(1) = 3, f(2) = 6 at a cut of 2 robots.
    let lifted = Curve::from_f(key, &[(1.0, 0.0, 2), (2.0, 0.0, 2), (9.0, 0.0, 2)]);
    assert_eq!(
        RegionCurve::envelope_of(&lifted, 2).expect("envelope").f,
        [0.0, 3.0, 6.0]
    );
    assert_eq!(
        RegionCurve::from_curve(&lifted, 2).expect("measured").f,
        [0.0, 1.0, 2.0]
    );
}

#[test]
fn ties_go_to_the_lexicographically_first_and_the_near_set_is_ordered() {
    let r = region(&[0.0, 3.0, 6.0], &[0.0; 3]);
    let o = optimum(&[r.clone(), r], 2).expect("optimum");
    assert_eq!(o.best.distribution, [0, 2]);
    let near: Vec<Vec<u32>> = o.near.iter().map(|s| s.distribution.clone()).collect();
    assert_eq!(near, [[0, 2], [1, 1], [2, 0]]);
}

#[test]
fn the_one_se_set_and_the_margins_by_hand() {
    // Three regions, 3 robots, 10 distributions. Region 1's second robot is worth 3.4, more
    // than region 3's first (3): (2, 1, 0) = 8.4 + 4 = 12.4 beats (1, 1, 1) = 12.
    let r1 = region(&[0.0, 5.0, 8.4, 9.0], &[0.0, 0.5, 0.5, 0.5]);
    let r2 = region(&[0.0, 4.0, 6.0, 7.0], &[0.0, 0.5, 0.5, 0.5]);
    let r3 = region(&[0.0, 3.0, 4.0, 4.5], &[0.0, 0.5, 0.5, 0.5]);
    let o = optimum(&[r1, r2, r3], 3).expect("optimum");
    assert_eq!(o.best.distribution, [2, 1, 0]);
    assert!((o.best.total - 12.4).abs() < 1e-12);
    // SE of (2, 1, 0): sqrt(0.25 + 0.25 + 0) = 0.7071; floor 11.693: (1, 1, 1) = 12 is in,
    // (2, 0, 1) = 11.4 and (1, 2, 0) = 11 are not.
    assert!((o.se - 0.5f64.sqrt()).abs() < 1e-12);
    let near: Vec<Vec<u32>> = o.near.iter().map(|s| s.distribution.clone()).collect();
    assert_eq!(near, [vec![2, 1, 0], vec![1, 1, 1]]);
    assert_eq!(o.count, 10);
    let m = &o.margins;
    assert_eq!(m.iter().map(|m| m.robots).collect::<Vec<_>>(), [2, 1, 0]);
    assert!((m[0].marginal.expect("s_1") - 3.4).abs() < 1e-12);
    assert!((m[0].marginal_se.expect("se") - 0.5f64.sqrt()).abs() < 1e-12);
    assert!((m[0].gain.expect("gain") - 0.6).abs() < 1e-12);
    assert_eq!((m[1].marginal, m[1].gain), (Some(4.0), Some(2.0)));
    assert_eq!(
        (m[2].marginal, m[2].marginal_se, m[2].gain),
        (None, None, Some(3.0))
    );
}

#[test]
fn distributions_are_counted_and_bounded() {
    assert_eq!(count_distributions(16, 3), 153);
    assert_eq!(count_distributions(32, 3), 561);
    assert_eq!(count_distributions(0, 5), 1);
    assert_eq!(count_distributions(7, 1), 1);
    assert_eq!(count_distributions(7, 0), 0);
    assert_eq!(count_distributions(4, 4), 35);
    assert_eq!(count_distributions(u32::MAX, 16), u128::MAX, "saturates");
    let flat = |q: usize| region(&vec![0.0; q + 1], &vec![0.0; q + 1]);
    let e = optimum(&[flat(2000), flat(2000), flat(2000)], 2000).expect_err("too many");
    assert!(e.to_string().contains("2003001 distributions"), "{e}");
    let e = optimum(&vec![flat(0); MAX_REGIONS + 1], 0).expect_err("too many regions");
    assert!(e.to_string().contains("17 regions"), "{e}");
    assert!(optimum(&[], 0).is_err());
    // Flat curves: every distribution is within one SE (of 0).
    assert_eq!(
        optimum(&[flat(4), flat(4), flat(4)], 4)
            .expect("flat")
            .near
            .len(),
        15
    );
}

#[test]
fn bad_region_curves_are_refused() {
    let ok = region(&[0.0, 1.0, 2.0], &[0.0, 0.1, 0.1]);
    let cases = [
        (region(&[0.0, 1.0], &[0.0, 0.1]), "2 values of f"),
        (region(&[0.0, 1.0, 2.0], &[0.0, 0.1]), "2 of SE"),
        (region(&[1.0, 1.0, 2.0], &[0.0, 0.1, 0.1]), "f(0) = 1"),
        (region(&[0.0, f64::NAN, 2.0], &[0.0, 0.1, 0.1]), "NaN"),
        (region(&[0.0, 1.0, 2.0], &[0.0, f64::INFINITY, 0.1]), "inf"),
        (region(&[0.0, 1.0, 2.0], &[0.0, -0.1, 0.1]), "-0.1"),
    ];
    for (bad, says) in cases {
        let e = optimum(&[ok.clone(), bad], 2).expect_err(says).to_string();
        assert!(e.contains("region 2") && e.contains(says), "{says}: {e}");
    }
}

#[test]
fn region_curves_come_from_the_curves_by_key() {
    let c = Curve::from_f(CurveKey::Rate(20), &[(5.0, 0.5, 30), (9.0, 0.6, 30)]);
    let curves = Curves {
        first_period: 2,
        curves: vec![c],
    };
    let r = regions_for(&curves, &[CurveKey::Rate(20), CurveKey::Rate(20)], 2).expect("two");
    assert_eq!(r[1], region(&[0.0, 5.0, 9.0], &[0.0, 0.5, 0.6]));
    assert_eq!(
        regions_for(&curves, &[CurveKey::Rate(20)], 1).expect("one")[0]
            .f
            .len(),
        2
    );
    let e = regions_for(&curves, &[CurveKey::Rate(40)], 2).expect_err("absent");
    assert!(
        e.to_string().contains("rate 40%") && e.to_string().contains("rate 20%"),
        "{e}"
    );
    let e = regions_for(&curves, &[CurveKey::Rate(20)], 3).expect_err("short");
    assert!(e.to_string().contains("reaches 2 robots"), "{e}");
}

#[test]
fn distance_to_the_nearest_of_a_set() {
    let set = vec![vec![5, 5, 6], vec![4, 6, 6]];
    assert!((distance(&[5, 6, 5], &set) - 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(distance(&[4, 6, 6], &set), 0.0);
    assert!((distance(&[1, 15, 16], &set) - 190f64.sqrt()).abs() < 1e-12);
    assert_eq!(distance(&[5, 5, 6], &[]), f64::INFINITY);
    assert_eq!(
        distance(&[3, 4], &[vec![3, 4, 12]]),
        12.0,
        "a missing region is 0"
    );
}

/// Two rooms at one rate read one curve: at equal team sizes the total holds one estimate
/// twice, so its SE is 2 SE_f(r), not sqrt(2) SE_f(r) (a narrower within-one-SE set).
#[test]
fn a_curve_read_twice_at_one_team_size_is_one_estimate() {
    let curves = crate::allocation::reference_curves().expect("built-in curves");
    let keys = [CurveKey::Rate(40), CurveKey::Rate(40)];
    let regions = regions_for(&curves, &keys, 8).expect("regions");
    let o = optimum(&regions, 8).expect("optimum");
    assert_eq!(o.best.distribution, vec![4, 4], "{:?}", o.best);
    let se4 = curves
        .get(&CurveKey::Rate(40))
        .and_then(|c| c.point(4))
        .expect("f(4) at 40 %")
        .f_se;
    assert!(se4 > 0.0);
    assert!(
        (o.se - 2.0 * se4).abs() < 1e-12,
        "{} against {}",
        o.se,
        2.0 * se4
    );
    // Two rates: two curves, their SEs in quadrature as before.
    let keys = [CurveKey::Rate(40), CurveKey::Rate(60)];
    let regions = regions_for(&curves, &keys, 8).expect("regions");
    let o = optimum(&regions, 8).expect("optimum");
    let se = |rate: u32, n: u32| {
        curves
            .get(&CurveKey::Rate(rate))
            .and_then(|c| c.point(n))
            .expect("a point")
            .f_se
    };
    let (a, b) = (o.best.distribution[0], o.best.distribution[1]);
    let want = (se(40, a) * se(40, a) + se(60, b) * se(60, b)).sqrt();
    assert!((o.se - want).abs() < 1e-12, "{} against {want}", o.se);
}
