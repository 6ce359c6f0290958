//! D's gain rule with perfect knowledge (`estimator = "curve"`) rests on the optimum of
//! MODEL.md §3.5 (issue 14; docs/notes/allocation-measurements.md, "The gain rule at rest"): in both built-in
//! scenarios, at least 27 of 30 replicates end at distance 0 from a distribution within one SE
//! of the best, having made no more travels than a monotone path needs. The two choices that
//! make it so are pinned: the curves read as their concave envelopes, and D's orders in flight
//! counted. Episodes are 20,000 steps (20 periods): in the scenarios' 10 periods the doors,
//! not the rule, decide how far the team gets (the docs give both).
//!
//! These findings are of the world before its calibration (issue 24): its geometry, robot and
//! delays are pinned here with its curves (`docs/data/world-before/allocation-curves.csv`).

use forage_lab::allocation::{ComparePlan, final_distance};
use forage_lab::folder::grid::SweepGrid;

/// The share of replicates at distance 0 and the mean travels.
fn rests(scenario: &str, set: &[&str]) -> (f64, f64) {
    let mut plan = ComparePlan::thesis(scenario);
    plan.strategies = vec!["d".into()];
    plan.topologies = vec!["full".into()];
    plan.steps = Some(20_000);
    plan.curves = Some(
        [
            env!("CARGO_MANIFEST_DIR"),
            "..",
            "..",
            "docs",
            "data",
            "world-before",
            "allocation-curves.csv",
        ]
        .iter()
        .collect(),
    );
    plan.set = [
        "allocation.room_side=1.5",
        "allocation.tam_margin=0",
        "allocation.hallway_length=0.5",
        "allocation.hallway_width=0.3",
        "allocation.door_search.wrong_clue=false",
        "robot.speed=0.0075",
        "delays.source=25",
        "delays.nest=25",
        "allocation.decision.estimator=curve",
        "allocation.decision.d.rule=gain",
        "allocation.decision.d.dead_band_curve=0",
    ]
    .iter()
    .chain(set)
    .map(|s| s.to_string())
    .collect();
    let target = plan.target().expect("target");
    let configs: Vec<_> = plan
        .episodes()
        .expect("episodes")
        .into_iter()
        .map(|(_, c)| c)
        .collect();
    assert_eq!(configs.len(), 30);
    let results = forage_lab::batch::run_all(configs, 2).expect("episodes run");
    let mut at = 0;
    let mut travels = 0.0;
    for r in &results {
        let a = r.allocation().expect("an allocation episode");
        if final_distance(&a.periods, &target.near) == 0.0 {
            at += 1;
        }
        travels += a.travels as f64;
    }
    (
        f64::from(at) / results.len() as f64,
        travels / results.len() as f64,
    )
}

#[test]
fn the_gain_rule_rests_on_the_optimum_in_both_scenarios() {
    let pinned = [
        "allocation.decision.curve_shape=envelope",
        "allocation.decision.d.pending=counted",
    ];
    // allocation-small: 5-5-6 to 3-4-9 is 3 moves; allocation-large: 1-15-16 to 8-12-12 is 7
    // (to 5-12-15, also within one SE, 4).
    for (scenario, moves) in [("allocation-small", 3.0), ("allocation-large", 7.0)] {
        let (share, travels) = rests(scenario, &pinned);
        assert!(
            share >= 0.9,
            "{scenario}: {share} of replicates at the optimum"
        );
        assert!(
            travels <= moves + 0.5,
            "{scenario}: {travels} travels for a {moves}-move path"
        );
    }
}

#[test]
fn on_the_measured_curves_the_climb_stops_short_in_allocation_small() {
    // The measured 80 % curve's rises (docs/notes/allocation-measurements.md) leave one-move local optima such as
    // 3-6-7: without the envelope the rule does not rest on 3-4-9.
    let (share, _) = rests(
        "allocation-small",
        &[
            "allocation.decision.curve_shape=measured",
            "allocation.decision.d.pending=counted",
        ],
    );
    assert!(share < 0.9, "{share}");
}

#[test]
fn with_orders_in_flight_ignored_the_rooms_overshoot_in_allocation_large() {
    // An order whose robot is still looking for its door is given again at the next period
    // end: more travels than the 7-move path, robots sent back and forth.
    let (_, travels) = rests(
        "allocation-large",
        &[
            "allocation.decision.curve_shape=envelope",
            "allocation.decision.d.pending=ignored",
        ],
    );
    assert!(travels > 7.5, "{travels}");
}
