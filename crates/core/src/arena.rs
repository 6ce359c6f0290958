//! The arena family of MODEL.md §2.1: two regions, a separating wall with caches, TAMs on the
//! outer walls, path entrances with landmarks; built from the scenario and the team size.
//!
//! Geometry (x to the right, y up): the source region is x in [0, D], the nest region
//! x in [D + w, 2D + w], both y in [0, H]. TAMs are flush with the walls: a robot enters one by
//! reaching the entrance spot in front of it and is then inside the booth (out of the physics
//! world) until it leaves through the same spot. The path is a corridor outside the regions
//! (below them, and above them too for entrances on the top wall under
//! `arena.entrance_layout = "spread"`); a robot on it is likewise out of the physics world and
//! travels for a fixed time.

use forage_physics::{Vec2, WallRect};

use crate::RobotId;
use crate::error::CoreError;
use crate::scenario::{EntranceLayout, Scenario};

mod doors;
pub use doors::{Door, Hallway};

/// Which region (room) an element or robot is in, by index into the arena's regions: the
/// partition arena has two ([`Region::SOURCE`], [`Region::NEST`]), the allocation arena three
/// rooms. Its name is [`Arena::region_names`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Region(pub u16);

impl Region {
    /// Task partitioning: the blue region with the sources (and the caches' receiver sides).
    pub const SOURCE: Region = Region(0);
    /// Task partitioning: the red region with the nests (and the caches' deliverer sides).
    pub const NEST: Region = Region(1);

    /// Task partitioning: the other region of the same tile (source 2t and nest 2t + 1).
    pub fn other(self) -> Region {
        Region(self.0 ^ 1)
    }
    /// Task partitioning: whether this is a source region (of any tile).
    pub fn is_source(self) -> bool {
        self.0.is_multiple_of(2)
    }
    /// Task partitioning: 0 for a source region, 1 for a nest region (the index into an
    /// entrance's two sides).
    pub fn side(self) -> usize {
        usize::from(self.0 % 2)
    }
    /// The region's index (0 for the source region, 1 for the nest region; a room's number).
    pub fn index(self) -> usize {
        usize::from(self.0)
    }
}

/// What an element is, as a robot sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ElementKind {
    /// A source TAM (pick an object).
    Source,
    /// A nest TAM (drop an object: a delivery).
    Nest,
    /// The receiver side of a cache (drop an object).
    CacheReceiver,
    /// The deliverer side of a cache (pick an object).
    CacheDeliverer,
    /// The cyan landmark at a path entrance.
    Landmark,
    /// The lit switch beside a door (task allocation), one on each side of each hallway.
    DoorSwitch,
}

impl ElementKind {
    /// Elements where a carrying robot leaves its object.
    pub fn is_drop(self) -> bool {
        matches!(self, ElementKind::Nest | ElementKind::CacheReceiver)
    }
    /// Elements where an empty robot takes an object.
    pub fn is_pick(self) -> bool {
        matches!(self, ElementKind::Source | ElementKind::CacheDeliverer)
    }
}

/// A thing a robot can see and reach: a TAM side or a landmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    /// What it is.
    pub kind: ElementKind,
    /// The region it is in.
    pub region: Region,
    /// Where a robot's centre must be to enter it (the entrance spot).
    pub spot: Vec2,
    /// The point a robot looks at (on the wall face or the floor).
    pub view_point: Vec2,
    /// Unit vector pointing from the element into its region.
    pub outward: Vec2,
    /// Index of its TAM (source, nest or cache index), of its path entrance, or of its door.
    pub index: usize,
}

/// The wall a path entrance opens in (both regions' openings of one entrance are in the same
/// wall, mirrored about the separating wall).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntranceWall {
    /// The bottom wall (y = 0): the corridor runs below the regions.
    Bottom,
    /// The top wall (y = H): the corridor runs above the regions.
    Top,
}

/// One path entrance pair: the source region's landmark leads to the exit spot of the nest
/// region, and the nest region's landmark leads to the source region's exit spot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entrance {
    /// Element index of the landmark in each region (by `Region::index`).
    pub landmark: [usize; 2],
    /// Where a robot leaves the path in each region (beside that region's landmark, on the
    /// same wall).
    pub exit_spot: [Vec2; 2],
    /// The wall both openings are in.
    pub wall: EntranceWall,
}

/// The built arena for one team size.
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Static walls.
    pub walls: Vec<WallRect>,
    /// Every element; indices are stable.
    pub elements: Vec<Element>,
    /// Element indices per region (by `Region::index`), for sensing.
    pub by_region: Vec<Vec<usize>>,
    /// Each region's name (`Source`, `Nest`; the rooms' floor colours).
    pub region_names: Vec<String>,
    /// Element index of each source TAM.
    pub sources: Vec<usize>,
    /// Element index of each nest TAM.
    pub nests: Vec<usize>,
    /// Element indices of each cache (receiver, deliverer).
    pub caches: Vec<(usize, usize)>,
    /// The path entrances.
    pub entrances: Vec<Entrance>,
    /// Region bounds (x0, x1, y0, y1) by `Region::index`.
    pub bounds: Vec<(f32, f32, f32, f32)>,
    /// Steps a robot spends travelling the path.
    pub path_steps: u64,
    /// Task allocation: the doors, two per hallway (empty for task partitioning).
    pub doors: Vec<Door>,
    /// Task allocation: the hallways between the rooms.
    pub hallways: Vec<Hallway>,
}

/// Number of sources (= nests), caches and path entrances per region for n robots (MODEL.md §2.1).
pub fn counts(scenario: &Scenario, n: u32) -> (u32, u32, u32) {
    let half = n.div_ceil(2).max(1);
    let sources = if scenario.arena.sources > 0 {
        scenario.arena.sources
    } else {
        half
    };
    let caches = if scenario.arena.caches > 0 {
        scenario.arena.caches
    } else {
        (half.saturating_sub(1)).max(1)
    };
    let per = scenario.arena.robots_per_entrance;
    // MODEL.md §2.1: ceil(n/10) entrances per region, n the team size.
    let entrances = if per == 0 { 1 } else { n.max(1).div_ceil(per) };
    (sources, caches, entrances)
}

/// Room kept between the last exit lane and the separating wall (its caches), metres.
const SEPARATING_WALL_MARGIN: f64 = 0.1;

/// Where each path entrance opens: its distance from the region's outer wall along the wall
/// it is in, by entrance index (MODEL.md §2.1; `arena.entrance_layout`).
///
/// `bottom`: every entrance on the bottom wall, `entrance_spacing` apart, closer when more of
/// them must fit before the separating wall. `spread`: entrances alternate bottom (0, 2, ...)
/// and top (1, 3, ...), each wall's `spread_spacing` apart; a scenario error (naming the keys)
/// when they do not fit, never a narrower spacing. One entrance is the `bottom` one under both.
fn entrance_places(
    scenario: &Scenario,
    n: u32,
    ne: u32,
    h: f64,
) -> Result<Vec<(f64, EntranceWall)>, CoreError> {
    let a = &scenario.arena;
    let d = a.region_depth;
    match a.entrance_layout {
        EntranceLayout::Bottom => {
            let room =
                (d - a.entrance_offset - a.exit_lane_offset - SEPARATING_WALL_MARGIN).max(0.0);
            let spacing = if ne > 1 {
                a.entrance_spacing.min(room / f64::from(ne - 1))
            } else {
                0.0
            };
            Ok((0..ne)
                .map(|j| {
                    (
                        a.entrance_offset + f64::from(j) * spacing,
                        EntranceWall::Bottom,
                    )
                })
                .collect())
        }
        EntranceLayout::Spread if ne <= 1 => Ok(vec![(a.entrance_offset, EntranceWall::Bottom)]),
        EntranceLayout::Spread => {
            let s = a.spread_spacing;
            let src = if scenario.source.is_empty() {
                scenario.name.as_str()
            } else {
                scenario.source.as_str()
            };
            let head = format!(
                "= \"spread\": {n} robots have {ne} path entrances per region \
                 (arena.robots_per_entrance = {})",
                a.robots_per_entrance
            );
            // The bottom wall holds the even entrances, ceil(ne/2) of them.
            let per_wall = ne.div_ceil(2);
            let last_exit = a.entrance_offset + f64::from(per_wall - 1) * s + a.exit_lane_offset;
            let limit = d - SEPARATING_WALL_MARGIN;
            if last_exit > limit {
                let fit = ((limit - a.entrance_offset - a.exit_lane_offset) / s)
                    .floor()
                    .max(0.0) as u32
                    + 1;
                return Err(CoreError::scenario(
                    src,
                    "arena.entrance_layout",
                    format!(
                        "{head}: {per_wall} on the bottom wall {s} m apart \
                         (arena.spread_spacing) from {} m (arena.entrance_offset) put the last \
                         exit lane at {last_exit:.2} m, past the {limit:.2} m a {d} m deep \
                         region allows",
                        a.entrance_offset,
                    ),
                    vec![format!(
                        "at most {} entrances per region here (a larger \
                         arena.robots_per_entrance), a smaller arena.spread_spacing or \
                         arena.entrance_offset, or arena.entrance_layout = \"bottom\"",
                        2 * fit
                    )],
                ));
            }
            let across = h - 2.0 * (scenario.robot.radius + LANDMARK_GAP);
            if across < s {
                return Err(CoreError::scenario(
                    src,
                    "arena.entrance_layout",
                    format!(
                        "{head}: the regions are {h} m tall, so a bottom and a top landmark \
                         would be {across:.2} m apart, less than arena.spread_spacing = {s} m"
                    ),
                    vec![
                        "a smaller arena.spread_spacing, one entrance per region, or \
                         arena.entrance_layout = \"bottom\""
                            .to_string(),
                    ],
                ));
            }
            Ok((0..ne)
                .map(|j| {
                    let wall = if j % 2 == 0 {
                        EntranceWall::Bottom
                    } else {
                        EntranceWall::Top
                    };
                    (a.entrance_offset + f64::from(j / 2) * s, wall)
                })
                .collect())
        }
    }
}

/// Distance between a robot's surface and the wall face when it stands at a TAM or landmark spot.
pub(crate) const LANDMARK_GAP: f64 = 0.004;

pub(crate) fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x as f32, y as f32)
}

pub(crate) fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> WallRect {
    WallRect {
        center: v((x0 + x1) / 2.0, (y0 + y1) / 2.0),
        half_extents: v((x1 - x0) / 2.0, (y1 - y0) / 2.0),
    }
}

impl Arena {
    /// Builds the task-partitioning arena of `scenario` for a team of `n` robots (one arena,
    /// or `arena.tile_robots` tiles of it).
    pub fn build_partition(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
        let k = scenario.arena.tile_robots;
        if k == 0 {
            return Arena::build_one(scenario, n);
        }
        let tile = Arena::build_one(scenario, k)?;
        Ok(tile.tiled(n.div_ceil(k) as usize, scenario.arena.tile_gap as f32))
    }

    /// The tile robot `robot` of a team of `n` belongs to (0 for a single arena), and the
    /// robots of that tile.
    pub fn tile_of(scenario: &Scenario, n: u32, robot: RobotId) -> (u32, u32) {
        let i = u32::from(robot);
        match scenario.arena.tile_robots {
            0 => (0, n),
            k => (i / k, k.min(n - (i / k) * k)),
        }
    }

    /// `count` copies of this (single) arena in rows of ceil(sqrt(count)), `gap` apart: tile
    /// t's regions are 2t (source) and 2t + 1 (nest), its TAMs and entrances numbered after
    /// those of the tiles before it.
    fn tiled(self, count: usize, gap: f32) -> Arena {
        if count <= 1 {
            return self;
        }
        let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
        for w in &self.walls {
            lo = lo.min(w.center - w.half_extents.abs());
            hi = hi.max(w.center + w.half_extents.abs());
        }
        let pitch = hi - lo + Vec2::splat(gap);
        let cols = (count as f64).sqrt().ceil() as usize;
        let (ne, ns, nn, nc) = (
            self.elements.len(),
            self.sources.len(),
            self.nests.len(),
            self.caches.len(),
        );
        let mut out = Arena {
            walls: Vec::with_capacity(self.walls.len() * count),
            elements: Vec::with_capacity(ne * count),
            by_region: Vec::new(),
            sources: Vec::with_capacity(ns * count),
            nests: Vec::with_capacity(nn * count),
            caches: Vec::with_capacity(nc * count),
            entrances: Vec::with_capacity(self.entrances.len() * count),
            bounds: Vec::with_capacity(2 * count),
            region_names: Vec::with_capacity(2 * count),
            path_steps: self.path_steps,
            doors: Vec::new(),
            hallways: Vec::new(),
        };
        for t in 0..count {
            let off = Vec2::new((t % cols) as f32 * pitch.x, (t / cols) as f32 * pitch.y);
            let base = t * ne;
            out.walls.extend(self.walls.iter().map(|w| WallRect {
                center: w.center + off,
                half_extents: w.half_extents,
            }));
            for e in &self.elements {
                let index = e.index
                    + t * match e.kind {
                        ElementKind::Source => ns,
                        ElementKind::Nest => nn,
                        ElementKind::CacheReceiver | ElementKind::CacheDeliverer => nc,
                        ElementKind::Landmark | ElementKind::DoorSwitch => self.entrances.len(),
                    };
                out.elements.push(Element {
                    region: Region(e.region.0 + 2 * t as u16),
                    spot: e.spot + off,
                    view_point: e.view_point + off,
                    index,
                    ..*e
                });
            }
            out.sources.extend(self.sources.iter().map(|&e| e + base));
            out.nests.extend(self.nests.iter().map(|&e| e + base));
            out.caches
                .extend(self.caches.iter().map(|&(a, b)| (a + base, b + base)));
            out.entrances
                .extend(self.entrances.iter().map(|en| Entrance {
                    landmark: [en.landmark[0] + base, en.landmark[1] + base],
                    exit_spot: [en.exit_spot[0] + off, en.exit_spot[1] + off],
                    wall: en.wall,
                }));
            out.bounds.extend(
                self.bounds
                    .iter()
                    .map(|&(x0, x1, y0, y1)| (x0 + off.x, x1 + off.x, y0 + off.y, y1 + off.y)),
            );
            out.region_names
                .extend(self.region_names.iter().map(|n| format!("{n} {t}")));
        }
        out.by_region = group_by_region(&out.elements, 2 * count);
        out
    }

    /// One partition arena built for `n` robots.
    fn build_one(scenario: &Scenario, n: u32) -> Result<Arena, CoreError> {
        let a = &scenario.arena;
        let r = scenario.robot.radius;
        let gap = LANDMARK_GAP;
        let (ns, nc, ne) = counts(scenario, n);
        let d = a.region_depth;
        let w = a.wall_thickness;
        let h = (a.height_per_source * f64::from(ns)).max(0.5);
        let x_right = 2.0 * d + w;
        let walls = vec![
            rect(-w, -w, x_right + w, 0.0),     // bottom
            rect(-w, h, x_right + w, h + w),    // top
            rect(-w, 0.0, 0.0, h),              // left (sources)
            rect(x_right, 0.0, x_right + w, h), // right (nests)
            rect(d, 0.0, d + w, h),             // separating wall (caches)
        ];
        let mut elements = Vec::new();
        let mut sources = Vec::new();
        let mut nests = Vec::new();
        let mut caches = Vec::new();
        for i in 0..ns {
            let y = (f64::from(i) + 0.5) * h / f64::from(ns);
            sources.push(elements.len());
            elements.push(Element {
                kind: ElementKind::Source,
                region: Region::SOURCE,
                spot: v(r + gap, y),
                view_point: v(0.002, y),
                outward: v(1.0, 0.0),
                index: i as usize,
            });
            nests.push(elements.len());
            elements.push(Element {
                kind: ElementKind::Nest,
                region: Region::NEST,
                spot: v(x_right - r - gap, y),
                view_point: v(x_right - 0.002, y),
                outward: v(-1.0, 0.0),
                index: i as usize,
            });
        }
        for c in 0..nc {
            let y = (f64::from(c) + 0.5) * h / f64::from(nc);
            let rx = elements.len();
            elements.push(Element {
                kind: ElementKind::CacheReceiver,
                region: Region::SOURCE,
                spot: v(d - r - gap, y),
                view_point: v(d - 0.002, y),
                outward: v(-1.0, 0.0),
                index: c as usize,
            });
            let dx = elements.len();
            elements.push(Element {
                kind: ElementKind::CacheDeliverer,
                region: Region::NEST,
                spot: v(d + w + r + gap, y),
                view_point: v(d + w + 0.002, y),
                outward: v(1.0, 0.0),
                index: c as usize,
            });
            caches.push((rx, dx));
        }
        let mut entrances = Vec::new();
        for (j, (off, wall)) in entrance_places(scenario, n, ne, h)?.into_iter().enumerate() {
            let xs = off;
            let xn = x_right - off;
            // Spot, view point and exit lane heights, and the way into the region.
            let (y_spot, y_view, y_exit, outward) = match wall {
                EntranceWall::Bottom => (r + gap, 0.01, r + gap + 0.01, v(0.0, 1.0)),
                EntranceWall::Top => (h - r - gap, h - 0.01, h - r - gap - 0.01, v(0.0, -1.0)),
            };
            let ls = elements.len();
            elements.push(Element {
                kind: ElementKind::Landmark,
                region: Region::SOURCE,
                spot: v(xs, y_spot),
                view_point: v(xs, y_view),
                outward,
                index: j,
            });
            let ln = elements.len();
            elements.push(Element {
                kind: ElementKind::Landmark,
                region: Region::NEST,
                spot: v(xn, y_spot),
                view_point: v(xn, y_view),
                outward,
                index: j,
            });
            entrances.push(Entrance {
                landmark: [ls, ln],
                exit_spot: [
                    v(xs + a.exit_lane_offset, y_exit),
                    v(xn - a.exit_lane_offset, y_exit),
                ],
                wall,
            });
        }
        let by_region = group_by_region(&elements, 2);
        let path_speed = scenario.robot.speed * scenario.path.speed_factor;
        let path_steps = (scenario.path.length / path_speed).ceil().max(1.0) as u64;
        Ok(Arena {
            walls,
            elements,
            by_region,
            sources,
            nests,
            caches,
            entrances,
            bounds: vec![
                (0.0, d as f32, 0.0, h as f32),
                ((d + w) as f32, x_right as f32, 0.0, h as f32),
            ],
            region_names: vec!["Source".into(), "Nest".into()],
            path_steps,
            doors: Vec::new(),
            hallways: Vec::new(),
        })
    }

    /// The region containing point `p`, if any.
    pub fn region_of(&self, p: Vec2) -> Option<Region> {
        self.bounds
            .iter()
            .position(|&(x0, x1, y0, y1)| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1)
            .map(|i| Region(i as u16))
    }

    /// Whether `p` is inside the arena's regions, allowing `slack` metres outside.
    pub fn contains(&self, p: Vec2, slack: f32) -> bool {
        self.bounds.iter().any(|&(x0, x1, y0, y1)| {
            p.x >= x0 - slack && p.x <= x1 + slack && p.y >= y0 - slack && p.y <= y1 + slack
        })
    }

    /// The entrance whose landmark is element `landmark`, and its region.
    pub fn entrance_of_landmark(&self, landmark: usize) -> Option<(usize, Region)> {
        let el = self.elements.get(landmark)?;
        let j = el.index;
        (el.kind == ElementKind::Landmark && self.entrances.get(j)?.landmark.contains(&landmark))
            .then_some((j, el.region))
    }
}

/// Element indices per region, for `regions` regions.
pub(crate) fn group_by_region(elements: &[Element], regions: usize) -> Vec<Vec<usize>> {
    let mut by_region = vec![Vec::new(); regions];
    for (i, e) in elements.iter().enumerate() {
        by_region[e.region.index()].push(i);
    }
    by_region
}

#[cfg(test)]
mod tests;
