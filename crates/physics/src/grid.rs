//! Uniform grids over the arena: the robots by cell (kept current as they move) and the static
//! walls by cell. They give forage's own solver its candidate pairs and answer the grid
//! queries; the cost of a look-up depends on the robots near it, not on the team size.

use crate::Vec2;
use crate::shapes::Wall;

/// Most cells a grid may have; a larger arena gets larger cells. A grid's arrays by cell (a
/// robot grid's list heads, a wall grid's list starts) are read at random once per robot and
/// step, so they are kept to a few MB: past that, the cache misses of finer cells over a large
/// arena (100,000 robots) cost more than the candidates they spare.
const MAX_CELLS: usize = 1 << 20;

/// The cell layout shared by the two grids.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Frame {
    /// Lower-left corner of cell (0, 0).
    origin: Vec2,
    /// Side of a cell (m).
    cell: f32,
    /// Its inverse: a point's cell by one multiplication (monotone, as the division was, so
    /// every look-up stays a superset of what it looks for).
    inv_cell: f32,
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
            inv_cell: 1.0 / cell,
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
        let c = (p - self.origin) * self.inv_cell;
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

/// Items by cell in one array (compressed rows): cell `c`'s items are
/// `items[starts[c]..starts[c + 1]]`, so neighbouring cells' lists are neighbours in memory.
#[derive(Clone, Debug, Default)]
struct Csr {
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    /// Builds from `(cell, item)` pairs; within a cell the items keep the pairs' order.
    fn build(&mut self, cells: usize, pairs: &[(u32, u32)]) {
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        for &(c, _) in pairs {
            self.starts[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.items.clear();
        self.items.resize(pairs.len(), 0);
        // `starts[c]` serves as cell c's write cursor, then is shifted back.
        for &(c, item) in pairs {
            let at = &mut self.starts[c as usize];
            self.items[*at as usize] = item;
            *at += 1;
        }
        for c in (1..=cells).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
    }

    #[inline]
    fn get(&self, c: usize) -> &[u32] {
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}

/// Most robots kept beside the cell lists before they are merged into them.
const MAX_EXTRA: usize = 4096;

/// No robot: the end of a cell's list.
const NONE: u32 = u32::MAX;

/// Active robots by cell: a linked list per cell (each cell's first robot, each robot's next),
/// rebuilt from every active robot's position after each step at a cost in the robots, not the
/// cells. A robot placed or removed between rebuilds (teleported, parked, unparked) is kept in a
/// short list beside them until the next rebuild, so queries always see the current positions.
/// The short list is chained by cell too: a query reads only its own cells' entries, so its
/// cost does not grow with the robots placed elsewhere (at 100,000 robots, about 400 of them
/// each step).
#[derive(Clone, Debug)]
pub(crate) struct RobotGrid {
    frame: Frame,
    /// Each cell's first robot, or [`NONE`].
    head: Vec<u32>,
    /// Each robot's next robot in its cell's list, or [`NONE`].
    next: Vec<u32>,
    /// The cells whose `head` is set (cleared at the next rebuild).
    occupied: Vec<u32>,
    /// Each robot's cell in the lists, or `None` when it is not listed there (never was,
    /// parked, or moved since the rebuild).
    listed: Vec<Option<u32>>,
    /// Each robot's entry in `extra`, or [`NONE`].
    extra_at: Vec<u32>,
    /// One bit per cell: whether `extra_head` holds an entry for it (queries over cells
    /// without one read nothing more).
    dirty: Vec<u64>,
    /// Each cell's last entry in `extra`, or [`NONE`] (read only where `dirty` is set).
    extra_head: Vec<u32>,
    /// Robots placed since the rebuild: the robot ([`NONE`] once it left again), its cell,
    /// and the cell's entry before it.
    extra: Vec<Extra>,
    /// Robots in `extra` (its entries less those left).
    extra_live: usize,
    /// `extra` is merged into the lists past this many robots ([`MAX_EXTRA`]).
    max_extra: usize,
}

/// One robot placed since the last rebuild, in its cell's chain of [`RobotGrid::extra`].
#[derive(Clone, Copy, Debug)]
struct Extra {
    robot: u32,
    cell: u32,
    before: u32,
}

impl RobotGrid {
    pub(crate) fn new(frame: Frame) -> RobotGrid {
        RobotGrid {
            head: vec![NONE; frame.len()],
            next: Vec::new(),
            occupied: Vec::new(),
            listed: Vec::new(),
            extra_at: Vec::new(),
            dirty: vec![0; frame.len().div_ceil(64)],
            extra_head: vec![NONE; frame.len()],
            extra: Vec::new(),
            extra_live: 0,
            max_extra: MAX_EXTRA,
            frame,
        }
    }

    /// Empties the lists.
    fn clear_lists(&mut self) {
        for &c in &self.occupied {
            self.head[c as usize] = NONE;
        }
        self.occupied.clear();
        for slot in &mut self.listed {
            *slot = None;
        }
    }

    /// Lists robot `i` in cell `c`.
    fn list(&mut self, i: u32, c: u32) {
        let idx = i as usize;
        if self.next.len() <= idx {
            self.next.resize(idx + 1, NONE);
            self.listed.resize(idx + 1, None);
        }
        let head = &mut self.head[c as usize];
        if *head == NONE {
            self.occupied.push(c);
        }
        self.next[idx] = *head;
        *head = i;
        self.listed[idx] = Some(c);
    }

    /// Forgets `extra` (its robots are listed again or gone) and clears its cells' bits.
    fn clear_extra(&mut self) {
        for e in &self.extra {
            if e.robot != NONE {
                self.extra_at[e.robot as usize] = NONE;
            }
            self.extra_head[e.cell as usize] = NONE;
            self.dirty[e.cell as usize / 64] = 0;
        }
        self.extra.clear();
        self.extra_live = 0;
    }

    /// Lists exactly the given robots at their positions (every active robot, after a step).
    pub(crate) fn rebuild(&mut self, robots: impl Iterator<Item = (u32, Vec2)>) {
        self.clear_lists();
        self.clear_extra();
        for (i, p) in robots {
            let c = self.frame.cell_of(p) as u32;
            self.list(i, c);
        }
    }

    /// Puts robot `i` at `p` (inserting it if it is not in the grid).
    pub(crate) fn place(&mut self, i: u32, p: Vec2) {
        let c = self.frame.cell_of(p) as u32;
        if self.listed.get(i as usize).copied().flatten() == Some(c) {
            return;
        }
        self.remove(i);
        let idx = i as usize;
        if self.extra_at.len() <= idx {
            self.extra_at.resize(idx + 1, NONE);
        }
        let cell = c as usize;
        let before = self.extra_head[cell];
        self.extra_at[idx] = self.extra.len() as u32;
        self.extra_head[cell] = self.extra.len() as u32;
        self.extra.push(Extra {
            robot: i,
            cell: c,
            before,
        });
        self.extra_live += 1;
        self.dirty[cell / 64] |= 1 << (cell % 64);
        if self.extra.len() > self.max_extra {
            self.compact();
        }
    }

    /// Lists the robots of `extra` with the others (their cells are known), leaving `extra`
    /// empty: the short list stays short when many robots are placed between steps (a team
    /// being set up).
    fn compact(&mut self) {
        let mut cells: Vec<(u32, u32)> = self
            .listed
            .iter()
            .enumerate()
            .filter_map(|(i, c)| Some((i as u32, (*c)?)))
            .collect();
        cells.extend(
            self.extra
                .iter()
                .filter(|e| e.robot != NONE)
                .map(|e| (e.robot, e.cell)),
        );
        self.clear_lists();
        self.clear_extra();
        for (i, c) in cells {
            self.list(i, c);
        }
    }

    /// Takes robot `i` out of the grid.
    pub(crate) fn remove(&mut self, i: u32) {
        let idx = i as usize;
        if let Some(slot) = self.listed.get_mut(idx) {
            *slot = None;
        }
        if let Some(at) = self.extra_at.get_mut(idx)
            && *at != NONE
        {
            // Its entry stays in its cell's chain, marked left.
            self.extra[*at as usize].robot = NONE;
            *at = NONE;
            self.extra_live -= 1;
        }
    }

    /// Calls `f` with every robot in the cells overlapping the box `[min, max]` (a superset of
    /// those whose centre is inside it), in no particular order.
    #[inline]
    pub(crate) fn for_each_near(&self, min: Vec2, max: Vec2, mut f: impl FnMut(u32)) {
        let (x0, y0) = self.frame.coords(min);
        let (x1, y1) = self.frame.coords(max);
        let any_extra = self.extra_live > 0;
        for y in y0..=y1 {
            let row = y * self.frame.nx;
            for c in row + x0..=row + x1 {
                let mut j = self.head[c];
                while j != NONE {
                    // A robot moved or parked since the rebuild is no longer where it is listed.
                    if self.listed[j as usize] == Some(c as u32) {
                        f(j);
                    }
                    j = self.next[j as usize];
                }
                if any_extra && self.dirty[c / 64] & (1 << (c % 64)) != 0 {
                    let mut at = self.extra_head[c];
                    while at != NONE {
                        let e = self.extra[at as usize];
                        if e.robot != NONE {
                            f(e.robot);
                        }
                        at = e.before;
                    }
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
    /// The walls overlapping each cell.
    cells: Csr,
    /// The walls overlapping each cell grown by one cell side on every side, ascending.
    around: Csr,
    /// Every wall and door.
    pub walls: Vec<Wall>,
}

impl WallGrid {
    pub(crate) fn new(frame: Frame, walls: Vec<Wall>) -> WallGrid {
        let mut g = WallGrid {
            cells: Csr::default(),
            around: Csr::default(),
            frame,
            walls,
        };
        g.index();
        g
    }

    /// Adds a wall (or door) after the others.
    pub(crate) fn add(&mut self, wall: Wall) {
        self.walls.push(wall);
        self.index();
    }

    /// Rebuilds both cell lists from `walls`.
    fn index(&mut self) {
        let pad = Vec2::splat(self.frame.cell);
        let mut pairs = Vec::new();
        for (k, w) in self.walls.iter().enumerate() {
            pairs.extend(
                self.frame
                    .cells_in(w.min, w.max)
                    .map(|c| (c as u32, k as u32)),
            );
        }
        self.cells.build(self.frame.len(), &pairs);
        pairs.clear();
        for (k, w) in self.walls.iter().enumerate() {
            pairs.extend(
                self.frame
                    .cells_in(w.min - pad, w.max + pad)
                    .map(|c| (c as u32, k as u32)),
            );
        }
        self.around.build(self.frame.len(), &pairs);
    }

    /// Calls `f` with every wall within `reach` of `p` (index and box; perhaps a few farther),
    /// each once, in index order: the list around `p`'s cell when `reach` is at most a cell
    /// side (the usual case, no search), else the cells of the box `p ± reach`.
    #[inline]
    pub(crate) fn for_each_within(&self, p: Vec2, reach: f32, mut f: impl FnMut(u32, &Wall)) {
        if reach <= self.frame.cell {
            for &k in self.around.get(self.frame.cell_of(p)) {
                f(k, &self.walls[k as usize]);
            }
        } else {
            let span = Vec2::splat(reach);
            let mut found = Vec::new();
            self.near(p - span, p + span, &mut found);
            for k in found {
                f(k, &self.walls[k as usize]);
            }
        }
    }

    /// The walls overlapping the cells of the box `[min, max]`, each once, in index order.
    fn near(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        out.clear();
        for c in self.frame.cells_in(min, max) {
            out.extend_from_slice(self.cells.get(c));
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

    /// Random placements, removals and rebuilds (past the short list's limit too): the grid
    /// finds exactly the robots a brute-force scan finds, each once. Over the whole frame, and
    /// crowded into a corner of a few cells, where each cell's chain of the short list is long
    /// and holds robots that left it; with the short list merged often, and never.
    #[test]
    fn the_grid_finds_what_a_scan_finds() {
        for (span, max_extra) in [(3.2, 40), (0.4, 40), (0.4, MAX_EXTRA)] {
            let frame = Frame::new(Vec2::ZERO, Vec2::new(3.0, 2.0), 0.15);
            let mut g = RobotGrid::new(frame);
            g.max_extra = max_extra;
            let mut pos: Vec<Option<Vec2>> = vec![None; 300];
            let mut seed = 7u64;
            let mut unit = || {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                (seed >> 40) as f32 / (1u64 << 24) as f32
            };
            for round in 0..20_000 {
                let i = (unit() * 300.0) as usize % 300;
                match (unit() * 10.0) as u32 {
                    0 => {
                        g.remove(i as u32);
                        pos[i] = None;
                    }
                    _ => {
                        let p = Vec2::new(unit() * span - 0.1, unit() * span * 0.7 - 0.1);
                        g.place(i as u32, p);
                        pos[i] = Some(p);
                    }
                }
                if round % 997 == 0 {
                    let active = pos
                        .iter()
                        .enumerate()
                        .filter_map(|(i, p)| Some((i as u32, (*p)?)));
                    g.rebuild(active);
                }
                let c = Vec2::new(unit() * span, unit() * span * 0.7);
                let r = unit() * 0.3;
                let mut found = Vec::new();
                g.for_each_near(c - Vec2::splat(r), c + Vec2::splat(r), |j| {
                    if pos[j as usize].is_some_and(|p| p.distance(c) <= r) {
                        found.push(j);
                    }
                });
                found.sort_unstable();
                let expected: Vec<u32> = (0..300u32)
                    .filter(|&j| pos[j as usize].is_some_and(|p| p.distance(c) <= r))
                    .collect();
                assert_eq!(found, expected, "span {span}, round {round}");
            }
        }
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
