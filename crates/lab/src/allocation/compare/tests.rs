//! The comparison's per-episode measures against hand-computed values.

use super::*;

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
