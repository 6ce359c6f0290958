//! Unit tests for `DecisionParams`: defaults, serde (deny_unknown_fields), validation.

use super::*;

#[test]
fn defaults_are_the_spec_values_and_valid() {
    let p = DecisionParams::default();
    assert_eq!(p.alpha, 0.6);
    assert_eq!(p.s, -2.5);
    assert_eq!(
        p.give_up,
        GiveUpParams {
            k: -0.6,
            o: -5.0,
            draw: GiveUpDraw::PerLook
        }
    );
    assert_eq!(p.m_2011, 1.0);
    assert_eq!(p.m_sgu, 5.0);
    assert_eq!(p.threshold_factor, 3.0);
    assert_eq!(p.greedy_eps, 0.1);
    assert_eq!(p.oracle_crossover_delay, 300.0);
    assert_eq!(p.initial.partitioning, (200.0, 800.0));
    assert_eq!(p.initial.path, (1000.0, 2500.0));
    assert_eq!(p.validate(), Ok(()));
}

#[test]
fn serde_defaults_partial_and_round_trip() {
    let p: DecisionParams = serde_json::from_str("{}").expect("empty object");
    assert_eq!(p, DecisionParams::default());
    let p: DecisionParams = serde_json::from_str(
        r#"{"alpha": 0.5, "give_up": {"o": -4}, "initial": {"path": [900, 1000]}}"#,
    )
    .expect("partial");
    assert_eq!(p.alpha, 0.5);
    assert_eq!(
        p.give_up,
        GiveUpParams {
            k: -0.6,
            o: -4.0,
            draw: GiveUpDraw::PerLook
        }
    );
    assert_eq!(p.initial.path, (900.0, 1000.0));
    assert_eq!(p.initial.partitioning, (200.0, 800.0));
    let back: DecisionParams =
        serde_json::from_str(&serde_json::to_string(&p).expect("ser")).expect("de");
    assert_eq!(back, p);
}

#[test]
fn unknown_fields_rejected() {
    for bad in [
        r#"{"alpah": 0.5}"#,
        r#"{"give_up": {"k": -1, "m": 2}}"#,
        r#"{"initial": {"paths": [1, 2]}}"#,
    ] {
        let err = serde_json::from_str::<DecisionParams>(bad).expect_err(bad);
        assert!(err.to_string().contains("unknown field"), "{bad}: {err}");
    }
}

fn err_key(p: &DecisionParams) -> &'static str {
    p.validate().expect_err("should be invalid").key
}

#[test]
fn validate_names_the_key() {
    let d = DecisionParams::default;
    let cases: Vec<(DecisionParams, &str)> = vec![
        (DecisionParams { alpha: 0.0, ..d() }, "decision.alpha"),
        (DecisionParams { alpha: 1.5, ..d() }, "decision.alpha"),
        (
            DecisionParams {
                alpha: f64::NAN,
                ..d()
            },
            "decision.alpha",
        ),
        (DecisionParams { s: 1.0, ..d() }, "decision.s"),
        (
            DecisionParams {
                give_up: GiveUpParams {
                    k: 0.6,
                    ..GiveUpParams::default()
                },
                ..d()
            },
            "decision.give_up.k",
        ),
        (
            DecisionParams {
                give_up: GiveUpParams {
                    o: 5.0,
                    ..GiveUpParams::default()
                },
                ..d()
            },
            "decision.give_up.o",
        ),
        (
            DecisionParams {
                m_2011: -1.0,
                ..d()
            },
            "decision.m_2011",
        ),
        (
            DecisionParams {
                m_sgu: f64::INFINITY,
                ..d()
            },
            "decision.m_sgu",
        ),
        (
            DecisionParams {
                threshold_factor: 0.0,
                ..d()
            },
            "decision.threshold_factor",
        ),
        (
            DecisionParams {
                greedy_eps: 1.5,
                ..d()
            },
            "decision.greedy_eps",
        ),
        (
            DecisionParams {
                greedy_eps: -0.1,
                ..d()
            },
            "decision.greedy_eps",
        ),
        (
            DecisionParams {
                oracle_crossover_delay: -1.0,
                ..d()
            },
            "decision.oracle_crossover_delay",
        ),
        (
            DecisionParams {
                initial: InitialEstimates {
                    partitioning: (800.0, 200.0),
                    ..Default::default()
                },
                ..d()
            },
            "decision.initial.partitioning",
        ),
        (
            DecisionParams {
                initial: InitialEstimates {
                    path: (0.0, 10.0),
                    ..Default::default()
                },
                ..d()
            },
            "decision.initial.path",
        ),
    ];
    for (p, key) in cases {
        assert_eq!(err_key(&p), key, "{p:?}");
    }
    // boundary values that are allowed
    for p in [
        DecisionParams { alpha: 1.0, ..d() },
        DecisionParams {
            greedy_eps: 0.0,
            ..d()
        },
        DecisionParams {
            greedy_eps: 1.0,
            ..d()
        },
        DecisionParams {
            m_2011: 0.0,
            m_sgu: 0.0,
            ..d()
        },
        DecisionParams {
            oracle_crossover_delay: 0.0,
            ..d()
        },
        DecisionParams {
            initial: InitialEstimates {
                partitioning: (5.0, 5.0),
                ..Default::default()
            },
            ..d()
        },
    ] {
        assert_eq!(p.validate(), Ok(()), "{p:?}");
    }
}

#[test]
fn error_message_says_key_value_and_allowed() {
    let e = DecisionParams {
        greedy_eps: 1.5,
        ..DecisionParams::default()
    }
    .validate()
    .expect_err("invalid");
    assert_eq!(
        e.to_string(),
        "invalid decision.greedy_eps = 1.5: must be a number in [0, 1]"
    );
}
