//! The cells made by index against the grid listed whole and sorted (the listing the folder
//! used before, kept here as the reference): the same keys, configurations and seeds in the
//! same order, and every key found at its own index.

use super::*;
use crate::folder::grid::Listed;

/// Every episode of `grid` listed whole, then sorted by key and kept once: the listing
/// `GridSpec::episodes` made before the cells were made by index.
fn listed(grid: &GridSpec) -> Vec<(SweepKey, EpisodeConfig)> {
    let strategies: Vec<StrategySpec> = grid
        .strategies
        .iter()
        .map(|s| grid.plugins.strategy(s).expect("strategy"))
        .collect();
    let topologies: Vec<TopologySpec> = grid
        .topologies
        .iter()
        .map(|s| grid.plugins.topology(s).expect("topology"))
        .collect();
    let mut combos = vec![Vec::<String>::new()];
    for (_, values) in &grid.grid {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |v| {
                    let mut n = c.clone();
                    n.push(v.clone());
                    n
                })
            })
            .collect();
    }
    let mut out = Vec::new();
    for combo in combos {
        let sc = Arc::new(grid.scenario_for(&combo).expect("scenario"));
        let mut cells: Vec<(String, Vec<(StrategySpec, TopologySpec)>)> = Vec::new();
        for ch in &grid.challenges {
            let pairs = strategies
                .iter()
                .flat_map(|s| topologies.iter().map(move |t| (s.clone(), t.clone())))
                .collect();
            cells.push((ch.clone(), pairs));
        }
        if grid.baselines {
            cells.push((
                "constant-short".into(),
                vec![
                    (StrategyKind::Always.into(), TopologySpec::None),
                    (StrategyKind::Never.into(), TopologySpec::None),
                ],
            ));
        }
        for (ch, pairs) in cells {
            for &robots in &grid.robots {
                for rep in 0..grid.reps {
                    let mut seed = paired_seed(grid.seed, &sc.name, &ch, robots, rep);
                    if !combo.is_empty() {
                        seed = derive(seed, label_hash(&combo.join(";")));
                    }
                    for (strategy, topology) in &pairs {
                        let mut c = EpisodeConfig::new(sc.clone(), strategy.clone(), &ch, seed);
                        c.robots = robots;
                        c.steps = grid.steps;
                        c.topology = topology.clone();
                        c.timeseries_every = grid.timeseries_every;
                        let key = SweepKey {
                            challenge: ch.clone(),
                            robots,
                            grid: combo.clone(),
                            strategy: strategy.name().to_string(),
                            topology: topology.to_string(),
                            rep,
                        };
                        out.push((key, c));
                    }
                }
            }
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out.dedup_by(|a, b| a.0 == b.0);
    out
}

/// The folder tests' tiny grid (2 strategies x 2 structures x 3 replicates).
fn base() -> GridSpec {
    crate::folder::tests::spec()
}

/// What an episode's configuration is made of, comparable.
fn shape(c: &EpisodeConfig) -> String {
    format!(
        "{} {} {} {} {:?} {} {:?} {:?} {:?}",
        c.scenario.name,
        c.strategy.name(),
        c.challenge,
        c.seed,
        c.steps,
        c.robots,
        c.topology,
        c.timeseries_every,
        c.scenario.robot.speed,
    )
}

fn grids() -> Vec<(&'static str, GridSpec)> {
    vec![
        ("plain", base()),
        (
            "unsorted, repeated and aliased names",
            GridSpec {
                strategies: vec!["m-agu".into(), "greedy".into(), "m-agu".into()],
                topologies: vec![
                    "small-world".into(),
                    "none".into(),
                    "small-world:0.2".into(),
                ],
                robots: vec![10, 2, 10],
                challenges: vec!["step-down".into(), "reoccurring".into()],
                ..base()
            },
        ),
        (
            "baselines, and constant-short also a challenge",
            GridSpec {
                strategies: vec!["always".into(), "greedy".into()],
                topologies: vec!["none".into(), "ring".into()],
                challenges: vec!["constant-short".into(), "step-down".into()],
                baselines: true,
                reps: 2,
                ..base()
            },
        ),
        (
            "two extra dimensions, values out of order",
            GridSpec {
                grid: vec![
                    (
                        "robot.speed".into(),
                        vec!["0.1".into(), "0.05".into(), "0.1".into()],
                    ),
                    // "10" sorts before "9" as text: the key's order, not the numbers'.
                    ("robot.look_interval".into(), vec!["9".into(), "10".into()]),
                ],
                baselines: true,
                timeseries_every: Some(50),
                ..base()
            },
        ),
    ]
}

#[test]
fn the_cells_are_the_listed_grid_in_its_order() {
    for (what, grid) in grids() {
        let want = listed(&grid);
        let cells = GridCells::new(&grid).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(cells.len(), want.len(), "{what}");
        for (i, (k, c)) in want.iter().enumerate() {
            let (gk, gc) = cells.get(i);
            assert_eq!((&gk, shape(&gc)), (k, shape(c)), "{what}: episode {i}");
            assert_eq!(cells.key(i), gk, "{what}: key {i}");
            let fields = k.fields();
            let bytes: Vec<&[u8]> = fields.iter().map(|f| f.as_bytes()).collect();
            assert_eq!(
                cells.index_of(&bytes),
                Some(i),
                "{what}: index of {fields:?}"
            );
        }
        // The listing the trait's default keeps finds the same indices.
        let listed = Listed::new(want);
        let last = cells.key(cells.len() - 1).fields();
        let bytes: Vec<&[u8]> = last.iter().map(|f| f.as_bytes()).collect();
        assert_eq!(listed.index_of(&bytes), Some(cells.len() - 1), "{what}");
    }
}

#[test]
fn a_key_that_is_not_a_cell_or_not_written_as_one_has_no_index() {
    let grid = grids().remove(3).1;
    let cells = GridCells::new(&grid).expect("cells");
    // The last episode: step-down's (constant-short, the baselines' challenge, comes first).
    let last = cells.len() - 1;
    let good = cells.key(last).fields();
    assert_eq!(good[0], "step-down");
    let bytes: Vec<&[u8]> = good.iter().map(|f| f.as_bytes()).collect();
    assert_eq!(cells.index_of(&bytes), Some(last));
    let n = good.len();
    let with = |at: usize, v: &str| {
        let mut f = good.clone();
        f[at] = v.into();
        f
    };
    for (why, fields) in [
        ("a team size written with a leading zero", with(1, "04")),
        ("a team size the grid lacks", with(1, "5")),
        ("a replicate past the last", with(n - 1, "3")),
        ("a replicate written with a leading zero", with(n - 1, "02")),
        ("a replicate written with a sign", with(n - 1, "+1")),
        ("an unknown challenge", with(0, "nope")),
        ("a value the dimension lacks", with(2, "0.3")),
        ("a pair of another challenge", with(n - 3, "always")),
        ("an unknown topology", with(n - 2, "star")),
        ("one field short", good[..n - 1].to_vec()),
    ] {
        let bytes: Vec<&[u8]> = fields.iter().map(|f| f.as_bytes()).collect();
        assert_eq!(cells.index_of(&bytes), None, "{why}: {fields:?}");
    }
    let mut torn: Vec<&[u8]> = good.iter().map(|f| f.as_bytes()).collect();
    torn[0] = b"\xff";
    assert_eq!(cells.index_of(&torn), None, "not UTF-8");
}
