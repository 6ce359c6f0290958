//! Criterion bench: the cost of one `forage_physics::World::step` with 10 to 10,000 wandering
//! robots, under rapier's contacts, forage's disc solver and no robot contacts.
//!
//! Each team gets an arena built for the purpose: a square box of walls sized so the density is
//! about 8 robots per square metre, the robots placed on a grid inside it. Robots cruise at the
//! scenario speed (0.03 m per step) in directions that change every few steps by a cheap
//! deterministic formula. Physics runs in Solver mode with the substeps of
//! `PhysicsParams::substeps_for(0.03, 0.005)`. Throughput is `Elements(robots)`, so criterion
//! reports robot-steps per second.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_main};
use forage_physics::{
    Contacts, PhysicsParams, Queries, RobotId, SubstepMode, Vec2, WallRect, World,
};

/// Cruise speed of the real scenarios (m per model step).
const SPEED: f32 = 0.03;
/// Largest travel per physics substep (m), as in the scenarios.
const SUBSTEP_TRAVEL: f32 = 0.005;
/// Robots per square metre of the benchmark box.
const DENSITY: f32 = 8.0;
/// Wall thickness (m).
const WALL: f32 = 0.02;
/// A robot picks a new heading every this many steps.
const TURN_EVERY: u64 = 8;

/// A square box of walls holding `n` robots at [`DENSITY`], robots on a grid, ready to step,
/// with the given contact structure (and the queries that go with it).
fn build_world(n: u32, contacts: Contacts) -> World {
    let side = (n as f32 / DENSITY).sqrt();
    let walls = [
        WallRect::from_corners(Vec2::new(-WALL, -WALL), Vec2::new(side + WALL, 0.0)),
        WallRect::from_corners(Vec2::new(-WALL, side), Vec2::new(side + WALL, side + WALL)),
        WallRect::from_corners(Vec2::new(-WALL, 0.0), Vec2::new(0.0, side)),
        WallRect::from_corners(Vec2::new(side, 0.0), Vec2::new(side + WALL, side)),
    ];
    let params = PhysicsParams {
        mode: SubstepMode::Solver,
        contacts,
        queries: if contacts == Contacts::Rapier {
            Queries::Rapier
        } else {
            Queries::Grid
        },
        substeps: PhysicsParams::substeps_for(SPEED, SUBSTEP_TRAVEL),
        ..PhysicsParams::default()
    };
    let mut world = World::new(&walls, params, SPEED);
    let per_row = (n as f32).sqrt().ceil() as u32;
    let cell = side / per_row as f32;
    for i in 0..n {
        let (col, row) = (i % per_row, i / per_row);
        let pos = Vec2::new((col as f32 + 0.5) * cell, (row as f32 + 0.5) * cell);
        world.add_robot(pos);
    }
    world
}

/// New headings for every robot: a cheap integer hash of (robot, epoch) turned into an angle.
fn set_headings(world: &mut World, n: u32, epoch: u64) {
    for i in 0..n {
        let h = u64::from(i)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(epoch.wrapping_mul(0xBF58_476D_1CE4_E5B9));
        let angle = ((h >> 40) % 6283) as f32 / 1000.0;
        world.set_velocity(RobotId(i), Vec2::new(angle.cos(), angle.sin()) * SPEED);
    }
}

/// One model step at step counter `t`: new headings every [`TURN_EVERY`] steps, then the physics.
fn wander_step(world: &mut World, n: u32, t: &mut u64) {
    if t.is_multiple_of(TURN_EVERY) {
        set_headings(world, n, *t / TURN_EVERY);
    }
    world.step();
    *t += 1;
}

fn world_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (name, contacts) in [
        ("rapier", Contacts::Rapier),
        ("discs", Contacts::Discs),
        ("none", Contacts::None),
    ] {
        for n in [10_u32, 30, 1_000, 10_000] {
            bench_team(&mut group, name, contacts, n);
        }
    }
    group.finish();
}

/// The step of a team of `n` under `contacts`.
fn bench_team(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    contacts: Contacts,
    n: u32,
) {
    {
        let mut world = build_world(n, contacts);
        let mut t = 0_u64;
        // Let the team spread out and build its contact set before measuring.
        for _ in 0..20 {
            wander_step(&mut world, n, &mut t);
        }
        group.throughput(Throughput::Elements(u64::from(n)));
        group.bench_function(BenchmarkId::new(name, n), |b| {
            b.iter(|| {
                wander_step(&mut world, n, &mut t);
                black_box(world.contacts_started())
            });
        });
    }
}

/// The criterion group, in a private module (the macro's `pub fn` carries no doc comment).
mod group {
    criterion::criterion_group!(benches, super::world_step);
}
criterion_main!(group::benches);
