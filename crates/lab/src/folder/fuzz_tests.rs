//! Property tests of the sweep folder under hostile edits: a journal, a `grid.json`, partial
//! and finished rows, and `--grid` / `--set` strings fuzzed. Whatever they hold, opening,
//! resuming and checking the folder gives a result or an error, never a panic; an edit of a
//! finished row is never accepted.

use super::*;
use crate::partition::SweepFolder;
use crate::partition::grid::GridSpec;
use forage_core::scratch::Scratch;
use proptest::prelude::*;

thread_local! {
    /// A finished folder of 4 short episodes, made once per test (a test runs on its own
    /// thread, so the folder goes when the test ends).
    static TEMPLATE: Scratch = make_template();
}

fn make_template() -> Scratch {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = Scratch::absent(&format!("fuzz-template-{n}"));
    let spec = GridSpec {
        scenario: "partition-sweep".into(),
        set: Vec::new(),
        strategies: vec!["greedy".into()],
        topologies: vec!["none".into(), "full".into()],
        robots: vec![3],
        challenges: vec!["step-down".into()],
        reps: 2,
        steps: Some(150),
        seed: 5,
        grid: Vec::new(),
        baselines: false,
        timeseries_every: None,
        plugins: crate::Plugins::new(),
        scenario_text: None,
    };
    let f = SweepFolder::create(&d, spec, None, "fuzz", "p\n").expect("create");
    f.run(1, |_| {}).expect("run");
    d
}

fn copy(case: &str) -> PathBuf {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("forage-fuzz-{case}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("mkdir");
    TEMPLATE.with(|t| {
        for e in std::fs::read_dir(t).expect("template").flatten() {
            std::fs::copy(e.path(), d.join(e.file_name())).expect("copy");
        }
    });
    d
}

/// Opens, checks and (if unfinished) lists what a resume would run; the result is not the
/// point: reaching it without a panic is.
fn exercise(d: &Path) {
    if let Ok(f) = SweepFolder::open(d, None) {
        if f.is_finished() {
            let _ = f.check_finished();
        } else {
            let _ = f.pending();
        }
    }
    let _ = SweepFolder::inspect(d);
    let _ = std::fs::remove_dir_all(d);
}

fn value() -> impl Strategy<Value = serde_json::Value> {
    prop_oneof![
        Just(serde_json::Value::Null),
        any::<bool>().prop_map(serde_json::Value::from),
        any::<u64>().prop_map(serde_json::Value::from),
        any::<i64>().prop_map(serde_json::Value::from),
        (-1e300f64..1e300).prop_map(serde_json::Value::from),
        "[ -~]{0,12}".prop_map(serde_json::Value::from),
        proptest::collection::vec(any::<u64>(), 0..4).prop_map(serde_json::Value::from),
        proptest::collection::vec(-10.0f64..10.0, 0..4).prop_map(serde_json::Value::from),
    ]
}

/// A `--grid` or `--set` string: keys, dots, brackets, quotes, commas, numbers.
fn override_text() -> impl Strategy<Value = String> {
    "[a-z_.=,\\[\\]{}\" 0-9eE+-]{0,40}"
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn a_fuzzed_journal_never_panics(key in "[a-z_]{1,10}|version|shard|ranking|scenario_hash|grid_hash", v in value()) {
        let d = copy("journal");
        let p = d.join(JOURNAL);
        let mut j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).expect("read")).expect("json");
        if key == "ranking" {
            j["ranking"]["bootstrap"] = v.clone();
            j["ranking"]["points"] = v;
        } else {
            j[key.as_str()] = v;
        }
        std::fs::write(&p, serde_json::to_string(&j).expect("json")).expect("write");
        exercise(&d);
    }

    #[test]
    fn a_fuzzed_grid_with_a_matching_hash_never_panics(key in "scenario|set|strategies|topologies|robots|challenges|reps|steps|seed|grid|baselines", v in value()) {
        let d = copy("grid");
        let p = d.join(GRID);
        let mut g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).expect("read")).expect("json");
        g[key.as_str()] = v;
        let text = serde_json::to_string_pretty(&g).expect("json");
        std::fs::write(&p, &text).expect("write");
        // The journal agrees with the edit, so the grid itself is read and checked.
        let jp = d.join(JOURNAL);
        let mut j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&jp).expect("read")).expect("json");
        j["grid_hash"] = serde_json::Value::from(text_hash(&text));
        std::fs::write(&jp, serde_json::to_string(&j).expect("json")).expect("write");
        exercise(&d);
    }

    #[test]
    fn fuzzed_rows_are_dropped_or_refused_never_kept_changed(
        finished in any::<bool>(),
        row in 1usize..5,
        col in 0usize..36,
        field in "[ -~]{0,10}|-5|2.5|NaN|inf|1e400|18446744073709551616",
    ) {
        let d = copy("rows");
        let from = d.join(EPISODES);
        let text = std::fs::read_to_string(&from).expect("read");
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let mut f: Vec<String> = lines[row].split(',').map(str::to_string).collect();
        let col = col % f.len();
        let changed = f[col] != field;
        f[col] = field;
        lines[row] = f.join(",");
        let edited = lines.join("\n") + "\n";
        if finished {
            std::fs::write(&from, &edited).expect("write");
            let f = SweepFolder::open(&d, None).expect("open");
            let checked = f.check_finished();
            prop_assert!(!changed || checked.is_err(), "an edited finished row was accepted");
        } else {
            std::fs::remove_file(&from).expect("unfinish");
            std::fs::write(d.join(PARTIAL), &edited).expect("write");
            std::fs::rename(d.join(DIGESTS), d.join(DIGESTS_PARTIAL)).expect("digests");
            std::fs::rename(d.join(TIMINGS), d.join(TIMINGS_PARTIAL)).expect("timings");
            let f = SweepFolder::open(&d, None).expect("open");
            if let Ok(p) = f.pending() {
                // An edited row is never kept: its episode runs again.
                prop_assert!(!changed || p.done <= 3, "kept {} rows", p.done);
            }
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn fuzzed_grid_and_set_strings_never_panic(set in proptest::collection::vec(override_text(), 0..3), dims in proptest::collection::vec(override_text(), 0..3)) {
        let mut grid = Vec::new();
        for dim in &dims {
            if let Ok(d) = crate::partition::grid::parse_dimension(dim) {
                grid.push(d);
            }
        }
        let spec = GridSpec {
            scenario: "partition-sweep".into(),
            set,
            strategies: vec!["greedy".into()],
            topologies: vec!["none".into()],
            robots: vec![2],
            challenges: vec!["step-down".into()],
            reps: 1,
            steps: Some(20),
            seed: 1,
            grid,
            baselines: false,
            timeseries_every: None,
            plugins: crate::Plugins::new(),
            scenario_text: None,
        };
        let _ = spec.check();
        let _ = spec.validate_cells();
    }
}
