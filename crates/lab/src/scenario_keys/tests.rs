//! The scenario keys: every key documented, values as loaded, overrides seen.

use super::*;

#[test]
fn every_key_has_its_value_and_a_doc() {
    let sc = Scenario::load("partition-sweep", &["robot.speed=0.02".into()]).expect("load");
    let keys = scenario_keys(&sc);
    let find = |k: &str| keys.iter().find(|e| e.key == k);
    let speed = find("robot.speed").expect("robot.speed");
    assert_eq!(speed.value, serde_json::json!(0.02));
    assert!(speed.doc.contains("speed"), "{}", speed.doc);
    for k in [
        "steps",
        "delays.long",
        "decision.alpha",
        "decision.give_up.k",
        "decision.initial.partitioning",
        "comms.latency",
        "gama.lambda",
        "physics.mode",
        "arena.entrance_layout",
    ] {
        assert!(find(k).is_some(), "{k} missing");
    }
    for e in &keys {
        assert!(!e.doc.is_empty(), "{} has no doc", e.key);
        assert!(
            !e.value.is_object() || e.key == "schedules" || e.key == "calibration",
            "{}",
            e.key
        );
    }
    assert!(find("source").is_none());
    // Every leaf of the scenario's JSON is listed.
    fn leaves(v: &Value, p: &str, out: &mut Vec<String>) {
        match v.as_object() {
            Some(m) if !["schedules", "calibration"].contains(&p) => {
                for (k, x) in m {
                    let key = if p.is_empty() {
                        k.clone()
                    } else {
                        format!("{p}.{k}")
                    };
                    leaves(x, &key, out);
                }
            }
            _ => out.push(p.to_string()),
        }
    }
    let mut all = Vec::new();
    leaves(&serde_json::to_value(&sc).expect("json"), "", &mut all);
    let mut listed: Vec<String> = keys.iter().map(|e| e.key.clone()).collect();
    all.sort();
    listed.sort();
    assert_eq!(all, listed);
}
