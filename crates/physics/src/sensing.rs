//! Sensing queries on the world: line of sight, nearest obstacle, robots near a point, free space, wall penetration.

use rapier2d::prelude::*;

use crate::Vec2;
use crate::params::Queries;
use crate::robot::{RobotId, Tag};
use crate::world::World;

/// What a line-of-sight ray meets first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sight {
    /// Nothing before the target.
    Clear,
    /// A wall blocks the view.
    Wall,
    /// This (active) robot blocks the view.
    Robot(RobotId),
}

/// The nearest thing around a robot, as seen by [`World::nearest_obstacle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Unit vector from the robot's centre toward the obstacle.
    pub direction: Vec2,
    /// Surface-to-surface distance (m); negative when overlapping.
    pub gap: f32,
    /// The obstacle robot, or `None` for a wall.
    pub robot: Option<RobotId>,
}

/// Unit vector of `v`, or +x when `v` is (nearly) zero.
pub(crate) fn unit_or_x(v: Vec2) -> Vec2 {
    v.try_normalize().unwrap_or(Vec2::X)
}

impl World {
    /// Whether the collider with this user data is a wall or an active robot.
    fn is_solid(&self, user_data: u128) -> bool {
        match Tag::decode(user_data) {
            Tag::Wall | Tag::Door(_) => true,
            Tag::Robot(i) => self.robots.get(i as usize).is_some_and(|r| !r.parked),
        }
    }

    /// Runs `f` with a query pipeline over walls and active robots, excluding `exclude`'s collider.
    fn with_query<T>(&self, exclude: Option<RobotId>, f: impl FnOnce(QueryPipeline<'_>) -> T) -> T {
        let predicate = |_h: ColliderHandle, co: &Collider| self.is_solid(co.user_data);
        let mut filter = QueryFilter::new().predicate(&predicate);
        if let Some(b) = exclude.and_then(|id| self.bodies.get(id.index())) {
            filter = filter.exclude_collider(b.collider);
        }
        self.with_filter(filter, f)
    }

    /// Runs `f` with a query pipeline under `filter`.
    fn with_filter<T>(&self, filter: QueryFilter<'_>, f: impl FnOnce(QueryPipeline<'_>) -> T) -> T {
        let r = &self.rapier;
        let qp = r.broad_phase.as_query_pipeline(
            r.narrow_phase.query_dispatcher(),
            &r.bodies,
            &r.colliders,
            filter,
        );
        f(qp)
    }

    /// Casts a ray from the robot's centre to `target` (the robot itself and parked robots are
    /// ignored) and reports the first wall or robot hit before reaching `target`. A target inside
    /// a robot disc (e.g. that robot's centre) reports that robot.
    pub fn line_of_sight(&self, from: RobotId, target: Vec2) -> Sight {
        let origin = self.position(from);
        let delta = target - origin;
        let len = delta.length();
        if !(len > 0.0 && len.is_finite()) {
            return Sight::Clear;
        }
        match self.params.queries {
            Queries::Rapier => self.bvh_line_of_sight(from, origin, delta / len, len),
            Queries::Grid => self.grid_line_of_sight(from, origin, delta / len, len),
        }
    }

    /// [`World::line_of_sight`] through rapier's BVH.
    fn bvh_line_of_sight(&self, from: RobotId, origin: Vec2, dir: Vec2, len: f32) -> Sight {
        let ray = Ray::new(origin, dir);
        let hit = if self.params.robots_block_sight {
            self.with_query(Some(from), |qp| qp.cast_ray(&ray, len, true))
        } else {
            let walls = |_h: ColliderHandle, co: &Collider| {
                matches!(Tag::decode(co.user_data), Tag::Wall | Tag::Door(_))
            };
            self.with_filter(QueryFilter::new().predicate(&walls), |qp| {
                qp.cast_ray(&ray, len, true)
            })
        };
        match hit {
            None => Sight::Clear,
            Some((h, _)) => match self
                .rapier
                .colliders
                .get(h)
                .map(|c| Tag::decode(c.user_data))
            {
                Some(Tag::Robot(i)) => Sight::Robot(RobotId(i)),
                _ => Sight::Wall,
            },
        }
    }

    /// The nearest wall or active robot whose surface is within `range` of this robot's
    /// surface, or `None`. Always `None` for a parked robot.
    pub fn nearest_obstacle(&self, id: RobotId, range: f32) -> Option<Obstacle> {
        if self.is_parked(id) || range.is_nan() || range < 0.0 {
            return None;
        }
        match self.params.queries {
            Queries::Rapier => self.bvh_nearest_obstacle(id, range),
            Queries::Grid => self.grid_nearest_obstacle(id, range),
        }
    }

    /// [`World::nearest_obstacle`] through rapier's BVH.
    fn bvh_nearest_obstacle(&self, id: RobotId, range: f32) -> Option<Obstacle> {
        let r = self.params.robot_radius;
        let c = self.position(id);
        let (h, proj) = self.with_query(Some(id), |qp| qp.project_point(c, r + range, false))?;
        let co = self.rapier.colliders.get(h)?;
        match Tag::decode(co.user_data) {
            Tag::Robot(j) => {
                let other = co.translation();
                let to = other - c;
                Some(Obstacle {
                    direction: unit_or_x(to),
                    gap: to.length() - 2.0 * r,
                    robot: Some(RobotId(j)),
                })
            }
            Tag::Wall | Tag::Door(_) => {
                let to = proj.point - c;
                let dist = to.length();
                let (direction, centre_dist) = if proj.is_inside {
                    (unit_or_x(-to), -dist)
                } else {
                    (unit_or_x(to), dist)
                };
                Some(Obstacle {
                    direction,
                    gap: centre_dist - r,
                    robot: None,
                })
            }
        }
        .filter(|o| o.gap <= range)
    }

    /// The active robot (other than `exclude`) whose centre is nearest to `point`, if its
    /// centre is within `radius` of `point`. Ties go to the lower id.
    pub fn robot_near(
        &self,
        point: Vec2,
        radius: f32,
        exclude: Option<RobotId>,
    ) -> Option<RobotId> {
        if radius.is_nan() || radius < 0.0 || !point.is_finite() {
            return None;
        }
        if self.params.queries == Queries::Grid {
            return self.grid_robot_near(point, radius, exclude);
        }
        let half = Vec2::splat(radius + self.params.robot_radius);
        let aabb = Aabb::new(point - half, point + half);
        self.with_query(exclude, |qp| {
            let mut best: Option<(f32, u32)> = None;
            for (_, co) in qp.intersect_aabb_conservative(aabb) {
                let Tag::Robot(j) = Tag::decode(co.user_data) else {
                    continue;
                };
                let d = co.translation().distance(point);
                if d <= radius && best.is_none_or(|(bd, bj)| d < bd || (d == bd && j < bj)) {
                    best = Some((d, j));
                }
            }
            best.map(|(_, j)| RobotId(j))
        })
    }

    /// Whether a robot disc at `pos` would overlap no wall and no active robot (other than
    /// `exclude`). Exact touching is treated as overlap.
    pub fn is_free(&self, pos: Vec2, exclude: Option<RobotId>) -> bool {
        if !pos.is_finite() {
            return false;
        }
        if self.params.queries == Queries::Grid {
            return self.grid_is_free(pos, exclude);
        }
        let ball = Ball::new(self.params.robot_radius);
        self.with_query(exclude, |qp| {
            qp.intersect_shape(Pose::from_translation(pos), &ball)
                .next()
                .is_none()
        })
    }

    /// How deep the robot's disc reaches into the nearest wall: `max(0, radius - distance from
    /// centre to that wall)`; 0 for a parked robot.
    pub fn wall_penetration(&self, id: RobotId) -> f32 {
        if self.is_parked(id) {
            return 0.0;
        }
        let r = self.params.robot_radius;
        let c = self.position(id);
        if self.params.queries == Queries::Grid {
            return self.grid_wall_penetration(c);
        }
        let walls_only = |_h: ColliderHandle, co: &Collider| Tag::decode(co.user_data) == Tag::Wall;
        let rp = &self.rapier;
        let qp = rp.broad_phase.as_query_pipeline(
            rp.narrow_phase.query_dispatcher(),
            &rp.bodies,
            &rp.colliders,
            QueryFilter::new().predicate(&walls_only),
        );
        match qp.project_point(c, r, false) {
            None => 0.0,
            Some((_, proj)) => {
                let dist = proj.point.distance(c);
                let centre_dist = if proj.is_inside { -dist } else { dist };
                (r - centre_dist).max(0.0)
            }
        }
    }
}
