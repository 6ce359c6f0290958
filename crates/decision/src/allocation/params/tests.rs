//! Unit tests for `AllocationDecisionParams`: defaults, serde (deny_unknown_fields), validation.

use super::*;

#[test]
fn defaults_are_the_spec_values_and_valid() {
    let p = AllocationDecisionParams::default();
    assert_eq!(p.lambda, 0.6);
    assert_eq!(p.alpha, 0.6);
    assert_eq!(p.phi, Cooperation::RangeMax);
    assert_eq!(p.phi_l, Cooperation::RangeMax);
    assert_eq!(p.d.gain_phi, 1.0);
    assert!(!p.d.min_one);
    assert_eq!(p.rho, 4.0 / 3.0);
    assert_eq!(p.relay_hops, 3);
    assert_eq!(p.d.rule, DRule::Thesis);
    assert_eq!(p.d.dead_band_curve, 0.0);
    assert_eq!(p.d.dead_band_learned, 0.5);
    assert_eq!(p.d.pending, DPending::Counted);
    assert_eq!(p.estimator, Estimator::Learned);
    assert_eq!(p.curve_shape, CurveShape::Envelope);
    assert_eq!(
        p.give_up,
        DoorGiveUpParams {
            k: -0.6,
            m: 5.0,
            o: -5.0,
            draw: GiveUpDraw::PerLook,
        }
    );
    assert_eq!(p.p.thresholds, PThresholds::Properties);
    assert_eq!(p.validate(), Ok(()));
}

#[test]
fn the_dead_band_follows_the_estimator() {
    let mut p = AllocationDecisionParams::default();
    assert_eq!(p.dead_band(), 0.5);
    p.estimator = Estimator::Curve;
    assert_eq!(p.dead_band(), 0.0);
}

#[test]
fn serde_defaults_partial_names_and_round_trip() {
    let p: AllocationDecisionParams = serde_json::from_str("{}").expect("empty object");
    assert_eq!(p, AllocationDecisionParams::default());
    let p: AllocationDecisionParams = serde_json::from_str(
        r#"{"rho": 2, "d": {"rule": "gain"}, "estimator": "curve", "curve_shape": "measured", "give_up": {"m": 3}}"#,
    )
    .expect("partial");
    assert_eq!(p.rho, 2.0);
    assert_eq!(p.d.rule, DRule::Gain);
    assert_eq!(p.d.dead_band_learned, 0.5);
    assert_eq!(p.estimator, Estimator::Curve);
    assert_eq!(p.curve_shape, CurveShape::Measured);
    assert_eq!(p.give_up.m, 3.0);
    assert_eq!(p.give_up.k, -0.6);
    let back: AllocationDecisionParams =
        serde_json::from_str(&serde_json::to_string(&p).expect("ser")).expect("de");
    assert_eq!(back, p);
    for (r, name) in [(DRule::Thesis, "thesis"), (DRule::Gain, "gain")] {
        assert_eq!(r.name(), name);
        assert_eq!(
            serde_json::to_string(&r).expect("ser"),
            format!("\"{name}\"")
        );
    }
    for (d, name) in [
        (DPending::Counted, "counted"),
        (DPending::Ignored, "ignored"),
    ] {
        assert_eq!(d.name(), name);
        assert_eq!(
            serde_json::to_string(&d).expect("ser"),
            format!("\"{name}\"")
        );
    }
    for (c, name) in [
        (CurveShape::Envelope, "envelope"),
        (CurveShape::Measured, "measured"),
    ] {
        assert_eq!(c.name(), name);
        assert_eq!(
            serde_json::to_string(&c).expect("ser"),
            format!("\"{name}\"")
        );
    }
    for (e, name) in [(Estimator::Learned, "learned"), (Estimator::Curve, "curve")] {
        assert_eq!(e.name(), name);
        assert_eq!(
            serde_json::to_string(&e).expect("ser"),
            format!("\"{name}\"")
        );
    }
}

#[test]
fn phi_and_phi_l_read_a_number_or_range_max() {
    let p: AllocationDecisionParams =
        serde_json::from_str(r#"{"phi": "range-max", "phi_l": 2}"#).expect("both forms");
    assert_eq!(p.phi, Cooperation::RangeMax);
    assert_eq!(p.phi_l, Cooperation::Value(2.0));
    let p: AllocationDecisionParams =
        serde_json::from_str(r#"{"phi": 0.25, "d": {"gain_phi": 0.5}}"#).expect("a float");
    assert_eq!(p.phi, Cooperation::Value(0.25));
    assert_eq!(p.d.gain_phi, 0.5);
    assert_eq!(
        serde_json::to_string(&Cooperation::RangeMax).expect("ser"),
        "\"range-max\""
    );
    assert_eq!(
        serde_json::to_string(&Cooperation::Value(0.5)).expect("ser"),
        "0.5"
    );
    assert_eq!(Cooperation::RangeMax.to_string(), "range-max");
    assert_eq!(Cooperation::RangeMax.resolve(Some(0.3)), Some(0.3));
    assert_eq!(Cooperation::RangeMax.resolve(None), None);
    assert_eq!(Cooperation::Value(2.0).resolve(Some(0.3)), Some(2.0));
    for bad in [r#"{"phi": "max"}"#, r#"{"phi_l": true}"#] {
        let err = serde_json::from_str::<AllocationDecisionParams>(bad).expect_err(bad);
        assert!(
            err.to_string()
                .contains("a finite number > 0 or \"range-max\""),
            "{bad}: {err}"
        );
    }
}

#[test]
fn unknown_fields_and_names_rejected() {
    for bad in [
        r#"{"lamda": 0.5}"#,
        r#"{"d": {"dead_band": 1}}"#,
        r#"{"give_up": {"draws": "per-look"}}"#,
        r#"{"p": {"threshold": "printed"}}"#,
    ] {
        let err = serde_json::from_str::<AllocationDecisionParams>(bad).expect_err(bad);
        assert!(err.to_string().contains("unknown field"), "{bad}: {err}");
    }
    for good in [
        r#"{"give_up": {"draw": "once"}, "p": {"thresholds": "printed"}}"#,
        r#"{"give_up": {"draw": "per-look"}, "p": {"thresholds": "properties"}}"#,
    ] {
        serde_json::from_str::<AllocationDecisionParams>(good).expect(good);
    }
    for bad in [
        r#"{"give_up": {"draw": "PerLook"}}"#,
        r#"{"p": {"thresholds": "print"}}"#,
        r#"{"d": {"rule": "Thesis"}}"#,
        r#"{"estimator": "tam"}"#,
        r#"{"curve_shape": "smooth"}"#,
    ] {
        let err = serde_json::from_str::<AllocationDecisionParams>(bad).expect_err(bad);
        assert!(err.to_string().contains("unknown variant"), "{bad}: {err}");
    }
}

#[test]
fn validation_names_the_key_and_the_allowed_range() {
    type Edit = fn(&mut AllocationDecisionParams);
    let cases: [(Edit, &str, &str); 16] = [
        (|p| p.lambda = 0.0, "allocation.decision.lambda", "(0, 1]"),
        (|p| p.lambda = 1.5, "allocation.decision.lambda", "(0, 1]"),
        (
            |p| p.alpha = f64::NAN,
            "allocation.decision.alpha",
            "(0, 1]",
        ),
        (
            |p| p.phi = Cooperation::Value(0.0),
            "allocation.decision.phi",
            "> 0 or \"range-max\"",
        ),
        (
            |p| p.phi_l = Cooperation::Value(f64::INFINITY),
            "allocation.decision.phi_l",
            "> 0 or \"range-max\"",
        ),
        (
            |p| p.phi_l = Cooperation::Value(f64::NAN),
            "allocation.decision.phi_l",
            "> 0 or \"range-max\"",
        ),
        (
            |p| p.d.gain_phi = -1.0,
            "allocation.decision.d.gain_phi",
            "> 0",
        ),
        (|p| p.rho = -1.0, "allocation.decision.rho", "> 0"),
        (
            |p| p.relay_hops = 65,
            "allocation.decision.relay_hops",
            "[0, 64]",
        ),
        (
            |p| p.d.dead_band_curve = -0.1,
            "allocation.decision.d.dead_band_curve",
            ">= 0",
        ),
        (
            |p| p.d.dead_band_learned = f64::NAN,
            "allocation.decision.d.dead_band_learned",
            ">= 0",
        ),
        (
            |p| p.give_up.k = 0.0,
            "allocation.decision.give_up.k",
            "< 0",
        ),
        (
            |p| p.give_up.k = f64::NEG_INFINITY,
            "allocation.decision.give_up.k",
            "< 0",
        ),
        (
            |p| p.give_up.m = -1.0,
            "allocation.decision.give_up.m",
            ">= 0",
        ),
        (
            |p| p.give_up.o = f64::NAN,
            "allocation.decision.give_up.o",
            "finite",
        ),
        (
            |p| p.give_up.o = f64::INFINITY,
            "allocation.decision.give_up.o",
            "finite",
        ),
    ];
    for (edit, key, allowed) in cases {
        let mut p = AllocationDecisionParams::default();
        edit(&mut p);
        let e = p.validate().expect_err(key);
        assert_eq!(e.key, key);
        assert!(e.allowed.contains(allowed), "{key}: {}", e.allowed);
        assert!(
            e.to_string().starts_with(&format!("invalid {key} = ")),
            "{e}"
        );
    }
    // the edges that are allowed
    let mut p = AllocationDecisionParams {
        lambda: 1.0,
        relay_hops: 0,
        give_up: DoorGiveUpParams {
            m: 0.0,
            o: 2.0,
            ..DoorGiveUpParams::default()
        },
        ..AllocationDecisionParams::default()
    };
    assert_eq!(p.validate(), Ok(()));
    p.relay_hops = 64;
    assert_eq!(p.validate(), Ok(()));
}
