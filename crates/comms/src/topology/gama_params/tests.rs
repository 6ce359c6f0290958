//! Unit tests for gama parameter validation.

use super::*;

#[test]
fn defaults_are_valid() {
    let p = GamaParams::default();
    assert_eq!(p.lambda, 0.9);
    assert_eq!(p.beta, 0.15);
    assert_eq!(p.low_degree, 2);
    assert_eq!(p.high_degree, None);
    assert_eq!(p.keep, LinkChoice::Ring);
    assert_eq!(p.change, ChangeMeasure::LogRatio);
    assert_eq!(p.rule, GamaRule::Banded);
    assert_eq!(p.pnp_from, PnpSource::Completed);
    assert_eq!(p.feed, FilterFeed::All);
    assert_eq!((p.margin, p.min_dwell), (0.4, 5));
    assert_eq!(p.validate(), Ok(()));
    let bad = GamaParams {
        margin: f64::NAN,
        ..GamaParams::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(CommsError::InvalidParam {
            key: "gama.margin",
            ..
        })
    ));
}

#[test]
fn errors_name_the_key() {
    for lambda in [0.0, 1.5, f64::NAN] {
        let p = GamaParams {
            lambda,
            ..GamaParams::default()
        };
        let e = p.validate().expect_err("bad lambda").to_string();
        assert!(e.contains("gama.lambda") && e.contains("(0, 1]"), "{e}");
    }
    let p = GamaParams {
        lambda: 1.0,
        ..GamaParams::default()
    };
    assert_eq!(p.validate(), Ok(()));
    for beta in [0.0, -0.1, f64::INFINITY] {
        let p = GamaParams {
            beta,
            ..GamaParams::default()
        };
        let e = p.validate().expect_err("bad beta").to_string();
        assert!(e.contains("gama.beta"), "{e}");
    }
    let p = GamaParams {
        low_degree: 5,
        high_degree: Some(3),
        ..GamaParams::default()
    };
    let e = p.validate().expect_err("low > high").to_string();
    assert!(e.contains("gama.low_degree"), "{e}");
}
