//! The calibrated allocation world's optimum holds from run to run (MODEL.md §3.5, issue 24):
//! `forage-cli calibrate`'s curves at its replicate count (20), run twice with other seeds than
//! the calibration grid's, give within-one-SE sets of at most 5 distributions that share a
//! distribution, and each run's best within distance 1.5 of the thesis's.
//!
//! allocation-small only: allocation-large's row is open (its optimum is flat; seed 2027 puts
//! 12 distributions within one SE: docs/notes/allocation-calibration.md).

use forage_lab::calibrate::CalOptions;
use forage_lab::calibrate::optima::{calibrate_allocation, near_sets_overlap};

fn options(seed: u64) -> CalOptions {
    CalOptions {
        reps: 20,
        jobs: 0,
        seed,
        scaling_sizes: Vec::new(),
    }
}

fn assert_stable(scenario: &str) {
    let a = calibrate_allocation(scenario, &[], &options(2026)).expect("seed 2026");
    let b = calibrate_allocation(scenario, &[], &options(2027)).expect("seed 2027");
    let mut targets = 0;
    for (x, y) in a.rows.iter().zip(&b.rows) {
        if x.pass.is_none() {
            continue; // reported only
        }
        targets += 1;
        for r in [x, y] {
            assert_eq!(r.pass, Some(true), "{scenario}: {:?}", r.optimum.near);
            assert!(
                r.optimum.near.len() <= 5,
                "{scenario}: {:?}",
                r.optimum.near
            );
        }
        assert!(
            near_sets_overlap(&x.optimum, &y.optimum),
            "{scenario}: {:?} and {:?}",
            x.optimum.near,
            y.optimum.near
        );
    }
    assert!(targets >= 1, "{scenario} has a target row");
}

#[test]
fn allocation_small_optimum_holds_from_run_to_run() {
    assert_stable("allocation-small");
}
