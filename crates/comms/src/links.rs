//! A shared undirected adjacency structure: per robot a sorted `Vec` of neighbours.

use crate::message::NodeId;

/// Undirected links between `n` robots, stored as one sorted neighbour list per robot.
///
/// Self-links and out-of-range robots are refused (the operations return `false`), never
/// panicking. Memory is `O(n + links)`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Links {
    adj: Vec<Vec<NodeId>>,
    count: u64,
}

impl Links {
    /// `n` robots with no links.
    pub fn new(n: usize) -> Links {
        Links {
            adj: vec![Vec::new(); n],
            count: 0,
        }
    }

    /// The number of robots.
    pub fn n(&self) -> usize {
        self.adj.len()
    }

    /// The number of undirected links.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Adds the link `a`–`b`; returns whether it was new (`false` for an existing link,
    /// a self-link or an out-of-range robot).
    pub fn add(&mut self, a: NodeId, b: NodeId) -> bool {
        if a == b || !self.in_range(a) || !self.in_range(b) {
            return false;
        }
        let list_a = &mut self.adj[a as usize];
        let Err(pos_a) = list_a.binary_search(&b) else {
            return false;
        };
        list_a.insert(pos_a, b);
        let list_b = &mut self.adj[b as usize];
        if let Err(pos_b) = list_b.binary_search(&a) {
            list_b.insert(pos_b, a);
        }
        self.count += 1;
        true
    }

    /// Removes the link `a`–`b`; returns whether it existed.
    pub fn remove(&mut self, a: NodeId, b: NodeId) -> bool {
        if a == b || !self.in_range(a) || !self.in_range(b) {
            return false;
        }
        let list_a = &mut self.adj[a as usize];
        let Ok(pos_a) = list_a.binary_search(&b) else {
            return false;
        };
        list_a.remove(pos_a);
        let list_b = &mut self.adj[b as usize];
        if let Ok(pos_b) = list_b.binary_search(&a) {
            list_b.remove(pos_b);
        }
        self.count -= 1;
        true
    }

    /// Whether `a` and `b` are linked.
    pub fn contains(&self, a: NodeId, b: NodeId) -> bool {
        self.adj
            .get(a as usize)
            .is_some_and(|list| list.binary_search(&b).is_ok())
    }

    /// The number of links of `robot` (0 when out of range).
    pub fn degree(&self, robot: NodeId) -> usize {
        self.neighbours(robot).len()
    }

    /// The neighbours of `robot` in ascending order (empty when out of range).
    pub fn neighbours(&self, robot: NodeId) -> &[NodeId] {
        self.adj.get(robot as usize).map_or(&[], Vec::as_slice)
    }

    /// Every link once, as `(a, b)` with `a < b`, in ascending order.
    pub fn edges(&self) -> Vec<(NodeId, NodeId)> {
        let mut out = Vec::with_capacity(usize::try_from(self.count).unwrap_or(0));
        for (a, list) in self.adj.iter().enumerate() {
            let a = a as NodeId;
            out.extend(list.iter().filter(|&&b| b > a).map(|&b| (a, b)));
        }
        out
    }

    /// Whether every robot can reach every other through links (true for `n <= 1`).
    pub fn is_connected(&self) -> bool {
        let n = self.adj.len();
        if n <= 1 {
            return true;
        }
        let mut seen = vec![false; n];
        let mut stack = vec![0usize];
        seen[0] = true;
        let mut reached = 1;
        while let Some(r) = stack.pop() {
            for &m in &self.adj[r] {
                let m = m as usize;
                if !seen[m] {
                    seen[m] = true;
                    reached += 1;
                    stack.push(m);
                }
            }
        }
        reached == n
    }

    fn in_range(&self, r: NodeId) -> bool {
        (r as usize) < self.adj.len()
    }
}

#[cfg(test)]
mod tests;
