//! Uniform grids over the arena: the robots by cell (kept current as they move) and the static
//! walls by cell. They give forage's own solver its candidate pairs and answer the grid
//! queries; the cost of a look-up depends on the robots near it, not on the team size.

use crate::Vec2;
use crate::shapes::Wall;

/// Most cells a grid may have; a larger arena gets larger cells.
const MAX_CELLS: usize = 1 << 22;

/// The cell layout shared by the two grids.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Frame {
    /// Lower-left corner of cell (0, 0).
    origin: Vec2,
    /// Side of a cell (m).
    cell: f32,
    /// Cells along x and y.
    nx: usize,
    ny: usize,
}

impl Frame {
    /// Cells of at least `cell` metres covering `[min, max]`. Points outside fall in the border
    /// cells, so every look-up stays correct (only slower) for them.
    pub(crate) fn new(min: Vec2, max: Vec2, cell: f32) -> Frame {
        let span = (max - min).max(Vec2::splat(1e-3));
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            1.0
        };
        let count = |c: f32| {
            let nx = ((span.x / c).ceil() as usize).max(1);
            let ny = ((span.y / c).ceil() as usize).max(1);
            (nx, ny)
        };
        let (mut nx, mut ny) = count(cell);
        while nx.saturating_mul(ny) > MAX_CELLS {
            cell *= 2.0;
            (nx, ny) = count(cell);
        }
        Frame {
            origin: min,
            cell,
            nx,
            ny,
        }
    }

    /// The lower-left corner of the grid.
    pub(crate) fn min(&self) -> Vec2 {
        self.origin
    }

    /// The upper-right corner of the grid.
    pub(crate) fn max(&self) -> Vec2 {
        self.origin + Vec2::new(self.nx as f32, self.ny as f32) * self.cell
    }

    /// The cell coordinates of `p`, clamped to the grid.
    fn coords(&self, p: Vec2) -> (usize, usize) {
        let c = (p - self.origin) / self.cell;
        let clamp = |v: f32, n: usize| {
            if v.is_nan() || v < 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (clamp(c.x, self.nx), clamp(c.y, self.ny))
    }

    /// The index of the cell holding `p`.
    pub(crate) fn cell_of(&self, p: Vec2) -> usize {
        let (x, y) = self.coords(p);
        y * self.nx + x
    }

    /// Every cell index overlapping the box `[min, max]`.
    pub(crate) fn cells_in(&self, min: Vec2, max: Vec2) -> impl Iterator<Item = usize> + use<> {
        let (x0, y0) = self.coords(min);
        let (x1, y1) = self.coords(max);
        let nx = self.nx;
        (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| y * nx + x))
    }

    /// Number of cells.
    fn len(&self) -> usize {
        self.nx * self.ny
    }
}

/// Active robots by cell, updated as they move, park and come back.
#[derive(Clone, Debug)]
pub(crate) struct RobotGrid {
    frame: Frame,
    /// The robots in each cell.
    cells: Vec<Vec<u32>>,
    /// Each robot's cell, or `None` when it is not in the grid (parked).
    cell_of: Vec<Option<u32>>,
}

impl RobotGrid {
    pub(crate) fn new(frame: Frame) -> RobotGrid {
        RobotGrid {
            cells: vec![Vec::new(); frame.len()],
            frame,
            cell_of: Vec::new(),
        }
    }

    /// Puts robot `i` at `p` (inserting it if it is not in the grid).
    pub(crate) fn place(&mut self, i: u32, p: Vec2) {
        let idx = i as usize;
        if self.cell_of.len() <= idx {
            self.cell_of.resize(idx + 1, None);
        }
        let new = self.frame.cell_of(p) as u32;
        match self.cell_of[idx] {
            Some(old) if old == new => {}
            Some(old) => {
                self.remove_from(old, i);
                self.cells[new as usize].push(i);
                self.cell_of[idx] = Some(new);
            }
            None => {
                self.cells[new as usize].push(i);
                self.cell_of[idx] = Some(new);
            }
        }
    }

    /// Takes robot `i` out of the grid.
    pub(crate) fn remove(&mut self, i: u32) {
        if let Some(Some(old)) = self.cell_of.get(i as usize).copied() {
            self.remove_from(old, i);
            self.cell_of[i as usize] = None;
        }
    }

    fn remove_from(&mut self, cell: u32, i: u32) {
        let list = &mut self.cells[cell as usize];
        if let Some(k) = list.iter().position(|&j| j == i) {
            list.swap_remove(k);
        }
    }

    /// Calls `f` with every robot in the cells overlapping the box `[min, max]` (a superset of
    /// those whose centre is inside it), in no particular order.
    #[inline]
    pub(crate) fn for_each_near(&self, min: Vec2, max: Vec2, mut f: impl FnMut(u32)) {
        let (x0, y0) = self.frame.coords(min);
        let (x1, y1) = self.frame.coords(max);
        for y in y0..=y1 {
            let row = y * self.frame.nx;
            for x in x0..=x1 {
                for &j in &self.cells[row + x] {
                    f(j);
                }
            }
        }
    }
}

/// The static walls (and doors) by the cells they overlap, and by the cells they come within
/// one cell side of (so that the walls near a point are one list, with no duplicates).
#[derive(Clone, Debug)]
pub(crate) struct WallGrid {
    frame: Frame,
    /// Indices into `walls` per cell: the walls overlapping the cell.
    cells: Vec<Vec<u32>>,
    /// Indices into `walls` per cell, ascending: the walls overlapping the cell grown by one
    /// cell side on every side.
    around: Vec<Vec<u32>>,
    /// Every wall and door.
    pub walls: Vec<Wall>,
}

impl WallGrid {
    pub(crate) fn new(frame: Frame, walls: Vec<Wall>) -> WallGrid {
        let mut g = WallGrid {
            cells: vec![Vec::new(); frame.len()],
            around: vec![Vec::new(); frame.len()],
            frame,
            walls: Vec::new(),
        };
        for w in walls {
            g.add(w);
        }
        g
    }

    /// Adds a wall (or door) after the others.
    pub(crate) fn add(&mut self, wall: Wall) {
        let k = self.walls.len() as u32;
        for c in self.frame.cells_in(wall.min, wall.max) {
            self.cells[c].push(k);
        }
        let pad = Vec2::splat(self.frame.cell);
        for c in self.frame.cells_in(wall.min - pad, wall.max + pad) {
            self.around[c].push(k);
        }
        self.walls.push(wall);
    }

    /// How far from a point [`WallGrid::around`] is complete (one cell side).
    pub(crate) fn around_reach(&self) -> f32 {
        self.frame.cell
    }

    /// Every wall within [`WallGrid::around_reach`] of `p` (and perhaps a few farther), each
    /// once, ascending.
    #[inline]
    pub(crate) fn around(&self, p: Vec2) -> &[u32] {
        &self.around[self.frame.cell_of(p)]
    }

    /// Calls `f` with the walls overlapping the cells of the box `[min, max]`, a wall spanning
    /// several of those cells once per cell (harmless for the nearest-hit and any-overlap
    /// queries).
    pub(crate) fn for_each_near(&self, min: Vec2, max: Vec2, mut f: impl FnMut(&Wall)) {
        let (x0, y0) = self.frame.coords(min);
        let (x1, y1) = self.frame.coords(max);
        for y in y0..=y1 {
            let row = y * self.frame.nx;
            for x in x0..=x1 {
                for &k in &self.cells[row + x] {
                    f(&self.walls[k as usize]);
                }
            }
        }
    }

    /// The walls overlapping the cells of the box `[min, max]`, each once, in index order.
    pub(crate) fn near(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        out.clear();
        for c in self.frame.cells_in(min, max) {
            out.extend_from_slice(&self.cells[c]);
        }
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl RobotGrid {
        fn near(&self, min: Vec2, max: Vec2) -> std::vec::IntoIter<u32> {
            let mut out = Vec::new();
            self.for_each_near(min, max, |j| out.push(j));
            out.into_iter()
        }
    }

    #[test]
    fn robots_move_between_cells_and_leave_when_removed() {
        let frame = Frame::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.25);
        let mut g = RobotGrid::new(frame);
        g.place(0, Vec2::new(0.1, 0.1));
        g.place(1, Vec2::new(0.9, 0.9));
        let near: Vec<u32> = g.near(Vec2::ZERO, Vec2::new(0.2, 0.2)).collect();
        assert_eq!(near, vec![0]);
        g.place(0, Vec2::new(0.8, 0.8));
        let mut near: Vec<u32> = g.near(Vec2::new(0.7, 0.7), Vec2::new(1.0, 1.0)).collect();
        near.sort_unstable();
        assert_eq!(near, vec![0, 1]);
        g.remove(1);
        let near: Vec<u32> = g.near(Vec2::new(0.7, 0.7), Vec2::new(1.0, 1.0)).collect();
        assert_eq!(near, vec![0]);
        // Outside the frame: the border cell.
        g.place(2, Vec2::new(-5.0, 0.1));
        assert!(g.near(Vec2::ZERO, Vec2::new(0.1, 0.1)).any(|i| i == 2));
    }

    #[test]
    fn a_huge_arena_gets_larger_cells_not_more_than_the_cap() {
        let f = Frame::new(Vec2::ZERO, Vec2::new(1e5, 1e5), 0.1);
        assert!(f.len() <= MAX_CELLS && f.cell >= 0.1);
    }

    #[test]
    fn walls_are_found_in_every_cell_they_overlap_once() {
        let frame = Frame::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.25);
        let walls = vec![
            Wall {
                min: Vec2::new(0.0, 0.0),
                max: Vec2::new(1.0, 0.02),
                door: None,
            },
            Wall {
                min: Vec2::new(0.5, 0.5),
                max: Vec2::new(0.52, 0.6),
                door: Some(0),
            },
        ];
        let g = WallGrid::new(frame, walls);
        let mut out = Vec::new();
        g.near(Vec2::ZERO, Vec2::new(1.0, 0.1), &mut out);
        assert_eq!(out, vec![0]);
        g.near(Vec2::ZERO, Vec2::new(1.0, 1.0), &mut out);
        assert_eq!(out, vec![0, 1]);
    }
}
