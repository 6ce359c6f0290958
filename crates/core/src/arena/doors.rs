//! Doors and hallways: the parts of an arena that join rooms (the task-allocation arena,
//! `model::allocation::rooms`, builds them; a two-region arena has none).

use forage_physics::{Vec2, WallRect};

use super::Region;

/// One end of a hallway: the physical door in a room's wall and its switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Door {
    /// The room it opens into.
    pub room: Region,
    /// Its hallway (index into `Arena::hallways`).
    pub hallway: usize,
    /// The room at the other end of the hallway.
    pub to: Region,
    /// The door's box (a gap in the room's wall, filled).
    pub rect: WallRect,
    /// Centre of the opening on the room's wall face.
    pub mouth: Vec2,
    /// Unit vector from the door into its room.
    pub inward: Vec2,
    /// Element index of its switch (in `room`).
    pub switch: usize,
}

/// A straight hallway between two rooms: doors at both ends, one lane per direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hallway {
    /// The door at each end (indices into `Arena::doors`): `[a, b]`.
    pub doors: [usize; 2],
    /// Unit vector from door `a` to door `b`.
    pub axis: Vec2,
    /// Distance between the two doors' wall faces.
    pub length: f32,
    /// Width between its side walls.
    pub width: f32,
}

impl Hallway {
    /// The lane offset of a robot going from end `from` (0 or 1) to the other: keep right, a
    /// quarter of the width from the centre line.
    pub fn lane_offset(&self, from: usize) -> Vec2 {
        let dir = if from == 0 { self.axis } else { -self.axis };
        Vec2::new(dir.y, -dir.x) * (self.width / 4.0)
    }
}
