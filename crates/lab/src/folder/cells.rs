//! A folder's cells without a list of them: the grid's episodes by index ([`Cells`]) that
//! belong to its shard ([`ShardCells`]), sets of them a bit per episode ([`Bits`]), and the
//! episodes a run still has to make ([`Episodes`]), each built when it is reached. A sweep of a
//! million episodes holds 125 KB per set, not its episodes.

use forage_core::EpisodeConfig;
use rayon::prelude::*;

use crate::folder::Shard;
use crate::folder::grid::{Cells, SweepKey};

/// A set of a grid's episodes by index, a bit each.
#[derive(Clone, Debug)]
pub struct Bits {
    words: Vec<u64>,
    count: usize,
}

impl Bits {
    /// The empty set of a grid of `len` episodes.
    pub fn new(len: usize) -> Bits {
        Bits {
            words: vec![0; len.div_ceil(64)],
            count: 0,
        }
    }

    /// Whether `i` is in the set.
    pub fn has(&self, i: usize) -> bool {
        self.words
            .get(i / 64)
            .is_some_and(|w| w >> (i % 64) & 1 == 1)
    }

    /// Adds `i`; whether it was not there.
    pub fn insert(&mut self, i: usize) -> bool {
        let bit = 1u64 << (i % 64);
        let w = &mut self.words[i / 64];
        let new = *w & bit == 0;
        *w |= bit;
        // Not `count += usize::from(new)`: rustc 1.95's MIR optimisations miscompile that
        // when the caller branches on the result (rust-lang/rust#158206; a release build
        // counted `insert(0) && insert(64)` as one).
        if new {
            self.count += 1;
        }
        new
    }

    /// Takes `i` out; whether it was there.
    pub fn remove(&mut self, i: usize) -> bool {
        let bit = 1u64 << (i % 64);
        let Some(w) = self.words.get_mut(i / 64) else {
            return false;
        };
        let was = *w & bit != 0;
        *w &= !bit;
        if was {
            self.count -= 1;
        }
        was
    }

    /// How many are in the set.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// The episodes of a grid that belong to a folder's shard (all of them without one):
/// episode i belongs to shard K/N when i mod N = K - 1.
pub struct ShardCells<'g> {
    cells: Box<dyn Cells + 'g>,
    shard: Option<Shard>,
}

impl<'g> ShardCells<'g> {
    /// The cells of the shard `shard` of the grid's `cells`.
    pub fn new(cells: Box<dyn Cells + 'g>, shard: Option<Shard>) -> ShardCells<'g> {
        ShardCells { cells, shard }
    }

    /// The grid's cells (all shards).
    pub fn grid(&self) -> &dyn Cells {
        &*self.cells
    }

    /// Whether grid episode `i` is of this shard.
    pub fn holds(&self, i: usize) -> bool {
        i < self.cells.len() && self.shard.is_none_or(|(k, n)| i % n == k - 1)
    }

    /// The grid indices of the shard's episodes, in order.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        let (first, step) = self.shard.map_or((0, 1), |(k, n)| (k - 1, n));
        (first..self.cells.len()).step_by(step)
    }

    /// How many episodes the shard has.
    pub fn len(&self) -> usize {
        let (first, step) = self.shard.map_or((0, 1), |(k, n)| (k - 1, n));
        self.cells.len().saturating_sub(first).div_ceil(step)
    }

    /// Whether the shard has none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The position of the shard's episode `i` among its episodes ([`ShardCells::indices`]).
    pub fn rank(&self, i: usize) -> usize {
        let (first, step) = self.shard.map_or((0, 1), |(k, n)| (k - 1, n));
        (i - first) / step
    }

    /// The grid index of the shard's episode whose key fields are `fields`, if any.
    pub fn index_of(&self, fields: &[&[u8]]) -> Option<usize> {
        self.cells.index_of(fields).filter(|&i| self.holds(i))
    }

    /// An empty set of this grid's episodes.
    pub fn none(&self) -> Bits {
        Bits::new(self.cells.len())
    }

    /// The set of all the shard's episodes.
    pub fn all(&self) -> Bits {
        let mut b = self.none();
        for i in self.indices() {
            b.insert(i);
        }
        b
    }
}

/// The episodes a run still has to make: a set of a shard's cells, each episode built when it
/// is reached.
pub struct Episodes<'g> {
    cells: ShardCells<'g>,
    todo: Bits,
}

impl<'g> Episodes<'g> {
    /// The episodes of `cells` in `todo`.
    pub fn new(cells: ShardCells<'g>, todo: Bits) -> Episodes<'g> {
        Episodes { cells, todo }
    }

    /// How many there are.
    pub fn len(&self) -> usize {
        self.todo.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.todo.is_empty()
    }

    /// Which they are (grid indices).
    pub fn todo(&self) -> &Bits {
        &self.todo
    }

    /// The cells they are of.
    pub fn cells(&self) -> &ShardCells<'g> {
        &self.cells
    }

    /// The grid index of the episode whose key fields are `fields` when it is one of these.
    pub fn index_of(&self, fields: &[&[u8]]) -> Option<usize> {
        self.cells.index_of(fields).filter(|&i| self.todo.has(i))
    }

    /// Each episode with its key, in grid order.
    pub fn iter(&self) -> impl Iterator<Item = (SweepKey, EpisodeConfig)> + '_ {
        self.cells
            .indices()
            .filter(|&i| self.todo.has(i))
            .map(|i| self.cells.grid().get(i))
    }

    /// Each episode with its key, made on rayon's threads.
    pub fn par_iter(&self) -> impl ParallelIterator<Item = (SweepKey, EpisodeConfig)> + '_ {
        (0..self.cells.grid().len())
            .into_par_iter()
            .filter(|&i| self.todo.has(i))
            .map(|i| self.cells.grid().get(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_counts_what_it_holds() {
        let mut b = Bits::new(130);
        assert!(b.insert(0) && b.insert(64) && b.insert(129) && !b.insert(64));
        assert_eq!(b.len(), 3);
        assert!(b.has(129) && !b.has(128) && !b.has(500));
        assert!(b.remove(64) && !b.remove(64) && !b.remove(500));
        assert_eq!(b.len(), 2);
    }

    #[test]
    fn a_shard_holds_every_nth_episode() {
        let eps = crate::folder::tests::spec().episodes().expect("episodes");
        let n = eps.len();
        assert_eq!(n, 12);
        let grid = || Box::new(crate::folder::grid::Listed::new(eps.clone())) as Box<dyn Cells>;
        let mut seen = Bits::new(n);
        for k in 1..=5 {
            let s = ShardCells::new(grid(), Some((k, 5)));
            let idx: Vec<usize> = s.indices().collect();
            assert_eq!(idx.len(), s.len(), "shard {k}/5");
            assert!(idx.iter().all(|&i| i % 5 == k - 1 && s.holds(i)));
            for &i in &idx {
                assert!(seen.insert(i));
                let f = eps[i].0.fields();
                let b: Vec<&[u8]> = f.iter().map(|x| x.as_bytes()).collect();
                assert_eq!(s.index_of(&b), Some(i));
            }
            assert_eq!(s.all().len(), s.len());
        }
        assert_eq!(seen.len(), n, "the shards partition the grid");
        let whole = ShardCells::new(grid(), None);
        let mut todo = whole.none();
        todo.insert(3);
        todo.insert(7);
        let e = Episodes::new(whole, todo);
        let keys: Vec<SweepKey> = e.iter().map(|(k, _)| k).collect();
        assert_eq!(keys, vec![eps[3].0.clone(), eps[7].0.clone()]);
        assert_eq!(e.par_iter().count(), 2);
        let f = eps[4].0.fields();
        let b: Vec<&[u8]> = f.iter().map(|x| x.as_bytes()).collect();
        assert_eq!(e.index_of(&b), None, "not pending");
    }
}
