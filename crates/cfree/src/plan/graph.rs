//! The roadmap graph: adjacency lists with edge lengths, union–find over connected
//! components (near O(1) per query), and A* shortest paths with an admissible heuristic
//! (the metric distance to the goal; O(E log V)).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Union–find with path halving and union by size.
#[derive(Debug, Clone, Default)]
pub(crate) struct Components {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl Components {
    pub fn push(&mut self) -> usize {
        self.parent.push(self.parent.len());
        self.size.push(1);
        self.parent.len() - 1
    }

    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    pub fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
    }

    pub fn same(&mut self, a: usize, b: usize) -> bool {
        self.find(a) == self.find(b)
    }
}

/// An undirected graph with weighted edges; edges can be removed (Lazy PRM).
#[derive(Debug, Clone, Default)]
pub(crate) struct Graph {
    pub adj: Vec<Vec<(usize, f64)>>,
}

/// A min-heap entry for [`BinaryHeap`] (a max-heap): the least key first, ties by the smaller
/// id (deterministic). A* here and FMT*'s open set use it.
#[derive(PartialEq)]
pub(crate) struct Entry(pub f64, pub usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then_with(|| o.1.cmp(&self.1))
    }
}

impl Graph {
    pub fn add_vertex(&mut self) -> usize {
        self.adj.push(vec![]);
        self.adj.len() - 1
    }

    pub fn add_edge(&mut self, a: usize, b: usize, w: f64) {
        self.adj[a].push((b, w));
        self.adj[b].push((a, w));
    }

    pub fn remove_edge(&mut self, a: usize, b: usize) {
        self.adj[a].retain(|e| e.0 != b);
        self.adj[b].retain(|e| e.0 != a);
    }

    pub fn edges(&self) -> Vec<[usize; 2]> {
        let mut out = vec![];
        for (a, list) in self.adj.iter().enumerate() {
            for &(b, _) in list {
                if a < b {
                    out.push([a, b]);
                }
            }
        }
        out
    }

    /// The shortest path from `s` to any vertex with `is_goal`, by A* with heuristic `h`.
    pub fn astar(
        &self,
        s: usize,
        is_goal: impl Fn(usize) -> bool,
        h: impl Fn(usize) -> f64,
    ) -> Option<Vec<usize>> {
        self.astar_with(s, is_goal, h, |_, _, w| w, |a, b| a + b, 0.0)
    }

    /// A* with edge costs `edge(u, v, length)` combined along a path by `combine` from
    /// `identity` (`+` and 0 for a sum; `max` and −∞ for a bottleneck cost, which Dijkstra's
    /// order also solves exactly), and `h` an admissible estimate combined the same way.
    pub fn astar_with(
        &self,
        s: usize,
        is_goal: impl Fn(usize) -> bool,
        h: impl Fn(usize) -> f64,
        mut edge: impl FnMut(usize, usize, f64) -> f64,
        combine: impl Fn(f64, f64) -> f64,
        identity: f64,
    ) -> Option<Vec<usize>> {
        let n = self.adj.len();
        let mut g = vec![f64::INFINITY; n];
        let mut prev = vec![usize::MAX; n];
        let mut closed = vec![false; n];
        let mut heap = BinaryHeap::new();
        g[s] = identity;
        heap.push(Entry(combine(identity, h(s)), s));
        while let Some(Entry(_, u)) = heap.pop() {
            if closed[u] {
                continue;
            }
            if is_goal(u) {
                let mut path = vec![u];
                let mut v = u;
                while prev[v] != usize::MAX {
                    v = prev[v];
                    path.push(v);
                }
                path.reverse();
                return Some(path);
            }
            closed[u] = true;
            for &(v, w) in &self.adj[u] {
                let ng = combine(g[u], edge(u, v, w));
                if ng < g[v] {
                    g[v] = ng;
                    prev[v] = u;
                    heap.push(Entry(combine(ng, h(v)), v));
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn astar_equals_brute_force_on_random_graphs() {
        // Against Floyd–Warshall on small random graphs with a zero heuristic and with
        // an admissible one (half the true distance).
        let mut x = 12345u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..50 {
            let n = 2 + (next() % 12) as usize;
            let mut g = Graph::default();
            let mut d = vec![vec![f64::INFINITY; n]; n];
            for i in 0..n {
                g.add_vertex();
                d[i][i] = 0.0;
            }
            for _ in 0..(next() % 30) {
                let (a, b) = ((next() % n as u64) as usize, (next() % n as u64) as usize);
                if a == b {
                    continue;
                }
                let w = 1.0 + (next() % 100) as f64 / 10.0;
                g.add_edge(a, b, w);
                d[a][b] = d[a][b].min(w);
                d[b][a] = d[b][a].min(w);
            }
            for k in 0..n {
                for i in 0..n {
                    for j in 0..n {
                        d[i][j] = d[i][j].min(d[i][k] + d[k][j]);
                    }
                }
            }
            let t = n - 1;
            for h in [0.0, 0.5] {
                let p = g.astar(0, |v| v == t, |v| h * d[v][t].min(1e9));
                match p {
                    None => assert!(d[0][t].is_infinite()),
                    Some(p) => {
                        let len: f64 = p
                            .windows(2)
                            .map(|w| {
                                g.adj[w[0]]
                                    .iter()
                                    .filter(|e| e.0 == w[1])
                                    .map(|e| e.1)
                                    .fold(f64::INFINITY, f64::min)
                            })
                            .sum();
                        assert!((len - d[0][t]).abs() < 1e-9, "{len} vs {}", d[0][t]);
                    }
                }
            }
        }
    }

    #[test]
    fn components_merge() {
        let mut c = Components::default();
        for _ in 0..5 {
            c.push();
        }
        c.union(0, 1);
        c.union(3, 4);
        assert!(c.same(0, 1) && c.same(3, 4) && !c.same(1, 3));
        c.union(1, 4);
        assert!(c.same(0, 3) && !c.same(2, 0));
    }
}
