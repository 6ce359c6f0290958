//! Diagnostic: an allocation episode step by step: deliveries, travels and where each robot is
//! at each period end.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]
use forage_core::{Episode, EpisodeConfig, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scen = args.get(1).cloned().unwrap_or("allocation-small".into());
    let strat = args.get(2).cloned().unwrap_or("move".into());
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let sc = Scenario::load(&scen, &[]).unwrap();
    let spec: forage_core::StrategySpec = strat.parse().unwrap();
    let cfg = EpisodeConfig::new(sc, spec, "constant-short", seed);
    let mut ep = Episode::new(cfg).unwrap();
    let mut last = 0;
    while ep.t() < ep.steps() {
        ep.step();
        let d = ep.counters().delivered;
        if ep.t().is_multiple_of(500) {
            let al = ep.allocation().unwrap();
            let modes: Vec<String> = ep
                .robots()
                .iter()
                .map(|r| {
                    let tr = al.travel_of(r.id);
                    format!(
                        "{}{}{}{}",
                        r.region.0,
                        r.mode.code(),
                        if r.carrying { "c" } else { "" },
                        match tr {
                            Some(t) => format!("{:?}", t.stage).chars().take(6).collect::<String>(),
                            None => String::new(),
                        }
                    )
                })
                .collect();
            println!("t={} delivered +{} {}", ep.t(), d - last, modes.join(" "));
            last = d;
        }
    }
}
