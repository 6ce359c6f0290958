//! The comparison as a sweep grid: paired seeds, the row checks of a resume, the report read
//! back from the rows of a folder.

use super::*;

fn plan() -> ComparePlan {
    ComparePlan {
        strategies: vec!["d".into(), "p".into()],
        topologies: vec!["ring".into(), "full".into()],
        reps: 2,
        steps: Some(2000),
        ..ComparePlan::thesis("allocation-small")
    }
}

#[test]
fn replicate_k_has_one_seed_in_every_configuration_and_keys_are_sorted() {
    let eps = plan().episodes().expect("episodes");
    assert_eq!(eps.len(), 8);
    let keys: Vec<&SweepKey> = eps.iter().map(|(k, _)| k).collect();
    assert!(
        keys.windows(2).all(|w| w[0] < w[1]),
        "sorted, no duplicates"
    );
    for rep in 0..2 {
        let seeds: BTreeMap<u64, ()> = eps
            .iter()
            .filter(|(k, _)| k.rep == rep)
            .map(|(_, c)| (c.seed, ()))
            .collect();
        assert_eq!(
            seeds.len(),
            1,
            "replicate {rep}: one seed over the configurations"
        );
    }
    assert_ne!(eps[0].1.seed, eps[1].1.seed, "replicates differ");
}

#[test]
fn every_measure_is_checked_in_its_type_and_range() {
    let p = plan();
    // steps, delivered, travels, set_offs, door_give_ups, distance, settling, messages_sent.
    assert!(
        p.check_measures(2000, &["2000", "12", "1", "2", "1", "-", "-", "300"])
            .is_ok()
    );
    assert!(
        p.check_measures(2000, &["2000", "12", "1", "2", "1", "0.5", "3", "300"])
            .is_ok()
    );
    for (bad, why) in [
        (["2000", "-", "1", "2", "1", "0.5", "3", "300"], "a count"),
        (
            ["2000", "12", "1", "2", "1", "NaN", "3", "300"],
            "not a finite number",
        ),
        (["2000", "12", "1", "2", "1", "0.5", "3", "inf"], "a count"),
        (["2000", "-5", "1", "2", "1", "0.5", "3", "300"], "a count"),
        (["2000", "2.5", "1", "2", "1", "0.5", "3", "300"], "a count"),
        (
            ["2000", "12", "1", "2.5", "1", "0.5", "3", "300"],
            "a count",
        ),
        (["2000", "12", "1", "2", "-", "0.5", "3", "300"], "a count"),
        (
            ["2000", "12", "1", "2", "1", "-0.5", "3", "300"],
            "a negative measure",
        ),
        (
            ["9", "12", "1", "2", "1", "0.5", "3", "300"],
            "other than the episode's length",
        ),
        (
            ["2000", "12", "1", "2", "1", "0.5", "1.5", "300"],
            "a count",
        ),
    ] {
        let e = p.check_measures(2000, &bad).expect_err("refused");
        assert!(e.contains(why), "{bad:?}: {e}");
    }
    assert!(
        p.check_measures(2000, &["2000", "12", "1", "2", "1", "0.5", "3"])
            .is_err()
    );
}

#[test]
fn the_report_reads_the_rows_of_the_folder_in_plan_order() {
    let d = forage_core::scratch::Scratch::absent("lab-alloc");
    let f = AllocationFolder::create(&d, plan(), None, "test", "test").expect("folder");
    assert_eq!(f.run(1, |_| {}).expect("run"), 8);
    let cmp = f.report().expect("report");
    let labels: Vec<(&str, &str)> = cmp
        .rows
        .iter()
        .map(|r| (r.strategy.as_str(), r.topology.as_str()))
        .collect();
    assert_eq!(
        labels,
        [("d", "ring"), ("d", "full"), ("p", "ring"), ("p", "full")]
    );
    assert_eq!(
        cmp.rows[0].delivered, cmp.rows[1].delivered,
        "D: the same trajectories"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("allocation.md")).expect("md"),
        cmp.markdown()
    );
    // A missing replicate is an error naming it, not a report over fewer rows.
    let p = d.join("episodes.csv");
    let text = std::fs::read_to_string(&p).expect("rows");
    let short: Vec<&str> = text.lines().take(8).collect();
    let t = Table::parse("episodes.csv", &(short.join("\n") + "\n")).expect("table");
    let e = f.spec().comparison(&t, &p).expect_err("a row missing");
    assert!(e.to_string().contains("replicate 1"), "{e}");
    std::fs::remove_dir_all(&d).expect("clean");
}

/// Episodes shorter than a period have no distance: `allocation.csv` says so in the mean, the
/// median and the share at the optimum alike (NaN), not a share of 0.
#[test]
fn no_distance_gives_no_share_at_the_optimum() {
    let d = forage_core::scratch::Scratch::absent("lab-alloc-short");
    let p = ComparePlan {
        steps: Some(500),
        ..plan()
    };
    let f = AllocationFolder::create(&d, p, None, "test", "test").expect("folder");
    f.run(1, |_| {}).expect("run");
    f.report().expect("report");
    let csv = std::fs::read_to_string(d.join("allocation.csv")).expect("csv");
    let md = std::fs::read_to_string(d.join("allocation.md")).expect("md");
    std::fs::remove_dir_all(&d).ok();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let col = |n: &str| row[header.iter().position(|h| *h == n).expect("column")];
        assert_eq!(
            (
                col("distance_mean"),
                col("distance_median"),
                col("at_optimum_share")
            ),
            ("NaN", "NaN", "NaN"),
            "{csv}"
        );
    }
    assert!(md.contains("| NaN / NaN | - |"), "{md}");
}
