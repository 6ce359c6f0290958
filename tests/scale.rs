//! `partition-scale` at work: every robot stays in its own tile and uses its own tile's TAMs,
//! objects are conserved, every tile delivers, and the same seed gives the same trace with 1 and 2 threads.

use forage::arena::ElementKind;
use forage::batch::run_all;
use forage::robot::Mode;
use forage::{Episode, EpisodeConfig, Scenario, StrategyKind};

fn config(robots: u32, seed: u64) -> EpisodeConfig {
    let sc = Scenario::load("partition-scale", &[]).expect("built-in scenario");
    let mut cfg = EpisodeConfig::new(sc, StrategyKind::MAgu, "constant-short", seed);
    cfg.robots = robots;
    cfg.steps = Some(4_000);
    cfg.trace_every = Some(100);
    cfg
}

#[test]
fn robots_stay_in_their_tiles_and_every_tile_delivers() {
    let cfg = config(40, 3);
    let sc = cfg.scenario.clone();
    let mut ep = Episode::new(cfg).expect("episode");
    // Robot samples inside a nest, by tile.
    let mut in_nest_by_tile = [0u64; 4];
    while ep.t() < ep.steps() {
        ep.step();
        let c = ep.counters();
        assert_eq!(
            c.picked,
            c.delivered + ep.objects_carried() + ep.tams().objects_in_caches(),
            "objects conserved at step {}",
            ep.t()
        );
        if !ep.t().is_multiple_of(50) {
            continue;
        }
        for rb in ep.robots() {
            let (tile, _) = forage::arena::Arena::tile_of(&sc, 40, rb.id);
            if let Mode::InTam { element, .. } = rb.mode {
                let el = &ep.arena().elements[element];
                if el.kind == ElementKind::Nest {
                    assert_eq!(u32::from(el.region.0 / 2), tile, "a nest of its own tile");
                    in_nest_by_tile[tile as usize] += 1;
                }
            }
            assert_eq!(
                u32::from(rb.region.0 / 2),
                tile,
                "robot {} left its tile",
                rb.id
            );
            if !matches!(rb.mode, Mode::InTam { .. } | Mode::OnPath { .. }) {
                let p = ep.world().position(rb.id);
                let region = ep.arena().region_of(p).map(|r| r.0 / 2);
                assert_eq!(
                    region,
                    Some(tile as u16),
                    "robot {} at {p} is in its tile",
                    rb.id
                );
            }
        }
    }
    assert!(
        in_nest_by_tile.iter().all(|&d| d > 0),
        "{in_nest_by_tile:?}"
    );
    assert!(ep.counters().delivered > 40, "{}", ep.counters().delivered);
}

#[test]
fn the_same_seed_gives_the_same_trace_with_1_and_2_threads() {
    let configs: Vec<EpisodeConfig> = (0..4).map(|s| config(30, 11 + s)).collect();
    let one = run_all(configs.clone(), 1).expect("one thread");
    let two = run_all(configs, 2).expect("two threads");
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.trace_digest, y.trace_digest);
        assert_eq!(x.counters, y.counters);
    }
    assert_ne!(one[0].trace_digest, one[1].trace_digest);
}
