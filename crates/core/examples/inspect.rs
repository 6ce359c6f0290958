//! Diagnostic: where the team's time goes, per activity and sub-state, and the mean activity durations.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]
use forage_core::{Episode, EpisodeConfig, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scen = args.get(1).cloned().unwrap_or("partition-sweep".into());
    let strat = args.get(2).cloned().unwrap_or("always".into());
    let ch = args.get(3).cloned().unwrap_or("constant-short".into());
    let n: u32 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(10);
    let sets: Vec<String> = args.iter().skip(5).cloned().collect();
    let sc = Scenario::load(&scen, &sets).unwrap();
    let mut cfg = EpisodeConfig::new(
        sc,
        strat.parse::<forage_core::StrategyKind>().unwrap(),
        &ch,
        7,
    );
    cfg.robots = n;
    let mut ep = Episode::new(cfg).unwrap();
    let mut occ = [[0u64; 6]; 6];
    let mut dur = [(0f64, 0u64); 6];
    while ep.t() < ep.steps() {
        ep.step();
        for r in ep.robots() {
            let m = usize::from(r.mode.code());
            occ[r.task.index()][m] += 1;
        }
        for e in ep.last_events() {
            dur[e.task.index()].0 += e.t_m;
            dur[e.task.index()].1 += 1;
        }
    }
    let names = ["PS", "DC", "PC", "DN", "S", "H"];
    println!("task  explore approach queue in_tam landmark path | ends mean_t");
    for i in 0..6 {
        let o = occ[i];
        println!(
            "{:<4} {:>8} {:>8} {:>6} {:>6} {:>8} {:>6} | {:>4} {:>7.1}",
            names[i],
            o[0],
            o[1],
            o[2],
            o[3],
            o[4],
            o[5],
            dur[i].1,
            if dur[i].1 > 0 {
                dur[i].0 / dur[i].1 as f64
            } else {
                0.0
            }
        );
    }
    let res = ep.finish(1.0);
    println!(
        "delivered {} per robot {:.2} give_ups {} abandons {} contacts {} blocked {}",
        res.summary.delivered,
        res.summary.delivered_per_robot,
        res.summary.give_ups,
        res.summary.abandons,
        res.summary.contacts,
        res.summary.blocked_sightings
    );
}
