//! The curves' statistics against hand-computed values: f, s and their SEs on a tiny dataset,
//! the concavity check on a made-up convex bump, the optimal size and the inflection.

use super::*;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

/// Rate 20: one robot, replicates whose periods 2..=3 average 3 and 5; two robots, 6, 7 and 8.
fn tiny() -> PeriodCounts {
    let mut c = PeriodCounts::new();
    c.add(CurveKey::Rate(20), 1, vec![9, 2, 4]);
    c.add(CurveKey::Rate(20), 1, vec![9, 4, 6]);
    for x in [6, 7, 8] {
        c.add(CurveKey::Rate(20), 2, vec![0, x, x]);
    }
    c
}

#[test]
fn f_s_and_their_standard_errors_by_hand() {
    let cs = curves(&tiny(), 2).expect("curves");
    assert_eq!(cs.first_period, 2);
    let c = cs.get(&CurveKey::Rate(20)).expect("rate 20");
    let (p1, p2) = (c.points[0], c.points[1]);
    // r = 1: means 3 and 5: f = 4, sd = sqrt(2), SE = sqrt(2)/sqrt(2) = 1; s = f - 0.
    assert_eq!((p1.robots, p1.n), (1, 2));
    assert!(close(p1.f_mean, 4.0) && close(p1.f_se, 1.0), "{p1:?}");
    assert!(close(p1.s_mean, 4.0) && close(p1.s_se, 1.0), "{p1:?}");
    // r = 2: means 6, 7, 8: f = 7, sd = 1, SE = 1/sqrt(3); s = 3, SE = sqrt(1 + 1/3).
    assert_eq!((p2.robots, p2.n), (2, 3));
    assert!(
        close(p2.f_mean, 7.0) && close(p2.f_se, 1.0 / 3f64.sqrt()),
        "{p2:?}"
    );
    assert!(
        close(p2.s_mean, 3.0) && close(p2.s_se, (4.0f64 / 3.0).sqrt()),
        "{p2:?}"
    );
    // From period 1: r = 1 means 15/3 and 19/3, f = 17/3.
    let all = curves(&tiny(), 1).expect("from period 1");
    assert!(close(all.curves[0].points[0].f_mean, 17.0 / 3.0));
}

#[test]
fn rates_come_before_labels_and_each_curve_is_separate() {
    let mut c = tiny();
    for x in [10, 12] {
        c.add(CurveKey::Label("partition per episode".into()), 1, vec![x]);
    }
    c.add(CurveKey::Rate(5), 1, vec![1, 1, 1]);
    c.add(CurveKey::Rate(5), 1, vec![1, 1, 1]);
    // One design for all: the label's replicates have 1 period, the rates' 3.
    let e = curves(&c, 1).expect_err("mixed designs").to_string();
    assert!(e.contains("the same number of periods"), "{e}");
    let mut c = PeriodCounts::new();
    for x in [10, 12] {
        c.add(CurveKey::Label("b".into()), 1, vec![x]);
        c.add(CurveKey::Label("a".into()), 1, vec![x + 1]);
        c.add(CurveKey::Rate(40), 1, vec![x + 2]);
    }
    let cs = curves(&c, 1).expect("curves");
    let keys: Vec<String> = cs.curves.iter().map(|c| c.key.to_string()).collect();
    assert_eq!(keys, ["rate 40%", "a", "b"]);
    assert!(close(cs.curves[1].points[0].f_mean, 12.0));
}

#[test]
fn refusals_name_what_is_wrong() {
    let err = |c: &PeriodCounts, first: usize| curves(c, first).expect_err("refused").to_string();
    assert!(err(&PeriodCounts::new(), 2).contains("none"));
    assert!(err(&tiny(), 0).contains("first_period"));
    assert!(err(&tiny(), 4).contains("3 periods"));
    let mut gap = tiny();
    gap.add(CurveKey::Rate(20), 4, vec![1, 1, 1]);
    gap.add(CurveKey::Rate(20), 4, vec![1, 1, 1]);
    let e = err(&gap, 2);
    assert!(e.contains("team size 4 where 3 was expected"), "{e}");
    let mut one = tiny();
    one.add(CurveKey::Rate(20), 3, vec![1, 1, 1]);
    assert!(err(&one, 2).contains("3 robots: 1"), "{}", err(&one, 2));
    let mut short = tiny();
    short.add(CurveKey::Rate(20), 2, vec![1, 1]);
    assert!(err(&short, 2).contains("replicate 3 has 2 periods"));
    assert_eq!(tiny().replicates(&CurveKey::Rate(20), 2).len(), 3);
    assert!(tiny().replicates(&CurveKey::Rate(40), 2).is_empty());
}

/// A curve of the given f(r), every SE `se`.
fn curve_of(f: &[f64], se: f64) -> Curve {
    let f: Vec<(f64, f64, usize)> = f.iter().map(|&m| (m, se, 30)).collect();
    Curve::from_f(CurveKey::Rate(20), &f)
}

#[test]
fn a_convex_bump_is_a_concavity_exception() {
    // s = 1, 1, 3, 1, 0.5: s(3) - s(2) = 2 against 2 SE = 2 sqrt(0.01 + 0.04 + 0.01).
    let c = curve_of(&[1.0, 2.0, 5.0, 6.0, 6.5], 0.1);
    let b = c.concavity_exceptions();
    assert_eq!(b.len(), 1, "{b:?}");
    assert_eq!(b[0].robots, 2);
    assert!(
        close(b[0].rise, 2.0) && close(b[0].se, 0.06f64.sqrt()),
        "{b:?}"
    );
    // The same bump within error when the means are uncertain (2 SE = 2 sqrt(6) > 2).
    assert!(
        curve_of(&[1.0, 2.0, 5.0, 6.0, 6.5], 1.0)
            .concavity_exceptions()
            .is_empty()
    );
    // A concave curve has none.
    assert!(
        curve_of(&[5.0, 9.0, 12.0, 14.0], 0.0)
            .concavity_exceptions()
            .is_empty()
    );
}

#[test]
fn the_concavity_se_is_that_of_the_second_difference() {
    // s(2) - s(1) = 0.42. Its SE is sqrt(0.01 + 4 * 0.01 + 0) = 0.2236 (2 SE = 0.447): within
    // error. Adding the SEs of s(1) and s(2) in quadrature (0.173, 2 SE = 0.346) would flag it.
    assert!(
        curve_of(&[1.0, 2.42], 0.1)
            .concavity_exceptions()
            .is_empty()
    );
    // At r = 1 the f(0) term is 0: a rise of 0.46 > 0.447 is flagged.
    let b = curve_of(&[1.0, 2.46], 0.1).concavity_exceptions();
    assert_eq!(b.iter().map(|b| b.robots).collect::<Vec<_>>(), [1]);
}

#[test]
fn optimal_size_and_inflection_by_hand() {
    let c = curve_of(&[1.0, 2.0, 5.0, 6.0, 6.5], 0.1);
    assert_eq!(c.optimal_size(1.0), Some(4), "the largest r with s(r) >= 1");
    assert_eq!(c.optimal_size(0.5), Some(5));
    assert_eq!(c.optimal_size(3.0), Some(3));
    assert_eq!(c.optimal_size(3.5), None);
    assert_eq!(c.inflection(), Some(3));
    // Ties of the largest s go to the smallest r.
    assert_eq!(curve_of(&[2.0, 4.0, 5.0], 0.0).inflection(), Some(1));
    let empty = curve_of(&[], 0.0);
    assert_eq!((empty.inflection(), empty.optimal_size(1.0)), (None, None));
    assert_eq!((c.max_robots(), empty.max_robots()), (5, 0));
    assert_eq!(c.point(3).map(|p| p.s_mean), Some(3.0));
    assert!(c.point(0).is_none() && c.point(6).is_none());
}
