//! Unit tests of the arena family (MODEL.md §2.1).

use super::*;

fn sweep_with(layout: &str) -> Scenario {
    Scenario::load(
        "partition-sweep",
        &[format!("arena.entrance_layout={layout}")],
    )
    .expect("built-in")
}

/// The landmark spots of region `region`, by entrance.
fn landmarks(a: &Arena, region: Region) -> Vec<Element> {
    a.entrances
        .iter()
        .map(|e| a.elements[e.landmark[region.index()]])
        .collect()
}

#[test]
fn tams_and_entrances_scale_with_the_team() {
    let sweep = Scenario::load("partition-sweep", &[]).expect("built-in");
    for (n, sources, caches, entrances) in [
        (10, 5, 4, 1),
        (14, 7, 6, 2),
        (20, 10, 9, 2),
        (24, 12, 11, 3),
        (30, 15, 14, 3),
    ] {
        assert_eq!(counts(&sweep, n), (sources, caches, entrances), "n = {n}");
        let a = Arena::build(&sweep, n).expect("the arena builds");
        assert_eq!(
            (
                a.sources.len(),
                a.nests.len(),
                a.caches.len(),
                a.entrances.len()
            ),
            (
                sources as usize,
                sources as usize,
                caches as usize,
                entrances as usize
            )
        );
        // Every landmark and exit lane lies inside its own region.
        for e in &a.entrances {
            for region in [Region::SOURCE, Region::NEST] {
                let l = a.elements[e.landmark[region.index()]];
                assert_eq!(a.region_of(l.spot), Some(region), "landmark of n = {n}");
                assert_eq!(
                    a.region_of(e.exit_spot[region.index()]),
                    Some(region),
                    "exit lane of n = {n}"
                );
            }
        }
    }
    let small = Scenario::load("partition-small", &[]).expect("built-in");
    assert_eq!(
        counts(&small, 8),
        (4, 3, 1),
        "the thesis's small environment"
    );
    let large = Scenario::load("partition-large", &[]).expect("built-in");
    assert_eq!(
        counts(&large, 16),
        (8, 7, 1),
        "the thesis's large environment"
    );
    let a = Arena::build(&small, 8).expect("the arena builds");
    assert!((a.bounds[0].3 - 1.0).abs() < 1e-6, "1.0 m tall for n = 8");
}

#[test]
fn spread_landmarks_are_apart_on_both_walls_and_inside_their_region() {
    let sc = sweep_with("spread");
    assert_eq!(sc.arena.entrance_layout, EntranceLayout::Spread);
    assert_eq!(
        Scenario::load("partition-sweep", &[])
            .expect("built-in")
            .arena
            .entrance_layout,
        EntranceLayout::Spread,
        "the default of partition-sweep"
    );
    for (n, ne) in [(10, 1), (20, 2), (30, 3), (40, 4)] {
        let a = Arena::build(&sc, n).expect("the arena builds");
        assert_eq!(a.entrances.len(), ne, "n = {n}");
        let h = a.bounds[0].3;
        for region in [Region::SOURCE, Region::NEST] {
            let ls = landmarks(&a, region);
            for (i, p) in ls.iter().enumerate() {
                for q in &ls[i + 1..] {
                    let d = (p.spot - q.spot).length();
                    // 1e-6 m: the f32 rounding of coordinates computed in f64.
                    assert!(d >= 0.40 - 1e-6, "n = {n}: landmarks {d} m apart");
                }
            }
            let bottom = ls.iter().filter(|l| l.spot.y < h / 2.0).count();
            let top = ls.len() - bottom;
            if ls.len() >= 2 {
                assert!(
                    bottom >= 1 && top >= 1,
                    "n = {n}: {bottom} bottom, {top} top"
                );
            }
            assert_eq!(
                bottom,
                ne.div_ceil(2),
                "n = {n}: the even entrances are at the bottom"
            );
            for (e, l) in a.entrances.iter().zip(&ls) {
                assert_eq!(a.region_of(l.spot), Some(region), "landmark of n = {n}");
                let exit = e.exit_spot[region.index()];
                assert_eq!(a.region_of(exit), Some(region), "exit lane of n = {n}");
                // The landmark faces into its region, from the wall its entrance is in; the exit
                // lane is beside it on the same wall.
                let (wall_y, inward) = match e.wall {
                    EntranceWall::Bottom => (0.0, 1.0),
                    EntranceWall::Top => (h, -1.0),
                };
                assert_eq!(l.outward, Vec2::new(0.0, inward), "n = {n}");
                assert!((l.spot.y - wall_y).abs() < 0.05, "n = {n}: on its wall");
                assert!(
                    (exit.y - wall_y).abs() < 0.06,
                    "n = {n}: exit on the same wall"
                );
                assert!(
                    (exit.x - l.spot.x).abs() > 0.1,
                    "n = {n}: exit beside the landmark"
                );
            }
        }
        // Mirrored about the separating wall: the same distance from each region's outer wall.
        let x_right = a.bounds[1].1;
        for e in &a.entrances {
            let s = a.elements[e.landmark[0]].spot;
            let t = a.elements[e.landmark[1]].spot;
            assert!(
                (s.x - (x_right - t.x)).abs() < 1e-5 && s.y == t.y,
                "n = {n}"
            );
        }
    }
}

#[test]
fn spread_with_one_entrance_is_the_bottom_layout() {
    for (name, n) in [
        ("partition-small", 8),
        ("partition-large", 16),
        ("partition-sweep", 10),
        ("partition-sweep", 1),
    ] {
        let layout = |l: &str| {
            Scenario::load(name, &[format!("arena.entrance_layout={l}")]).expect("built-in")
        };
        let spread = Arena::build(&layout("spread"), n).expect("the arena builds");
        let bottom = Arena::build(&layout("bottom"), n).expect("the arena builds");
        assert_eq!(spread.entrances.len(), 1, "{name} at {n}");
        assert_eq!(spread, bottom, "{name} at {n}");
    }
    // The Webots-like scenarios keep one entrance whatever the team.
    let small = Scenario::load("partition-small", &[]).expect("built-in");
    assert_eq!(small.arena.robots_per_entrance, 0);
    assert_eq!(
        Arena::build(&small, 30)
            .expect("the arena builds")
            .entrances
            .len(),
        1
    );
}

/// `bottom` is the layout before `spread`: every entrance on the bottom wall from
/// `entrance_offset`, `entrance_spacing` apart or closer (the room before the separating wall
/// shared out), bit for bit.
#[test]
fn bottom_keeps_the_earlier_positions() {
    let sc = sweep_with("bottom");
    let a = &sc.arena;
    let (r, gap) = (sc.robot.radius, 0.004);
    for n in [10, 14, 20, 24, 30, 40, 100] {
        let arena = Arena::build(&sc, n).expect("the arena builds");
        let ne = n.div_ceil(10);
        let room = (a.region_depth - a.entrance_offset - a.exit_lane_offset - 0.1).max(0.0);
        let spacing = if ne > 1 {
            a.entrance_spacing.min(room / f64::from(ne - 1))
        } else {
            0.0
        };
        let x_right = 2.0 * a.region_depth + a.wall_thickness;
        assert_eq!(arena.entrances.len(), ne as usize);
        for (j, e) in arena.entrances.iter().enumerate() {
            let off = a.entrance_offset + j as f64 * spacing;
            let f = |x: f64, y: f64| Vec2::new(x as f32, y as f32);
            let s = arena.elements[e.landmark[0]];
            let t = arena.elements[e.landmark[1]];
            assert_eq!(e.wall, EntranceWall::Bottom);
            assert_eq!(
                (s.spot, s.view_point, s.outward, s.index),
                (f(off, r + gap), f(off, 0.01), f(0.0, 1.0), j),
                "n = {n}, source landmark {j}"
            );
            assert_eq!(
                (t.spot, t.view_point, t.outward, t.index),
                (
                    f(x_right - off, r + gap),
                    f(x_right - off, 0.01),
                    f(0.0, 1.0),
                    j
                ),
                "n = {n}, nest landmark {j}"
            );
            assert_eq!(
                e.exit_spot,
                [
                    f(off + a.exit_lane_offset, r + gap + 0.01),
                    f(x_right - off - a.exit_lane_offset, r + gap + 0.01)
                ],
                "n = {n}, exit lanes {j}"
            );
        }
    }
    // At 30 robots the three entrances are 0.28 m apart, within 0.56 m of the outer corner.
    let arena = Arena::build(&sc, 30).expect("the arena builds");
    let xs: Vec<f32> = landmarks(&arena, Region::SOURCE)
        .iter()
        .map(|l| l.spot.x)
        .collect();
    for (x, want) in xs.iter().zip([0.2, 0.48, 0.76]) {
        assert!((x - want).abs() < 1e-6, "{xs:?}");
    }
}

#[test]
fn spread_entrances_that_do_not_fit_are_a_scenario_error() {
    // Five entrances per region put three on the bottom wall: 0.2 + 2 x 0.4 + 0.14 > 0.9 m.
    let err = Arena::build(&sweep_with("spread"), 50).expect_err("does not fit");
    let msg = err.to_string();
    for part in [
        "built-in:partition-sweep",
        "arena.entrance_layout",
        "arena.spread_spacing",
        "50 robots",
        "at most 4 entrances",
        "bottom",
    ] {
        assert!(msg.contains(part), "{part:?} not in {msg}");
    }
    // The bottom layout narrows its spacing instead (the earlier behaviour).
    assert!(Arena::build(&sweep_with("bottom"), 50).is_ok());
    // Regions too low for a bottom and a top landmark spread_spacing apart.
    let low = Scenario::load(
        "partition-sweep",
        &["arena.sources=2".into(), "arena.spread_spacing=0.45".into()],
    )
    .expect("built-in");
    let msg = Arena::build(&low, 20).expect_err("too low").to_string();
    assert!(
        msg.contains("arena.entrance_layout") && msg.contains("tall"),
        "{msg}"
    );
    // An episode reports it as its error.
    let cfg = crate::EpisodeConfig::new(
        sweep_with("spread"),
        crate::StrategyKind::Never,
        "constant-short",
        1,
    );
    let mut cfg = cfg;
    cfg.robots = 50;
    let err = crate::Episode::new(cfg).err().expect("an episode error");
    assert!(err.to_string().contains("arena.entrance_layout"), "{err}");
}

/// `partition-scale`: ceil(n / 10) copies of the 10-robot arena, apart, each with its own
/// regions, TAMs and entrances, numbered tile by tile.
#[test]
fn tiles_copy_the_ten_robot_arena_side_by_side() {
    let sc = Scenario::load("partition-scale", &[]).expect("built-in");
    let one = Arena::build_one(&sc, 10).expect("one tile");
    let a = Arena::build(&sc, 95).expect("tiles");
    let k = 10;
    assert_eq!(a.walls.len(), k * one.walls.len());
    assert_eq!(a.elements.len(), k * one.elements.len());
    assert_eq!(a.sources.len(), k * one.sources.len());
    assert_eq!(a.caches.len(), k * one.caches.len());
    assert_eq!(a.entrances.len(), k * one.entrances.len());
    assert_eq!((a.bounds.len(), a.by_region.len()), (2 * k, 2 * k));
    // Every TAM index once; every element in its tile's regions and bounds.
    let mut source_index: Vec<usize> = a.sources.iter().map(|&e| a.elements[e].index).collect();
    source_index.sort_unstable();
    assert_eq!(source_index, (0..a.sources.len()).collect::<Vec<_>>());
    for e in &a.elements {
        assert_eq!(a.region_of(e.spot), Some(e.region), "{e:?}");
    }
    // Landmarks lead to their own entrance, and its exits are in the same tile.
    for (j, en) in a.entrances.iter().enumerate() {
        for side in 0..2 {
            let (jj, region) = a.entrance_of_landmark(en.landmark[side]).expect("landmark");
            assert_eq!((jj, region.side()), (j, side));
            let exit_region = a.region_of(en.exit_spot[side]).expect("exit in a region");
            assert_eq!(exit_region.0 / 2, region.0 / 2, "same tile");
        }
    }
    // Tiles do not overlap: the regions' boxes are disjoint.
    for (i, p) in a.bounds.iter().enumerate() {
        for q in &a.bounds[i + 1..] {
            assert!(
                p.1 < q.0 || q.1 < p.0 || p.3 < q.2 || q.3 < p.2,
                "{p:?} {q:?}"
            );
        }
    }
    // A tile's robots: 10 each, the last tile the rest.
    assert_eq!(Arena::tile_of(&sc, 95, crate::RobotId(0)), (0, 10));
    assert_eq!(Arena::tile_of(&sc, 95, crate::RobotId(94)), (9, 5));
    // A team of 10 is one tile: the partition-sweep arena of 10 robots.
    assert_eq!(Arena::build(&sc, 10).expect("one").walls, one.walls);
}

#[test]
fn tiles_refuse_the_physical_path_lanes() {
    let err = Scenario::load(
        "partition-scale",
        &["physics.path_robots=\"bodies\"".into()],
    )
    .expect_err("refused");
    assert!(err.to_string().contains("arena.tile_robots"), "{err}");
}
