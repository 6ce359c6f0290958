//! The CLI's words for a refused value ([`Refusal`]): an option as its flag (`--robots`), a
//! scenario key as `FILE: `key``, an override as `--set k=v` / `--grid k=v`, a CSV row as
//! `FILE:LINE`; then what is wrong and `; allowed: ...`.

use forage_core::{CoreError, Origin, OverrideKind, Refusal};
use forage_lab::LabError;

/// The flag of a library option name (`timeseries_every` is `--every`, a sweep's
/// `challenges` is `--challenge`, a run's `robot_trace` is `--trace-robots`).
pub fn flag(key: &str) -> String {
    match key {
        "timeseries_every" => "--every".into(),
        "robot_trace" => "--trace-robots".into(),
        "challenges" => "--challenge".into(),
        // The grid as a whole (its size, an empty dimension).
        "grid" => "the sweep grid".into(),
        // `reproduce`'s names are positional, not a flag.
        "experiments" => "experiment name".into(),
        k => format!("--{}", k.replace('_', "-")),
    }
}

/// A refusal as one line in the CLI's words.
pub fn render(r: &Refusal) -> String {
    let what = r.message_and_allowed();
    let key = &r.key;
    match &r.origin {
        Origin::Option => format!("{} {what}", flag(key)),
        Origin::ScenarioFile { source } => format!("{source}: `{key}` {what}"),
        Origin::Override { kind, text, source } => {
            let f = match kind {
                OverrideKind::Set => "--set",
                OverrideKind::Grid => "--grid",
            };
            format!("{f} {text} (on {source}): `{key}` {what}")
        }
        Origin::CsvRow { path, line } => format!("{path}:{line}: `{key}` {what}"),
    }
}

/// The refusal somewhere in an error's chain, if there is one.
pub fn find(e: &anyhow::Error) -> Option<&Refusal> {
    e.chain().find_map(|cause| {
        cause
            .downcast_ref::<LabError>()
            .and_then(LabError::refusal)
            .or_else(|| {
                cause
                    .downcast_ref::<CoreError>()
                    .and_then(CoreError::refusal)
            })
            .or_else(|| cause.downcast_ref::<Refusal>())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_origin_renders_in_the_cli_words() {
        let allowed = vec!["a probability in [0, 1]".to_string()];
        let r = |origin: Origin, key: &str| Refusal::new(origin, key, "= 1.5", allowed.clone());
        let cases = [
            (
                r(Origin::Option, "timeseries_every"),
                "--every = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                r(Origin::Option, "record_every"),
                "--record-every = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                r(
                    Origin::ScenarioFile {
                        source: "s.toml".into(),
                    },
                    "comms.loss",
                ),
                "s.toml: `comms.loss` = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                r(
                    Origin::Override {
                        kind: OverrideKind::Set,
                        text: "comms.loss=1.5".into(),
                        source: "built-in:partition-sweep".into(),
                    },
                    "comms.loss",
                ),
                "--set comms.loss=1.5 (on built-in:partition-sweep): `comms.loss` = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                r(
                    Origin::Override {
                        kind: OverrideKind::Grid,
                        text: "comms.loss=1.5".into(),
                        source: "s.toml".into(),
                    },
                    "comms.loss",
                ),
                "--grid comms.loss=1.5 (on s.toml): `comms.loss` = 1.5; allowed: a probability in [0, 1]",
            ),
            (
                r(
                    Origin::CsvRow {
                        path: "e.csv".into(),
                        line: 7,
                    },
                    "delivered",
                ),
                "e.csv:7: `delivered` = 1.5; allowed: a probability in [0, 1]",
            ),
        ];
        for (r, want) in cases {
            assert_eq!(render(&r), want);
        }
        let bare = Refusal::option("robots", "= 0 must be at least 1", Vec::new());
        assert_eq!(render(&bare), "--robots = 0 must be at least 1");
        assert_eq!(flag("challenges"), "--challenge");
        assert_eq!(flag("robot_trace"), "--trace-robots");
    }

    #[test]
    fn a_refusal_is_found_through_the_error_chain() {
        let r = Refusal::option("jobs", "= 9", vec!["0 to 8".into()]);
        let e = anyhow::Error::new(LabError::from(r.clone())).context("sweep");
        assert_eq!(find(&e), Some(&r));
        let e = anyhow::Error::new(CoreError::from(r.clone()));
        assert_eq!(find(&e), Some(&r));
        assert_eq!(find(&anyhow::anyhow!("other")), None);
    }
}
