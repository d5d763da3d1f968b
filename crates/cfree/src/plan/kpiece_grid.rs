//! The grid KPIECE1 and LBKPIECE1 lay over a projection of the state (OMPL's
//! `Discretization` over `GridB`): [`Projection`], the default projection and its cells;
//! [`Grid`], the cells by key with their motions, scores and neighbour counts, in an exterior
//! and an interior max-heap by importance. Cost: adding or removing a motion is one hash
//! lookup (a new or emptied cell: 2k more, its axis neighbours') and O(log cells) heap
//! updates; selecting a cell is a heap top. Memory: one entry per cell and per motion.

use crate::space::{Space, Topology};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Cells across each projected coordinate's bounds (OMPL's `PROJECTION_DIMENSION_SPLITS`).
pub const PROJECTION_SPLITS: f64 = 20.0;

/// Most projected coordinates (max(2, ⌈ln d⌉) reaches 5 only beyond 54 dimensions).
const MAX_PROJECTION: usize = 4;

/// A grid cell's integer coordinates, unused axes 0.
pub(crate) type Key = [i64; MAX_PROJECTION];

/// The default projection, as OMPL's: the position of SE(2) / SE(3) (the leading block of
/// 2 or 3 real coordinates), all coordinates of R¹–R³, the first max(2, ⌈ln d⌉) of R^d
/// for d > 3 (OMPL projects those randomly; the leading coordinates are cfree's choice,
/// deterministic and, for arms, the joints that move the robot most), else the first two
/// real or angle coordinates (the first two coordinates of an opaque space: x, y of the car
/// spaces). Each projected coordinate's bounds (from the space's unit map) are split in
/// [`PROJECTION_SPLITS`] cells.
#[derive(Debug, Clone)]
pub(crate) struct Projection {
    idx: Vec<usize>,
    lo: Vec<f64>,
    inv_size: Vec<f64>,
}

impl Projection {
    pub fn new<S: Space>(space: &S) -> Self {
        let topo = space.topology();
        let mut cands = vec![];
        flat_coordinates(&topo, 0, &mut cands);
        let lead = match &topo {
            Topology::Real { len, .. } => *len,
            Topology::Product { parts, .. } => match parts.first() {
                Some((Topology::Real { len, .. }, _)) => *len,
                _ => 0,
            },
            _ => 0,
        };
        let idx: Vec<usize> = if (2..=3).contains(&lead) {
            (0..lead).collect()
        } else if lead > 3 {
            let k = ((lead as f64).ln().ceil() as usize).clamp(2, MAX_PROJECTION);
            (0..k).collect()
        } else if !cands.is_empty() {
            cands.into_iter().take(2).collect()
        } else {
            (0..space.dim().min(2)).collect()
        };
        let (mut a, mut b) = (vec![0.0; space.dim()], vec![0.0; space.dim()]);
        space.map_unit(&vec![0.0; space.unit_dim()], &mut a);
        space.map_unit(&vec![1.0; space.unit_dim()], &mut b);
        let mut lo = vec![];
        let mut inv_size = vec![];
        for &i in &idx {
            let (l, h) = (a[i].min(b[i]), a[i].max(b[i]));
            let width = if h - l > 0.0 && (h - l).is_finite() { h - l } else { 2.0 };
            lo.push(if l.is_finite() { l } else { 0.0 });
            inv_size.push(PROJECTION_SPLITS / width);
        }
        Projection { idx, lo, inv_size }
    }

    /// Projected coordinates.
    pub fn dim(&self) -> usize {
        self.idx.len()
    }

    /// The cell of `q`.
    pub fn key(&self, q: &[f64]) -> Key {
        let mut k = [0i64; MAX_PROJECTION];
        for (j, &i) in self.idx.iter().enumerate() {
            let c = ((q[i] - self.lo[j]) * self.inv_size[j]).floor();
            k[j] = if c.is_finite() { c.clamp(-1e15, 1e15) as i64 } else { 0 };
        }
        k
    }
}

/// Indices of the real and angle coordinates of `t` (starting at `at`), in order.
fn flat_coordinates(t: &Topology, at: usize, out: &mut Vec<usize>) -> usize {
    match t {
        Topology::Real { len, .. } => {
            out.extend(at..at + len);
            at + len
        }
        Topology::Angle => {
            out.push(at);
            at + 1
        }
        Topology::Product { parts, .. } => parts.iter().fold(at, |a, (p, _)| flat_coordinates(p, a, out)),
        other => at + other.len(),
    }
}

/// A multiplicative hash of a cell key (FxHash's constant): keys are small integers.
#[derive(Default)]
pub(crate) struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    /// Eight bytes a step: a key's integers arrive as one byte slice (`i64::hash_slice`), and
    /// a multiply per byte made hashing 18% of an LBKPIECE1 run.
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.write_u64(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        for &b in chunks.remainder() {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

/// One grid cell (OMPL's `CellData` and its grid bookkeeping).
#[derive(Debug)]
pub(crate) struct Cell {
    /// Motion ids, in the order they were added.
    pub motions: Vec<usize>,
    coverage: f64,
    selections: f64,
    pub score: f64,
    iteration: f64,
    importance: f64,
    neighbors: usize,
    border: bool,
    /// Position in its heap (exterior if `border`, else interior).
    pos: usize,
}

/// A max-heap of cell ids by importance; positions live in the cells.
#[derive(Debug, Default)]
struct Heap(Vec<usize>);

impl Heap {
    fn less(cells: &[Cell], a: usize, b: usize) -> bool {
        cells[a].importance < cells[b].importance
    }

    fn swap(&mut self, cells: &mut [Cell], i: usize, j: usize) {
        self.0.swap(i, j);
        cells[self.0[i]].pos = i;
        cells[self.0[j]].pos = j;
    }

    fn up(&mut self, cells: &mut [Cell], mut i: usize) {
        while i > 0 {
            let p = (i - 1) / 2;
            if !Self::less(cells, self.0[p], self.0[i]) {
                break;
            }
            self.swap(cells, i, p);
            i = p;
        }
    }

    fn down(&mut self, cells: &mut [Cell], mut i: usize) {
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut m = i;
            if l < self.0.len() && Self::less(cells, self.0[m], self.0[l]) {
                m = l;
            }
            if r < self.0.len() && Self::less(cells, self.0[m], self.0[r]) {
                m = r;
            }
            if m == i {
                break;
            }
            self.swap(cells, i, m);
            i = m;
        }
    }

    fn push(&mut self, cells: &mut [Cell], id: usize) {
        cells[id].pos = self.0.len();
        self.0.push(id);
        self.up(cells, self.0.len() - 1);
    }

    fn update(&mut self, cells: &mut [Cell], id: usize) {
        let i = cells[id].pos;
        self.up(cells, i);
        self.down(cells, cells[id].pos);
    }

    fn remove(&mut self, cells: &mut [Cell], id: usize) {
        let i = cells[id].pos;
        let last = self.0.len() - 1;
        self.swap(cells, i, last);
        self.0.pop();
        if i < self.0.len() {
            self.update(cells, self.0[i]);
        }
    }

    fn top(&self) -> Option<usize> {
        self.0.first().copied()
    }
}

/// OMPL's `Discretization` over `GridB`: cells by key, an exterior and an interior heap.
pub(crate) struct Grid {
    pub cells: Vec<Cell>,
    map: HashMap<Key, usize, BuildHasherDefault<KeyHasher>>,
    exterior: Heap,
    interior: Heap,
    dim: usize,
    /// Motions in the grid.
    pub motions: usize,
}

impl Grid {
    pub fn new(dim: usize) -> Self {
        Grid {
            cells: vec![],
            map: HashMap::default(),
            exterior: Heap::default(),
            interior: Heap::default(),
            dim,
            motions: 0,
        }
    }

    fn importance(c: &Cell) -> f64 {
        c.score / ((c.neighbors + 1) as f64 * c.coverage * c.selections)
    }

    /// Recomputes the cell's importance and its place in its heap.
    pub fn update(&mut self, id: usize) {
        self.cells[id].importance = Self::importance(&self.cells[id]);
        if self.cells[id].border {
            self.exterior.update(&mut self.cells, id);
        } else {
            self.interior.update(&mut self.cells, id);
        }
    }

    /// Adds motion `motion` at `key` (ids are added in increasing order, which
    /// [`Grid::remove_motion`] relies on); `dist` is its distance to the goal (a new cell's score
    /// is (1 + ln iteration) / (1 + dist)). Returns the cell.
    pub fn add_motion(&mut self, key: Key, motion: usize, iteration: f64, dist: f64) -> usize {
        self.motions += 1;
        if let Some(&id) = self.map.get(&key) {
            debug_assert!(
                self.cells[id].motions.last() < Some(&motion),
                "motion ids added in increasing order"
            );
            self.cells[id].motions.push(motion);
            self.cells[id].coverage += 1.0;
            self.update(id);
            return id;
        }
        let limit = 2 * self.dim;
        let id = self.cells.len();
        let mut neighbors = 0;
        for axis in 0..self.dim {
            for step in [-1i64, 1] {
                let mut k = key;
                k[axis] = k[axis].saturating_add(step);
                let Some(&n) = self.map.get(&k) else { continue };
                neighbors += 1;
                let c = &mut self.cells[n];
                c.neighbors += 1;
                let was_border = c.border;
                if c.border && c.neighbors >= limit {
                    c.border = false;
                }
                c.importance = Self::importance(c);
                if was_border && !self.cells[n].border {
                    self.exterior.remove(&mut self.cells, n);
                    self.interior.push(&mut self.cells, n);
                } else if self.cells[n].border {
                    self.exterior.update(&mut self.cells, n);
                } else {
                    self.interior.update(&mut self.cells, n);
                }
            }
        }
        let mut cell = Cell {
            motions: vec![motion],
            coverage: 1.0,
            selections: 1.0,
            score: (1.0 + iteration.ln()) / (1.0 + dist),
            iteration,
            importance: 0.0,
            neighbors,
            border: neighbors < limit,
            pos: 0,
        };
        cell.importance = Self::importance(&cell);
        let border = cell.border;
        self.cells.push(cell);
        self.map.insert(key, id);
        if border {
            self.exterior.push(&mut self.cells, id);
        } else {
            self.interior.push(&mut self.cells, id);
        }
        id
    }

    /// The cell to expand: the top exterior cell with probability max(`border`, exterior
    /// fraction) (`u` uniform in [0, 1)), else the top interior one; its selections counted.
    /// A vanishing score (repeated failures) lifts every cell's score by 1 + ln(its
    /// iteration), as OMPL does.
    pub fn select(&mut self, u: f64, border: f64) -> usize {
        let frac = self.exterior.0.len() as f64 / self.map.len() as f64;
        let pick = if u < border.max(frac) {
            self.exterior.top().or(self.interior.top())
        } else {
            self.interior.top().or(self.exterior.top())
        };
        let id = pick.expect("the grid holds the start");
        if self.cells[id].score < f64::EPSILON {
            for c in &mut self.cells {
                c.score += 1.0 + c.iteration.ln();
                c.importance = Self::importance(c);
            }
            for h in [&mut self.exterior, &mut self.interior] {
                for i in (0..h.0.len()).rev() {
                    h.down(&mut self.cells, i);
                }
            }
        }
        self.cells[id].selections += 1.0;
        id
    }

    /// Removes motion `motion` from the cell at `key` (OMPL's `removeMotion`); an emptied cell
    /// leaves the grid, and its neighbours, one neighbour fewer, may return to the exterior.
    pub fn remove_motion(&mut self, key: Key, motion: usize) {
        let Some(&id) = self.map.get(&key) else { return };
        // A cell's motions are in the order they were added, which is id order (ids only
        // grow): a binary search, not a scan of a cell that may hold thousands.
        if let Ok(i) = self.cells[id].motions.binary_search(&motion) {
            self.cells[id].motions.remove(i);
            self.motions -= 1;
        }
        if !self.cells[id].motions.is_empty() {
            return;
        }
        self.map.remove(&key);
        if self.cells[id].border {
            self.exterior.remove(&mut self.cells, id);
        } else {
            self.interior.remove(&mut self.cells, id);
        }
        let limit = 2 * self.dim;
        for axis in 0..self.dim {
            for step in [-1i64, 1] {
                let mut k = key;
                k[axis] = k[axis].saturating_add(step);
                let Some(&n) = self.map.get(&k) else { continue };
                let c = &mut self.cells[n];
                c.neighbors -= 1;
                c.importance = Self::importance(c);
                if !c.border && c.neighbors < limit {
                    c.border = true;
                    self.interior.remove(&mut self.cells, n);
                    self.exterior.push(&mut self.cells, n);
                } else if c.border {
                    self.exterior.update(&mut self.cells, n);
                } else {
                    self.interior.update(&mut self.cells, n);
                }
            }
        }
    }

    /// The cell at `key`, if any.
    pub fn cell_at(&self, key: &Key) -> Option<usize> {
        self.map.get(key).copied()
    }

    /// Cells on the border of the explored region.
    #[cfg(test)]
    pub fn exterior_count(&self) -> usize {
        self.exterior.0.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{RealVector, Se2};

    #[test]
    fn projections_follow_ompl_defaults() {
        let se2 = Se2::new(&[-1.0, -2.0], &[1.0, 2.0]).unwrap();
        let p = Projection::new(&se2);
        assert_eq!(p.idx, vec![0, 1]);
        // 20 cells across each bound: x cells 0.1 wide, y cells 0.2 wide.
        assert_eq!(p.key(&[-1.0, -2.0, 0.0])[..2], [0, 0]);
        assert_eq!(p.key(&[0.05, 1.99, 3.0])[..2], [10, 19]);
        let r7 = RealVector::unit_cube(7).unwrap();
        assert_eq!(Projection::new(&r7).idx, vec![0, 1]);
        let r3 = RealVector::unit_cube(3).unwrap();
        assert_eq!(Projection::new(&r3).idx, vec![0, 1, 2]);
        let r30 = RealVector::unit_cube(30).unwrap();
        assert_eq!(Projection::new(&r30).idx.len(), 4);
    }

    #[test]
    fn grid_tracks_interior_cells_and_importance() {
        let mut g = Grid::new(2);
        // A plus shape: the centre gets all four neighbours and becomes interior.
        let centre = g.add_motion([0, 0, 0, 0], 0, 1.0, 1.0);
        for (i, k) in [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, -1, 0, 0]].into_iter().enumerate() {
            g.add_motion(k, i + 1, 2.0, 0.0);
        }
        assert!(!g.cells[centre].border);
        assert_eq!((g.exterior_count(), g.interior.0.len()), (4, 1));
        assert_eq!(g.cell_at(&[0, 0, 0, 0]), Some(centre));
        // With border fraction 1 the exterior is always chosen; 0: the interior (u ≥ 0.8 =
        // the exterior fraction).
        let ext = g.select(0.5, 1.0);
        assert!(g.cells[ext].border);
        assert_eq!(g.select(0.9, 0.0), centre);
        // Importance orders the exterior heap: a failed cell sinks below the others.
        let top = g.exterior.top().unwrap();
        g.cells[top].score *= 1e-3;
        g.update(top);
        assert_ne!(g.exterior.top(), Some(top));
        assert!(g.exterior.0.iter().all(|&c| g.cells[c].border));
        // Removing a neighbour's only motion empties its cell: the centre is exterior again.
        g.remove_motion([1, 0, 0, 0], 1);
        assert_eq!(g.cell_at(&[1, 0, 0, 0]), None);
        assert!(g.cells[centre].border && g.motions == 4);
        assert_eq!((g.exterior_count(), g.interior.0.len()), (4, 0));
    }
}
