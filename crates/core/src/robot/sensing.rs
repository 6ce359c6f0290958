//! Abstracted vision (MODEL.md §1.1): elements within range, inside the field of view and with a
//! clear line of sight (walls and other robots block it).

use forage_physics::{RobotId, Sight, Vec2, World};

use crate::arena::{Arena, ElementKind};
use crate::tam::Tams;

/// What one look found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sighting {
    /// The nearest visible wanted element that is available, with its distance.
    pub available: Option<(usize, f32)>,
    /// The nearest visible wanted element that is busy, with its distance to its spot.
    pub busy: Option<(usize, f32)>,
    /// Whether the current target was seen (and whether it is available).
    pub target: Option<bool>,
    /// Whether an element of the opposite kind was seen (a wrong clue).
    pub wrong_clue: bool,
    /// Wanted elements in range and view but hidden by a robot.
    pub blocked_by_robot: u32,
}

/// What robot `id` at `pos`, facing `fwd` (a unit vector), sees of `point`: `None` beyond
/// `range` (given squared) or outside the field of view (`cos_half_fov`) or behind a wall or
/// a shut door, `Some(false)` hidden by a robot, `Some(true)` in sight. MODEL.md §1.1's sight
/// of one element, shared by [`look`] and the allocation model's switch search.
pub fn sees(
    world: &World,
    id: RobotId,
    pos: Vec2,
    fwd: Vec2,
    point: Vec2,
    range2: f32,
    cos_half_fov: f32,
) -> Option<bool> {
    let dv = point - pos;
    let d2 = dv.length_squared();
    if d2 > range2 {
        return None;
    }
    let d = d2.sqrt();
    if d > 1e-4 && fwd.dot(dv) < cos_half_fov * d {
        return None;
    }
    match world.line_of_sight(id, point) {
        Sight::Clear => Some(true),
        Sight::Robot(_) => Some(false),
        Sight::Wall => None,
    }
}

/// Looks from robot `id` at `pos`, facing `fwd` (its heading's unit vector), for elements of
/// kind `want`.
#[allow(clippy::too_many_arguments)]
pub fn look(
    world: &World,
    arena: &Arena,
    tams: &Tams,
    id: RobotId,
    pos: Vec2,
    fwd: Vec2,
    region: usize,
    want: ElementKind,
    wrong: fn(ElementKind, ElementKind) -> bool,
    target: Option<usize>,
    range: f32,
    cos_half_fov: f32,
) -> Sighting {
    let mut s = Sighting::default();
    let range2 = range * range;
    for &e in &arena.by_region[region] {
        let el = &arena.elements[e];
        let is_wanted = el.kind == want;
        if !is_wanted && !wrong(want, el.kind) {
            continue;
        }
        match sees(world, id, pos, fwd, el.view_point, range2, cos_half_fov) {
            Some(true) => {}
            Some(false) => {
                if is_wanted {
                    s.blocked_by_robot += 1;
                }
                continue;
            }
            None => continue,
        }
        if !is_wanted {
            s.wrong_clue = true;
            continue;
        }
        let avail = tams.is_available(arena, e);
        if Some(e) == target {
            s.target = Some(avail);
        }
        let ds = (el.spot - pos).length();
        if avail {
            if s.available.is_none_or(|(_, b)| ds < b) {
                s.available = Some((e, ds));
            }
        } else if s.busy.is_none_or(|(_, b)| ds < b) {
            s.busy = Some((e, ds));
        }
    }
    s
}

/// The wrong-clue rule: a robot that wants to drop turns from pick elements and vice versa.
pub fn is_wrong_clue(want: ElementKind, seen: ElementKind) -> bool {
    (want.is_drop() && seen.is_pick()) || (want.is_pick() && seen.is_drop())
}
