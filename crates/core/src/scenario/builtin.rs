//! The built-in scenarios, compiled into the binary from `scenarios/*.toml`.

use crate::error::CoreError;

/// (name, TOML text) of every built-in scenario.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "partition-sweep",
        include_str!("../../../../scenarios/partition-sweep.toml"),
    ),
    (
        "partition-small",
        include_str!("../../../../scenarios/partition-small.toml"),
    ),
    (
        "partition-scale",
        include_str!("../../../../scenarios/partition-scale.toml"),
    ),
    (
        "partition-large",
        include_str!("../../../../scenarios/partition-large.toml"),
    ),
    (
        "allocation-small",
        include_str!("../../../../scenarios/allocation-small.toml"),
    ),
    (
        "allocation-large",
        include_str!("../../../../scenarios/allocation-large.toml"),
    ),
];

/// The built-in names, comma separated (for error messages).
pub fn builtin_names() -> String {
    BUILTIN
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Finds a scenario's text: a built-in name first, else a file path.
pub fn resolve(name_or_path: &str) -> Result<(String, String), CoreError> {
    if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
        return Ok((format!("built-in:{name}"), (*text).to_string()));
    }
    let path = std::path::Path::new(name_or_path);
    match crate::files::read_text(path, crate::files::TEXT_CAP) {
        Ok(text) => Ok((name_or_path.to_string(), text)),
        Err(crate::files::ReadError::NotFound) => Err(CoreError::UnknownScenario {
            name: name_or_path.to_string(),
            allowed: builtin_names(),
        }),
        Err(e) => Err(CoreError::Io {
            path: name_or_path.to_string(),
            message: e.to_string(),
        }),
    }
}
