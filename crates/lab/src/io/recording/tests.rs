//! Unit tests of the recordings: frames, the MCAP file read back, and no effect on the run.
#![allow(clippy::unwrap_used, reason = "a test should fail loudly on any error")]

use super::*;
use forage_core::{Episode, Scenario, StrategyKind, TopologySpec};

fn recorded() -> (EpisodeConfig, EpisodeResult, Vec<u8>) {
    let sc = Scenario::load("partition-sweep", &[]).unwrap();
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "step-up", 11);
    cfg.robots = 6;
    cfg.steps = Some(600);
    cfg.topology = TopologySpec::Gama;
    cfg.record_every = Some(50);
    cfg.timeseries_every = Some(100);
    cfg.robot_trace = Some(Vec::new());
    let result = Episode::new(cfg.clone()).unwrap().run();
    let bytes = mcap_bytes(&cfg, &result).unwrap();
    (cfg, result, bytes)
}

#[test]
fn frames_are_sampled_like_the_time_series() {
    let (_, result, _) = recorded();
    let steps: Vec<u64> = result.frames.iter().map(|f| f.step).collect();
    let mut expected = vec![1];
    expected.extend((1..=12).map(|k| 50 * k));
    assert_eq!(steps, expected);
    let last = result.frames.last().unwrap();
    assert_eq!(last.delivered, result.summary.delivered);
    assert!(result.frames.iter().all(|f| f.robots.len() == 6));
}

#[test]
fn every_message_reads_back_with_its_topic_schema_and_time() {
    let (cfg, result, bytes) = recorded();
    let arena = Arena::build(&cfg.scenario, cfg.robots).expect("the arena builds");
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_delivered = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(m.channel.message_encoding, "json");
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        let s: Value = serde_json::from_slice(&schema.data).unwrap();
        if let Err(e) = check(&s, &v, &topic) {
            panic!("{topic} does not fit its schema {}: {e}", schema.name);
        }
        // Every field of the message is named by the schema, and every field the schema
        // requires is there (optional ones, such as a frame's task-allocation rooms, may be
        // absent).
        let named: Vec<&String> = s["properties"].as_object().unwrap().keys().collect();
        let has: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert!(
            has.iter().all(|k| named.contains(k)),
            "{topic}: the schema names the message's fields ({named:?} vs {has:?})"
        );
        let required: Vec<&str> = s["required"]
            .as_array()
            .map(|r| r.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        assert!(
            required
                .iter()
                .all(|k| has.iter().any(|h| h.as_str() == *k)),
            "{topic}: the message has every required field ({required:?} vs {has:?})"
        );
        match topic.as_str() {
            "/arena" => {
                assert_eq!(schema.name, "forage.Arena");
                assert_eq!(v["walls"].as_array().unwrap().len(), arena.walls.len());
                assert_eq!(
                    v["elements"].as_array().unwrap().len(),
                    arena.elements.len()
                );
            }
            "/frames" => {
                let step = v["step"].as_u64().unwrap();
                assert_eq!(m.log_time, step * 1_000_000_000);
                let delivered = v["delivered"].as_u64().unwrap();
                assert!(delivered >= last_delivered);
                last_delivered = delivered;
                assert_eq!(v["caches"].as_array().unwrap().len(), arena.caches.len());
                for r in v["robots"].as_array().unwrap() {
                    let p = forage_physics::Vec2::new(
                        r["x"].as_f64().unwrap() as f32,
                        r["y"].as_f64().unwrap() as f32,
                    );
                    assert!(arena.contains(p, 0.05), "robot outside the arena: {r}");
                    assert!(
                        ["PS", "DC", "PC", "DN", "S", "H"].contains(&r["task"].as_str().unwrap())
                    );
                }
            }
            "/learning" => assert!(v["pnp"].as_f64().unwrap() > 0.0),
            "/timeseries" => assert!(v["by_task"].as_array().unwrap().len() == 6),
            "/scene" => {
                assert_eq!(schema.name, "foxglove.SceneUpdate");
                let entities = v["entities"].as_array().unwrap();
                let first = &entities[0];
                let ns = first["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000
                    + first["timestamp"]["nsec"].as_u64().unwrap();
                assert_eq!(ns, m.log_time);
                match first["id"].as_str().unwrap() {
                    "arena" => assert_eq!(
                        first["cubes"].as_array().unwrap().len(),
                        arena.walls.len() + arena.elements.len()
                    ),
                    "robots" => {
                        assert_eq!(first["cylinders"].as_array().unwrap().len(), 6);
                        assert_eq!(entities[1]["id"], "caches");
                        assert_eq!(
                            entities[1]["cubes"].as_array().unwrap().len(),
                            arena.caches.len()
                        );
                    }
                    other => panic!("unexpected entity {other}"),
                }
            }
            other => panic!("unexpected topic {other}"),
        }
        *count.entry(topic).or_default() += 1;
    }
    assert_eq!(count["/arena"], 1);
    assert_eq!(count["/frames"], result.frames.len());
    assert_eq!(count["/learning"], result.robot_trace.len());
    assert_eq!(count["/timeseries"], result.timeseries.len());
    assert_eq!(count["/scene"], result.frames.len() + 1);
    assert_eq!(last_delivered, result.summary.delivered);
}

#[test]
fn metadata_and_the_scenario_attachment_identify_the_run() {
    let (cfg, result, bytes) = recorded();
    let mut run = None;
    let mut summary = None;
    let mut scenario = None;
    for rec in mcap::read::LinearReader::new(&bytes).unwrap() {
        match rec.unwrap() {
            mcap::records::Record::Metadata(m) if m.name == "run" => run = Some(m.metadata),
            mcap::records::Record::Metadata(m) if m.name == "summary" => {
                summary = Some(m.metadata);
            }
            mcap::records::Record::Attachment { header, data, .. } => {
                assert_eq!(header.name, "scenario.toml");
                scenario = Some(String::from_utf8(data.to_vec()).unwrap());
            }
            _ => {}
        }
    }
    let run = run.unwrap();
    assert_eq!(run["strategy"], "m-agu");
    assert_eq!(run["challenge"], "step-up");
    assert_eq!(run["seed"], "11");
    assert_eq!(run["topology"], "gama");
    assert_eq!(
        summary.unwrap()["delivered"],
        result.summary.delivered.to_string()
    );
    let back: Scenario = toml::from_str(&scenario.unwrap()).unwrap();
    assert_eq!(back.robot, cfg.scenario.robot);
}

#[test]
fn recording_leaves_the_episode_unchanged() {
    let sc = Scenario::load("partition-sweep", &[]).unwrap();
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "reoccurring", 3);
    cfg.robots = 6;
    cfg.steps = Some(1500);
    cfg.trace_every = Some(10);
    let plain = Episode::new(cfg.clone()).unwrap().run();
    cfg.record_every = Some(7);
    let rec = Episode::new(cfg).unwrap().run();
    assert_eq!(plain.trace_digest, rec.trace_digest);
    assert_eq!(plain.summary.delivered, rec.summary.delivered);
    assert!(plain.frames.is_empty() && !rec.frames.is_empty());
}

/// (topic, log time, data) of every message, sorted.
fn messages(bytes: &[u8]) -> Vec<(String, u64, Vec<u8>)> {
    let mut v: Vec<(String, u64, Vec<u8>)> = mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect();
    v.sort();
    v
}

#[test]
fn the_streamed_recording_holds_what_the_finished_one_does() {
    let (cfg, result, bytes) = recorded();
    let path = std::env::temp_dir().join(format!("forage-stream-{}.mcap", std::process::id()));
    let streamed = record(cfg.clone(), &path).unwrap();
    assert_eq!(streamed.trace_digest, result.trace_digest);
    assert_eq!(streamed.summary.delivered, result.summary.delivered);
    assert!(streamed.frames.is_empty(), "the frames went to the file");
    let file = std::fs::read(&path).unwrap();
    let (a, b) = (messages(&bytes), messages(&file));
    assert_eq!(a.len(), b.len());
    assert!(
        a == b,
        "the same messages on the same topics at the same times"
    );
    // The same metadata, but for the wall-clock timings.
    let meta = |bytes: &[u8]| {
        let summary = mcap::Summary::read(bytes).unwrap().unwrap();
        let mut out = Vec::new();
        for idx in &summary.metadata_indexes {
            let m = mcap::read::metadata(bytes, idx).unwrap();
            let kept: Vec<(String, String)> = m
                .metadata
                .into_iter()
                .filter(|(k, _)| k != "wall_s" && k != "robot_steps_per_s")
                .collect();
            out.push((m.name, kept));
        }
        out
    };
    assert_eq!(meta(&bytes), meta(&file));
    assert!(
        std::fs::read_dir(std::env::temp_dir())
            .unwrap()
            .flatten()
            .all(|e| !e
                .file_name()
                .to_string_lossy()
                .starts_with(".forage-stream-")),
        "no temporary file is left"
    );
    std::fs::remove_file(&path).ok();
}

/// Checks `v` against `schema` for the keywords the recordings' schemas use (type, const, enum,
/// minimum, oneOf, anyOf, properties, required, items, minItems, maxItems); an object may hold
/// no property its schema does not name. The error names the path and what failed.
fn check(schema: &Value, v: &Value, at: &str) -> Result<(), String> {
    let fail = |what: String| Err(format!("{at}: {what} (got {v})"));
    if let Some(t) = schema.get("type") {
        let types: Vec<&str> = match t {
            Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
            other => other.as_str().into_iter().collect(),
        };
        let fits = |t: &str| match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "boolean" => v.is_boolean(),
            "null" => v.is_null(),
            "integer" => v.is_u64() || v.is_i64(),
            "number" => v.is_number(),
            _ => false,
        };
        if !types.into_iter().any(fits) {
            return fail(format!("not of type {t}"));
        }
    }
    if let Some(c) = schema.get("const")
        && c != v
    {
        return fail(format!("not {c}"));
    }
    if let Some(Value::Array(e)) = schema.get("enum")
        && !e.contains(v)
    {
        return fail("not one of the enum".into());
    }
    if let (Some(min), Some(x)) = (schema.get("minimum").and_then(Value::as_f64), v.as_f64())
        && x < min
    {
        return fail(format!("below {min}"));
    }
    if let Some(Value::Array(alts)) = schema.get("oneOf")
        && alts.iter().filter(|a| check(a, v, at).is_ok()).count() != 1
    {
        return fail("not exactly one of oneOf".into());
    }
    if let Some(Value::Array(alts)) = schema.get("anyOf")
        && !alts.iter().any(|a| check(a, v, at).is_ok())
    {
        return fail("none of anyOf".into());
    }
    if let Some(obj) = v.as_object() {
        if let Some(Value::Array(required)) = schema.get("required") {
            for r in required.iter().filter_map(Value::as_str) {
                if !obj.contains_key(r) {
                    return fail(format!("`{r}` is missing"));
                }
            }
        }
        let props = schema.get("properties").and_then(Value::as_object);
        for (k, x) in obj {
            match props.and_then(|p| p.get(k)) {
                Some(s) => check(s, x, &format!("{at}.{k}"))?,
                None => return fail(format!("`{k}` is not in the schema")),
            }
        }
    }
    if let Some(a) = v.as_array() {
        let n = a.len() as u64;
        if schema
            .get("minItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| n < m)
            || schema
                .get("maxItems")
                .and_then(Value::as_u64)
                .is_some_and(|m| n > m)
        {
            return fail("wrong number of items".into());
        }
        if let Some(items) = schema.get("items") {
            for (i, x) in a.iter().enumerate() {
                check(items, x, &format!("{at}[{i}]"))?;
            }
        }
    }
    Ok(())
}

#[test]
fn the_schema_check_refuses_a_message_that_does_not_fit() {
    let (_, result, _) = recorded();
    let schema = |name: &str| schemas().into_iter().find(|(n, _)| *n == name).unwrap().1;
    let frame = schema("forage.Frame");
    let good = serde_json::to_value(&result.frames[0]).unwrap();
    assert_eq!(check(&frame, &good, "f"), Ok(()));
    let mut bad = good.clone();
    bad["robots"][0]["task"] = json!("XX");
    assert!(
        check(&frame, &bad, "f")
            .unwrap_err()
            .contains("f.robots[0].task")
    );
    let mut bad = good.clone();
    bad["robots"][0]["mode"] = json!("flying");
    assert!(check(&frame, &bad, "f").is_err());
    let mut bad = good.clone();
    bad["extra"] = json!(1);
    assert!(check(&frame, &bad, "f").unwrap_err().contains("`extra`"));
    let mut bad = good;
    bad.as_object_mut().unwrap().remove("step");
    assert!(
        check(&frame, &bad, "f")
            .unwrap_err()
            .contains("`step` is missing")
    );
    let time = schema("forage.TimeRow");
    let mut row = serde_json::to_value(&result.timeseries[0]).unwrap();
    assert_eq!(check(&time, &row, "t"), Ok(()));
    row["by_task"] = json!([1, 2, 3]);
    assert!(check(&time, &row, "t").is_err());
    let learning = schema("forage.LearningEvent");
    let mut event = learning_json(&result.robot_trace[0]);
    assert_eq!(check(&learning, &event, "l"), Ok(()));
    event["detection"] = json!("sideways");
    assert!(check(&learning, &event, "l").is_err());
    event["detection"] = json!("up");
    event["gamma"] = json!("high");
    assert!(check(&learning, &event, "l").is_err());
}

#[test]
fn the_derived_schemas_are_titled_with_their_names() {
    for (name, schema) in schemas() {
        assert_eq!(schema["title"], name);
        assert_eq!(schema["type"], "object");
    }
}

/// An allocation recording: every frame has the rooms (each robot's room and travel stage,
/// the doors' holders, counts that add up to the team), the arena message names the rooms and
/// draws the doors, and the messages fit their schemas.
#[test]
fn an_allocation_recording_has_rooms_doors_and_robots_by_room() {
    let sc = Scenario::load("allocation-small", &[]).unwrap();
    let mut cfg = EpisodeConfig::new(sc, forage_core::AllocationKind::Move, "constant-short", 3);
    cfg.steps = Some(2500);
    cfg.record_every = Some(50);
    cfg.timeseries_every = Some(100);
    let result = Episode::new(cfg.clone()).unwrap().run();
    let mut travelling = 0;
    for f in &result.frames {
        let rooms = f.rooms.as_ref().expect("an allocation frame has rooms");
        assert_eq!(rooms.robot_room.len(), 16);
        assert_eq!(rooms.door_holder.len(), 6, "two doors per hallway");
        let c = &rooms.counts;
        assert_eq!(c.robots.iter().sum::<u32>() + c.in_hallways, 16);
        travelling += rooms.travel.iter().filter(|t| !t.is_empty()).count();
    }
    assert!(
        travelling > 0,
        "the move strategy shows travels in the frames"
    );
    let bytes = mcap_bytes(&cfg, &result).unwrap();
    let mut saw_rooms = false;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        let s: Value = serde_json::from_slice(&m.channel.schema.as_ref().unwrap().data).unwrap();
        if let Err(e) = check(&s, &v, &m.channel.topic) {
            panic!("{} does not fit its schema: {e}", m.channel.topic);
        }
        if m.channel.topic == "/arena" {
            let regions: Vec<&str> = v["elements"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(|e| e["region"].as_str())
                .collect();
            assert!(["red", "gray", "blue"].iter().all(|r| regions.contains(r)));
        }
        saw_rooms |= m.channel.topic == "/frames" && v["rooms"].is_object();
    }
    assert!(saw_rooms);
}
