//! Property tests of the scenario parser under hostile input: random bytes, random
//! valid-looking TOML over the real keys, and random `--set` strings never panic; each gives
//! an error or a scenario that passes its own validation.

use proptest::prelude::*;

use super::Scenario;

/// Keys of the built-in scenario (dotted), with a value of the right type.
const KEYS: &[&str] = &[
    "steps",
    "robots",
    "seconds_per_step",
    "robot.speed",
    "robot.radius",
    "robot.field_of_view_deg",
    "arena.region_depth",
    "arena.entrance_layout",
    "arena.spread_spacing",
    "delays.short",
    "delays.long",
    "delays.change_step",
    "decision.alpha",
    "decision.give_up.draw",
    "decision.learn_give_ups",
    "gama.beta",
    "gama.lambda",
    "gama.rule",
    "gama.margin",
    "gama.min_dwell",
    "comms.loss",
    "comms.latency",
    "physics.mode",
    "physics.contacts",
    "physics.queries",
    "sensing.robots_block",
    "physics.max_substep_travel",
    "topology",
    "strategy",
];

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("\"\"".to_string()),
        "[a-z-]{0,12}".prop_map(|s| format!("\"{s}\"")),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("true".to_string()),
    ]
}

/// A TOML document of 10 robots for 1,000 steps setting `pairs` (each table once, the last
/// value of a key kept).
fn document(pairs: &[(&str, String)]) -> String {
    let mut tables: std::collections::BTreeMap<&str, std::collections::BTreeMap<&str, &str>> =
        std::collections::BTreeMap::new();
    let top = tables.entry("").or_default();
    top.insert("steps", "1000");
    top.insert("robots", "10");
    for (k, v) in pairs {
        let (table, key) = k.rsplit_once('.').unwrap_or(("", k));
        tables.entry(table).or_default().insert(key, v);
    }
    let mut text = String::from("name = \"fuzz\"\n");
    for (table, keys) in &tables {
        if !table.is_empty() {
            text.push_str(&format!("[{table}]\n"));
        }
        for (k, v) in keys {
            text.push_str(&format!("{k} = {v}\n"));
        }
    }
    text
}

fn check(result: Result<Scenario, crate::error::CoreError>) {
    match result {
        Ok(s) => {
            // A scenario that comes back must pass its own validation and round-trip.
            s.validate("again").expect("valid");
            assert!(!s.to_toml().is_empty());
        }
        Err(e) => {
            let m = e.to_string();
            assert!(!m.is_empty() && !m.contains('\n'), "one line: {m:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        check(Scenario::from_toml("fuzz.toml", &text, &[]));
    }

    #[test]
    fn valid_looking_toml_is_a_scenario_or_an_error(
        pairs in prop::collection::vec((prop::sample::select(KEYS), value()), 0..6)
    ) {
        check(Scenario::from_toml("fuzz.toml", &document(&pairs), &[]));
    }

    #[test]
    fn random_overrides_never_panic(
        sets in prop::collection::vec(
            prop_oneof![
                (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k}={v}")),
                ".{0,30}",
            ],
            0..4,
        )
    ) {
        check(Scenario::load("partition-sweep", &sets));
    }
}

#[test]
fn the_generated_documents_do_reach_valid_scenarios() {
    // Without hostile values the generator's documents are scenarios: the property above
    // explores the space around valid ones, not only parse errors.
    let pairs = [
        ("robot.speed", "0.01".to_string()),
        ("gama.rule", "\"level\"".to_string()),
    ];
    let s = Scenario::from_toml("fuzz.toml", &document(&pairs), &[]).expect("valid");
    assert_eq!((s.robot.speed, s.name.as_str()), (0.01, "fuzz"));
    assert!(Scenario::from_toml("fuzz.toml", &document(&[]), &[]).is_ok());
}
