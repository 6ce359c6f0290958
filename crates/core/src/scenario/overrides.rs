//! `--set key=value`: dotted keys into the scenario's TOML tree, values parsed as TOML.

/// Applies one `key=value` override to a TOML table; the value is read as TOML (number, bool,
/// string, array), or as a bare string when it is not valid TOML.
pub fn apply(table: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| "expected key=value (e.g. robot.speed=0.02)".to_string())?;
    let key = key.trim();
    if key.is_empty() {
        return Err("empty key".into());
    }
    let value = override_value(raw.trim());
    let parts: Vec<&str> = key.split('.').collect();
    let mut node = table;
    for (i, part) in parts.iter().enumerate() {
        if i + 1 == parts.len() {
            node.insert((*part).to_string(), value);
            return Ok(());
        }
        let entry = node
            .entry((*part).to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(format!("`{}` is not a table", parts[..=i].join("."))),
        };
    }
    Ok(())
}

/// The value an override's text `raw` sets: read as TOML, or a bare string when it is not valid
/// TOML (`1`, `+1` and `1_0`... are whole numbers; `0.03` and `0.030` the same float).
pub fn override_value(raw: &str) -> toml::Value {
    let doc = format!("v = {raw}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    }
}
