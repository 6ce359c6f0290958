//! Every key of a scenario with its value and its documentation: the `///` lines of the
//! parameter structs (one definition per fact: the docs are read from the sources the structs
//! are compiled from), for `forage.scenario` and anyone listing what can be `--set`.

use forage_core::Scenario;
use serde_json::Value;

/// One scenario key.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioKey {
    /// The dotted key, as `--set` / `set=` take it (`robot.speed`).
    pub key: String,
    /// Its value in the scenario (JSON).
    pub value: Value,
    /// Its documentation (the field's doc comment, one paragraph).
    pub doc: String,
}

/// The sources of the parameter structs a scenario is made of.
const SOURCES: [&str; 7] = [
    include_str!("../../core/src/scenario/mod.rs"),
    include_str!("../../core/src/scenario/allocation.rs"),
    include_str!("../../decision/src/allocation/params.rs"),
    include_str!("../../decision/src/params.rs"),
    include_str!("../../decision/src/initial_estimates.rs"),
    include_str!("../../comms/src/medium.rs"),
    include_str!("../../comms/src/topology/gama_params.rs"),
];

/// A struct's fields: (name, type, doc).
type Fields = Vec<(String, String, String)>;

/// The `pub struct NAME { /// doc  pub field: Type, ... }` blocks of `src`.
fn structs(src: &str) -> Vec<(String, Fields)> {
    let mut out = Vec::new();
    let mut current: Option<(String, Fields)> = None;
    let mut doc: Vec<String> = Vec::new();
    for line in src.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("pub struct ") {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if rest.trim_end().ends_with('{') {
                current = Some((name, Vec::new()));
            }
            doc.clear();
            continue;
        }
        let Some((_, fields)) = current.as_mut() else {
            continue;
        };
        if t == "}" {
            out.extend(current.take());
            doc.clear();
        } else if let Some(d) = t.strip_prefix("///") {
            doc.push(d.trim().to_string());
        } else if let Some(f) = t.strip_prefix("pub ")
            && let Some((name, ty)) = f.split_once(':')
        {
            fields.push((
                name.trim().to_string(),
                ty.trim().trim_end_matches(',').to_string(),
                doc.join(" "),
            ));
            doc.clear();
        } else if !t.starts_with("#[") {
            doc.clear();
        }
    }
    out
}

/// Every key of `sc` with its value and documentation, in the order of the structs' fields
/// (sections expanded; maps such as `schedules` are one key).
pub fn scenario_keys(sc: &Scenario) -> Vec<ScenarioKey> {
    let all: Vec<(String, Fields)> = SOURCES.iter().flat_map(|s| structs(s)).collect();
    let value = serde_json::to_value(sc).unwrap_or(Value::Null);
    let mut out = Vec::new();
    walk(&all, "Scenario", "", &value, &mut out);
    out
}

fn walk(all: &[(String, Fields)], name: &str, prefix: &str, v: &Value, out: &mut Vec<ScenarioKey>) {
    let Some((_, fields)) = all.iter().find(|(n, _)| n == name) else {
        return;
    };
    for (field, ty, doc) in fields {
        let Some(value) = v.get(field) else {
            // Not serialised (`source`).
            continue;
        };
        let key = format!("{prefix}{field}");
        if all.iter().any(|(n, _)| n == ty) && value.is_object() {
            walk(all, ty, &format!("{key}."), value, out);
        } else {
            out.push(ScenarioKey {
                key,
                value: value.clone(),
                doc: doc.clone(),
            });
        }
    }
}

#[cfg(test)]
mod tests;
