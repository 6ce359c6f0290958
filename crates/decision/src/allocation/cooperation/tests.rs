//! `fastest_decrease` and `decrease_weights` against hand-made curves: 1/a on concave and
//! production-limited curves, the team size bounding r, the envelope read, the weights
//! rebuilding a.

use super::*;

/// f = 4, 7, 9, 10, 10.5 (concave: s = 4, 3, 2, 1, 0.5), decreases 1, 1, 1, 0.5: a = 1 at r = 1
/// (the first of the ties).
#[test]
fn range_max_is_one_over_the_largest_decrease_on_a_concave_curve() {
    let f = vec![4.0, 7.0, 9.0, 10.0, 10.5];
    let d = fastest_decrease(&[f], 5).expect("a decrease");
    assert_eq!((d.curve, d.r), (0, 1));
    assert!((d.a - 1.0).abs() < 1e-12, "{}", d.a);
    assert!((d.range_max().expect("a > 0") - 1.0).abs() < 1e-12);
}

/// A production-limited curve: f = 3, 6, 9, 10, 10 (s = 3, 3, 3, 1, 0): a = 2 from 3 to 4
/// robots on one curve; another curve, f = 1, 2, 2 (s = 1, 1, 0), decreases by 1 at most. The
/// team size bounds r + 1: with a team of 3 the first curve's bend is out of reach.
#[test]
fn range_max_reads_every_curve_up_to_the_team_size() {
    let steep = vec![3.0, 6.0, 9.0, 10.0, 10.0];
    let flat = vec![1.0, 2.0, 2.0];
    let both = [flat.clone(), steep.clone()];
    let d = fastest_decrease(&both, 5).expect("a decrease");
    assert_eq!((d.curve, d.r), (1, 3));
    assert!((d.a - 2.0).abs() < 1e-12);
    assert!((d.range_max().expect("a > 0") - 0.5).abs() < 1e-12);
    let d = fastest_decrease(&both, 3).expect("a decrease");
    assert_eq!((d.curve, d.r), (0, 2), "{d:?}");
    assert!((d.a - 1.0).abs() < 1e-12);
}

/// The curve is read on its concave envelope: f = 2, 2, 6 (a rise after a flat) is bridged by
/// the chord from (0, 0) to (3, 6), s = 2, 2, 2, so a = 0 and the range has no top.
#[test]
fn range_max_reads_the_envelope_and_has_no_top_on_a_straight_line() {
    let d = fastest_decrease(&[vec![2.0, 2.0, 6.0]], 3).expect("two counts");
    assert_eq!(d.a, 0.0);
    assert_eq!(d.range_max(), None);
    assert_eq!(fastest_decrease(&[vec![5.0]], 8), None, "one count");
    assert_eq!(
        fastest_decrease(&[vec![1.0, 2.0]], 1),
        None,
        "a team of one"
    );
}

/// The weights give a back from the measured points, vertices held fixed: on f = 3, 6, 9,
/// 10, 10, a at r = 3 is s(3) - s(4) = (f3 - f2) - (f4 - f3) = 2 f3 - f2 - f4. On f = 4, 5, 9
/// (the point at 2 is bridged: E(2) = 6.5 from 4 and 9), a at r = 1 is s(1) - s(2) =
/// f1 - (E(2) - f1) = 2 f1 - (f1 + f3) / 2 = 1.5 f1 - 0.5 f3.
#[test]
fn decrease_weights_rebuild_a_from_the_measured_points() {
    let f = vec![3.0, 6.0, 9.0, 10.0, 10.0];
    let w = decrease_weights(&f, 3);
    assert_eq!(w, vec![(2, -1.0), (3, 2.0), (4, -1.0)]);
    let f = vec![4.0, 5.0, 9.0];
    let w = decrease_weights(&f, 1);
    assert_eq!(w, vec![(1, 1.5), (3, -0.5)]);
    let a: f64 = w.iter().map(|&(j, x)| x * f[j - 1]).sum();
    let reference = ReferenceCurve::new(f.clone(), CurveShape::Envelope);
    let want = reference.marginal(1, 0) - reference.marginal(2, 0);
    assert!((a - want).abs() < 1e-12, "{a} {want}");
}
