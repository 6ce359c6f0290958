//! The example's strategy and topology run in a sweep folder beside built-in ones, and the
//! result is deterministic and ranked.

use forage_example_plugins::{grid, plugins, sweep};

fn temp(name: &str) -> forage_core::scratch::Scratch {
    forage_core::scratch::Scratch::absent(&format!("plugins-{name}"))
}

#[test]
fn a_user_strategy_and_topology_run_in_a_sweep() {
    let (a, b) = (temp("a"), temp("b"));
    let md = sweep(&a, 2, 1_500, 2).expect("sweep");
    let episodes = std::fs::read_to_string(a.join("episodes.csv")).expect("episodes.csv");
    // 2 challenges x 2 strategies x 3 topologies x 2 replicates.
    assert_eq!(episodes.lines().count(), 1 + 24);
    for (strategy, topology) in [
        ("proportional", "star"),
        ("greedy", "star"),
        ("proportional", "full"),
    ] {
        let n = episodes
            .lines()
            .filter(|l| l.contains(&format!(",{strategy},{topology},")))
            .count();
        assert_eq!(n, 4, "{strategy} {topology}");
    }
    // The user strategy did run: it delivered objects and partitioned some of the time.
    let delivered: f64 = episodes
        .lines()
        .skip(1)
        .filter(|l| l.contains(",proportional,"))
        .map(|l| {
            l.split(',')
                .nth(8)
                .expect("delivered")
                .parse::<f64>()
                .expect("number")
        })
        .sum();
    assert!(delivered > 0.0, "{delivered}");
    assert!(md.contains("star"), "{md}");
    // One thread or two: the same bytes.
    sweep(&b, 2, 1_500, 1).expect("sweep");
    let again = std::fs::read_to_string(b.join("episodes.csv")).expect("episodes.csv");
    assert_eq!(episodes, again);
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn plugin_names_may_not_shadow_built_ins() {
    let mut p = plugins();
    let e = p
        .add_strategy(forage_example_plugins::ProportionalFactory)
        .expect_err("taken");
    assert!(e.to_string().contains("already added"), "{e}");
    assert_eq!(
        p.strategy("proportional").expect("plugin").name(),
        "proportional"
    );
    assert!(
        p.strategy("nope")
            .expect_err("unknown")
            .contains("proportional")
    );
    let g = grid(1, 10);
    assert_eq!(g.candidate_order(), vec!["star", "ring", "full"]);
}

#[test]
fn the_shards_of_a_plugin_sweep_merge_to_the_whole_sweep() {
    use forage_lab::SweepFolder;
    let (whole, s1, s2, merged) = (temp("whole"), temp("s1"), temp("s2"), temp("merged"));
    sweep(&whole, 1, 600, 1).expect("whole");
    for (dir, shard) in [(&s1, (1, 2)), (&s2, (2, 2))] {
        let f = SweepFolder::create(dir, grid(1, 600), Some(shard), "t", "p").expect("shard");
        f.run(1, |_| {}).expect("run");
    }
    let dirs = [s1.to_path_buf(), s2.to_path_buf()];
    assert!(
        forage_lab::partition::merge(&dirs, &merged, 200, None).is_err(),
        "without the plugins their names are unknown"
    );
    forage_lab::partition::merge_with(&dirs, &merged, 200, None, &plugins()).expect("merge");
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("episodes.csv")).expect("read");
    assert_eq!(read(&merged), read(&whole));
    for d in [whole, s1, s2, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A third model, from this crate: `one-room` runs in a sweep folder, its rows say what its
/// world is (no partitioning, so the strategy changes nothing), and the same seeds give the
/// same bytes on one thread and on two.
#[test]
fn a_user_model_runs_in_a_sweep_folder() {
    let (a, b) = (temp("room-a"), temp("room-b"));
    let md = forage_example_plugins::one_room_sweep(&a, 2, 2_000, 2).expect("one-room sweep");
    let episodes = std::fs::read_to_string(a.join("episodes.csv")).expect("episodes.csv");
    let header: Vec<&str> = episodes
        .lines()
        .next()
        .expect("header")
        .split(',')
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (strategy, topology, robots, delivered, partitioning) = (
        col("strategy"),
        col("topology"),
        col("robots"),
        col("delivered"),
        col("partitioning_share"),
    );
    let rows: Vec<Vec<&str>> = episodes
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // 3 strategies x 2 structures x 2 team sizes x 2 replicates.
    assert_eq!(rows.len(), 24);
    for r in &rows {
        let d: f64 = r[delivered].parse().expect("delivered");
        assert!(d > 0.0, "{r:?}: the robots deliver");
        assert_eq!(r[partitioning].parse::<f64>().expect("share"), 0.0, "{r:?}");
    }
    // P? is never asked in one room and no activity end is shared: every strategy and
    // structure gives the same episode, replicate by replicate (the rows differ only in the
    // strategy and structure names, and the structure's mean degree).
    let degree = col("mean_degree");
    let key = |r: &Vec<&str>| {
        let mut r = r.clone();
        for c in [strategy, topology, degree] {
            r[c] = "";
        }
        r.join(",")
    };
    for n in ["10", "20"] {
        let team: Vec<String> = rows.iter().filter(|r| r[robots] == n).map(key).collect();
        let mut distinct = team.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(
            distinct.len(),
            2,
            "{n} robots: one row per replicate, {team:?}"
        );
    }
    assert!(md.contains("star"), "{md}");
    forage_example_plugins::one_room_sweep(&b, 2, 2_000, 1).expect("again");
    let again = std::fs::read_to_string(b.join("episodes.csv")).expect("episodes.csv");
    assert_eq!(episodes, again);
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A task-allocation strategy from this crate, `richest`, runs beside `ss` in the allocation
/// comparison's sweep folder: its robots travel, and its rows are its own.
#[test]
fn a_user_allocation_strategy_runs_in_a_sweep_folder() {
    let dir = temp("richest");
    let cmp =
        forage_example_plugins::allocation_sweep(&dir, 2, 6_000, 2).expect("allocation sweep");
    let episodes = std::fs::read_to_string(dir.join("episodes.csv")).expect("episodes.csv");
    let header: Vec<&str> = episodes
        .lines()
        .next()
        .expect("header")
        .split(',')
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (strategy, travels) = (col("strategy"), col("travels"));
    let travelled: u64 = episodes
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[strategy] == "richest")
        .map(|r| r[travels].parse::<u64>().expect("travels"))
        .sum();
    assert_eq!(
        episodes
            .lines()
            .skip(1)
            .filter(|l| l.contains(",richest,"))
            .count(),
        2,
        "{episodes}"
    );
    assert!(travelled > 0, "richest robots travel: {episodes}");
    assert!(cmp.markdown().contains("richest"), "{}", cmp.markdown());
    // The folder resumes with the plugins, and only with them.
    assert!(
        forage_lab::allocation::AllocationFolder::open(&dir, None)
            .and_then(|f| f.run(1, |_| {}))
            .is_err(),
        "without the plugins `richest` is unknown"
    );
    let f = forage_lab::allocation::AllocationFolder::open(&dir, None)
        .expect("open")
        .with_plugins(plugins());
    assert_eq!(f.run(1, |_| {}).expect("finished: nothing to run"), 0);
    let _ = std::fs::remove_dir_all(dir);
}
