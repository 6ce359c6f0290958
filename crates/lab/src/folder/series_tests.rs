//! Unit tests of a sweep folder's time series (`timeseries.csv.gz`): kept whole through a
//! stop, a torn line, a short series, shards and merge; consistent with the rows; capped.

use super::*;
use crate::partition::grid::GridSpec;
use crate::partition::{SweepFolder, merge};

fn tmp(name: &str) -> forage_core::scratch::Scratch {
    super::tests::tmp(&format!("ts-{name}"))
}

/// The folder tests' tiny grid (12 episodes of 300 steps), a time-series row every 100 steps
/// (steps 1, 100, 200, 300: 4 rows an episode).
fn spec() -> GridSpec {
    GridSpec {
        timeseries_every: Some(100),
        ..super::tests::spec()
    }
}

fn finished(dir: &Path, spec: GridSpec, shard: Option<Shard>) -> SweepFolder {
    let f = SweepFolder::create(dir, spec, shard, "test", "provenance\n").expect("create");
    f.run(1, |_| {}).expect("run");
    f
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(p).expect("read")
}

fn bytes(p: PathBuf) -> Vec<u8> {
    std::fs::read(p).expect("read")
}

#[test]
fn a_sweep_keeps_every_episodes_series_sorted_and_agreeing_with_its_row() {
    let (d, plain) = (tmp("whole"), tmp("plain"));
    finished(&d, spec(), None);
    finished(
        &plain,
        GridSpec {
            timeseries_every: None,
            ..spec()
        },
        None,
    );
    // Observing changes no row; a grid without series has no file and no key in grid.json.
    assert_eq!(read(d.join(EPISODES)), read(plain.join(EPISODES)));
    assert!(!plain.join(SERIES).exists());
    assert!(!read(plain.join(GRID)).contains("timeseries_every"));
    assert!(read(d.join(GRID)).contains("\"timeseries_every\": 100"));
    assert!(
        !d.join(SERIES_PARTIAL).exists(),
        "the partial file is removed"
    );
    let t = read_gz_table(&d.join(SERIES)).expect("series");
    assert_eq!(
        t.header.iter().collect::<Vec<_>>()[..6],
        ["challenge", "robots", "strategy", "topology", "rep", "step"]
    );
    assert_eq!(t.rows.len(), 12 * 4);
    let col = |name: &str| t.column(name).expect(name);
    let steps: Vec<&str> = t.rows.iter().take(4).map(|r| &r[col("step")]).collect();
    assert_eq!(steps, ["1", "100", "200", "300"]);
    // The last row of each episode holds its delivered count; robots per activity sum to the
    // team; every estimate is a finite positive number of steps.
    let eps = Table::read(&d.join(EPISODES)).expect("episodes");
    let delivered = eps.column("delivered").expect("delivered");
    for (i, r) in eps.rows.iter().enumerate() {
        let last = &t.rows[4 * i + 3];
        let key: Vec<&str> = r.iter().skip(1).take(5).collect();
        assert_eq!(last.iter().take(5).collect::<Vec<_>>(), key);
        assert_eq!(&last[col("delivered")], &r[delivered], "{key:?}");
    }
    for r in &t.rows {
        let team: u32 = ["PS", "DC", "PC", "DN", "S", "H"]
            .iter()
            .map(|c| r[col(c)].parse::<u32>().expect("count"))
            .sum();
        assert_eq!(team, 4);
        for c in ["t_PS", "t_DC", "t_PC", "t_DN", "t_S", "t_H"] {
            let v: f64 = r[col(c)].parse().expect("estimate");
            assert!(v.is_finite() && v > 0.0, "{c} = {v}");
        }
    }
    for x in [d, plain] {
        std::fs::remove_dir_all(x).ok();
    }
}

#[test]
fn a_stopped_sweep_with_a_torn_and_a_short_series_resumes_to_the_same_bytes() {
    let whole = tmp("ref");
    finished(&whole, spec(), None);
    let d = tmp("stopped");
    let f = SweepFolder::create(&d, spec(), None, "test", "provenance\n").expect("create");
    let started = std::sync::atomic::AtomicUsize::new(0);
    let go = || started.fetch_add(1, std::sync::atomic::Ordering::Relaxed) < 5;
    f.run_while(1, |_| {}, None, &go).expect_err("stopped");
    let partial = read(d.join(SERIES_PARTIAL));
    assert_eq!(
        partial.lines().count(),
        1 + 5 * 4,
        "5 episodes' series kept"
    );
    // A kill inside the sixth episode's series (a whole row and a torn one, no digest) and a
    // kept row whose series lost its last line.
    let lines: Vec<&str> = partial.lines().collect();
    let first_key = lines[1].rsplitn(20, ',').last().expect("key").to_string();
    let mut text: Vec<String> = lines
        .iter()
        .filter(|l| !(l.starts_with(&first_key) && l.contains(",300,")))
        .map(|l| (*l).to_string())
        .collect();
    text.push("step-down,4,m-agu,none,2,1,1000,0,4,4,0,0,0,0,0,1,1,1,1,1,1,0,0,0".into());
    text.push("step-down,4,m-agu,none,2,100,10".into());
    std::fs::write(d.join(SERIES_PARTIAL), text.join("\n")).expect("write");
    drop(f);
    let f = SweepFolder::open(&d, None).expect("open");
    let dropped = std::sync::Mutex::new(Vec::new());
    let ran = f
        .run(1, |p| {
            if let Progress::Dropped { reason, .. } = p {
                dropped.lock().expect("lock").push(reason);
            }
        })
        .expect("resume");
    assert_eq!(
        dropped.into_inner().expect("lock"),
        ["its time series is incomplete"]
    );
    assert_eq!(ran, 8, "the short one runs again with the 7 never started");
    for name in [SERIES, EPISODES, DIGESTS] {
        assert_eq!(bytes(d.join(name)), bytes(whole.join(name)), "{name}");
    }
    for x in [whole, d] {
        std::fs::remove_dir_all(x).ok();
    }
}

#[test]
fn shards_merge_their_series_to_the_whole_sweeps() {
    let whole = tmp("mwhole");
    finished(&whole, spec(), None);
    let (a, b, out) = (tmp("s1"), tmp("s2"), tmp("merged"));
    drop(finished(&a, spec(), Some((1, 2))));
    drop(finished(&b, spec(), Some((2, 2))));
    assert_eq!(
        read_gz_table(&a.join(SERIES)).expect("shard").rows.len(),
        6 * 4
    );
    merge(&[a.to_path_buf(), b.to_path_buf()], &out, 10, None).expect("merge");
    assert_eq!(bytes(out.join(SERIES)), bytes(whole.join(SERIES)));
    // A shard that lost its series is not merged, and nothing is made.
    std::fs::remove_file(a.join(SERIES)).expect("remove");
    let out2 = tmp("merged2");
    let e = merge(&[a.to_path_buf(), b.to_path_buf()], &out2, 10, None).expect_err("no series");
    assert!(e.to_string().contains("timeseries.csv.gz"), "{e}");
    assert!(!out2.join(GRID).exists());
    for x in [whole, a, b, out, out2] {
        std::fs::remove_dir_all(x).ok();
    }
}

#[test]
fn a_series_beyond_the_cap_is_refused_naming_the_key() {
    let d = tmp("cap");
    let big = GridSpec {
        steps: Some(400_000),
        timeseries_every: Some(1),
        ..spec()
    };
    let e = SweepFolder::create(&d, big, None, "t", "p").expect_err("too many rows");
    let r = e.refusal().expect("a refusal");
    assert_eq!(r.key, "timeseries_every");
    assert!(e.to_string().contains("4800000 time-series rows"), "{e}");
    assert!(!d.join(GRID).exists());
    // A row that comes back without its series is not written.
    let f = SweepFolder::create(&d, spec(), None, "t", "p").expect("create");
    let e = f
        .run_with(
            |episodes, done| {
                for (k, c) in episodes.iter() {
                    let mut row = FinishedRow::of(&k, &forage_core::Episode::new(c)?.run());
                    row.series.pop();
                    done(&k, row);
                }
                Ok(())
            },
            |_| {},
        )
        .expect_err("short series");
    assert!(
        e.to_string().contains("came with 3 time-series rows"),
        "{e}"
    );
    assert_eq!(read(d.join(PARTIAL)).lines().count(), 1, "no row written");
    std::fs::remove_dir_all(d).ok();
}

/// `sort_file` writes the bytes `write_sorted` (and `write_sorted_gz`) writes of the same
/// rows: numbers ordered as numbers (as forage writes them: `007` is text), text as text after
/// them, quoted fields whole, duplicates of one key
/// kept once (the first), a torn last row dropped; a short row is refused naming its line.
#[test]
fn sorting_a_file_gives_the_bytes_of_sorting_its_table() {
    let d = tmp("sort");
    std::fs::create_dir_all(&d).expect("dir");
    let text = "scenario,challenge,robots,rep,x\n\
                s,b,10,2,1\ns,b,9,2,2\n\"s,1\",a,10,1,3\ns,b,10,2,4\ns,\"a,b\",9,0,5\n\
                s,b,007,1,6\ns,b,10,10,7\ns,b,10,";
    let from = d.join("in.csv");
    std::fs::write(&from, text).expect("write");
    for (gz, name) in [(false, "a.csv"), (true, "a.csv.gz")] {
        sort_file(&from, &d.join(name), 3, gz).expect("sort");
    }
    let table = Table::parse("in.csv", text).expect("table");
    write_sorted(table.clone(), &d.join("b.csv"), 3).expect("sorted");
    write_sorted_gz(table, &d.join("b.csv.gz"), 3).expect("sorted gz");
    assert_eq!(bytes(d.join("a.csv")), bytes(d.join("b.csv")));
    assert_eq!(bytes(d.join("a.csv.gz")), bytes(d.join("b.csv.gz")));
    let lines: Vec<String> = read(d.join("a.csv")).lines().map(String::from).collect();
    assert_eq!(
        lines[1..],
        [
            "\"s,1\",a,10,1,3",
            "s,\"a,b\",9,0,5",
            "s,b,9,2,2",
            "s,b,10,2,1",
            "s,b,10,10,7",
            "s,b,007,1,6"
        ]
    );
    // Runs of a row or two spilled and merged give the same bytes, and leave no run behind.
    for (run_bytes, gz) in [(1, false), (20, false), (45, false), (20, true)] {
        let ext = if gz { "csv.gz" } else { "csv" };
        let to = d.join(format!("runs{run_bytes}.{ext}"));
        super::sort::sort_file_in_runs(&from, &to, 3, gz, run_bytes).expect("runs");
        let want = bytes(d.join(format!("b.{ext}")));
        assert_eq!(bytes(to.clone()), want, "runs of {run_bytes} bytes");
        assert!(!super::sort::run_path(&to, 0).exists());
    }
    // What a kill mid-sort leaves (runs 0 and 7) is removed, and nothing else.
    let to = d.join("killed.csv");
    for name in [
        "killed.csv.run0.tmp",
        "killed.csv.run7.tmp",
        "killed.csv.runx.tmp",
    ] {
        std::fs::write(d.join(name), "x").expect("run");
    }
    super::sort::remove_runs(&to);
    assert!(!d.join("killed.csv.run0.tmp").exists() && !d.join("killed.csv.run7.tmp").exists());
    assert!(d.join("killed.csv.runx.tmp").exists(), "not a run");
    std::fs::write(&from, "k,v\n1,2\n3\n4,5\n").expect("write");
    let e = sort_file(&from, &d.join("c.csv"), 1, false).expect_err("short row");
    assert!(
        e.to_string().contains("line 3: 1 fields, the header has 2"),
        "{e}"
    );
    assert!(!d.join("c.csv").exists());
    // Refused after a run was spilled: the run goes too.
    let e = super::sort::sort_file_in_runs(&from, &d.join("c.csv"), 1, false, 1)
        .expect_err("short row");
    assert!(e.to_string().contains("line 3"), "{e}");
    assert!(!d.join("c.csv").exists() && !d.join("c.csv.run0.tmp").exists());
    std::fs::remove_dir_all(d).ok();
}
