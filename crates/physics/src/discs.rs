//! forage's own contact solver (`physics.contacts = "discs"`, and the walls of `"none"`).
//!
//! Contacts are paid for only where they can happen. At the start of a model step the grid gives
//! every robot's possible contacts: the robots and walls within one step's reach (two robots
//! closing head-on at the largest speed, plus a margin). A robot with none moves by its
//! velocity, one addition and no solver work. The others move in the world's substeps; after
//! each substep their overlaps are removed by position projection, robot pairs (equal masses:
//! each moves half the overlap along the line of centres) then walls (a wall moves the robot
//! the whole overlap). Discs are frictionless, so a blocked robot slides along what blocks it,
//! and a moving robot pushes a standing one as rapier's equal-mass contacts do. The pairs and
//! walls are visited in index order, so the result depends only on the state.

use crate::Vec2;
use crate::contacts::{MARGIN, PASSES, Scratch, TOUCH_OFF, TOUCH_ON, reach};
use crate::params::Contacts;
use crate::world::World;

impl World {
    /// One model step of forage's own solver.
    pub(crate) fn step_discs(&mut self) {
        let r = self.params.robot_radius;
        let substeps = self.params.substeps.max(1);
        let h = 1.0 / substeps as f32;
        // The reach follows the fastest robot of this step (a caller may exceed the speed the
        // world was built for).
        let fastest = self
            .robots
            .iter()
            .filter(|e| !e.parked)
            .map(|e| e.velocity.length())
            .fold(self.max_speed, f32::max);
        let pair_reach = reach(r, fastest);
        let wall_reach = r + fastest + MARGIN;
        let discs = self.params.contacts == Contacts::Discs;
        let mut s = std::mem::take(&mut self.scratch);
        s.pairs.clear();
        s.walls.clear();
        s.bound.clear();
        s.marked.clear();
        s.marked.resize(self.robots.len(), false);
        for (i, e) in self.robots.iter().enumerate() {
            if e.parked {
                continue;
            }
            let i = i as u32;
            let p = e.pos;
            let mut bound = false;
            let candidates = &mut s.walls;
            self.walls.for_each_within(p, wall_reach, |k, w| {
                if (w.door.is_none() || !e.crossing)
                    && !w.surely_beyond(p, wall_reach)
                    && w.signed_distance(p).0 < wall_reach
                {
                    candidates.push((i, k));
                    bound = true;
                }
            });
            if discs {
                let span = Vec2::splat(pair_reach);
                let robots = &self.robots;
                let pairs = &mut s.pairs;
                let first = pairs.len();
                // Each pair once: from its lower robot.
                self.grid.for_each_near(p - span, p + span, |j| {
                    if j > i && robots[j as usize].pos.distance_squared(p) < pair_reach * pair_reach
                    {
                        pairs.push((i, j));
                    }
                });
                // Pairs come by lower robot, ascending: sorting each robot's run sorts them all.
                pairs[first..].sort_unstable();
                for &(_, j) in &pairs[first..] {
                    s.marked[j as usize] = true;
                }
                bound |= pairs.len() > first;
            }
            if bound {
                s.marked[i as usize] = true;
            }
        }
        // A robot in a pair is bound too (its partner found it). Free robots: one move, no
        // solver work; the bound ones are listed in ascending order.
        for (i, e) in self.robots.iter_mut().enumerate() {
            if s.marked[i] {
                s.bound.push(i as u32);
            } else if !e.parked {
                e.pos += e.velocity;
            }
        }
        // Bound robots: substeps with projection.
        let min_gap = 2.0 * r;
        for _ in 0..substeps {
            for &i in &s.bound {
                let e = &mut self.robots[i as usize];
                e.pos += e.velocity * h;
            }
            for _ in 0..PASSES {
                for &(a, b) in &s.pairs {
                    let (pa, pb) = (self.robots[a as usize].pos, self.robots[b as usize].pos);
                    let d = pb - pa;
                    let len = d.length();
                    if len >= min_gap {
                        continue;
                    }
                    // Coincident centres separate along +x (the lower index to the left).
                    let n = if len > 1e-9 { d / len } else { Vec2::X };
                    let shift = n * (0.5 * (min_gap - len));
                    self.robots[a as usize].pos = pa - shift;
                    self.robots[b as usize].pos = pb + shift;
                }
                for &(i, k) in &s.walls {
                    let e = &mut self.robots[i as usize];
                    e.pos = self.walls.walls[k as usize].push_out(e.pos, r);
                }
            }
        }
        self.rebuild_grid();
        if discs {
            self.count_touches(&mut s);
        }
        self.scratch = s;
    }

    /// Counts the pairs that began touching this step (gap <= [`TOUCH_ON`], re-armed once the
    /// gap exceeds [`TOUCH_OFF`]). A pair touching at the step's start was within reach, so the
    /// candidate pairs hold every pair that can still touch.
    fn count_touches(&mut self, s: &mut Scratch) {
        let r2 = 2.0 * self.params.robot_radius;
        s.next_touching.clear();
        for &(a, b) in &s.pairs {
            let d = self.robots[a as usize]
                .pos
                .distance(self.robots[b as usize].pos);
            let was = s.touching.binary_search(&(a, b)).is_ok();
            if d <= r2 + TOUCH_ON {
                if !was {
                    self.contacts_started += 1;
                }
                s.next_touching.push((a, b));
            } else if was && d <= r2 + TOUCH_OFF {
                s.next_touching.push((a, b));
            }
        }
        std::mem::swap(&mut s.touching, &mut s.next_touching);
    }
}
