//! The example's strategy and topology run in a sweep folder beside built-in ones, and the
//! result is deterministic and ranked.

use forage_example_plugins::{grid, plugins, sweep};

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("forage-plugins-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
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
    let dirs = [s1.clone(), s2.clone()];
    assert!(
        forage_lab::sweep_folder::merge(&dirs, &merged, 200, None).is_err(),
        "without the plugins their names are unknown"
    );
    forage_lab::sweep_folder::merge_with(&dirs, &merged, 200, None, &plugins()).expect("merge");
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("episodes.csv")).expect("read");
    assert_eq!(read(&merged), read(&whole));
    for d in [whole, s1, s2, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}
