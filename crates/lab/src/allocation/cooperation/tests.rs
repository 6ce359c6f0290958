//! phi = 1/a with its SE off hand-made curves (the delta method through the envelope
//! weights), and its refusals.

use super::*;
use crate::allocation::curves::Curve;

fn curves_of(list: &[(u32, &[(f64, f64)])]) -> Curves {
    Curves {
        first_period: 2,
        curves: list
            .iter()
            .map(|&(rate, pts)| {
                let pts: Vec<(f64, f64, usize)> = pts.iter().map(|&(f, se)| (f, se, 30)).collect();
                Curve::from_f(CurveKey::Rate(rate), &pts)
            })
            .collect(),
    }
}

/// Rate 20: f = 3, 6, 9, 10, 10 (SE 0.1, 0.1, 0.2, 0.3, 0.1): a = 2 from 3 to 4 robots, a =
/// 2 f3 - f2 - f4, SE = sqrt(0.1² + (2 · 0.2)² + 0.3²) = sqrt(0.26); phi = 0.5, SE(phi) =
/// SE(a) / 4. Rate 40's curve (straight, a = 0) holds no larger decrease.
#[test]
fn range_max_has_the_delta_method_se_of_the_measured_points() {
    let curves = curves_of(&[
        (
            20,
            &[(3.0, 0.1), (6.0, 0.1), (9.0, 0.2), (10.0, 0.3), (10.0, 0.1)],
        ),
        (
            40,
            &[(2.0, 0.1), (4.0, 0.1), (6.0, 0.1), (8.0, 0.1), (10.0, 0.1)],
        ),
    ]);
    let keys = [CurveKey::Rate(40), CurveKey::Rate(20)];
    let m = range_max(&curves, &keys, 5).expect("a bend");
    assert_eq!((m.key.clone(), m.r), (CurveKey::Rate(20), 3));
    assert!((m.a - 2.0).abs() < 1e-12);
    assert!((m.a_se - 0.26f64.sqrt()).abs() < 1e-12, "{}", m.a_se);
    assert!((m.phi - 0.5).abs() < 1e-12);
    assert!((m.phi_se - 0.26f64.sqrt() / 4.0).abs() < 1e-12);
    // A team of 3 stops before the bend; the straight curves never bend.
    for (keys, team) in [(&keys[..], 3), (&keys[..1], 5)] {
        let e = range_max(&curves, keys, team).expect_err("no bend");
        assert!(e.to_string().contains("never bend"), "{e}");
    }
    let e = range_max(&curves, &[CurveKey::Rate(60)], 5).expect_err("absent");
    assert!(e.to_string().contains("rate 60%"), "{e}");
    let e = range_max(&curves, &keys, 1).expect_err("one robot");
    assert!(e.to_string().contains("no two team sizes"), "{e}");
}
