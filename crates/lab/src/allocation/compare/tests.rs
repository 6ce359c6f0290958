//! The comparison's per-episode measures against hand-computed values.

use super::*;
use crate::allocation::CurveKey;
use forage_core::{EpisodeConfig, Scenario};

fn row(period: u64, robots: [u32; 3], marginal: Option<[f64; 3]>) -> PeriodRow {
    PeriodRow {
        period,
        end_step: 1000 * period,
        delivered: [0; 3],
        robots,
        tam_robots: [0; 3],
        in_hallways: 0,
        produced: [0; 3],
        marginal,
    }
}

#[test]
fn the_final_distance_is_the_mean_over_the_last_three_periods_to_the_nearest() {
    let near = vec![vec![3, 4, 9], vec![4, 4, 8]];
    let periods = vec![
        row(1, [10, 3, 3], None),
        row(2, [3, 4, 9], None),
        row(3, [4, 4, 8], None),
        row(4, [5, 4, 7], None),
    ];
    // Periods 2-4: distances 0, 0 and |(5,4,7) - (4,4,8)| = sqrt(2).
    let d = final_distance(&periods, &near);
    assert!((d - 2f64.sqrt() / 3.0).abs() < 1e-12, "{d}");
    assert!(final_distance(&[], &near).is_nan());
}

#[test]
fn the_settling_period_is_the_first_after_which_the_spread_stays_within_one() {
    let periods = vec![
        row(1, [0; 3], Some([0.2, 2.5, 0.4])),
        row(2, [0; 3], Some([0.5, 0.9, 1.2])),
        row(3, [0; 3], Some([0.1, 1.6, 0.3])),
        row(4, [0; 3], Some([0.5, 0.6, 0.7])),
        row(5, [0; 3], Some([0.4, 1.3, 0.9])),
    ];
    assert_eq!(
        settling_period(&periods),
        Some(4),
        "period 2 settles but 3 does not"
    );
    let never = vec![row(1, [0; 3], Some([0.0, 2.0, 0.0])), row(2, [0; 3], None)];
    assert_eq!(settling_period(&never), None);
}

/// `estimator = "curve"`: `run` fills each room's reference from the built-in curves at its
/// rate; an episode without them is refused naming `allocation.reference`.
#[test]
fn the_curve_estimator_reads_the_reference_curves() {
    let o = crate::run_options::RunOptions {
        scenario: "allocation-small".into(),
        set: vec!["allocation.decision.estimator=curve".into()],
        steps: Some(10),
        ..Default::default()
    };
    let cfg = o.build().expect("options");
    let refs = &cfg.scenario.allocation.reference;
    assert_eq!(refs.len(), 3);
    let curves = crate::allocation::reference_curves().expect("built-in curves");
    let at80 = curves.get(&CurveKey::Rate(80)).expect("80 %");
    assert_eq!(refs[2][0], at80.points[0].f_mean, "room 2 runs at 80 %");
    assert_eq!(refs[2].len(), 32);
    assert!(forage_core::Episode::new(cfg.clone()).is_ok());
    let sc = Scenario::load(
        "allocation-small",
        &["allocation.decision.estimator=curve".into()],
    )
    .expect("scenario");
    let bare = EpisodeConfig::new(sc, forage_core::AllocationKind::D, "constant-short", 1);
    let err = forage_core::Episode::new(bare)
        .err()
        .expect("no reference curves");
    assert!(err.to_string().contains("allocation.reference"), "{err}");
    let mut nan = cfg.clone();
    std::sync::Arc::make_mut(&mut nan.scenario)
        .allocation
        .reference[1][4] = f64::NAN;
    let err = forage_core::Episode::new(nan)
        .err()
        .expect("a non-finite reference value");
    let text = err.to_string();
    assert!(
        text.contains("allocation.reference[1][4]") && text.contains("finite"),
        "{text}"
    );
}

/// A comparison of allocation-small (16 robots at 20/40/80 %) against its thesis target, of
/// `rows`.
fn small_comparison(cooperation: (Option<f64>, Option<f64>), rows: Vec<ConfigRow>) -> Comparison {
    let target = crate::allocation::ComparePlan::thesis("allocation-small")
        .target()
        .expect("target");
    Comparison {
        scenario: "allocation-small".into(),
        robots: 16,
        rates: vec![20, 40, 80],
        optimum: target.optimum,
        envelope: target.envelope,
        curves_source: "built-in".into(),
        cooperation,
        rows,
    }
}

/// `at_optimum`: the share of replicates whose final distance is exactly 0, in both files,
/// beside the envelopes' best.
#[test]
fn the_share_at_the_optimum_counts_replicates_at_distance_zero() {
    let cmp = small_comparison(
        (Some(2.609_4), None),
        vec![ConfigRow {
            strategy: "d".into(),
            topology: "full".into(),
            delivered: vec![80.0, 81.0, 79.0, 82.0],
            travels: vec![3.0; 4],
            set_offs: vec![5.0, 4.0, 6.0, 5.0],
            door_give_ups: vec![2.0, 1.0, 2.0, 2.0],
            // 1 of the last three periods one robot off: 0.47, not 0.
            distance: vec![
                0.0,
                0.0,
                std::f64::consts::SQRT_2,
                std::f64::consts::SQRT_2 / 3.0,
            ],
            settling: vec![Some(1); 4],
            messages: vec![100.0; 4],
        }],
    );
    let csv = String::from_utf8(cmp.csv().expect("csv")).expect("utf-8");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let row: Vec<&str> = lines.next().expect("row").split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == "at_optimum_share")
        .expect("column");
    assert_eq!(row[i], "0.5");
    let md = cmp.markdown();
    // distance mean (1.414 + 0.471) / 4 = 0.47, median (0 + 0.471) / 2 = 0.24
    assert!(
        md.contains("| 3.0 (0.0) | 5.0 | 1.8 | 0.47 / 0.24 | 50 % |"),
        "{md}"
    );
    assert!(
        md.contains("Cooperation: phi 2.609 (D's thesis rule), phi_l - (range-max without curves)"),
        "{md}"
    );
    assert!(
        // The built-in curves' (the calibrated world's) envelope best.
        md.contains(": 3-5-8, 15.59 on the measured curves (within one SE of the best)"),
        "{md}"
    );
}

#[test]
fn a_replicate_without_a_distance_is_left_out_of_the_mean_as_of_the_median() {
    let d = [1.0, f64::NAN, 3.0, 2.0];
    assert_eq!(distance_mean(&d), 2.0);
    assert_eq!(median(&d), 2.0);
    // None has one: no mean (not 0, which would read as at the optimum).
    assert!(distance_mean(&[f64::NAN, f64::NAN]).is_nan());
    assert!(median(&[f64::NAN]).is_nan());
}

#[test]
fn the_share_at_the_optimum_is_of_the_replicates_with_a_distance() {
    assert_eq!(
        at_optimum_share(&[0.0, f64::NAN]),
        1.0,
        "one of one with a distance"
    );
    assert_eq!(at_optimum_share(&[0.0, 1.0, 0.0, 2.0]), 0.5);
    assert!(at_optimum_share(&[f64::NAN, f64::NAN]).is_nan());
    assert_eq!(percent_or_dash(f64::NAN), "-");
    assert_eq!(percent_or_dash(0.25), "25 %");
}

/// Replicate k has one seed in every configuration, so `allocation.md` gives each test against
/// the best, and each structure pair, paired as well as Welch's (MODEL.md §4). Hand-computed:
/// differences 1, 2, 3, 2 (mean 2, sd 0.8165): paired t = 2 / (0.8165 / 2) = 4.90, df 3.
#[test]
fn the_tests_of_allocation_md_are_paired_as_well() {
    let row = |topology: &str, delivered: Vec<f64>| ConfigRow {
        strategy: "ss".into(),
        topology: topology.into(),
        delivered,
        travels: vec![3.0; 4],
        set_offs: vec![5.0; 4],
        door_give_ups: vec![2.0; 4],
        distance: vec![0.0; 4],
        settling: vec![Some(1); 4],
        messages: vec![100.0; 4],
    };
    let cmp = small_comparison(
        (None, None),
        vec![
            row("full", vec![81.0, 82.0, 83.0, 82.0]),
            row("ring", vec![80.0, 80.0, 80.0, 80.0]),
        ],
    );
    let md = cmp.markdown();
    let paired = crate::stats::paired_t(&cmp.rows[1].delivered, &cmp.rows[0].delivered)
        .expect("a paired test");
    assert!((paired.t + 4.899).abs() < 1e-3, "{}", paired.t);
    let cells = format!("{:.2} | {:.3} |", paired.t, paired.p);
    assert!(md.contains("| paired t | paired p |"), "{md}");
    let line = md
        .lines()
        .find(|l| l.starts_with("| ss / ring |"))
        .unwrap_or_else(|| panic!("no test of ring against the best: {md}"));
    assert!(line.ends_with(&cells), "{line} against {cells}");
    let pair = md
        .lines()
        .find(|l| l.starts_with("| ss | full vs ring |"))
        .unwrap_or_else(|| panic!("no structure pair: {md}"));
    assert!(
        pair.ends_with(&format!("{:.2} | {:.3} |", -paired.t, paired.p)),
        "{pair}"
    );
}
