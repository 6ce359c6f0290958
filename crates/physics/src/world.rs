//! The physics world: rapier state, robot table, construction and the model step.

use rapier2d::prelude::*;

use crate::Vec2;
use crate::arena::{WallRect, insert_walls};
use crate::contacts::{ContactEvents, NearPair, Scratch, TOUCH_OFF, TOUCH_ON, reach};
use crate::grid::{Frame, RobotGrid, WallGrid};
use crate::params::{Contacts, PhysicsParams, Queries};
use crate::robot::{Body, RobotEntry, RobotId, Tag};
use crate::shapes::Wall;

/// The rapier2d world of one simulation: static walls plus robot discs.
///
/// All methods taking a [`RobotId`] panic if the id was not returned by this world's
/// [`World::add_robot`] (ids are dense indices, so this is a caller bug, not an input error).
pub struct World {
    /// Rapier state.
    pub(crate) rapier: PhysicsWorld,
    /// Robot table indexed by [`RobotId`].
    pub(crate) robots: Vec<RobotEntry>,
    /// Each robot's rapier body, by [`RobotId`], under `contacts = "rapier"` only: rapier steps
    /// nothing else, and under the other solvers the grids answer every query, so a robot has
    /// no body to keep in step (empty then).
    pub(crate) bodies: Vec<Body>,
    /// Parameters as given (substeps clamped to >= 1).
    pub(crate) params: PhysicsParams,
    /// Collision event sink (reused buffer).
    events: ContactEvents,
    /// Robot pairs with an active rapier contact, sorted by `(a, b)`.
    pub(crate) near: Vec<NearPair>,
    /// Cumulative robot-robot touch starts.
    pub(crate) contacts_started: u64,
    /// Active robots by cell (current whenever `queries` is `Grid`, the only reader).
    pub(crate) grid: RobotGrid,
    /// Walls and doors by cell.
    pub(crate) walls: WallGrid,
    /// The same by coarse cells, for lines of sight up to [`SIGHT_CELL`] long.
    pub(crate) sight_walls: WallGrid,
    /// The largest commanded speed the world was built for (m per model step).
    pub(crate) max_speed: f32,
    /// Buffers of forage's own solver, reused across steps.
    pub(crate) scratch: Scratch,
}

impl World {
    /// Builds a world with the given static walls. `max_speed_per_step` (m per model step) sizes
    /// the contact prediction distance; `params.substeps` should come from
    /// [`PhysicsParams::substeps_for`] (0 is treated as 1).
    pub fn new(walls: &[WallRect], params: PhysicsParams, max_speed_per_step: f32) -> World {
        let mut params = params;
        params.substeps = params.substeps.max(1);
        if params.contacts != Contacts::Rapier {
            // Rapier's BVH follows the robots only when rapier steps them.
            params.queries = Queries::Grid;
        }
        let mut rapier = PhysicsWorld::new();
        rapier.gravity = Vec2::ZERO;
        rapier.broad_phase = rapier2d::geometry::BroadPhaseBvh::with_optimization_strategy(
            rapier2d::geometry::BvhOptimizationStrategy::None,
        );
        rapier.integration_parameters = params.integration_parameters(max_speed_per_step);
        insert_walls(&mut rapier, walls);
        let max_speed = if max_speed_per_step.is_finite() {
            max_speed_per_step.abs()
        } else {
            0.0
        };
        let boxes: Vec<Wall> = walls.iter().map(|w| Wall::new(w, None)).collect();
        let frame = arena_frame(&boxes, params.robot_radius, max_speed);
        let coarse = Frame::new(frame.min(), frame.max(), SIGHT_CELL);
        World {
            rapier,
            robots: Vec::new(),
            bodies: Vec::new(),
            events: ContactEvents::default(),
            near: Vec::new(),
            contacts_started: 0,
            grid: RobotGrid::new(frame.clone()),
            sight_walls: WallGrid::new(coarse, boxes.clone()),
            walls: WallGrid::new(frame, boxes),
            max_speed,
            scratch: Scratch::default(),
            params,
        }
    }

    /// Adds an active robot disc at `pos` (no overlap check) and returns its id.
    pub fn add_robot(&mut self, pos: Vec2) -> RobotId {
        let id = RobotId(self.robots.len() as u32);
        self.robots.push(RobotEntry {
            pos,
            velocity: Vec2::ZERO,
            parked: false,
            crossing: false,
        });
        self.grid.place(id.0, pos);
        if self.params.contacts != Contacts::Rapier {
            return id;
        }
        let body = RigidBodyBuilder::dynamic()
            .translation(pos)
            .lock_rotations()
            // Speeds are a few cm per time unit, below rapier's sleep threshold.
            .can_sleep(false)
            .build();
        let collider = ColliderBuilder::ball(self.params.robot_radius)
            .friction(0.0)
            .restitution(0.0)
            .user_data(Tag::Robot(id.0).encode())
            .active_events(ActiveEvents::COLLISION_EVENTS)
            .build();
        let (body, collider) = self.rapier.insert(body, collider);
        self.bodies.push(Body { body, collider });
        // Make the new disc visible to queries before the next step.
        self.refresh_query_aabb(id);
        id
    }

    /// Number of robots ever added (parked ones included).
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Current centre of the robot (parked robots keep their last position).
    #[inline]
    pub fn position(&self, id: RobotId) -> Vec2 {
        self.robots[id.index()].pos
    }

    /// Sets the commanded velocity (m per model step); it is held until changed.
    /// Ignored (kept zero) while the robot is parked; non-finite values are treated as zero.
    #[inline]
    pub fn set_velocity(&mut self, id: RobotId, v: Vec2) {
        let entry = &mut self.robots[id.index()];
        if !entry.parked {
            entry.velocity = if v.is_finite() { v } else { Vec2::ZERO };
        }
    }

    /// Physics substeps per model step.
    pub fn substeps(&self) -> u32 {
        self.params.substeps
    }

    /// The parameters this world was built with.
    pub fn params(&self) -> &PhysicsParams {
        &self.params
    }

    /// Cumulative number of robot-robot contact starts: two active robots' discs begin
    /// touching (surface gap <= 0.5 mm, re-armed once they separate by more than 2 mm).
    pub fn contacts_started(&self) -> u64 {
        self.contacts_started
    }

    /// Advances one model step (all substeps).
    pub fn step(&mut self) {
        match self.params.contacts {
            Contacts::Rapier => {
                for _ in 0..self.params.pipeline_steps() {
                    self.apply_velocities();
                    self.rapier.step_with_events(&(), &self.events);
                    self.events.drain_into(&mut self.near);
                }
                self.follow_rapier();
                self.update_touching();
            }
            Contacts::Discs | Contacts::None => {
                self.step_discs();
            }
        }
    }

    /// Copies the bodies' positions (rapier stepped them) into the robot table, and into the
    /// grid when the grid answers the queries (under rapier's BVH nothing reads it).
    fn follow_rapier(&mut self) {
        for (entry, b) in self.robots.iter_mut().zip(&self.bodies) {
            if !entry.parked {
                entry.pos = self.rapier.bodies[b.body].translation();
            }
        }
        if self.params.queries == Queries::Grid {
            self.rebuild_grid();
        }
    }

    /// Lists every active robot in the grid at its position.
    pub(crate) fn rebuild_grid(&mut self) {
        let active = self.robots.iter().enumerate().filter(|(_, e)| !e.parked);
        self.grid.rebuild(active.map(|(i, e)| (i as u32, e.pos)));
    }

    /// Writes the commanded velocities (m per model step) into the bodies as rapier
    /// velocities (m per unit time, where one model step is one time unit).
    fn apply_velocities(&mut self) {
        for (entry, b) in self.robots.iter().zip(&self.bodies) {
            if entry.parked {
                continue;
            }
            let rb = &mut self.rapier.bodies[b.body];
            if rb.linvel() != entry.velocity {
                rb.set_linvel(entry.velocity, true);
            }
        }
    }

    /// Re-evaluates which near pairs touch and counts new touches.
    fn update_touching(&mut self) {
        let limit_on = 2.0 * self.params.robot_radius + TOUCH_ON;
        let limit_off = 2.0 * self.params.robot_radius + TOUCH_OFF;
        for pair in &mut self.near {
            let pa = self.robots[pair.a as usize].pos;
            let pb = self.robots[pair.b as usize].pos;
            let d = pa.distance(pb);
            if !pair.touching && d <= limit_on {
                pair.touching = true;
                self.contacts_started += 1;
            } else if pair.touching && d > limit_off {
                pair.touching = false;
            }
        }
    }

    /// Moves the robot's collider and its broad-phase leaf to the body's current pose, so scene
    /// queries see a teleported or unparked robot before the next step. No-op for parked robots
    /// (their collider leaves the broad phase at the next step) and robots without a body.
    pub(crate) fn refresh_query_aabb(&mut self, id: RobotId) {
        let Some(&b) = self.bodies.get(id.index()) else {
            return;
        };
        if self.robots[id.index()].parked {
            return;
        }
        let pose = *self.rapier.bodies[b.body].position();
        let Some(co) = self.rapier.colliders.get_mut(b.collider) else {
            return;
        };
        co.set_position(pose);
        let aabb =
            co.compute_broad_phase_aabb(&self.rapier.integration_parameters, &self.rapier.bodies);
        self.rapier
            .broad_phase
            .set_aabb(&self.rapier.integration_parameters, b.collider, aabb);
    }
}

/// The cell side of the coarse wall grid of the line-of-sight queries (m): a ray up to this
/// long meets only walls listed around its origin's cell.
const SIGHT_CELL: f32 = 0.5;

/// The grid cells over the walls' extent (padded by a step's reach), each as large as the
/// reach of two robots closing head-on in one step, so that a robot's possible contacts are in
/// the 3 x 3 cells around it.
fn arena_frame(walls: &[Wall], radius: f32, max_speed: f32) -> Frame {
    let cell = reach(radius, max_speed).max(2.0 * radius);
    let (mut min, mut max) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    for w in walls {
        min = min.min(w.min);
        max = max.max(w.max);
    }
    if walls.is_empty() || !(min.is_finite() && max.is_finite()) {
        (min, max) = (Vec2::splat(-1.0), Vec2::splat(1.0));
    }
    Frame::new(min - Vec2::splat(cell), max + Vec2::splat(cell), cell)
}
