//! Unit tests of the statistics, against reference values computed with scipy 1.17.1.

use super::*;

/// Asserts `got` is within `rel` relative error of `want` (absolute near 0).
fn close(got: f64, want: f64, rel: f64) {
    let scale = libm::fabs(want).max(1e-300);
    assert!(
        libm::fabs(got - want) <= rel * scale,
        "got {got:e}, want {want:e} (relative error {:e})",
        libm::fabs(got - want) / scale
    );
}

#[test]
fn betai_matches_scipy_betainc() {
    // scipy.special.betainc(a, b, x)
    let cases = [
        (2.0, 3.0, 0.4, 0.5247999999999999),
        (0.5, 0.5, 0.1, 0.20483276469913345),
        (5.0, 1.5, 0.9, 0.7761721343162159),
        (10.0, 20.0, 0.3, 0.3640040810719437),
        (1.75, 0.5, 0.6, 0.2112274823421051),
        (0.5, 2.0, 1e-6, 0.0014999994999999996),
        (300.0, 0.5, 0.999, 0.438654268870091),
    ];
    for (a, b, x, want) in cases {
        close(betai(a, b, x), want, 1e-11);
    }
}

#[test]
fn betai_edges() {
    assert_eq!(betai(2.0, 3.0, 0.0), 0.0);
    assert_eq!(betai(2.0, 3.0, 1.0), 1.0);
    assert_eq!(betai(2.0, 3.0, -0.5), 0.0);
    assert_eq!(betai(2.0, 3.0, 1.5), 1.0);
    assert!(betai(0.0, 3.0, 0.5).is_nan());
    assert!(betai(2.0, -1.0, 0.5).is_nan());
    assert!(betai(2.0, 3.0, f64::NAN).is_nan());
    // Symmetry I_x(a, b) = 1 - I_{1-x}(b, a).
    close(betai(3.0, 7.0, 0.2), 1.0 - betai(7.0, 3.0, 0.8), 1e-13);
}

/// (t, df, scipy.stats.t.cdf(t, df), 2 * scipy.stats.t.sf(abs(t), df), relative tolerance).
///
/// The tolerance is what `statrs` 0.19 achieves: within 1e-12 up to df = 1000 (every test of a
/// sweep has df < 100), 1e-9 at df = 1e6, 1e-8 at df = 1e8 and 1e-5 at df = 9e9, where
/// `x = df / (df + t²)` is too close to 1 for `I_x(df/2, 1/2)` to keep more digits.
const T_CASES: [(f64, f64, f64, f64, f64); 14] = [
    (0.0, 5.0, 0.5, 1.0, 1e-12),
    (1.5, 3.5, 0.8910909064923275, 0.21781818701534503, 1e-12),
    (-2.0, 3.5, 0.06306926128795672, 0.12613852257591343, 1e-12),
    (0.3, 3.5, 0.6094332950800552, 0.7811334098398895, 1e-12),
    (2.5, 10.0, 0.9842765778816955, 0.03144684423660882, 1e-12),
    (-0.7, 1.0, 0.30559988778578523, 0.6111997755715705, 1e-12),
    (
        -4.2,
        7.0,
        0.0020177799626099795,
        0.004035559925219959,
        1e-12,
    ),
    (12.0, 4.0, 0.9998617857257485, 0.000276428548502973, 1e-12),
    (-1.2, 250.5, 0.1156365023415963, 0.2312730046831926, 1e-12),
    (
        1.96,
        1000.0,
        0.9748634075221256,
        0.050273184955748736,
        1e-12,
    ),
    (3.0, 1e6, 0.9986500687292891, 0.0026998625414218, 1e-9),
    (2.2, 1e8, 0.9860965513470574, 0.02780689730588506, 1e-8),
    (3.0, 9e9, 0.9986501019646767, 0.0026997960706466005, 1e-5),
    (
        -5.0,
        3e9,
        2.8665158798532333e-07,
        5.733031759706467e-07,
        1e-7,
    ),
];

#[test]
fn student_t_cdf_matches_scipy() {
    for (t, df, cdf, _, tol) in T_CASES {
        close(student_t_cdf(t, df), cdf, tol);
    }
}

#[test]
fn two_sided_p_matches_scipy() {
    for (t, df, _, p, tol) in T_CASES {
        close(two_sided_p(t, df), p, tol);
        close(two_sided_p(-t, df), p, tol);
    }
}

#[test]
fn t_distribution_edges() {
    assert_eq!(student_t_cdf(f64::INFINITY, 3.0), 1.0);
    assert_eq!(student_t_cdf(f64::NEG_INFINITY, 3.0), 0.0);
    assert_eq!(two_sided_p(f64::INFINITY, 3.0), 0.0);
    assert_eq!(two_sided_p(0.0, 3.0), 1.0);
    // Infinite df is the standard normal: scipy.stats.norm.cdf(1.96) = 0.9750021048517795
    // (statrs's normal is within 1.2e-12 of it).
    close(
        student_t_cdf(1.96, f64::INFINITY),
        0.9750021048517795,
        1e-11,
    );
    assert!(student_t_cdf(1.0, 0.0).is_nan());
    assert!(two_sided_p(f64::NAN, 3.0).is_nan());
}

/// Hand-made paired samples.
const PA: [f64; 8] = [12.1, 14.3, 11.8, 15.2, 13.9, 12.7, 14.8, 13.1];
const PB: [f64; 8] = [11.4, 13.9, 12.2, 14.1, 13.0, 12.9, 13.6, 12.5];
/// Hand-made independent samples with different spreads.
const WA: [f64; 8] = [3.2, 4.8, 2.9, 5.5, 4.1, 3.7, 6.0, 4.4];
const WB: [f64; 8] = [5.9, 7.8, 4.6, 8.9, 6.2, 9.4, 5.1, 7.3];

#[test]
fn paired_t_matches_scipy_ttest_rel() {
    // r = scipy.stats.ttest_rel(PA, PB): r.statistic, r.df, r.pvalue
    let r = paired_t(&PA, &PB).expect("valid samples");
    close(r.t, 2.6189760415273624, 1e-9);
    assert_eq!(r.df, 7.0);
    close(r.p, 0.03446046689898043, 1e-9);
    // Swapping the samples flips the sign only.
    let s = paired_t(&PB, &PA).expect("valid samples");
    close(s.t, -r.t, 1e-12);
    close(s.p, r.p, 1e-12);
}

#[test]
fn welch_t_matches_scipy_ttest_ind_unequal_var() {
    // r = scipy.stats.ttest_ind(WA, WB, equal_var=False): r.statistic, r.df, r.pvalue
    let r = welch_t(&WA, &WB).expect("valid samples");
    close(r.t, -3.554139866241568, 1e-9);
    close(r.df, 11.684651857354012, 1e-9);
    close(r.p, 0.004126483405317851, 1e-9);
}

#[test]
fn t_tests_reject_bad_input() {
    assert!(paired_t(&[1.0], &[2.0]).is_none());
    assert!(paired_t(&[1.0, 2.0], &[1.0, 2.0, 3.0]).is_none());
    assert!(paired_t(&[1.0, f64::NAN], &[1.0, 2.0]).is_none());
    assert!(welch_t(&[1.0], &[1.0, 2.0]).is_none());
    assert!(welch_t(&[1.0, 2.0], &[]).is_none());
    assert!(welch_t(&[1.0, f64::INFINITY], &[1.0, 2.0]).is_none());
}

#[test]
fn t_tests_without_spread() {
    // All differences 0: no evidence of a difference.
    let r = paired_t(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]).expect("valid");
    assert_eq!(
        r,
        TTest {
            t: 0.0,
            df: 2.0,
            p: 1.0
        }
    );
    // All differences equal and non-zero: certain difference, signed infinite t.
    let r = paired_t(&[2.0, 3.0, 4.0], &[1.0, 2.0, 3.0]).expect("valid");
    assert_eq!(
        r,
        TTest {
            t: f64::INFINITY,
            df: 2.0,
            p: 0.0
        }
    );
    let r = paired_t(&[1.0, 2.0, 3.0], &[2.0, 3.0, 4.0]).expect("valid");
    assert_eq!(
        r,
        TTest {
            t: f64::NEG_INFINITY,
            df: 2.0,
            p: 0.0
        }
    );
    // Both samples constant.
    let r = welch_t(&[5.0, 5.0], &[5.0, 5.0, 5.0]).expect("valid");
    assert_eq!(
        r,
        TTest {
            t: 0.0,
            df: 3.0,
            p: 1.0
        }
    );
    let r = welch_t(&[4.0, 4.0], &[5.0, 5.0, 5.0]).expect("valid");
    assert_eq!(
        r,
        TTest {
            t: f64::NEG_INFINITY,
            df: 3.0,
            p: 0.0
        }
    );
    // One sample constant: the df is the other sample's n - 1 and the test is finite.
    // scipy.stats.ttest_ind([4, 4, 4], [1, 2, 3, 4], equal_var=False)
    let r = welch_t(&[4.0, 4.0, 4.0], &[1.0, 2.0, 3.0, 4.0]).expect("valid");
    close(r.t, 2.32379000772445, 1e-9);
    close(r.df, 3.0, 1e-12);
    close(r.p, 0.10272807885839899, 1e-9);
}

#[test]
fn bootstrap_share_is_deterministic_and_in_range() {
    let reps = 7;
    let record = |seed: u64| {
        let mut seen: Vec<Vec<usize>> = Vec::new();
        let share = bootstrap_share(reps, 50, seed, |idx| {
            seen.push(idx.to_vec());
            idx.iter().sum::<usize>() % 2 == 0
        });
        (share, seen)
    };
    let (s1, v1) = record(42);
    let (s2, v2) = record(42);
    let (_, v3) = record(43);
    assert_eq!(s1, s2);
    assert_eq!(v1, v2);
    assert_ne!(v1, v3);
    assert_eq!(v1.len(), 50);
    assert!(
        v1.iter()
            .all(|v| v.len() == reps && v.iter().all(|&i| i < reps))
    );
    // The share is the fraction of resamples on which the closure returned true.
    let trues = v1
        .iter()
        .filter(|v| v.iter().sum::<usize>() % 2 == 0)
        .count();
    assert_eq!(s1, trues as f64 / 50.0);
    // Resamples differ from one another (indices are actually redrawn).
    assert!(v1.windows(2).any(|w| w[0] != w[1]));
}

#[test]
fn bootstrap_share_extremes() {
    assert_eq!(bootstrap_share(10, 100, 1, |_| true), 1.0);
    assert_eq!(bootstrap_share(10, 100, 1, |_| false), 0.0);
    assert_eq!(bootstrap_share(0, 100, 1, |_| true), 0.0);
    assert_eq!(bootstrap_share(10, 0, 1, |_| true), 0.0);
}

/// Several winners on one pass give each the share of its own pass: the same resamples.
#[test]
fn bootstrap_shares_are_the_shares_of_one_pass_each() {
    let tests: [fn(&[usize]) -> bool; 3] = [
        |idx| idx.iter().sum::<usize>() % 2 == 0,
        |idx| idx[0] < 3,
        |idx| idx.iter().filter(|&&i| i == 4).count() > 1,
    ];
    let shares = bootstrap_shares(9, 200, 5, 3, |idx, won| {
        for (w, t) in won.iter_mut().zip(&tests) {
            *w = t(idx);
        }
    });
    for (j, t) in tests.iter().enumerate() {
        assert_eq!(shares[j], bootstrap_share(9, 200, 5, t), "winner {j}");
    }
    assert!(shares.iter().any(|&s| s > 0.0 && s < 1.0), "{shares:?}");
    assert_eq!(
        bootstrap_shares(0, 10, 1, 2, |_, w| w.fill(true)),
        vec![0.0, 0.0]
    );
}

#[test]
fn bootstrap_share_estimates_a_known_probability() {
    // P(indices[0] < reps/2) = 1/2 exactly for even reps; sd of the share over 2000 is ~0.011.
    let reps = 10;
    let share = bootstrap_share(reps, 2000, 7, |idx| idx[0] < reps / 2);
    assert!(libm::fabs(share - 0.5) < 0.05, "share {share}");
    // P(index 0 drawn at least once) = 1 - (1 - 1/reps)^reps = 0.6513215599.
    let share = bootstrap_share(reps, 2000, 8, |idx| idx.contains(&0));
    assert!(libm::fabs(share - 0.651_321_559_9) < 0.05, "share {share}");
}

#[test]
fn median_mean_and_p90_by_nearest_rank() {
    assert_eq!(median_mean_p90(&[]), None);
    assert_eq!(median_mean_p90(&[7]), Some((7, 7.0, 7)));
    // 1..=10: the median is the 5th value, p90 the 9th; the mean 5.5.
    let xs: Vec<u64> = (1..=10).rev().collect();
    assert_eq!(median_mean_p90(&xs), Some((5, 5.5, 9)));
    // 1..=11: the 6th and the 10th (ceil(9.9) = 10).
    let xs: Vec<u64> = (1..=11).collect();
    assert_eq!(median_mean_p90(&xs), Some((6, 6.0, 10)));
}
