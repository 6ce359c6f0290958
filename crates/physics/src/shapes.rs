//! Exact geometry of the two shapes the arena has: axis-aligned wall boxes and robot discs
//! (closest points, ray hits), for forage's own solver and grid queries.

use crate::Vec2;
use crate::arena::WallRect;

/// The factor on a squared distance bound in [`Wall::surely_beyond`]: 1 + 1e-4, above the
/// relative error of a squared distance and a square root in `f32` (a few 1e-7).
const SURELY: f32 = 1.0 + 1e-4;

/// A wall or door box by its corners, as the solver and the grid queries use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Wall {
    /// Lower-left corner.
    pub min: Vec2,
    /// Upper-right corner.
    pub max: Vec2,
    /// The door's index, or `None` for a wall.
    pub door: Option<u32>,
}

impl Wall {
    /// The box of a [`WallRect`].
    pub(crate) fn new(rect: &WallRect, door: Option<u32>) -> Wall {
        let h = rect.half_extents.abs();
        Wall {
            min: rect.center - h,
            max: rect.center + h,
            door,
        }
    }

    /// Signed distance from `p` to the box: positive outside, negative inside (minus the
    /// distance to the nearest face), with the unit direction from `p` toward the nearest
    /// boundary point (outside) or away from the nearest face (inside: the way out).
    pub(crate) fn signed_distance(&self, p: Vec2) -> (f32, Vec2) {
        let q = p.clamp(self.min, self.max);
        if q != p {
            let d = q - p;
            let len = d.length();
            return (len, d / len);
        }
        // Inside: the nearest face, ties in the order left, right, bottom, top.
        let faces = [
            (p.x - self.min.x, Vec2::new(-1.0, 0.0)),
            (self.max.x - p.x, Vec2::new(1.0, 0.0)),
            (p.y - self.min.y, Vec2::new(0.0, -1.0)),
            (self.max.y - p.y, Vec2::new(0.0, 1.0)),
        ];
        let mut best = faces[0];
        for f in &faces[1..] {
            if f.0 < best.0 {
                best = *f;
            }
        }
        (-best.0, best.1)
    }

    /// Whether `p` is certainly farther than `d` from the box: a test without a square root,
    /// false for every point whose [`Wall::signed_distance`] is at most `d` (the squared
    /// distance is compared with `d²` grown by [`SURELY`], far more than the rounding of
    /// either), so a caller that skips such a wall gets what the exact test gives.
    #[inline]
    pub(crate) fn surely_beyond(&self, p: Vec2, d: f32) -> bool {
        let q = p.clamp(self.min, self.max);
        (q - p).length_squared() > d * d * SURELY
    }

    /// Moves a disc of radius `r` centred at `p` out of the box (along the shortest way);
    /// returns `p` unchanged if they do not overlap.
    pub(crate) fn push_out(&self, p: Vec2, r: f32) -> Vec2 {
        if self.surely_beyond(p, r) {
            return p;
        }
        let (dist, dir) = self.signed_distance(p);
        if dist >= r {
            return p;
        }
        if dist > 0.0 {
            // `dir` points toward the box: back off along it.
            p - dir * (r - dist)
        } else {
            // Inside: out through the nearest face.
            p + dir * (r - dist)
        }
    }

    /// Time of impact (in units of `dir`'s length) of the ray `origin + t dir`, t in
    /// `[0, max_t]`, with the solid box: 0 if `origin` is inside.
    pub(crate) fn ray_hit(&self, origin: Vec2, dir: Vec2, max_t: f32) -> Option<f32> {
        let mut t0 = 0.0f32;
        let mut t1 = max_t;
        for axis in 0..2 {
            let (o, d, lo, hi) = (origin[axis], dir[axis], self.min[axis], self.max[axis]);
            if d == 0.0 {
                if o < lo || o > hi {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / d;
            let (mut a, mut b) = ((lo - o) * inv, (hi - o) * inv);
            if a > b {
                std::mem::swap(&mut a, &mut b);
            }
            t0 = t0.max(a);
            t1 = t1.min(b);
            if t0 > t1 {
                return None;
            }
        }
        Some(t0)
    }
}

/// Time of impact of the ray `origin + t dir` (`dir` a unit vector), t in `[0, max_t]`, with
/// the solid disc of radius `r` at `centre`: 0 if `origin` is inside.
pub(crate) fn ray_disc(origin: Vec2, dir: Vec2, max_t: f32, centre: Vec2, r: f32) -> Option<f32> {
    let m = origin - centre;
    let c = m.length_squared() - r * r;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = m.dot(dir);
    if b > 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t <= max_t).then_some(t.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Wall {
        Wall {
            min: Vec2::new(0.0, 0.0),
            max: Vec2::new(1.0, 1.0),
            door: None,
        }
    }

    #[test]
    fn signed_distance_outside_inside_and_at_a_corner() {
        let w = unit_box();
        let (d, dir) = w.signed_distance(Vec2::new(1.5, 0.5));
        assert!((d - 0.5).abs() < 1e-6 && (dir - Vec2::new(-1.0, 0.0)).length() < 1e-6);
        let (d, _) = w.signed_distance(Vec2::new(1.3, 1.4));
        assert!((d - 0.5).abs() < 1e-6, "corner: 3-4-5 triangle, got {d}");
        let (d, dir) = w.signed_distance(Vec2::new(0.9, 0.5));
        assert!((d + 0.1).abs() < 1e-6 && (dir - Vec2::new(1.0, 0.0)).length() < 1e-6);
    }

    /// Points at and around the bound, outside, inside and at corners: `surely_beyond` never
    /// says so of a point the exact distance puts within the bound.
    #[test]
    fn surely_beyond_never_skips_a_wall_within_reach() {
        let w = Wall {
            min: Vec2::new(0.3, -0.2),
            max: Vec2::new(1.7, 0.02),
            door: None,
        };
        let mut x = 99u64;
        let mut unit = || {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (x >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut skipped = 0;
        for _ in 0..200_000 {
            let d = 0.01 + unit() * 0.1;
            let p = Vec2::new(unit() * 2.2 - 0.1, unit() * 0.6 - 0.4);
            // Half the points right at the bound, along a random way out of the box.
            let p = if unit() < 0.5 {
                let a = unit() * std::f32::consts::TAU;
                p.clamp(w.min, w.max) + Vec2::new(a.cos(), a.sin()) * d
            } else {
                p
            };
            if w.surely_beyond(p, d) {
                skipped += 1;
                assert!(w.signed_distance(p).0 > d, "{p} {d}");
            }
        }
        assert!(skipped > 50_000, "the test skips walls: {skipped}");
    }

    #[test]
    fn push_out_leaves_the_disc_touching_the_face() {
        let w = unit_box();
        let p = w.push_out(Vec2::new(1.02, 0.5), 0.037);
        assert!((p.x - 1.037).abs() < 1e-6 && p.y == 0.5, "{p}");
        let p = w.push_out(Vec2::new(0.99, 0.5), 0.037);
        assert!((p.x - 1.037).abs() < 1e-6, "from inside: {p}");
        let far = Vec2::new(2.0, 0.5);
        assert_eq!(w.push_out(far, 0.037), far);
    }

    #[test]
    fn rays_hit_boxes_and_discs_at_the_hand_computed_times() {
        let w = unit_box();
        let t = w.ray_hit(Vec2::new(-1.0, 0.5), Vec2::new(1.0, 0.0), 5.0);
        assert_eq!(t, Some(1.0));
        assert_eq!(
            w.ray_hit(Vec2::new(-1.0, 0.5), Vec2::new(1.0, 0.0), 0.9),
            None
        );
        assert_eq!(
            w.ray_hit(Vec2::new(-1.0, 1.5), Vec2::new(1.0, 0.0), 5.0),
            None
        );
        assert_eq!(
            w.ray_hit(Vec2::new(0.5, 0.5), Vec2::new(1.0, 0.0), 5.0),
            Some(0.0)
        );
        let t = ray_disc(Vec2::ZERO, Vec2::X, 5.0, Vec2::new(2.0, 0.0), 0.5).expect("hit");
        assert!((t - 1.5).abs() < 1e-6);
        // Grazing at distance 0.3 from the axis: t = 2 - sqrt(0.25 - 0.09) = 1.6.
        let t = ray_disc(Vec2::ZERO, Vec2::X, 5.0, Vec2::new(2.0, 0.3), 0.5).expect("hit");
        assert!((t - 1.6).abs() < 1e-6);
        assert_eq!(
            ray_disc(Vec2::ZERO, Vec2::X, 5.0, Vec2::new(-2.0, 0.0), 0.5),
            None
        );
        assert_eq!(
            ray_disc(Vec2::ZERO, Vec2::X, 1.0, Vec2::new(2.0, 0.0), 0.5),
            None
        );
        assert_eq!(
            ray_disc(Vec2::ZERO, Vec2::X, 1.0, Vec2::new(0.1, 0.0), 0.5),
            Some(0.0)
        );
    }
}
