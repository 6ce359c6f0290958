//! The task-allocation arena (MODEL.md §3.1, §3.3 "Doors"): three square rooms joined pairwise
//! by straight two-lane hallways, a door at each end of each hallway and a lit switch beside
//! each door, the rooms' sources and nests flush with the walls given in the scenario.
//!
//! Layout (S = `allocation.room_side`, L = `allocation.hallway_length`): room 0 is
//! [0, S] x [0, S], room 1 is [S + L, 2S + L] x [0, S], room 2 is [(S + L)/2, (3S + L)/2] x
//! [S + L, 2S + L]. The 0-1 hallway is horizontal at mid height; the 0-2 and 1-2 hallways are
//! vertical, centred in the x-overlap of the rooms they join. Every wall is axis-aligned.

use forage_physics::{Vec2, WallRect};

use crate::arena::{
    Arena, Door, Element, ElementKind, Hallway, LANDMARK_GAP, Region, group_by_region, rect, v,
};
use crate::scenario::{RoomWall, Scenario};

/// The rooms' interior bounds (x0, x1, y0, y1).
fn room_bounds(s: f64, l: f64) -> [(f64, f64, f64, f64); 3] {
    let x2 = (s + l) / 2.0;
    [
        (0.0, s, 0.0, s),
        (s + l, 2.0 * s + l, 0.0, s),
        (x2, x2 + s, s + l, 2.0 * s + l),
    ]
}

/// One door of the layout before its switch is placed: room, wall, position along the wall
/// (x for horizontal walls, y for vertical ones), and the side the switch goes (+1 / -1 along
/// the wall).
struct DoorPlace {
    room: usize,
    wall: RoomWall,
    at: f64,
    switch_side: f64,
}

/// Builds the allocation arena of `scenario`.
pub(crate) fn build(scenario: &Scenario) -> Arena {
    let al = &scenario.allocation;
    let (s, l, hw) = (al.room_side, al.hallway_length, al.hallway_width);
    let t = scenario.arena.wall_thickness;
    let r = scenario.robot.radius;
    let rooms = room_bounds(s, l);
    let c02 = (3.0 * s + l) / 4.0;
    let c12 = (5.0 * s + 3.0 * l) / 4.0;
    // Hallways 0-1, 0-2, 1-2; each end: (room, wall, position along the wall, switch side:
    // toward the room's inside).
    let places: [[DoorPlace; 2]; 3] = [
        [
            DoorPlace {
                room: 0,
                wall: RoomWall::Right,
                at: s / 2.0,
                switch_side: -1.0,
            },
            DoorPlace {
                room: 1,
                wall: RoomWall::Left,
                at: s / 2.0,
                switch_side: -1.0,
            },
        ],
        [
            DoorPlace {
                room: 0,
                wall: RoomWall::Top,
                at: c02,
                switch_side: -1.0,
            },
            DoorPlace {
                room: 2,
                wall: RoomWall::Bottom,
                at: c02,
                switch_side: 1.0,
            },
        ],
        [
            DoorPlace {
                room: 1,
                wall: RoomWall::Top,
                at: c12,
                switch_side: 1.0,
            },
            DoorPlace {
                room: 2,
                wall: RoomWall::Bottom,
                at: c12,
                switch_side: -1.0,
            },
        ],
    ];
    let mut walls = Vec::new();
    // Each room's four walls, with a gap (filled by a door) per door in it.
    for (i, &(x0, x1, y0, y1)) in rooms.iter().enumerate() {
        for wall in [
            RoomWall::Left,
            RoomWall::Right,
            RoomWall::Bottom,
            RoomWall::Top,
        ] {
            let gaps: Vec<f64> = places
                .iter()
                .flatten()
                .filter(|p| p.room == i && p.wall == wall)
                .map(|p| p.at)
                .collect();
            let (lo, hi) = match wall {
                RoomWall::Left | RoomWall::Right => (y0 - t, y1 + t),
                RoomWall::Bottom | RoomWall::Top => (x0 - t, x1 + t),
            };
            let mut cuts = vec![lo];
            for g in gaps {
                cuts.push(g - hw / 2.0);
                cuts.push(g + hw / 2.0);
            }
            cuts.push(hi);
            for piece in cuts.chunks(2) {
                let (a, b) = (piece[0], piece[1]);
                walls.push(match wall {
                    RoomWall::Left => rect(x0 - t, a, x0, b),
                    RoomWall::Right => rect(x1, a, x1 + t, b),
                    RoomWall::Bottom => rect(a, y0 - t, b, y0),
                    RoomWall::Top => rect(a, y1, b, y1 + t),
                });
            }
        }
    }
    let mut elements = Vec::new();
    let mut sources = Vec::new();
    let mut nests = Vec::new();
    // TAMs: evenly along their wall between its two `tam_margin` ends, flush with it.
    for (i, &(x0, x1, y0, y1)) in rooms.iter().enumerate() {
        let room = Region(i as u16);
        for (kind, wall, count, list) in [
            (
                ElementKind::Source,
                al.source_walls[i],
                al.sources,
                &mut sources,
            ),
            (ElementKind::Nest, al.nest_walls[i], al.nests, &mut nests),
        ] {
            let m = al.tam_margin;
            for k in 0..count {
                let f = (f64::from(k) + 0.5) / f64::from(count);
                let (spot, view_point, outward) = match wall {
                    RoomWall::Left => {
                        let y = y0 + m + f * (y1 - y0 - 2.0 * m);
                        (v(x0 + r + LANDMARK_GAP, y), v(x0 + 0.002, y), v(1.0, 0.0))
                    }
                    RoomWall::Right => {
                        let y = y0 + m + f * (y1 - y0 - 2.0 * m);
                        (v(x1 - r - LANDMARK_GAP, y), v(x1 - 0.002, y), v(-1.0, 0.0))
                    }
                    RoomWall::Bottom => {
                        let x = x0 + m + f * (x1 - x0 - 2.0 * m);
                        (v(x, y0 + r + LANDMARK_GAP), v(x, y0 + 0.002), v(0.0, 1.0))
                    }
                    RoomWall::Top => {
                        let x = x0 + m + f * (x1 - x0 - 2.0 * m);
                        (v(x, y1 - r - LANDMARK_GAP), v(x, y1 - 0.002), v(0.0, -1.0))
                    }
                };
                list.push(elements.len());
                elements.push(Element {
                    kind,
                    region: room,
                    spot,
                    view_point,
                    outward,
                    index: list.len() - 1,
                });
            }
        }
    }
    let mut doors = Vec::new();
    let mut hallways = Vec::new();
    for (h, ends) in places.iter().enumerate() {
        let mut idx = [0; 2];
        for (e, p) in ends.iter().enumerate() {
            let (x0, x1, y0, y1) = rooms[p.room];
            // Wall face point of the opening, the inward normal, the door box, and the unit
            // vector along the wall.
            let (mouth, inward, door_rect, along) = match p.wall {
                RoomWall::Left => (
                    v(x0, p.at),
                    v(1.0, 0.0),
                    rect(x0 - t, p.at - hw / 2.0, x0, p.at + hw / 2.0),
                    v(0.0, 1.0),
                ),
                RoomWall::Right => (
                    v(x1, p.at),
                    v(-1.0, 0.0),
                    rect(x1, p.at - hw / 2.0, x1 + t, p.at + hw / 2.0),
                    v(0.0, 1.0),
                ),
                RoomWall::Bottom => (
                    v(p.at, y0),
                    v(0.0, 1.0),
                    rect(p.at - hw / 2.0, y0 - t, p.at + hw / 2.0, y0),
                    v(1.0, 0.0),
                ),
                RoomWall::Top => (
                    v(p.at, y1),
                    v(0.0, -1.0),
                    rect(p.at - hw / 2.0, y1, p.at + hw / 2.0, y1 + t),
                    v(1.0, 0.0),
                ),
            };
            let sw = mouth + along * (p.switch_side * al.switch_offset) as f32;
            let switch = elements.len();
            elements.push(Element {
                kind: ElementKind::DoorSwitch,
                region: Region(p.room as u16),
                spot: sw + inward * (r + LANDMARK_GAP) as f32,
                view_point: sw + inward * 0.002,
                outward: inward,
                index: doors.len(),
            });
            idx[e] = doors.len();
            doors.push(Door {
                room: Region(p.room as u16),
                hallway: h,
                to: Region(ends[1 - e].room as u16),
                rect: door_rect,
                mouth,
                inward,
                switch,
            });
        }
        let (a, b) = (doors[idx[0]].mouth, doors[idx[1]].mouth);
        let axis = (b - a).normalize();
        hallways.push(Hallway {
            doors: idx,
            axis,
            length: (b - a).length(),
            width: hw as f32,
        });
        // The side walls, from one room's wall face to the other's.
        let side = Vec2::new(axis.y, -axis.x);
        for sign in [-1.0f32, 1.0] {
            let inner = side * (sign * hw as f32 / 2.0);
            let outer = side * (sign * (hw / 2.0 + t) as f32);
            walls.push(WallRect::from_corners(a + inner, b + outer));
        }
    }
    let regions = rooms.len();
    let by_region = group_by_region(&elements, regions);
    Arena {
        walls,
        elements,
        by_region,
        region_names: al.rooms.clone(),
        sources,
        nests,
        caches: Vec::new(),
        entrances: Vec::new(),
        bounds: rooms
            .iter()
            .map(|&(x0, x1, y0, y1)| (x0 as f32, x1 as f32, y0 as f32, y1 as f32))
            .collect(),
        path_steps: 0,
        doors,
        hallways,
    }
}

impl Arena {
    /// Task allocation: the door of `room` toward room `to`.
    pub fn door_toward(&self, room: Region, to: Region) -> Option<usize> {
        self.doors.iter().position(|d| d.room == room && d.to == to)
    }

    /// Task allocation: the hallway whose corridor holds `p` (between its side walls and its
    /// doors' wall faces), if any.
    pub fn hallway_of(&self, p: Vec2) -> Option<usize> {
        self.hallways.iter().position(|h| {
            let a = self.doors[h.doors[0]].mouth;
            let along = (p - a).dot(h.axis);
            let across = (p - a).dot(Vec2::new(h.axis.y, -h.axis.x));
            along >= 0.0 && along <= h.length && across.abs() <= h.width / 2.0
        })
    }
}
