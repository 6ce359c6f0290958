//! Measures the wall-clock cost of one `World::step` for 20 robots wandering in a 1 m box, in both substep modes.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use forage_physics::{PhysicsParams, RobotId, SubstepMode, Vec2, WallRect, World};

const SPEED: f32 = 0.021;

fn walls(side: f32) -> Vec<WallRect> {
    let t = 0.05;
    vec![
        WallRect::from_corners(Vec2::new(-t, -t), Vec2::new(side + t, 0.0)),
        WallRect::from_corners(Vec2::new(-t, side), Vec2::new(side + t, side + t)),
        WallRect::from_corners(Vec2::new(-t, -t), Vec2::new(0.0, side + t)),
        WallRect::from_corners(Vec2::new(side, -t), Vec2::new(side + t, side + t)),
    ]
}

/// Deterministic pseudo-random unit floats (SplitMix64).
fn next_unit(state: &mut u64) -> f32 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
}

fn run(mode: SubstepMode, robots: usize, steps: usize) -> f64 {
    let params = PhysicsParams {
        mode,
        substeps: PhysicsParams::substeps_for(SPEED, 0.005),
        ..PhysicsParams::default()
    };
    let mut world = World::new(&walls(1.0), params, SPEED);
    let ids: Vec<RobotId> = (0..robots)
        .map(|i| {
            world.add_robot(Vec2::new(
                0.1 + (i % 5) as f32 * 0.2,
                0.1 + (i / 5) as f32 * 0.2,
            ))
        })
        .collect();
    let mut rng = 1u64;
    let mut elapsed = 0.0;
    for s in 0..steps {
        if s % 10 == 0 {
            for &id in &ids {
                let a = next_unit(&mut rng) * std::f32::consts::TAU;
                world.set_velocity(id, Vec2::new(a.cos(), a.sin()) * SPEED);
            }
        }
        let t = Instant::now();
        world.step();
        elapsed += t.elapsed().as_secs_f64();
    }
    elapsed * 1e6 / steps as f64
}

fn main() {
    let steps = 20_000;
    for mode in [SubstepMode::Solver, SubstepMode::Pipeline] {
        let us = run(mode, 20, steps);
        println!("{mode:?}: {us:.2} us per World::step (20 robots, {steps} steps, 5 substeps)");
    }
}
