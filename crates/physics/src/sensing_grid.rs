//! The sensing queries through the grids (`physics.queries = "grid"`): the robots near a point
//! from the robot grid, the walls from the wall grid, exact disc and box geometry. They answer
//! what the BVH queries answer (the reference); `tests` compares the two on random scenes.

use crate::Vec2;
use crate::robot::RobotId;
use crate::sensing::{Obstacle, Sight, unit_or_x};
use crate::shapes::ray_disc;
use crate::world::World;

impl World {
    /// [`World::line_of_sight`] through the grids: the nearest hit along the ray, walls (and
    /// doors) before robots at an equal distance, then the lower robot id.
    pub(crate) fn grid_line_of_sight(
        &self,
        from: RobotId,
        origin: Vec2,
        dir: Vec2,
        len: f32,
    ) -> Sight {
        let r = self.params.robot_radius;
        let end = origin + dir * len;
        let (lo, hi) = (origin.min(end), origin.max(end));
        let mut best: Option<(f32, Sight)> = None;
        // Every wall the ray can meet is within its length of its origin.
        self.sight_walls.for_each_within(origin, len, |_, w| {
            if let Some(t) = w.ray_hit(origin, dir, len)
                && best.is_none_or(|(bt, _)| t < bt)
            {
                best = Some((t, Sight::Wall));
            }
        });
        if self.params.robots_block_sight {
            let span = Vec2::splat(r);
            self.grid.for_each_near(lo - span, hi + span, |j| {
                if j == from.0 {
                    return;
                }
                let Some(t) = ray_disc(origin, dir, len, self.robots[j as usize].pos, r) else {
                    return;
                };
                let better = match best {
                    None => true,
                    Some((bt, Sight::Robot(RobotId(bj)))) => t < bt || (t == bt && j < bj),
                    Some((bt, _)) => t < bt,
                };
                if better {
                    best = Some((t, Sight::Robot(RobotId(j))));
                }
            });
        }
        best.map_or(Sight::Clear, |(_, s)| s)
    }

    /// [`World::nearest_obstacle`] through the grids: a wall before a robot at an equal
    /// distance, robots by centre distance, ties to the lower id.
    pub(crate) fn grid_nearest_obstacle(&self, id: RobotId, range: f32) -> Option<Obstacle> {
        let r = self.params.robot_radius;
        let c = self.position(id);
        let reach = r + range;
        // The nearest wall: distance from the centre to its surface, and its direction.
        let mut wall: Option<(f32, Vec2)> = None;
        self.walls.for_each_within(c, reach, |_, w| {
            if w.surely_beyond(c, reach) {
                return;
            }
            let (dist, dir) = w.signed_distance(c);
            if dist <= reach && wall.is_none_or(|(bd, _)| dist < bd) {
                wall = Some((dist, if dist > 0.0 { dir } else { -dir }));
            }
        });
        // The nearest robot whose surface is within `reach` of the centre.
        let span = Vec2::splat(reach + r);
        let limit = (reach + r) * (reach + r);
        let mut robot: Option<(f32, u32)> = None;
        self.grid.for_each_near(c - span, c + span, |j| {
            if j == id.0 {
                return;
            }
            let d2 = self.robots[j as usize].pos.distance_squared(c);
            if d2 <= limit && robot.is_none_or(|(bd2, bj)| d2 < bd2 || (d2 == bd2 && j < bj)) {
                robot = Some((d2, j));
            }
        });
        let robot = robot.map(|(_, j)| {
            let to = self.robots[j as usize].pos - c;
            (to.length() - r, j, to)
        });
        let o = match (wall, robot) {
            (Some((wd, dir)), Some((rd, _, _))) if wd <= rd => Obstacle {
                direction: dir,
                gap: wd - r,
                robot: None,
            },
            (_, Some((rd, j, to))) => Obstacle {
                direction: unit_or_x(to),
                gap: rd - r,
                robot: Some(RobotId(j)),
            },
            (Some((wd, dir)), None) => Obstacle {
                direction: dir,
                gap: wd - r,
                robot: None,
            },
            (None, None) => return None,
        };
        Some(o).filter(|o| o.gap <= range)
    }

    /// [`World::robot_near`] through the robot grid.
    pub(crate) fn grid_robot_near(
        &self,
        point: Vec2,
        radius: f32,
        exclude: Option<RobotId>,
    ) -> Option<RobotId> {
        let span = Vec2::splat(radius);
        let mut best: Option<(f32, u32)> = None;
        self.grid.for_each_near(point - span, point + span, |j| {
            if exclude.is_some_and(|e| e.0 == j) {
                return;
            }
            let d = self.robots[j as usize].pos.distance(point);
            if d <= radius && best.is_none_or(|(bd, bj)| d < bd || (d == bd && j < bj)) {
                best = Some((d, j));
            }
        });
        best.map(|(_, j)| RobotId(j))
    }

    /// [`World::is_free`] through the grids: touching counts as overlap.
    pub(crate) fn grid_is_free(&self, pos: Vec2, exclude: Option<RobotId>) -> bool {
        let r = self.params.robot_radius;
        let mut free = true;
        self.walls
            .for_each_within(pos, r, |_, w| free &= w.signed_distance(pos).0 > r);
        if !free {
            return false;
        }
        let span = Vec2::splat(2.0 * r);
        let limit = 4.0 * r * r;
        self.grid.for_each_near(pos - span, pos + span, |j| {
            free &= exclude.is_some_and(|e| e.0 == j)
                || self.robots[j as usize].pos.distance_squared(pos) > limit;
        });
        free
    }

    /// [`World::wall_penetration`] of a disc centred at `c`, through the wall grid (walls only,
    /// not doors).
    pub(crate) fn grid_wall_penetration(&self, c: Vec2) -> f32 {
        let r = self.params.robot_radius;
        let mut deepest = 0.0f32;
        self.walls.for_each_within(c, r, |_, w| {
            if w.door.is_none() {
                deepest = deepest.max(r - w.signed_distance(c).0);
            }
        });
        deepest
    }
}
