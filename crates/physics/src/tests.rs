//! Unit tests of the physics world: wall and robot contacts, swarm stress, queries, parking, determinism.
#![allow(clippy::print_stderr)] // tests report the measured penetrations/overlaps with --nocapture

use crate::{
    Contacts, Obstacle, PhysicsParams, Queries, RobotId, Sight, SubstepMode, Vec2, WallRect, World,
};

const R: f32 = 0.037;
const SPEED: f32 = 0.021;

/// Four walls (0.05 m thick) enclosing the square `[0, side]^2`.
fn box_walls(side: f32) -> Vec<WallRect> {
    let t = 0.05;
    vec![
        WallRect::from_corners(Vec2::new(-t, -t), Vec2::new(side + t, 0.0)),
        WallRect::from_corners(Vec2::new(-t, side), Vec2::new(side + t, side + t)),
        WallRect::from_corners(Vec2::new(-t, -t), Vec2::new(0.0, side + t)),
        WallRect::from_corners(Vec2::new(side, -t), Vec2::new(side + t, side + t)),
    ]
}

/// One physics configuration under test.
#[derive(Clone, Copy, Debug)]
struct Setup {
    mode: SubstepMode,
    contacts: Contacts,
    queries: Queries,
}

const fn setup(mode: SubstepMode, contacts: Contacts, queries: Queries) -> Setup {
    Setup {
        mode,
        contacts,
        queries,
    }
}

/// The reference: rapier steps and answers the queries.
const REFERENCE: Setup = setup(SubstepMode::Solver, Contacts::Rapier, Queries::Rapier);

/// Every configuration in which robots collide: both rapier modes, forage's disc solver, and
/// rapier with the grid queries.
const PHYSICAL: [Setup; 4] = [
    REFERENCE,
    setup(SubstepMode::Pipeline, Contacts::Rapier, Queries::Rapier),
    setup(SubstepMode::Solver, Contacts::Discs, Queries::Grid),
    setup(SubstepMode::Solver, Contacts::Rapier, Queries::Grid),
];

fn params(s: Setup) -> PhysicsParams {
    PhysicsParams {
        mode: s.mode,
        contacts: s.contacts,
        queries: s.queries,
        substeps: PhysicsParams::substeps_for(SPEED, 0.005),
        ..PhysicsParams::default()
    }
}

fn box_world(side: f32, mode: Setup) -> World {
    World::new(&box_walls(side), params(mode), SPEED)
}

/// Small deterministic generator (SplitMix64) so tests need no rand dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn velocity(&mut self) -> Vec2 {
        let a = self.unit() * std::f32::consts::TAU;
        let s = SPEED * self.unit().sqrt();
        Vec2::new(a.cos(), a.sin()) * s
    }
}

#[test]
fn substeps_for_rounds_up() {
    assert_eq!(PhysicsParams::substeps_for(0.021, 0.005), 5);
    assert_eq!(PhysicsParams::substeps_for(0.02, 0.005), 4);
    assert_eq!(PhysicsParams::substeps_for(0.0201, 0.005), 5);
    assert_eq!(PhysicsParams::substeps_for(0.0, 0.005), 1);
    assert_eq!(PhysicsParams::substeps_for(0.021, 0.0), 1);
    assert!(PhysicsParams::default().validate().is_ok());
    let bad = PhysicsParams {
        robot_radius: -1.0,
        ..PhysicsParams::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn solver_mode_prediction_covers_head_on_approach() {
    let w = box_world(1.0, REFERENCE);
    let ip = &w.rapier.integration_parameters;
    assert!(ip.prediction_distance() >= 2.0 * SPEED + 0.005 - 1e-6);
    assert_eq!(ip.num_solver_iterations, 5);
    assert_eq!(ip.num_internal_stabilization_iterations, 0);
    assert_eq!(ip.max_ccd_substeps, 0);
    assert_eq!(w.substeps(), 5);
}

fn wall_run(mode: Setup) -> (f32, f32) {
    let mut w = box_world(1.0, mode);
    let id = w.add_robot(Vec2::new(0.5, 0.5));
    w.set_velocity(id, Vec2::new(SPEED, 0.0));
    let mut max_pen: f32 = 0.0;
    for _ in 0..300 {
        w.step();
        max_pen = max_pen.max(w.wall_penetration(id));
    }
    (w.position(id).x, max_pen)
}

#[test]
fn robot_stops_at_wall_both_modes() {
    for mode in PHYSICAL {
        let (x, max_pen) = wall_run(mode);
        eprintln!(
            "{mode:?}: wall x = {x}, max penetration = {:.3} mm",
            max_pen * 1e3
        );
        assert!(
            x > 1.0 - R - 0.003,
            "{mode:?}: did not reach the wall, x = {x}"
        );
        assert!(
            x < 1.0 - R + 0.003,
            "{mode:?}: went through the wall, x = {x}"
        );
        assert!(max_pen < 0.003, "{mode:?}: penetration {max_pen}");
    }
}

#[test]
fn diagonal_robot_slides_along_wall() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let id = w.add_robot(Vec2::new(0.5, 0.5));
        w.set_velocity(id, Vec2::new(SPEED, SPEED * 0.2));
        for _ in 0..40 {
            w.step();
        }
        let p = w.position(id);
        assert!(p.x > 1.0 - R - 0.003 && p.x < 1.0 - R + 0.003, "{p:?}");
        // Frictionless wall: the tangential component keeps moving.
        assert!(p.y > 0.5 + 40.0 * SPEED * 0.2 * 0.9, "{p:?}");
    }
}

#[test]
fn head_on_robots_do_not_pass_both_modes() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let a = w.add_robot(Vec2::new(0.3, 0.5));
        let b = w.add_robot(Vec2::new(0.7, 0.5));
        w.set_velocity(a, Vec2::new(SPEED, 0.0));
        w.set_velocity(b, Vec2::new(-SPEED, 0.0));
        let mut max_overlap: f32 = 0.0;
        for _ in 0..200 {
            w.step();
            let (pa, pb) = (w.position(a), w.position(b));
            assert!(pa.x < pb.x, "{mode:?}: passed through: {pa:?} {pb:?}");
            max_overlap = max_overlap.max(2.0 * R - pa.distance(pb));
        }
        eprintln!(
            "{mode:?}: head-on max overlap = {:.3} mm",
            max_overlap * 1e3
        );
        assert!(max_overlap < 0.005, "{mode:?}: overlap {max_overlap}");
        assert!(w.position(a).distance(w.position(b)) < 2.0 * R + 0.001);
        assert_eq!(w.contacts_started(), 1, "{mode:?}");
    }
}

#[test]
fn near_miss_is_not_a_contact() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let a = w.add_robot(Vec2::new(0.2, 0.5));
        let b = w.add_robot(Vec2::new(0.8, 0.5 + 2.0 * R + 0.01));
        w.set_velocity(a, Vec2::new(SPEED, 0.0));
        w.set_velocity(b, Vec2::new(-SPEED, 0.0));
        for _ in 0..30 {
            w.step();
        }
        assert_eq!(w.contacts_started(), 0);
        // Separating and meeting again counts twice.
        let mut w = box_world(1.0, mode);
        let a = w.add_robot(Vec2::new(0.4, 0.5));
        let b = w.add_robot(Vec2::new(0.6, 0.5));
        for v in [SPEED, -SPEED, SPEED] {
            w.set_velocity(a, Vec2::new(v, 0.0));
            w.set_velocity(b, Vec2::new(-v, 0.0));
            for _ in 0..20 {
                w.step();
            }
        }
        assert_eq!(w.contacts_started(), 2);
    }
}

/// Runs 30 random walkers in a 1 m box; returns (max wall penetration, p99 overlap, max overlap).
fn swarm_run(mode: Setup, steps: usize) -> (f32, f32, f32) {
    let mut w = box_world(1.0, mode);
    let ids: Vec<RobotId> = (0..30)
        .map(|i| {
            let (gx, gy) = (i % 6, i / 6);
            w.add_robot(Vec2::new(0.1 + gx as f32 * 0.16, 0.1 + gy as f32 * 0.2))
        })
        .collect();
    let mut rng = Rng(42);
    let mut max_pen: f32 = 0.0;
    let mut overlaps = Vec::new();
    for s in 0..steps {
        if s % 10 == 0 {
            for &id in &ids {
                w.set_velocity(id, rng.velocity());
            }
        }
        w.step();
        for (k, &id) in ids.iter().enumerate() {
            let p = w.position(id);
            assert!(
                p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0,
                "{mode:?}: robot {id:?} left the box at {p:?}"
            );
            max_pen = max_pen.max(w.wall_penetration(id));
            for &other in &ids[k + 1..] {
                let o = 2.0 * R - p.distance(w.position(other));
                if o > 0.0 {
                    overlaps.push(o);
                }
            }
        }
    }
    overlaps.sort_by(f32::total_cmp);
    let p99 = overlaps
        .get(overlaps.len() * 99 / 100)
        .copied()
        .unwrap_or(0.0);
    let max = overlaps.last().copied().unwrap_or(0.0);
    eprintln!(
        "{mode:?}: swarm max wall pen = {:.3} mm, overlaps n = {}, p99 = {:.3} mm, max = {:.3} mm, contacts = {}",
        max_pen * 1e3,
        overlaps.len(),
        p99 * 1e3,
        max * 1e3,
        w.contacts_started()
    );
    (max_pen, p99, max)
}

#[test]
fn swarm_in_box_stays_inside_both_modes() {
    for mode in PHYSICAL {
        let (pen, p99, _max) = swarm_run(mode, 5000);
        assert!(pen < 0.003, "{mode:?}: wall penetration {pen}");
        assert!(p99 < 0.005, "{mode:?}: p99 overlap {p99}");
    }
}

#[test]
fn line_of_sight_cases() {
    for mode in PHYSICAL {
        let mut walls = box_walls(2.0);
        // An interior wall across x = 1.0 for y in [0, 1].
        walls.push(WallRect::from_corners(
            Vec2::new(0.98, 0.0),
            Vec2::new(1.02, 1.0),
        ));
        let mut w = World::new(&walls, params(mode), SPEED);
        let me = w.add_robot(Vec2::new(0.5, 1.5));
        let other = w.add_robot(Vec2::new(1.0, 1.5));
        let low = w.add_robot(Vec2::new(0.5, 0.5));
        // Clear view to a free point (and the robot itself never blocks).
        assert_eq!(w.line_of_sight(me, Vec2::new(0.5, 1.9)), Sight::Clear);
        assert_eq!(w.line_of_sight(me, Vec2::new(0.5, 1.5)), Sight::Clear);
        // Blocked by the interior wall.
        assert_eq!(w.line_of_sight(low, Vec2::new(1.5, 0.5)), Sight::Wall);
        // Blocked by a robot.
        assert_eq!(
            w.line_of_sight(me, Vec2::new(1.5, 1.5)),
            Sight::Robot(other)
        );
        // Target short of the robot: clear.
        assert_eq!(w.line_of_sight(me, Vec2::new(0.9, 1.5)), Sight::Clear);
        // Parked robots never block.
        w.park(other);
        assert_eq!(w.line_of_sight(me, Vec2::new(1.5, 1.5)), Sight::Clear);
        w.step();
        assert_eq!(w.line_of_sight(me, Vec2::new(1.5, 1.5)), Sight::Clear);
    }
}

#[test]
fn queries_see_positions_after_step() {
    for mode in PHYSICAL {
        let mut w = box_world(2.0, mode);
        let watcher = w.add_robot(Vec2::new(0.2, 1.0));
        let mover = w.add_robot(Vec2::new(0.6, 0.3));
        w.set_velocity(mover, Vec2::new(0.0, SPEED));
        for _ in 0..60 {
            w.step();
            let p = w.position(mover);
            assert_eq!(w.line_of_sight(watcher, p), Sight::Robot(mover));
            assert_eq!(w.robot_near(p, 0.001, None), Some(mover));
            assert!(!w.is_free(p, None));
        }
    }
}

#[test]
fn queries_see_teleport_and_unpark_immediately() {
    for mode in PHYSICAL {
        let mut w = box_world(2.0, mode);
        let watcher = w.add_robot(Vec2::new(0.2, 1.0));
        let r = w.add_robot(Vec2::new(1.5, 1.5));
        w.step();
        let target = Vec2::new(1.0, 1.0);
        assert_eq!(w.line_of_sight(watcher, Vec2::new(1.8, 1.0)), Sight::Clear);
        w.teleport(r, target);
        assert_eq!(w.position(r), target);
        assert_eq!(
            w.line_of_sight(watcher, Vec2::new(1.8, 1.0)),
            Sight::Robot(r)
        );
        assert_eq!(w.robot_near(target, 0.01, None), Some(r));
        assert!(!w.is_free(target, None));
        assert!(w.is_free(Vec2::new(1.5, 1.5), None));
        // Park, step (collider leaves the broad phase), teleport while parked, unpark elsewhere.
        w.park(r);
        w.step();
        w.teleport(r, Vec2::new(1.0, 0.5));
        assert_eq!(w.robot_near(Vec2::new(1.0, 0.5), 0.01, None), None);
        assert!(w.unpark(r, Vec2::new(1.0, 1.0)));
        assert_eq!(
            w.line_of_sight(watcher, Vec2::new(1.8, 1.0)),
            Sight::Robot(r)
        );
        assert_eq!(w.robot_near(Vec2::new(1.0, 1.0), 0.01, None), Some(r));
        w.step();
        assert_eq!(
            w.line_of_sight(watcher, Vec2::new(1.8, 1.0)),
            Sight::Robot(r)
        );
        // Park and unpark without an intermediate step.
        w.park(r);
        assert_eq!(w.line_of_sight(watcher, Vec2::new(1.8, 1.0)), Sight::Clear);
        assert!(w.unpark(r, Vec2::new(1.0, 1.0)));
        assert_eq!(
            w.line_of_sight(watcher, Vec2::new(1.8, 1.0)),
            Sight::Robot(r)
        );
    }
}

#[test]
fn parked_robots_do_not_collide_and_unpark_checks_space() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let a = w.add_robot(Vec2::new(0.3, 0.5));
        let b = w.add_robot(Vec2::new(0.5, 0.5));
        w.park(b);
        assert!(w.is_parked(b));
        assert!(!w.is_parked(a));
        assert_eq!(w.wall_penetration(b), 0.0);
        assert_eq!(w.nearest_obstacle(b, 1.0), None);
        w.set_velocity(b, Vec2::new(SPEED, 0.0));
        w.set_velocity(a, Vec2::new(SPEED, 0.0));
        for _ in 0..20 {
            w.step();
        }
        // a drove straight through b's parked spot; b did not move.
        assert!(w.position(a).x > 0.5 + 2.0 * R, "{:?}", w.position(a));
        assert_eq!(w.position(b), Vec2::new(0.5, 0.5));
        assert_eq!(w.contacts_started(), 0);
        // Unparking onto a occupied place fails; onto a wall fails; onto free space works.
        let pa = w.position(a);
        assert!(!w.unpark(b, pa + Vec2::new(0.03, 0.0)));
        assert!(w.is_parked(b));
        assert!(!w.unpark(b, Vec2::new(0.02, 0.5)));
        assert!(w.is_parked(b));
        assert!(w.unpark(b, Vec2::new(0.2, 0.2)));
        assert!(!w.is_parked(b));
        assert_eq!(w.position(b), Vec2::new(0.2, 0.2));
        // A parked robot does not make a place busy.
        w.park(a);
        assert!(w.is_free(pa, None));
        assert!(w.is_free(w.position(b), Some(b)));
        assert!(!w.is_free(w.position(b), None));
        // Unparked robots collide again.
        assert!(w.unpark(a, Vec2::new(0.5, 0.2)));
        w.set_velocity(a, Vec2::new(-SPEED, 0.0));
        for _ in 0..30 {
            w.step();
        }
        assert!(w.position(a).x >= w.position(b).x + 2.0 * R - 0.005);
        assert_eq!(w.contacts_started(), 1);
    }
}

#[test]
fn nearest_obstacle_cases() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let id = w.add_robot(Vec2::new(0.5, 0.5));
        assert_eq!(w.nearest_obstacle(id, 0.1), None);
        let near_wall = w.add_robot(Vec2::new(0.5, 1.0 - R - 0.02));
        let o = w.nearest_obstacle(near_wall, 0.05).expect("wall in range");
        assert_eq!(o.robot, None);
        assert!((o.direction - Vec2::Y).length() < 1e-4, "{o:?}");
        assert!((o.gap - 0.02).abs() < 1e-4, "{o:?}");
        assert_eq!(w.nearest_obstacle(near_wall, 0.01), None);
        // A robot closer than the wall wins.
        let buddy = w.add_robot(Vec2::new(0.5 + 2.0 * R + 0.01, 0.5));
        let o: Obstacle = w.nearest_obstacle(id, 0.05).expect("robot in range");
        assert_eq!(o.robot, Some(buddy));
        assert!((o.direction - Vec2::X).length() < 1e-4);
        assert!((o.gap - 0.01).abs() < 1e-4);
        w.park(buddy);
        assert_eq!(w.nearest_obstacle(id, 0.05), None);
        // Overlapping a wall gives a negative gap, still pointing at the wall.
        w.teleport(near_wall, Vec2::new(R - 0.002, 0.5));
        let o = w.nearest_obstacle(near_wall, 0.01).expect("wall");
        assert!((o.direction + Vec2::X).length() < 1e-4, "{o:?}");
        assert!((o.gap + 0.002).abs() < 1e-4, "{o:?}");
        assert!((w.wall_penetration(near_wall) - 0.002).abs() < 1e-4);
    }
}

#[test]
fn robot_near_picks_nearest_active() {
    for mode in PHYSICAL {
        let mut w = box_world(1.0, mode);
        let a = w.add_robot(Vec2::new(0.3, 0.3));
        let b = w.add_robot(Vec2::new(0.5, 0.3));
        assert_eq!(w.robot_near(Vec2::new(0.42, 0.3), 0.1, None), Some(b));
        assert_eq!(w.robot_near(Vec2::new(0.42, 0.3), 0.13, Some(b)), Some(a));
        assert_eq!(w.robot_near(Vec2::new(0.42, 0.3), 0.05, Some(b)), None);
        w.park(b);
        assert_eq!(w.robot_near(Vec2::new(0.5, 0.3), 0.01, None), None);
    }
}

fn determinism_run(mode: Setup) -> Vec<(u32, u32)> {
    let mut w = box_world(1.0, mode);
    let ids: Vec<RobotId> = (0..20)
        .map(|i| {
            w.add_robot(Vec2::new(
                0.1 + (i % 5) as f32 * 0.2,
                0.1 + (i / 5) as f32 * 0.2,
            ))
        })
        .collect();
    let mut rng = Rng(7);
    for s in 0..1000 {
        if s % 10 == 0 {
            for &id in &ids {
                w.set_velocity(id, rng.velocity());
            }
        }
        if s == 500 {
            w.park(ids[3]);
        }
        if s == 700 {
            let _ = w.unpark(ids[3], Vec2::new(0.5, 0.5));
        }
        w.step();
    }
    ids.iter()
        .map(|&id| {
            let p = w.position(id);
            (p.x.to_bits(), p.y.to_bits())
        })
        .collect()
}

#[test]
fn same_calls_give_bit_identical_positions() {
    for mode in PHYSICAL {
        assert_eq!(determinism_run(mode), determinism_run(mode), "{mode:?}");
    }
}

/// A door across the middle of a 2 m box (x = 1): robots that are not crossing stop at it, a
/// crossing robot passes and still meets walls; queries see the door as a wall.
#[test]
fn doors_stop_every_robot_but_the_crossing_one() {
    for mode in PHYSICAL {
        let mut w = box_world(2.0, mode);
        w.add_doors(&[WallRect::from_corners(
            Vec2::new(1.0, 0.0),
            Vec2::new(1.02, 2.0),
        )]);
        let stopped = w.add_robot(Vec2::new(0.8, 0.5));
        let crossing = w.add_robot(Vec2::new(0.8, 1.5));
        w.set_crossing(crossing, true);
        assert_eq!(
            w.line_of_sight(stopped, Vec2::new(1.5, 0.5)),
            Sight::Wall,
            "a shut door blocks the view"
        );
        for _ in 0..100 {
            w.set_velocity(stopped, Vec2::new(SPEED, 0.0));
            w.set_velocity(crossing, Vec2::new(SPEED, 0.0));
            w.step();
        }
        let (a, b) = (w.position(stopped), w.position(crossing));
        assert!(
            a.x <= 1.0 - R + 0.003,
            "{mode:?}: stopped at the door, x = {}",
            a.x
        );
        assert!(
            b.x > 1.5,
            "{mode:?}: the crossing robot passed, x = {}",
            b.x
        );
        assert!(
            b.x <= 2.0 - R + 0.003,
            "{mode:?}: and still meets the wall, x = {}",
            b.x
        );
        // Shut again for it: from the far side it now stops at the door.
        w.set_crossing(crossing, false);
        for _ in 0..100 {
            w.set_velocity(crossing, Vec2::new(-SPEED, 0.0));
            w.step();
        }
        let b = w.position(crossing);
        assert!(b.x >= 1.02 + R - 0.003, "{mode:?}: shut again, x = {}", b.x);
    }
}

/// A 2 m box with an interior wall and a door, and 40 robots at random free places.
fn cluttered(s: Setup, seed: u64) -> (World, Vec<RobotId>, Rng) {
    let mut walls = box_walls(2.0);
    walls.push(WallRect::from_corners(
        Vec2::new(0.98, 0.0),
        Vec2::new(1.02, 1.2),
    ));
    let mut w = World::new(&walls, params(s), SPEED);
    w.add_doors(&[WallRect::from_corners(
        Vec2::new(0.98, 1.2),
        Vec2::new(1.02, 2.0),
    )]);
    let mut rng = Rng(seed);
    let mut ids = Vec::new();
    while ids.len() < 40 {
        let p = Vec2::new(rng.unit() * 2.0, rng.unit() * 2.0);
        if w.is_free(p, None) {
            ids.push(w.add_robot(p));
        }
    }
    (w, ids, rng)
}

/// The grid queries answer what the BVH queries answer, on scenes after motion, parking and
/// crossing, for random points, targets and ranges.
#[test]
fn grid_queries_agree_with_the_bvh() {
    let bvh = setup(SubstepMode::Solver, Contacts::Rapier, Queries::Rapier);
    let grid = setup(SubstepMode::Solver, Contacts::Rapier, Queries::Grid);
    for seed in 1..=3 {
        let (mut a, ids, mut rng) = cluttered(bvh, seed);
        let (mut b, _, _) = cluttered(grid, seed);
        let mut checked = 0;
        let mut ties = 0;
        for step in 0..300 {
            if step % 20 == 0 {
                for &id in &ids {
                    let v = rng.velocity();
                    a.set_velocity(id, v);
                    b.set_velocity(id, v);
                }
            }
            if step == 100 {
                a.park(ids[5]);
                b.park(ids[5]);
                a.set_crossing(ids[6], true);
                b.set_crossing(ids[6], true);
            }
            a.step();
            b.step();
            for &id in &ids {
                assert_eq!(
                    a.position(id),
                    b.position(id),
                    "the solver ignores the queries"
                );
            }
            for _ in 0..10 {
                let id = ids[(rng.unit() * ids.len() as f32) as usize % ids.len()];
                let p = Vec2::new(rng.unit() * 2.2 - 0.1, rng.unit() * 2.2 - 0.1);
                let target = a.position(id) + (p - a.position(id)) * 0.4;
                assert_eq!(
                    a.line_of_sight(id, target),
                    b.line_of_sight(id, target),
                    "sight from {:?} to {target}",
                    a.position(id)
                );
                let range = rng.unit() * 0.3;
                match (a.nearest_obstacle(id, range), b.nearest_obstacle(id, range)) {
                    (None, None) => {}
                    (Some(x), Some(y)) => {
                        // Two obstacles at the same distance (a corner, a robot touching a
                        // robot and a wall) are a tie either structure may break.
                        assert!((x.gap - y.gap).abs() < 1e-5, "{x:?} {y:?}");
                        if x.robot == y.robot && x.robot.is_some() {
                            assert!((x.direction - y.direction).length() < 1e-4, "{x:?} {y:?}");
                        } else if x.robot != y.robot {
                            ties += 1;
                        }
                    }
                    (x, y) => panic!("nearest obstacle of {id:?}: {x:?} vs {y:?}"),
                }
                assert_eq!(a.is_free(p, None), b.is_free(p, None), "free at {p}");
                assert_eq!(a.is_free(p, Some(id)), b.is_free(p, Some(id)));
                let radius = rng.unit() * 0.3;
                assert_eq!(a.robot_near(p, radius, None), b.robot_near(p, radius, None));
                let pen = (a.wall_penetration(id) - b.wall_penetration(id)).abs();
                assert!(pen < 1e-6);
                checked += 1;
            }
        }
        assert_eq!(checked, 3000);
        assert!(ties < 30, "{ties} nearest-obstacle ties");
    }
}

/// Without robot contacts robots pass through one another, walls and shut doors still stop
/// them, and no contact is counted.
#[test]
fn without_contacts_robots_pass_through_each_other_but_not_walls() {
    {
        let s = setup(SubstepMode::Solver, Contacts::None, Queries::Grid);
        let mut w = box_world(1.0, s);
        let a = w.add_robot(Vec2::new(0.3, 0.5));
        let b = w.add_robot(Vec2::new(0.7, 0.5));
        w.set_velocity(a, Vec2::new(SPEED, 0.0));
        w.set_velocity(b, Vec2::new(-SPEED, 0.0));
        for _ in 0..200 {
            w.step();
            assert!(w.wall_penetration(a) < 1e-6 && w.wall_penetration(b) < 1e-6);
        }
        assert!(
            (w.position(a).x - (1.0 - R)).abs() < 1e-5,
            "{s:?}: a at the far wall"
        );
        assert!(
            (w.position(b).x - R).abs() < 1e-5,
            "{s:?}: b at the far wall"
        );
        assert_eq!(w.contacts_started(), 0);
        // Robots still block sight.
        let c = w.add_robot(Vec2::new(0.5, 0.5));
        assert_eq!(w.line_of_sight(b, Vec2::new(0.8, 0.5)), Sight::Robot(c));
    }
}

/// A robot with nothing within a step's reach moves by exactly its velocity (no solver work);
/// next to a wall it is resolved and stops there.
#[test]
fn a_free_robot_moves_by_its_velocity_exactly() {
    let s = setup(SubstepMode::Solver, Contacts::Discs, Queries::Grid);
    let mut w = box_world(2.0, s);
    let id = w.add_robot(Vec2::new(0.5, 1.0));
    let v = Vec2::new(SPEED, 0.3 * SPEED);
    w.set_velocity(id, v);
    let mut expected = Vec2::new(0.5, 1.0);
    for _ in 0..20 {
        w.step();
        expected += v;
        assert_eq!(w.position(id), expected);
    }
}

/// With `robots_block_sight = false` only walls block a line of sight, in both query modes.
#[test]
fn robots_can_be_made_transparent_to_sight() {
    for (contacts, queries) in [
        (Contacts::Rapier, Queries::Rapier),
        (Contacts::Discs, Queries::Grid),
    ] {
        let mut p = params(setup(SubstepMode::Solver, contacts, queries));
        p.robots_block_sight = false;
        let mut w = World::new(&box_walls(2.0), p, SPEED);
        let me = w.add_robot(Vec2::new(0.5, 1.0));
        let _other = w.add_robot(Vec2::new(1.0, 1.0));
        assert_eq!(w.line_of_sight(me, Vec2::new(1.5, 1.0)), Sight::Clear);
        assert_eq!(w.line_of_sight(me, Vec2::new(2.5, 1.0)), Sight::Wall);
    }
}

/// Only rapier's own solver gives robots rapier bodies: under the disc solver (and without
/// contacts) a robot is its table entry, so a large team keeps no body and no broad-phase leaf
/// per robot. Parking, unparking, teleporting and door crossing work the same without one.
#[test]
fn only_the_rapier_solver_keeps_a_rapier_body_per_robot() {
    let own = setup(SubstepMode::Solver, Contacts::Discs, Queries::Grid);
    let none = setup(SubstepMode::Solver, Contacts::None, Queries::Grid);
    for (s, bodies_per_robot) in [(REFERENCE, 1), (PHYSICAL[3], 1), (own, 0), (none, 0)] {
        let mut w = box_world(1.0, s);
        let walls = w.rapier.bodies.len();
        let ids: Vec<RobotId> = (0..20)
            .map(|i| w.add_robot(Vec2::new(0.1 + 0.04 * i as f32, 0.5)))
            .collect();
        w.park(ids[3]);
        assert!(w.unpark(ids[3], Vec2::new(0.5, 0.2)));
        w.teleport(ids[4], Vec2::new(0.5, 0.8));
        w.set_crossing(ids[5], true);
        w.step();
        assert_eq!(
            w.rapier.bodies.len(),
            walls + 20 * bodies_per_robot,
            "{s:?}"
        );
        assert_eq!(w.bodies.len(), 20 * bodies_per_robot, "{s:?}");
        assert_eq!(w.position(ids[3]), Vec2::new(0.5, 0.2), "{s:?}");
        assert!(
            w.position(ids[4]).distance(Vec2::new(0.5, 0.8)) < 1e-6,
            "{s:?}"
        );
        assert_eq!(
            w.robot_near(Vec2::new(0.5, 0.8), 0.01, None),
            Some(ids[4]),
            "{s:?}"
        );
    }
}
