//! Navigation primitives (MODEL.md §1.2): Lévy-like runs, random turns, approach speed.

use rand::Rng;

use crate::geom::Vec2;
use crate::rng::SimRng;

/// Steps of a Lévy run: length l = l_min * u^(-1/(mu-1)) capped at l_max, at `speed` m/step.
pub fn levy_run_steps(rng: &mut SimRng, mu: f64, l_min: f64, l_max: f64, speed: f64) -> u32 {
    let u: f64 = rng.random::<f64>().max(1e-12);
    let l = (l_min * libm::pow(u, -1.0 / (mu - 1.0))).min(l_max);
    (l / speed).ceil().max(1.0) as u32
}

/// A uniformly random angle in [-a, a].
pub fn uniform_angle(rng: &mut SimRng, a: f32) -> f32 {
    (rng.random::<f32>() * 2.0 - 1.0) * a
}

/// The unit vector of a heading.
pub fn dir(heading: f32) -> Vec2 {
    Vec2::new(libm::cosf(heading), libm::sinf(heading))
}

/// The heading of a vector.
pub fn angle_of(v: Vec2) -> f32 {
    libm::atan2f(v.y, v.x)
}
