//! Invariants of the crowded case over 100,000 steps (partition-sweep, 30 robots, `always`,
//! `constant-long`), under each contact structure: objects are conserved, no robot leaves the
//! arena, wall penetration stays under 3 mm, a cache never holds two objects, and, where robots
//! collide (`physics.contacts = "rapier"` and `"discs"`), the 99th percentile of robot-robot
//! overlap under 5 mm.

use forage::robot::Mode;
use forage::{Episode, EpisodeConfig, Scenario, StrategyKind};

#[test]
fn crowded_episode_keeps_every_invariant_for_100000_steps_with_rapier_contacts() {
    crowded(
        &["physics.contacts=\"rapier\"", "physics.queries=\"rapier\""],
        true,
    );
}

#[test]
fn crowded_episode_keeps_every_invariant_for_100000_steps_with_the_disc_solver() {
    crowded(
        &["physics.contacts=\"discs\"", "physics.queries=\"grid\""],
        true,
    );
}

#[test]
fn without_contacts_walls_and_conservation_hold_for_100000_steps() {
    crowded(
        &["physics.contacts=\"none\"", "physics.queries=\"grid\""],
        false,
    );
}

fn crowded(sets: &[&str], collide: bool) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = Scenario::load("partition-sweep", &sets).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::Always, "constant-long", 11);
    cfg.robots = 30;
    cfg.steps = Some(100_000);
    let mut ep = Episode::new(cfg).expect("episode");
    let r = 0.037_f32;
    let mut overlaps: Vec<f32> = Vec::new();
    let mut max_pen = 0.0_f32;
    let mut max_cache_objects = 0;
    while ep.t() < ep.steps() {
        ep.step();
        if !ep.t().is_multiple_of(10) {
            continue;
        }
        let c = ep.counters();
        let carried = ep.objects_carried();
        let cached = ep.tams().objects_in_caches();
        assert_eq!(
            c.picked,
            c.delivered + carried + cached,
            "objects conserved at step {}",
            ep.t()
        );
        for cache in &ep.tams().caches {
            let held = u32::from(cache.holds_object());
            max_cache_objects = max_cache_objects.max(held);
        }
        let active: Vec<_> = ep
            .robots()
            .iter()
            .filter(|rb| !matches!(rb.mode, Mode::InTam { .. } | Mode::OnPath { .. }))
            .map(|rb| ep.world().position(rb.id))
            .collect();
        for (i, p) in active.iter().enumerate() {
            assert!(
                ep.arena().contains(*p, 0.003),
                "robot at {p:?} left the arena at step {}",
                ep.t()
            );
            for q in &active[i + 1..] {
                let gap = (*p - *q).length() - 2.0 * r;
                if gap < 0.0 {
                    overlaps.push(-gap);
                }
            }
        }
        for rb in ep.robots() {
            max_pen = max_pen.max(ep.world().wall_penetration(rb.id));
        }
    }
    let c = ep.counters();
    assert!(
        c.delivered > 100,
        "the crowded team still delivers: {}",
        c.delivered
    );
    assert!(max_pen < 0.003, "wall penetration {max_pen} m");
    overlaps.sort_by(f32::total_cmp);
    let touching_samples = overlaps.len();
    let p99 = if overlaps.is_empty() {
        0.0
    } else {
        overlaps[(overlaps.len() * 99 / 100).min(overlaps.len() - 1)]
    };
    if collide {
        assert!(
            p99 < 0.005,
            "99th percentile overlap {p99} m over {touching_samples} overlapping pairs"
        );
    } else {
        assert!(
            p99 > 0.01,
            "robots pass through one another: p99 overlap {p99} m"
        );
    }
    assert!(max_cache_objects <= 1);
}
