//! Unit tests of the sweep folder: create, run, resume with torn-line repair, shards and
//! merge, finalise, refusals.

use super::*;
use crate::folder::grid::row_key;
use crate::folder::journal::{Ranking, ResumeRequest};
use crate::partition::grid::GridSpec;
use crate::partition::{SweepFolder, merge};

/// A temporary folder's name for one test, nothing there yet; removed when the test ends.
pub(super) fn tmp(name: &str) -> forage_core::scratch::Scratch {
    forage_core::scratch::Scratch::absent(&format!("lab-{name}"))
}

/// A tiny grid: 2 strategies x 2 structures x 1 team size x 1 challenge x 3 replicates of
/// 300 steps (12 episodes).
pub(crate) fn spec() -> GridSpec {
    GridSpec {
        scenario: "partition-sweep".into(),
        set: Vec::new(),
        strategies: vec!["greedy".into(), "m-agu".into()],
        topologies: vec!["none".into(), "full".into()],
        robots: vec![4],
        challenges: vec!["step-down".into()],
        reps: 3,
        steps: Some(300),
        seed: 9,
        grid: Vec::new(),
        baselines: false,
        timeseries_every: None,
        plugins: crate::Plugins::new(),
        scenario_text: None,
    }
}

fn finished(dir: &Path, shard: Option<Shard>) -> SweepFolder {
    let f = SweepFolder::create(dir, spec(), shard, "test", "provenance\n").expect("create");
    f.run(1, |_| {}).expect("run");
    f
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(p).expect("read")
}

/// Runs the test grid whole in `dir` and returns its `episodes.csv` rows (without the header).
fn finished_rows(dir: &Path) -> Vec<String> {
    finished(dir, None);
    read(dir.join(EPISODES))
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect()
}

/// Resumes `f` and returns the rows it dropped: (line, reason).
fn resume_dropped(f: &SweepFolder) -> Vec<(u64, &'static str)> {
    let dropped = std::sync::Mutex::new(Vec::new());
    f.run(1, |p| {
        if let Progress::Dropped { line, reason } = p {
            dropped.lock().expect("lock").push((line, reason));
        }
    })
    .expect("resume");
    dropped.into_inner().expect("lock")
}

#[test]
fn create_run_finalise_and_rank() {
    let d = tmp("run");
    let f = finished(&d, None);
    assert!(f.is_finished());
    for name in [
        "grid.json",
        "scenario.toml",
        "command.txt",
        "provenance.txt",
        "timings.csv",
    ] {
        assert!(d.join(name).exists(), "{name}");
    }
    assert!(!d.join(PARTIAL).exists(), "the partial file is gone");
    let csv = Table::read(&d.join(EPISODES)).expect("episodes.csv");
    assert_eq!(csv.rows.len(), 12);
    assert!(csv.header.iter().eq(spec().episode_columns()));
    // Rows sorted by configuration key: strategy, then topology...
    let keys: Vec<Vec<String>> = csv.rows.iter().map(|r| row_key(r, 0)).collect();
    let mut sorted = keys.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(keys, sorted);
    let md = f.rank(50, None).expect("rank");
    assert!(md.contains("### Borda ranking: greedy"), "{md}");
    assert!(d.join("borda.md").exists() && d.join("borda_cells.csv").exists());
    // A finished folder runs nothing more.
    assert_eq!(f.run(1, |_| {}).expect("again"), 0);
    // A second sweep in the same folder is refused, naming it.
    let e = SweepFolder::create(&d, spec(), None, "t", "p").expect_err("exists");
    assert!(e.to_string().contains("already holds a sweep"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn resume_repairs_a_torn_line_and_gives_the_same_bytes() {
    let whole = tmp("whole");
    finished(&whole, None);
    let reference = read(whole.join(EPISODES));

    let d = tmp("torn");
    let f = SweepFolder::create(&d, spec(), None, "test", "p\n").expect("create");
    // As if killed: the header, five finished episodes and half of a sixth.
    let rows: Vec<&str> = reference.lines().collect();
    let mut partial = format!("{}\n", rows[0]);
    for r in &rows[1..6] {
        partial.push_str(r);
        partial.push('\n');
    }
    partial.push_str(&rows[6][..rows[6].len() / 2]);
    std::fs::write(d.join(PARTIAL), partial).expect("write");
    // Each row's digest was on disk before the row (the digests of every cell are).
    std::fs::write(d.join(DIGESTS_PARTIAL), read(whole.join(DIGESTS))).expect("digests");
    drop(f);
    let reopened = SweepFolder::open(&d, None).expect("open");
    let pending = reopened.pending().expect("pending");
    assert_eq!((pending.episodes.len(), pending.done), (7, 5));
    assert!(pending.dropped.is_empty(), "a torn last row goes silently");
    let seen = std::sync::Mutex::new(Vec::new());
    reopened
        .run(2, |p| {
            if let Ok(mut s) = seen.lock() {
                s.push(p);
            }
        })
        .expect("resume");
    assert_eq!(
        read(d.join(EPISODES)),
        reference,
        "byte-identical after the resume"
    );
    let seen = seen.into_inner().expect("progress");
    assert_eq!(
        seen.first(),
        Some(&Progress::Resuming { done: 5, total: 7 })
    );
    assert_eq!(seen.last(), Some(&Progress::Episode { n: 7, total: 7 }));
    for x in [&whole, &d] {
        std::fs::remove_dir_all(x).ok();
    }
}

#[test]
fn shards_merge_to_the_whole_sweep() {
    let whole = tmp("mwhole");
    finished(&whole, None);
    let (a, b, out) = (tmp("s1"), tmp("s2"), tmp("merged"));
    let fa = finished(&a, Some((1, 2)));
    finished(&b, Some((2, 2)));
    assert_eq!(read(a.join(EPISODES)).lines().count(), 1 + 6);
    assert_eq!(fa.shard_episodes().expect("episodes").len(), 6);
    // A held shard is not merged.
    let e = merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect_err("held");
    assert!(e.to_string().contains("is in use by"), "{e}");
    assert!(!out.exists(), "a refused merge makes nothing");
    drop(fa);
    // The shard is recorded: reopening without --shard keeps it.
    assert_eq!(
        SweepFolder::open(&a, None).expect("open").shard(),
        Some((1, 2))
    );
    // One shard alone is not the sweep.
    let e = merge(&[a.to_path_buf()], &out, 10, None).expect_err("missing shard");
    assert!(e.to_string().contains("a shard is missing"), "{e}");
    merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect("merge");
    assert_eq!(read(out.join(EPISODES)), read(whole.join(EPISODES)));
    assert_eq!(read(out.join("grid.json")), read(whole.join("grid.json")));
    for x in [&whole, &a, &b, &out] {
        std::fs::remove_dir_all(x).ok();
    }
}

#[test]
fn a_merge_into_a_folder_another_process_is_making_leaves_it_alone() {
    let (a, b, out) = (tmp("lm1"), tmp("lm2"), tmp("lmout"));
    drop(finished(&a, Some((1, 2))));
    drop(finished(&b, Some((2, 2))));
    // Another process is making a sweep in `out`: it holds the lock and has written its
    // journal, not yet its grid.json.
    std::fs::create_dir_all(&out).expect("mkdir");
    let held = crate::folder::lock::FolderLock::acquire(&out).expect("hold");
    std::fs::write(out.join(JOURNAL), "{}").expect("journal");
    let e = merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect_err("held");
    assert!(e.to_string().contains("is in use by"), "{e}");
    assert!(
        out.join(JOURNAL).exists() && out.join(crate::folder::lock::LOCK).exists(),
        "the other process's files are its own"
    );
    // Once it has made its grid, the folder holds a sweep: a merge is refused, not written over.
    std::fs::write(out.join(GRID), "{}").expect("grid");
    drop(held);
    let e = merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect_err("a sweep");
    assert!(e.to_string().contains("already holds a sweep"), "{e}");
    assert_eq!(read(out.join(GRID)), "{}");
}

#[test]
fn a_shard_file_under_another_header_is_not_merged() {
    let (a, b, out) = (tmp("hm1"), tmp("hm2"), tmp("hmout"));
    drop(finished(&a, Some((1, 2))));
    drop(finished(&b, Some((2, 2))));
    let p = b.join(TIMINGS);
    let text = read(p.clone());
    let (head, rows) = text.split_once('\n').expect("a header");
    let renamed = head.replacen(',', ",x", 1);
    std::fs::write(&p, format!("{renamed}\n{rows}")).expect("write");
    let e = merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect_err("foreign");
    assert!(
        e.to_string().contains("timings.csv") && e.to_string().contains("header"),
        "{e}"
    );
    assert!(!out.exists(), "a refused merge makes nothing");
}

#[test]
fn a_foreign_partial_file_is_refused_and_left_alone() {
    let d = tmp("foreign");
    SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    std::fs::write(d.join(PARTIAL), "a,b\n1,2\n").expect("write");
    let f = SweepFolder::open(&d, None).expect("open");
    let e = f.run(1, |_| {}).expect_err("foreign header");
    assert!(
        e.to_string().contains("its header is not this sweep's"),
        "{e}"
    );
    assert_eq!(read(d.join(PARTIAL)), "a,b\n1,2\n");
    // A header that is not text is foreign too (it was read as no header, and rewritten).
    let bytes = b"\xff\xfe,b\n1,2\n";
    std::fs::write(d.join(PARTIAL), bytes).expect("write");
    let e = f.run(1, |_| {}).expect_err("a header not text");
    assert!(
        e.to_string().contains("its header is not this sweep's"),
        "{e}"
    );
    assert_eq!(std::fs::read(d.join(PARTIAL)).expect("read"), bytes);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn rows_that_fail_the_checks_are_dropped_by_line_and_run_again() {
    let reference = tmp("journal-ref");
    let rows = finished_rows(&reference);
    let d = tmp("journal");
    let f = SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    let header = spec().episode_columns().join(",");
    let ngrid = 0;
    let mut fields: Vec<String> = rows[1].split(',').map(str::to_string).collect();
    fields[6 + ngrid] = "12345".into(); // an edited seed
    let mut nan: Vec<String> = rows[2].split(',').map(str::to_string).collect();
    nan[9] = "NaN".into(); // delivered_per_robot
    let mut foreign: Vec<String> = rows[3].split(',').map(str::to_string).collect();
    foreign[2] = "99".into(); // a team size not in the grid
    let text = format!(
        "{header}\n{}\nnot,a,row\n{}\n{}\n{}\n{}\n",
        rows[0],
        fields.join(","),
        nan.join(","),
        foreign.join(","),
        rows[0]
    );
    std::fs::write(d.join(PARTIAL), &text).expect("write");
    std::fs::write(d.join(DIGESTS_PARTIAL), read(reference.join(DIGESTS))).expect("digests");
    assert_eq!(
        resume_dropped(&f),
        vec![
            (3, "a field is missing or extra"),
            (4, "a seed other than the cell's paired seed"),
            (5, "a measure that is not a finite number"),
            (6, "not a cell of this sweep and shard"),
            (7, "a second row for one cell"),
        ]
    );
    assert_eq!(read(d.join(EPISODES)), read(reference.join(EPISODES)));
    for dir in [d, reference] {
        std::fs::remove_dir_all(dir).ok();
    }
}

/// A resume reads its partial files a row at a time: a row whose digest is missing or not
/// its own, or that is not text, is dropped with its line, and a timing or digest row that is
/// not text is left out without a word; the finished files are the uninterrupted run's.
#[test]
fn rows_without_their_own_digest_or_not_text_are_dropped_by_line() {
    let reference = tmp("digest-ref");
    let rows = finished_rows(&reference);
    let key_len = spec().key_len();
    let key_of = |row: &str| -> String {
        let fields: Vec<&str> = row.split(',').collect();
        fields[1..=key_len].join(",")
    };
    let digests: Vec<String> = read(reference.join(DIGESTS))
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect();
    let digest_of = |row: &str| -> String {
        let key = key_of(row);
        digests
            .iter()
            .find(|d| d.starts_with(&format!("{key},")))
            .expect("a digest")
            .clone()
    };
    let d = tmp("digest");
    let f = SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    let header = spec().episode_columns().join(",");
    let dheader = read(reference.join(DIGESTS))
        .lines()
        .next()
        .expect("header")
        .to_string();
    // Row 1: whole. Row 2: its digest in capitals (not a digest as written). Row 3: no
    // digest. Row 4: a field that is not UTF-8 (its digest line is not either).
    let mut partial = format!("{header}\n{}\n{}\n{}\n", rows[0], rows[1], rows[2]).into_bytes();
    let mut bad = rows[3].clone().into_bytes();
    let at = bad.iter().rposition(|&b| b == b',').expect("a field") + 1;
    bad.insert(at, 0xff);
    partial.extend_from_slice(&bad);
    partial.push(b'\n');
    std::fs::write(d.join(PARTIAL), &partial).expect("write");
    let line = digest_of(&rows[1]);
    let (key, hash) = line.rsplit_once(',').expect("digest");
    let hex = hash.strip_prefix("fnv1a64:").expect("a digest");
    let upper = format!("{key},fnv1a64:{}", hex.to_uppercase());
    assert_ne!(upper, line, "the digest has letters");
    let mut dtext = format!("{dheader}\n{}\n{upper}\n", digest_of(&rows[0])).into_bytes();
    let mut dbad = digest_of(&rows[3]).into_bytes();
    dbad.insert(0, 0xff);
    dtext.extend_from_slice(&dbad);
    dtext.push(b'\n');
    std::fs::write(d.join(DIGESTS_PARTIAL), &dtext).expect("digests");
    assert_eq!(
        resume_dropped(&f),
        vec![
            (3, "differs from its digest"),
            (4, "has no digest"),
            (5, "not a CSV row"),
        ]
    );
    for file in [EPISODES, DIGESTS] {
        assert_eq!(read(d.join(file)), read(reference.join(file)), "{file}");
    }
    for dir in [d, reference] {
        std::fs::remove_dir_all(dir).ok();
    }
}

#[test]
fn a_resume_uses_the_recorded_values_and_refuses_others() {
    let d = tmp("recorded");
    let ranking = Ranking {
        bootstrap: 50,
        points: Some(vec![2.0, 1.0]),
    };
    drop(SweepFolder::create_with(&d, spec(), Some((1, 2)), ranking, "t", "p").expect("create"));
    let again = SweepFolder::open(&d, None).expect("open");
    assert_eq!(again.shard(), Some((1, 2)), "the recorded shard");
    drop(again);
    let e = SweepFolder::open(&d, Some((2, 2))).expect_err("another shard");
    assert!(
        matches!(&e, LabError::Invalid(r) if r.key == "shard"),
        "{e}"
    );
    let req = |b, p, o| ResumeRequest {
        shard: None,
        out: o,
        bootstrap: b,
        points: p,
        curves: None,
    };
    let f = SweepFolder::open(&d, None).expect("open");
    assert!(
        f.check_resume(&req(Some(50), Some(&[2.0, 1.0][..]), Some(&d)))
            .is_ok()
    );
    for (r, key) in [
        (req(Some(51), None, None), "bootstrap"),
        (req(None, Some(&[3.0, 1.0][..]), None), "points"),
        (req(None, None, Some(Path::new("/tmp/elsewhere"))), "out"),
    ] {
        let e = f.check_resume(&r).expect_err(key);
        assert!(matches!(&e, LabError::Invalid(r) if r.key == key), "{e}");
    }
    drop(f);
    std::fs::remove_dir_all(&d).ok();
    // An edited scenario file is refused by name; the folder runs from its copy otherwise.
    let d = tmp("edited");
    std::fs::create_dir_all(&d).expect("mkdir");
    let file = d.join("s.toml");
    std::fs::write(&file, forage_core::scenario::BUILTIN[0].1).expect("write");
    let mut g = spec();
    g.scenario = file.display().to_string();
    let out = d.join("sweep");
    SweepFolder::create(&out, g, None, "t", "p").expect("create");
    std::fs::write(
        &file,
        forage_core::scenario::BUILTIN[0]
            .1
            .replace("speed = 0.03 ", "speed = 0.02 "),
    )
    .expect("edit");
    let e = SweepFolder::open(&out, None).expect_err("edited");
    assert!(
        matches!(
            &e,
            LabError::Invalid(r) if r.key == "scenario"
        ) && e.to_string().contains("was edited"),
        "{e}"
    );
    std::fs::remove_file(&file).expect("remove");
    let f = SweepFolder::open(&out, None).expect("runs from its copy when the file is gone");
    f.run(1, |_| {}).expect("run");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_kill_during_finalisation_resumes_to_the_same_bytes() {
    let reference = tmp("fin-ref");
    finished(&reference, None);
    // Killed after timings.csv was written, before episodes.csv: the partial files are whole.
    let d = tmp("fin");
    let f = SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    f.run(1, |_| {}).expect("run");
    let partial = read(reference.join(EPISODES));
    std::fs::write(d.join(PARTIAL), &partial).expect("partial back");
    std::fs::write(d.join(TIMINGS_PARTIAL), read(d.join(TIMINGS))).expect("timings back");
    std::fs::write(d.join(DIGESTS_PARTIAL), read(d.join(DIGESTS))).expect("digests back");
    std::fs::remove_file(d.join(EPISODES)).expect("unfinish");
    assert!(!f.is_finished());
    assert_eq!(f.run(1, |_| {}).expect("resume"), 0);
    assert_eq!(read(d.join(EPISODES)), read(reference.join(EPISODES)));
    assert!(!d.join(PARTIAL).exists() && !d.join(TIMINGS_PARTIAL).exists());
    // Killed after episodes.csv, before the partial files went: they are removed.
    std::fs::write(d.join(PARTIAL), &partial).expect("leftover");
    assert_eq!(f.run(1, |_| {}).expect("finished"), 0);
    assert!(!d.join(PARTIAL).exists());
    for dir in [d, reference] {
        std::fs::remove_dir_all(dir).ok();
    }
}

#[test]
fn a_second_run_of_one_folder_is_refused_while_the_first_holds_it() {
    let d = tmp("locked");
    let f = SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    let e = SweepFolder::open(&d, None).expect_err("held by its maker");
    assert!(e.to_string().contains("is in use by pid"), "{e}");
    drop(f);
    let held = crate::folder::lock::FolderLock::acquire(&d).expect("hold");
    let e = SweepFolder::open(&d, None).expect_err("locked");
    assert!(e.to_string().contains("is in use by pid"), "{e}");
    // A folder opened to be read cannot be run.
    let seen = SweepFolder::inspect(&d).expect("inspect");
    let e = seen.run(1, |_| {}).expect_err("read-only");
    assert!(e.to_string().contains("opened to be read"), "{e}");
    drop(held);
    SweepFolder::open(&d, None)
        .expect("free again")
        .run(1, |_| {})
        .expect("run");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn open_refuses_a_folder_without_a_grid_and_shards_parse() {
    let d = tmp("empty");
    std::fs::create_dir_all(&d).expect("mkdir");
    let e = SweepFolder::open(&d, None).expect_err("no grid");
    assert!(e.to_string().contains("grid.json: cannot read"), "{e}");
    assert_eq!(parse_shard("2/8"), Ok((2, 8)));
    for bad in ["0/2", "3/2", "x", "1/0", "1/"] {
        assert!(parse_shard(bad).is_err(), "{bad}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn write_sorted_orders_numbers_as_numbers_and_drops_duplicates() {
    let d = tmp("sorted");
    std::fs::create_dir_all(&d).expect("mkdir");
    let p = d.join("x.csv");
    let t = Table::parse(
        "x.csv",
        "scenario,strategy,rep\ns,b,10\ns,a,2\ns,b,9\ns,a,2\n",
    )
    .expect("parse");
    write_sorted(t, &p, 2).expect("write");
    assert_eq!(read(p), "scenario,strategy,rep\ns,a,2\ns,b,9\ns,b,10\n");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_number_is_one_key_only_as_forage_writes_it() {
    // `1` and `+1` (or `01`) are two cells; sorted as one number, one of their rows was kept
    // and the other lost. Both sorts keep both, numbers as numbers, the other texts after.
    let d = tmp("spelled");
    std::fs::create_dir_all(&d).expect("mkdir");
    let text = "scenario,v,rep\ns,+1,0\ns,10,0\ns,1,0\ns,01,0\ns,0,0\ns,1,0\n";
    let want = "scenario,v,rep\ns,0,0\ns,1,0\ns,10,0\ns,+1,0\ns,01,0\n";
    let t = Table::parse("x.csv", text).expect("parse");
    write_sorted(t, &d.join("a.csv"), 2).expect("write");
    assert_eq!(read(d.join("a.csv")), want);
    std::fs::write(d.join("x.csv"), text).expect("write");
    sort_file(&d.join("x.csv"), &d.join("b.csv"), 2, false).expect("sort");
    assert_eq!(read(d.join("b.csv")), want);
}

#[test]
fn sorting_a_file_with_crlf_line_breaks_or_blank_lines_gives_write_sorteds_bytes() {
    let d = tmp("crlf-sort");
    std::fs::create_dir_all(&d).expect("mkdir");
    for text in [
        "scenario,k,v\r\ns,2,b\r\ns,1,a\r\n",
        "scenario,k,v\n\ns,2,b\n\n\ns,1,a\n",
        "scenario,k,v\r\n\r\ns,2,\"b\r\nc\"\r\ns,1,a\n",
    ] {
        std::fs::write(d.join("in.csv"), text).expect("write");
        for run_bytes in [crate::folder::sort::RUN_BYTES, 1] {
            crate::folder::sort::sort_file_in_runs(
                &d.join("in.csv"),
                &d.join("a.csv"),
                1,
                false,
                run_bytes,
            )
            .expect("sort");
            let table = Table::parse("in.csv", text).expect("table");
            write_sorted(table, &d.join("b.csv"), 1).expect("sorted");
            assert_eq!(read(d.join("a.csv")), read(d.join("b.csv")), "{text:?}");
        }
    }
}

#[test]
fn a_grid_value_spelled_twice_is_refused() {
    for (values, said) in [
        (["1", "+1"], "`+1`"),
        (["0.03", "0.030"], "`0.030`"),
        (["1_0", "10"], "`10`"),
        (["2.0", "2"], "`2`"),
    ] {
        let mut g = spec();
        g.grid = vec![(
            "robot.look_pause".into(),
            values.iter().map(|v| v.to_string()).collect(),
        )];
        let e = g.check().expect_err("one value, two spellings");
        assert!(
            e.to_string().contains("the same value") && e.to_string().contains(said),
            "{e}"
        );
    }
    // A `;` joins a cell's values in its seed: `a;b`,`c` and `a`,`b;c` would be one seed.
    let mut g = spec();
    g.grid = vec![
        ("description".into(), vec!["a;b".into(), "a".into()]),
        ("name".into(), vec!["c".into(), "b;c".into()]),
    ];
    let e = g.check().expect_err("a value holding `;`");
    assert!(e.to_string().contains("`a;b`, which holds a `;`"), "{e}");
    // The same text twice is one cell, as before.
    let mut g = spec();
    g.grid = vec![("robot.look_pause".into(), vec!["1".into(), "1".into()])];
    g.check().expect("one value, one spelling");
}

#[test]
fn borda_files_keep_every_rank_column() {
    let d = tmp("six");
    let mut six = spec();
    six.strategies = vec!["greedy".into()];
    six.topologies = ["none", "ring", "regular:3", "small-world", "full", "gama"]
        .map(String::from)
        .into();
    six.reps = 2;
    let f = SweepFolder::create(&d, six, None, "t", "p").expect("create");
    f.run(1, |_| {}).expect("run");
    let md = f
        .rank(10, Some(&[5.0, 4.0, 3.0, 2.0, 1.0, 0.0]))
        .expect("rank");
    assert!(
        md.contains("| structure | 1st | 2nd | 3rd | 4th | 5th | 6th | points |"),
        "{md}"
    );
    let csv = read(d.join("borda.csv"));
    let header = csv.lines().next().expect("header");
    assert_eq!(
        header,
        "strategy,topology,first,second,third,fourth,fifth,sixth,points,links_held"
    );
    // One cell: every structure holds exactly one rank, the sixth included.
    for line in csv.lines().skip(1).filter(|l| l.starts_with("greedy,")) {
        let ranks: Vec<u64> = line
            .split(',')
            .skip(2)
            .take(6)
            .map(|x| x.parse().expect("count"))
            .collect();
        assert_eq!(ranks.iter().sum::<u64>(), 1, "{line}");
    }
    assert_eq!(
        csv.lines()
            .filter(|l| l.starts_with("greedy,"))
            .map(|l| l.split(',').nth(7).unwrap_or(""))
            .filter(|x| *x == "1")
            .count(),
        1,
        "one structure is sixth"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_tie_break_order_is_the_grids() {
    let mut g = spec();
    g.topologies = ["small-world", "gama", "none"].map(String::from).into();
    assert_eq!(g.candidate_order(), ["small-world:0.2", "gama", "none"]);
    // Two structures that deliver the same and hold no links: the grid's order decides.
    let row = |topology: &str, rep: u64| crate::partition::borda::RankRow {
        key: SweepKey {
            challenge: "constant-short".into(),
            robots: 4,
            grid: Vec::new(),
            strategy: "greedy".into(),
            topology: topology.into(),
            rep,
        },
        delivered: 10.0,
        mean_degree: 0.0,
    };
    let rows: Vec<_> = (0..3)
        .flat_map(|r| [row("none", r), row("ring", r)])
        .collect();
    for order in [["none", "ring"], ["ring", "none"]] {
        let order: Vec<String> = order.map(String::from).into();
        let report = crate::partition::borda::borda_report(&rows, 10, 1, None, &order);
        assert_eq!(report.cells[0].ranked[0].0, order[0]);
        assert_eq!(report.overall.0[0].candidate, order[0]);
    }
}

#[test]
fn a_scenario_name_with_a_comma_is_quoted_and_read_back_whole() {
    let d = tmp("comma");
    std::fs::create_dir_all(&d).expect("mkdir");
    let text = forage_core::scenario::BUILTIN[0].1.replace(
        "name = \"partition-sweep\"",
        "name = \"sweep, \\\"quoted\\\"\"",
    );
    let file = d.join("comma.toml");
    std::fs::write(&file, text).expect("write");
    let mut g = spec();
    g.scenario = file.display().to_string();
    g.reps = 1;
    let out = d.join("sweep");
    let f = SweepFolder::create(&out, g, None, "t", "p").expect("create");
    f.run(1, |_| {}).expect("run");
    let csv = read(out.join(EPISODES));
    let row = csv.lines().nth(1).expect("a row");
    assert!(
        row.starts_with("\"sweep, \"\"quoted\"\"\",step-down,4,"),
        "{row}"
    );
    let t = Table::read(&out.join(EPISODES)).expect("parse");
    assert_eq!(&t.rows[0][0], "sweep, \"quoted\"");
    assert!(f.rank(10, None).expect("rank").contains("greedy 4 robots"));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn run_options_of_a_cell_build_its_episode() {
    let mut s = spec();
    s.grid = vec![("robot.speed".into(), vec!["0.02".into(), "0.03".into()])];
    for (k, cfg) in s.episodes().expect("episodes") {
        let built = s.run_options(&k, cfg.seed).build().expect("build");
        assert_eq!(built, cfg, "{}", k.fields().join(","));
    }
}

#[test]
fn empty_grid_lists_are_refused_naming_the_field() {
    for (field, s) in [
        (
            "strategies",
            GridSpec {
                strategies: vec![],
                ..spec()
            },
        ),
        (
            "topologies",
            GridSpec {
                topologies: vec![],
                ..spec()
            },
        ),
        (
            "robots",
            GridSpec {
                robots: vec![],
                ..spec()
            },
        ),
        (
            "challenges",
            GridSpec {
                challenges: vec![],
                ..spec()
            },
        ),
        ("reps", GridSpec { reps: 0, ..spec() }),
        (
            "grid",
            GridSpec {
                grid: vec![("robot.speed".into(), vec![])],
                ..spec()
            },
        ),
    ] {
        let e = s.episodes().expect_err(field);
        assert!(
            matches!(&e, LabError::Invalid(r) if r.key == field),
            "{field}: {e}"
        );
    }
}

#[test]
fn rows_from_another_executor_give_the_same_bytes() {
    let a = tmp("exec-a");
    finished(&a, None);
    let b = tmp("exec-b");
    let f = SweepFolder::create(&b, spec(), None, "test", "provenance\n").expect("create");
    // Rows computed elsewhere and handed back in reverse order.
    let n = f
        .run_with(
            |episodes, done| {
                for (k, cfg) in episodes.iter().collect::<Vec<_>>().into_iter().rev() {
                    let r = forage_core::Episode::new(cfg)?.run();
                    done(&k, FinishedRow::of(&k, &r));
                }
                Ok(())
            },
            |_| {},
        )
        .expect("run_with");
    assert_eq!(n, 12);
    assert_eq!(read(a.join(EPISODES)), read(b.join(EPISODES)));
    // An executor that loses a row leaves the folder unfinished; a resume completes it.
    let c = tmp("exec-c");
    let f = SweepFolder::create(&c, spec(), None, "test", "provenance\n").expect("create");
    let e = f
        .run_with(
            |episodes, done| {
                for (k, cfg) in episodes.iter().skip(1) {
                    done(
                        &k,
                        FinishedRow::of(&k, &forage_core::Episode::new(cfg)?.run()),
                    );
                }
                Ok(())
            },
            |_| {},
        )
        .expect_err("one missing");
    assert!(
        e.to_string().contains("1 of 12 episodes did not come back"),
        "{e}"
    );
    assert!(!f.is_finished());
    assert_eq!(f.run(1, |_| {}).expect("resume"), 1);
    assert_eq!(read(a.join(EPISODES)), read(c.join(EPISODES)));
    for d in [a, b, c] {
        std::fs::remove_dir_all(d).ok();
    }
}

/// An executor that hands back one cell's row twice, or a row of a cell the sweep does not
/// have: refused, the row written once (or not at all), and a resume finishes the folder.
#[test]
fn an_executors_second_row_of_a_cell_or_a_foreign_row_is_refused() {
    let a = tmp("exec-twice-ref");
    finished(&a, None);
    for twice in [true, false] {
        let d = tmp(&format!("exec-twice-{twice}"));
        let f = SweepFolder::create(&d, spec(), None, "test", "provenance\n").expect("create");
        let e = f
            .run_with(
                |episodes, done| {
                    for (i, (k, cfg)) in episodes.iter().enumerate() {
                        let row = FinishedRow::of(&k, &forage_core::Episode::new(cfg)?.run());
                        if i == 2 {
                            if twice {
                                done(&k, row.clone());
                            } else {
                                let mut other = k.clone();
                                other.rep = 99;
                                let mut foreign = row;
                                foreign.episode[5] = "99".into();
                                done(&other, foreign);
                                continue;
                            }
                        }
                        done(&k, row);
                    }
                    Ok(())
                },
                |_| {},
            )
            .expect_err("refused");
        assert!(e.to_string().contains("not a pending episode"), "{e}");
        let rows = if twice { 13 } else { 12 };
        assert_eq!(read(d.join(PARTIAL)).lines().count(), rows, "twice {twice}");
        f.run(1, |_| {}).expect("resume");
        assert_eq!(
            read(a.join(EPISODES)),
            read(d.join(EPISODES)),
            "twice {twice}"
        );
        std::fs::remove_dir_all(d).ok();
    }
    std::fs::remove_dir_all(a).ok();
}

/// A row an executor hands back with the right key but another sweep's seed or scenario, a
/// field too many, or a measure out of its type is refused as a resume would drop it: the
/// folder stays unfinished, the row is not written, and a resume runs the episode.
#[test]
fn an_executors_row_with_another_seed_or_scenario_is_refused() {
    let a = tmp("exec-ref");
    finished(&a, None);
    // The seed follows the scenario and the key; the measures follow the seed.
    let seed = 1 + spec().key_len();
    assert_eq!(spec().episode_columns()[seed], "seed");
    type Spoil = fn(&mut Vec<String>, usize);
    let spoils: [(&str, Spoil, &str); 4] = [
        (
            "seed",
            |e, s| e[s] = "12345".into(),
            "a seed other than the cell's paired seed",
        ),
        (
            "scenario",
            |e, _| e[0] = "partition-large".into(),
            "another scenario's row",
        ),
        (
            "extra",
            |e, _| e.push("1".into()),
            "a field is missing or extra",
        ),
        ("measure", |e, s| e[s + 1] = "NaN".into(), ""),
    ];
    for (name, spoil, why) in spoils {
        let d = tmp(&format!("exec-spoil-{name}"));
        let f = SweepFolder::create(&d, spec(), None, "test", "provenance\n").expect("create");
        let e = f
            .run_with(
                |episodes, done| {
                    for (i, (k, cfg)) in episodes.iter().enumerate() {
                        let mut row = FinishedRow::of(&k, &forage_core::Episode::new(cfg)?.run());
                        if i == 3 {
                            spoil(&mut row.episode, seed);
                        }
                        done(&k, row);
                    }
                    Ok(())
                },
                |_| {},
            )
            .expect_err(name);
        let text = e.to_string();
        assert!(
            text.contains("is refused") && text.contains(why),
            "{name}: {e}"
        );
        assert!(!f.is_finished(), "{name}");
        let partial = read(d.join(PARTIAL));
        assert_eq!(
            partial.lines().count(),
            12,
            "{name}: the header and 11 rows\n{partial}"
        );
        assert_eq!(f.run(1, |_| {}).expect("resume"), 1, "{name}");
        assert_eq!(read(a.join(EPISODES)), read(d.join(EPISODES)), "{name}");
        std::fs::remove_dir_all(d).ok();
    }
    std::fs::remove_dir_all(a).ok();
}

/// Observers attached to a sweep's run: each episode gets its own (made from its key), they
/// see every step, and the folder's rows are those of a run without them.
#[test]
fn observers_attached_to_a_sweep_watch_each_episode_and_change_no_row() {
    use std::sync::{Arc, Mutex};

    use forage_core::{Observer, StepView};

    struct Steps {
        key: String,
        n: u64,
        into: Arc<Mutex<Vec<(String, u64)>>>,
    }
    impl Observer for Steps {
        fn on_step(&mut self, _view: &StepView<'_>) {
            self.n += 1;
        }
        fn on_finish(&mut self, _view: &StepView<'_>) {
            if let Ok(mut v) = self.into.lock() {
                v.push((self.key.clone(), self.n));
            }
        }
    }
    let seen = Arc::new(Mutex::new(Vec::new()));
    let observe: &crate::batch::ObserverFactory<'_, SweepKey> = &|k, _| {
        vec![Box::new(Steps {
            key: k.fields().join("/"),
            n: 0,
            into: Arc::clone(&seen),
        })]
    };
    let (a, b) = (tmp("observed"), tmp("unobserved"));
    let f = SweepFolder::create(&a, spec(), None, "test", "provenance\n").expect("create");
    assert_eq!(f.run_observed(2, |_| {}, Some(observe)).expect("run"), 12);
    finished(&b, None);
    assert_eq!(read(a.join("episodes.csv")), read(b.join("episodes.csv")));
    let mut v = seen.lock().expect("lock").clone();
    v.sort();
    v.dedup();
    assert_eq!(v.len(), 12, "one observer per episode: {v:?}");
    assert!(v.iter().all(|(_, n)| *n == 300), "{v:?}");
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_run_told_to_stop_keeps_its_rows_and_a_resume_finishes_it() {
    // `run_while` with `go()` turning false after 5 starts (an interrupt): on one thread, 5
    // episodes run and keep their rows, the other 7 never start; the folder is unfinished
    // (the error says so) and a resume gives the uninterrupted bytes.
    let whole = tmp("stop-whole");
    finished(&whole, None);
    let d = tmp("stop");
    let f = SweepFolder::create(&d, spec(), None, "test", "provenance\n").expect("create");
    let started = std::sync::atomic::AtomicUsize::new(0);
    let go = || started.fetch_add(1, std::sync::atomic::Ordering::Relaxed) < 5;
    let e = f
        .run_while(1, |_| {}, None, &go)
        .expect_err("stopped")
        .to_string();
    assert!(e.contains("7 of 12 episodes did not come back"), "{e}");
    assert!(!f.is_finished());
    assert_eq!(read(d.join(PARTIAL)).lines().count(), 1 + 5, "5 rows kept");
    drop(f);
    let f = SweepFolder::open(&d, None).expect("the lock is free");
    assert_eq!(f.run(1, |_| {}).expect("resume"), 7);
    assert_eq!(
        read(d.join("episodes.csv")),
        read(whole.join("episodes.csv"))
    );
}
