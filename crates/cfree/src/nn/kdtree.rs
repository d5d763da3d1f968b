//! A kd-tree with bucket leaves and tight bounding boxes, for every cfree space.
//!
//! **Construction** splits at the median of the coordinate with the largest weighted spread
//! (`select_nth_unstable`, O(d n log n) in all). Every node keeps the tight box of its points
//! in *canonical* coordinates (angles wrapped, quaternions with w ≥ 0); queries prune a
//! subtree when the lower bound of [`super::bound`] from the query to its box exceeds the
//! current best. Bounds come from the metric's [`Topology`], so the tree is exact for SO(2)
//! wrap-around (an arc bound, not a line), for q ≡ −q quaternions (both signs bounded, as in
//! Ichnowski & Alterovitz's SE(3) kd-tree), and for weighted compounds. Distances themselves
//! are always the metric's own, on the points as given, so results are bit-identical to the
//! linear scan.
//!
//! **Insertion** walks down by the split values, widens the boxes on the way (O(d log n)),
//! and splits a leaf at its median when it overflows. Leaves split where the data is, so the
//! tree follows the order an RRT inserts in (each point near an older one). Inserts in
//! sorted order (points along a line, a trajectory) would still grow one spine a level per
//! half leaf, so insertion keeps subtree sizes and, as in a scapegoat tree (Galperin &
//! Rivest), rebuilds the lowest subtree on the path whose height exceeds
//! log_{1/α}(size / leaf) + 2 for α = 0.7 (depth stays O(log n), amortised O(log n) work a
//! point: 10⁵ sorted inserts went from depth 3,765 to 25). The whole tree is also rebuilt
//! each time it doubles in size past 16k points, which re-chooses the split coordinates and
//! drops the nodes that partial rebuilds left unused.
//! Leaves keep their points in one arena (ids by slot, coordinates column by column within
//! each leaf, canonical coordinates for flat weighted-L2 metrics), laid out depth-first by
//! each rebuild, so a query reads a leaf without chasing a pointer, nodes stay 24 bytes, and
//! a leaf's squared distances are computed for all its points at once in SIMD lanes; the
//! metric's own distance is then taken only for the points whose squared distance passes
//! the current threshold.
//! **Cost of a query** (SE(2), 3k points: ~20 nodes reached, ~2 leaves scanned, ~9 inner
//! nodes expanded, ~7 box bounds, ~2,000 instructions) is set as much by mispredicted
//! branches as by instructions, so the flat search is written without data-dependent
//! branches where it can be (bounds by bit masks, a leaf's minimum found without a branch
//! per point and offered first, fixed trip counts, boxes widened by selections). The walk
//! is depth first, near child first: it goes straight on into the near child and stacks
//! only the far one, with an O(1) plane bound; the threshold is re-read only after a leaf.
//! SE(2)'s axis layout is compiled in, and on x86-64 CPUs with AVX2 the whole flat search
//! runs an AVX2 build (chosen at run time, no FMA, so answers are the same bit for bit):
//! there a leaf has exactly 32 slots (31 points by default, [`KDTREE_FLAT_LEAF_SIZE`]) and is
//! scanned in eight registers of four lanes, its minimum, that minimum's slot and the other
//! candidates taken as lane masks; box bounds are one register. (An AVX2 build of the leaf
//! loop alone, without the rest of the search, was tried: 15-20% slower planners.)
//! Splitting a leaf keeps its lower half in place, so the arena grows by one leaf a split.
//! **Small SE(2) trees sweep instead of walking** (nearest queries, AVX2, ≤ [`SWEEP_MAX`]
//! leaves, ~3,500 points): the query scans the leaf it descends to, then bounds every leaf's
//! box at once, four a register, from columns the tree keeps beside its nodes ([`Sweep`]),
//! and scans only the leaves within the threshold. That trades the walk's ~10
//! data-dependent prune decisions a query (most of them mispredicted) for ~40 branch-free
//! instructions per four leaves: RRT-Connect on the narrow passage 4-6% faster per seed,
//! the same answers (ties go by id, so the order of the leaves does not matter).
//! **Removal** takes the point out of its leaf in O(leaf size); boxes stay valid (they only
//! become looser) and the tree is rebuilt once half of it has been removed.
//!
//! **Where it falls back.** A metric with an [`Topology::Opaque`] part gives no bound, so the
//! tree keeps one leaf and scans it (use [`super::Gnat`] for such metrics). Like every
//! kd-tree it needs n ≫ 2^d to beat the scan (past ~16 dimensions of uniform data it visits
//! most leaves), and clustered data widens boxes less than it would a cell-based tree but
//! still costs more than uniform data.

use super::bound::{canonical_angle_distance, Bounder};
use super::{
    check_batch, k_nearest_by, nearest_by, slack, within_radius_at_most_by, within_radius_by,
    within_radius_into_by, within_radius_unsorted_by, Collect, NearestNeighbors, Neighbor, Store,
};
use crate::space::{Metric, Topology};
use crate::Result;
use std::sync::atomic::{AtomicU64, Ordering};

/// Default bucket size of a leaf.
pub const KDTREE_DEFAULT_LEAF_SIZE: usize = 24;

/// Default bucket size of a leaf of a flat weighted-L2 metric (SE(2), R^n × SO(2)^k) on a CPU
/// with AVX2: a leaf then fills its 32 slots before it splits, since the scan computes all 32
/// anyway (RRT-Connect on the narrow passage: 3% fewer instructions, 5% fewer mispredicted
/// branches than at 24; 40 and 48 slots were no better).
pub const KDTREE_FLAT_LEAF_SIZE: usize = CHUNK - 1;

const NONE: u32 = u32::MAX;

/// Trees grown point by point are rebuilt whole each time they double past this size. Below
/// it the leaf-by-leaf splits give as good a tree (SE(2), uniform inserts: 39.4 distance
/// evaluations a nearest query at 3k points against 39.3 rebuilt, 41.0 against 42.3 at 10k),
/// and the rebuilds were 6% of an RRT's instructions; past it, splits chosen from 25 points
/// each drift (62.7 evaluations at 30k against 34.8, 72 against 38 at 10⁶).
const FULL_REBUILD_FROM: usize = 16_384;

#[derive(Debug, Clone)]
enum Node {
    Inner {
        axis: u32,
        split: f64,
        left: u32,
        right: u32,
    },
    /// Points in arena slots `start .. start + len` (room for `cap`) of `leaf_ids` and
    /// `leaf_pts`, so a leaf is read without a pointer chase and neighbouring leaves of a
    /// (re)built tree lie next to each other. Coordinates are stored by column: coordinate
    /// `k` of the leaf's `i`-th point is `leaf_pts[start·d + k·cap + i]`, so a leaf's
    /// distances are computed a coordinate at a time over all its points (vectorised).
    Leaf {
        start: u32,
        len: u32,
        cap: u32,
        no_split_below: u32,
    },
}

/// A weighted-L2 product of L2 reals and angles (SE(2), R^n × SO(2)^k, …): the squared
/// distance is Σ w_k g_k² over coordinates, so bounds and leaf filters need no square root
/// and no remainder (leaves of such a tree hold canonical coordinates).
#[derive(Debug, Clone)]
struct Flat {
    w: Vec<f64>,
    angle: Vec<bool>,
    /// `w` on real axes, 0 on angles: the weight of a split plane's gap (an angle's plane
    /// bounds nothing, the circle goes round it).
    plane_w: Vec<f64>,
    /// Whether the axes are SE(2)'s (x, y real, θ an angle): the layout of [`SE2_MASK`].
    se2: bool,
}

impl Flat {
    fn new(w: Vec<f64>, angle: Vec<bool>) -> Self {
        let plane_w = w.iter().zip(&angle).map(|(&w, &a)| if a { 0.0 } else { w }).collect();
        let se2 = angle == [false, false, true];
        Flat { w, angle, plane_w, se2 }
    }
}

/// Angle-axis mask for [`Flat`]'s compile-time specialisations: bit k set when coordinate k
/// is an angle; `DYNAMIC` reads `Flat::angle` at run time instead.
const DYNAMIC: u64 = u64::MAX;
/// SE(2): x, y real, θ an angle.
const SE2_MASK: u64 = 0b100;

impl Flat {
    /// Whether coordinate `k` is an angle (known at compile time unless `A` is `DYNAMIC`).
    #[inline(always)]
    fn is_angle<const A: u64>(&self, k: usize) -> bool {
        if A == DYNAMIC {
            self.angle[k]
        } else {
            A >> k & 1 == 1
        }
    }

    /// A lower bound on ρ² from canonical `c` to the box `[lo, hi]`, rounded down. `D` is
    /// the dimension when known at compile time (0: `c.len()`), `A` the angle axes.
    #[inline(always)]
    fn bound_sq<const D: usize, const A: u64>(&self, c: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
        let n = if D == 0 { c.len() } else { D };
        let (c, lo, hi, w) = (&c[..n], &lo[..n], &hi[..n], &self.w[..n]);
        let mut s = 0.0;
        for k in 0..n {
            let (x, l, h) = (c[k], lo[k], hi[k]);
            // Selections by masks, not branches: the side of the box is a coin toss to a
            // branch predictor (no NaN here: every point and query is checked on the way in).
            let real = || {
                let g = sel(l - x > x - h, l - x, x - h);
                sel(g > 0.0, g, 0.0)
            };
            let arc = || {
                let (a, b) = (canonical_angle_distance(x, l), canonical_angle_distance(x, h));
                sel(x >= l && x <= h, 0.0, sel(a < b, a, b))
            };
            let g = if A == DYNAMIC {
                sel(self.angle[k], arc(), real())
            } else if self.is_angle::<A>(k) {
                arc()
            } else {
                real()
            };
            s += w[k] * g * g;
        }
        s * (1.0 - 1e-12)
    }
}

impl Flat {
    /// [`Flat::bound_sq`] for three coordinates in AVX2 lanes: the same selections (`max`
    /// and `min` are the comparisons `sel` makes), the same products and the same sum, in
    /// the same order, so the same bound bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn bound3_avx2<const A: u64>(&self, c: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
        use std::arch::x86_64::*;
        assert!(c.len() >= 3 && lo.len() >= 3 && hi.len() >= 3 && self.w.len() >= 3);
        let three = _mm256_set_epi64x(0, -1, -1, -1);
        let load = |p: &[f64]| _mm256_maskload_pd(p.as_ptr(), three);
        let (x, l, h, w) = (load(c), load(lo), load(hi), load(&self.w));
        let zero = _mm256_setzero_pd();
        // Real axes: max(l − x, x − h, 0).
        let real = _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(l, x), _mm256_sub_pd(x, h)), zero);
        // Angles: 0 inside the arc [l, h], else the shorter way round to its nearer end.
        let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
        let tau = _mm256_set1_pd(std::f64::consts::TAU);
        let circ = |a: __m256d, b: __m256d| {
            let d = _mm256_and_pd(_mm256_sub_pd(a, b), abs);
            _mm256_min_pd(_mm256_sub_pd(tau, d), d)
        };
        let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(x, l), _mm256_cmp_pd::<_CMP_LE_OQ>(x, h));
        let arc = _mm256_blendv_pd(_mm256_min_pd(circ(x, l), circ(x, h)), zero, inside);
        let angle = if A == DYNAMIC {
            let m = |k: usize| -(self.angle[k] as i64);
            _mm256_castsi256_pd(_mm256_set_epi64x(0, m(2), m(1), m(0)))
        } else {
            let m = |k: usize| -((A >> k & 1) as i64);
            _mm256_castsi256_pd(_mm256_set_epi64x(0, m(2), m(1), m(0)))
        };
        let g = _mm256_blendv_pd(real, arc, angle);
        let v = _mm256_mul_pd(_mm256_mul_pd(w, g), g);
        // ((v0 + v1) + v2), the scalar loop's order.
        let v01 = _mm256_castpd256_pd128(v);
        let s = _mm_add_sd(_mm_add_sd(v01, _mm_unpackhi_pd(v01, v01)), _mm256_extractf128_pd::<1>(v));
        _mm_cvtsd_f64(s) * (1.0 - 1e-12)
    }
}

/// `if c { a } else { b }` without a branch (a mask on the bits).
#[inline(always)]
fn sel(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// Whether this CPU has AVX2 (false off x86-64).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// A LIFO stack of search entries on the machine stack, spilling to the heap past 64.
/// The array is left uninitialised (a query that visits two leaves touches a few entries;
/// filling all 64 cost more than the rest of a small query).
struct Stack<T: Copy> {
    arr: [std::mem::MaybeUninit<T>; 64],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    fn new() -> Self {
        Stack { arr: [const { std::mem::MaybeUninit::uninit() }; 64], len: 0, spill: Vec::new() }
    }

    #[inline(always)]
    fn push(&mut self, x: T) {
        if self.len < 64 {
            self.arr[self.len].write(x);
            self.len += 1;
        } else {
            self.spill.push(x);
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        if let Some(x) = self.spill.pop() {
            return Some(x);
        }
        (self.len > 0).then(|| {
            self.len -= 1;
            // SAFETY: entries below `len` were written by `push` and `T: Copy`.
            unsafe { self.arr[self.len].assume_init() }
        })
    }
}

/// Points of a leaf at a time: ρ² of up to this many are computed in one pass.
const CHUNK: usize = 32;

/// Widens box `b` (lo then hi, `D` coordinates each; `D = 0`: `b.len() / 2`) to take `c`.
/// Selections, not branches (whether a point widens a box is a coin toss near the leaves:
/// these were a tenth of an RRT-Connect's mispredicted branches).
#[inline(always)]
fn widen_box<const D: usize>(b: &mut [f64], c: &[f64]) {
    let d = if D == 0 { b.len() / 2 } else { D };
    let (lo, hi) = b[..2 * d].split_at_mut(d);
    for k in 0..d {
        let x = c[k];
        lo[k] = if x < lo[k] { x } else { lo[k] };
        hi[k] = if x > hi[k] { x } else { hi[k] };
    }
}

/// A flat leaf scan's rounding allowance: ρ² · ROUND ≤ threshold² lets a point through.
const ROUND: f64 = 1.0 - 1e-12;

/// The collector's threshold with its slack, squared: what a leaf's ρ² are compared with.
#[inline(always)]
fn threshold_sq<C: Collect>(col: &C) -> f64 {
    let t = slack(col.threshold());
    t * t
}

/// Scans a leaf's column block (stride `cap`) from canonical `c`: computes ρ² (Σ w_k g_k²,
/// summed over k in order, so for weights of 1 it is the Euclidean square bit for bit) for
/// a chunk of points a coordinate at a time, then offers every point whose ρ²·`round` is
/// within the current threshold squared; `offer(id, ρ²)` decides with the metric's own
/// distance. Written against branch mispredictions, which cost more here than instructions:
/// a leaf that fits one chunk is computed over all `cap` slots (the same trip count for
/// every leaf of a tree, so the loop exits are predicted; slots past the leaf's points hold
/// finite stale values and are never offered), a chunk whose minimum fails the threshold is
/// skipped on one branch, and a nearest-point search ([`Collect::NEAREST`]) offers the
/// chunk's minimum first, so the threshold drops before the other points are compared and
/// their comparisons almost all go the same way.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn scan_leaf<const D: usize, const A: u64, const AVX: bool, C: Collect, F: Fn(u32, f64)>(
    f: &Flat,
    c: &[f64],
    block: &[f64],
    cap: usize,
    ids: &[u32],
    col: &C,
    round: f64,
    offer: F,
) {
    #[cfg(target_arch = "x86_64")]
    if AVX && cap == CHUNK {
        // SAFETY: `AVX` is set only in the AVX2 build of the search, run where the CPU has it.
        return unsafe { scan_full_leaf_avx2::<D, A, C, F>(f, c, block, ids, col, round, offer) };
    }
    let n = if D == 0 { c.len() } else { D };
    let mut buf = [0.0f64; CHUNK];
    let mut base = 0;
    while base < ids.len() {
        let m = (ids.len() - base).min(CHUNK);
        let width = if base == 0 && cap <= CHUNK { cap } else { m };
        let out = &mut buf[..width];
        for k in 0..n {
            let col_k = &block[k * cap + base..k * cap + base + width];
            let (ck, w) = (c[k], f.w[k]);
            // The first coordinate stores, the others add (0 + x = x: the same sums).
            match (f.is_angle::<A>(k), k == 0) {
                (true, first) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = (x - ck).abs();
                        let h = std::f64::consts::TAU - g;
                        let g = if h < g { h } else { g };
                        *o = if first { w * g * g } else { *o + w * g * g };
                    }
                }
                (false, true) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = x - ck;
                        *o = w * g * g;
                    }
                }
                (false, false) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = x - ck;
                        *o += w * g * g;
                    }
                }
            }
        }
        let (ids, out) = (&ids[base..base + m], &buf[..m]);
        base += m;
        // The minimum and where it is, without a branch per point.
        let (mut lo, mut at) = (out[0], 0);
        for (i, &x) in out.iter().enumerate().skip(1) {
            let less = x < lo;
            lo = if less { x } else { lo };
            at = if less { i } else { at };
        }
        // The threshold changes only when a point is offered.
        let mut t2 = threshold_sq(col);
        if lo * round > t2 {
            continue;
        }
        if C::NEAREST {
            offer(ids[at], lo);
            t2 = threshold_sq(col);
        }
        for i in 0..m {
            if out[i] * round <= t2 && !(C::NEAREST && i == at) {
                offer(ids[i], out[i]);
                t2 = threshold_sq(col);
            }
        }
    }
}

/// [`scan_leaf`] for a leaf whose room is exactly [`CHUNK`] slots (every leaf of a tree with
/// the default leaf size), in AVX2: the chunk's ρ² stay in eight registers of four lanes,
/// their minimum is a tree of `min`s, and its position and the candidates are bit masks
/// over the lanes (slots past the leaf's points are set to +∞ and masked off), so the scan
/// has one data-dependent branch unless a point is offered. The same sums (no FMA, the
/// coordinates added in order), the same offers in the same order as [`scan_leaf`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn scan_full_leaf_avx2<const D: usize, const A: u64, C: Collect, F: Fn(u32, f64)>(
    f: &Flat,
    c: &[f64],
    block: &[f64],
    ids: &[u32],
    col: &C,
    round: f64,
    offer: F,
) {
    use std::arch::x86_64::*;
    const Q: usize = CHUNK / 4;
    let n = if D == 0 { c.len() } else { D };
    assert!(block.len() >= n * CHUNK && ids.len() <= CHUNK);
    if ids.is_empty() {
        return;
    }
    let mut acc = [_mm256_setzero_pd(); Q];
    let abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let tau = _mm256_set1_pd(std::f64::consts::TAU);
    for k in 0..n {
        let (ck, w) = (_mm256_set1_pd(c[k]), _mm256_set1_pd(f.w[k]));
        let angle = f.is_angle::<A>(k);
        let col_k = block.as_ptr().add(k * CHUNK);
        for (j, a) in acc.iter_mut().enumerate() {
            let mut g = _mm256_sub_pd(_mm256_loadu_pd(col_k.add(4 * j)), ck);
            if angle {
                // |g|, then the shorter way round: `if h < g { h } else { g }` is min(h, g).
                g = _mm256_and_pd(g, abs_mask);
                g = _mm256_min_pd(_mm256_sub_pd(tau, g), g);
            }
            let v = _mm256_mul_pd(_mm256_mul_pd(w, g), g);
            *a = if k == 0 { v } else { _mm256_add_pd(*a, v) };
        }
    }
    let m = ids.len();
    let live: u64 = (1u64 << m) - 1;
    let mf = _mm256_set1_pd(m as f64);
    let inf = _mm256_set1_pd(f64::INFINITY);
    let mut lo4 = inf;
    for (j, a) in acc.iter_mut().enumerate() {
        let b = 4.0 * j as f64;
        let slot = _mm256_set_pd(b + 3.0, b + 2.0, b + 1.0, b);
        *a = _mm256_blendv_pd(inf, *a, _mm256_cmp_pd::<_CMP_LT_OQ>(slot, mf));
        lo4 = _mm256_min_pd(*a, lo4);
    }
    let lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo4), _mm256_extractf128_pd::<1>(lo4));
    let lo = _mm_cvtsd_f64(_mm_min_sd(_mm_unpackhi_pd(lo2, lo2), lo2));
    let mut t2 = threshold_sq(col);
    if lo * round > t2 {
        return;
    }
    let mut skip = 0u64;
    if C::NEAREST {
        let l = _mm256_set1_pd(lo);
        let mut eq = 0u64;
        for (j, a) in acc.iter().enumerate() {
            eq |= (_mm256_movemask_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(*a, l)) as u64) << (4 * j);
        }
        let at = (eq & live).trailing_zeros() as usize;
        offer(ids[at], lo);
        t2 = threshold_sq(col);
        skip = 1u64 << at;
    }
    let (r, t) = (_mm256_set1_pd(round), _mm256_set1_pd(t2));
    let mut cand = 0u64;
    for (j, a) in acc.iter().enumerate() {
        let pass = _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_mul_pd(*a, r), t);
        cand |= (_mm256_movemask_pd(pass) as u64) << (4 * j);
    }
    cand &= live & !skip;
    if cand == 0 {
        return;
    }
    let mut out = [0.0f64; CHUNK];
    for (j, a) in acc.iter().enumerate() {
        _mm256_storeu_pd(out.as_mut_ptr().add(4 * j), *a);
    }
    while cand != 0 {
        let i = cand.trailing_zeros() as usize;
        cand &= cand - 1;
        // The threshold may have fallen since the mask was taken.
        if out[i] * round <= t2 {
            offer(ids[i], out[i]);
            t2 = threshold_sq(col);
        }
    }
}

/// Leaves of a tree the sweep takes at most (≈ 3,500 points at the default leaf size): past
/// that, bounding every leaf costs more than the walk's mispredictions.
const SWEEP_MAX: usize = 128;

/// The leaves of a small SE(2) tree (flat, on AVX2) as columns of their boxes — lower x, y,
/// θ, then upper — padded to a multiple of 4 with empty boxes (+∞ below, −∞ above: an
/// infinite bound). A nearest query scans the leaf that holds the query, then bounds every
/// leaf at once, four in the lanes of a register, and scans only those within the
/// threshold: a few branches a query where the walk took ~10 data-dependent prune
/// decisions, most of them mispredicted. Current while `version` equals the tree's (every
/// new node bumps it): a leaf split updates it in place, other changes rebuild it (a
/// traversal); insertion widens a leaf's columns with its box (`slot`).
#[derive(Debug, Clone)]
struct Sweep {
    version: u64,
    /// Whether the tree had at most [`SWEEP_MAX`] leaves at `version`.
    valid: bool,
    /// Leaf node ids by ordinal.
    leaves: Vec<u32>,
    cols: [Vec<f64>; 6],
    /// Per node: its ordinal, or NONE.
    slot: Vec<u32>,
}

impl Default for Sweep {
    fn default() -> Self {
        Sweep { version: u64::MAX, valid: false, leaves: vec![], cols: Default::default(), slot: vec![] }
    }
}

/// A dynamic kd-tree over a metric with a known [`Topology`].
pub struct KdTree<M> {
    metric: M,
    bounder: Bounder,
    flat: Option<Box<Flat>>,
    /// Unit weights, no angles: the leaf scan of the Euclidean path.
    ones: Box<Flat>,
    store: Store,
    /// Canonical coordinates by id.
    canon: Vec<f64>,
    nodes: Vec<Node>,
    /// Per node: `dim` lower then `dim` upper canonical coordinates.
    boxes: Vec<f64>,
    /// The leaves' arena: ids and coordinates by slot (`pts_dim` per slot). Slots of leaves
    /// that split or moved stay unused until the next rebuild, which lays leaves out afresh
    /// in depth-first order (the tree rebuilds as it doubles, so the arena stays O(n)).
    leaf_ids: Vec<u32>,
    leaf_pts: Vec<f64>,
    /// Coordinates per arena slot: `dim` where the leaf scan reads them (flat and Euclidean
    /// metrics), 0 otherwise (the general search reads the points from the store).
    pts_dim: usize,
    leaf_of: Vec<u32>,
    /// Per node: points inserted under it since it was built (removals not subtracted).
    sizes: Vec<u32>,
    /// Nodes left unreachable by partial rebuilds (dropped by the next full rebuild).
    garbage: usize,
    /// Scratch: the node path of the insertion in progress.
    path: Vec<u32>,
    root: u32,
    leaf_size: usize,
    built: usize,
    removed_since_build: usize,
    evals: AtomicU64,
    /// Whether the CPU has AVX2 (the flat search then runs its AVX2 build).
    avx2: bool,
    /// Bumped by every new node and every rebuild (see [`Sweep`]).
    version: u64,
    sweep: Sweep,
}

impl<M: Metric> KdTree<M> {
    /// An empty tree over `metric` with the default leaf size ([`KDTREE_DEFAULT_LEAF_SIZE`];
    /// [`KDTREE_FLAT_LEAF_SIZE`] for weighted-L2 products of reals and angles on a CPU with
    /// AVX2, whose leaves are scanned a chunk of slots at a time).
    pub fn new(metric: M) -> Self {
        let mut t = Self::with_leaf_size(metric, KDTREE_DEFAULT_LEAF_SIZE);
        if t.flat.is_some() && t.avx2 {
            t.leaf_size = KDTREE_FLAT_LEAF_SIZE;
        }
        t
    }

    /// An empty tree with leaves of up to `leaf_size` (≥ 1) points.
    pub fn with_leaf_size(metric: M, leaf_size: usize) -> Self {
        let topo = metric.topology();
        let d = metric.dim();
        let bounder =
            if topo.len() == d { Bounder::new(&topo) } else { Bounder::new(&Topology::Opaque { len: d }) };
        let leaf_size = if bounder.prunes() { leaf_size.max(1) } else { usize::MAX };
        let flat = bounder.flat_weights().map(|(w, angle)| Box::new(Flat::new(w, angle)));
        let pts_dim = if flat.is_some() || bounder.is_euclidean() { d } else { 0 };
        KdTree {
            metric,
            bounder,
            flat,
            ones: Box::new(Flat::new(vec![1.0; d], vec![false; d])),
            store: Store::new(d),
            canon: vec![],
            nodes: vec![],
            boxes: vec![],
            leaf_ids: vec![],
            leaf_pts: vec![],
            pts_dim,
            leaf_of: vec![],
            sizes: vec![],
            garbage: 0,
            path: vec![],
            root: NONE,
            leaf_size,
            built: 0,
            removed_since_build: 0,
            evals: AtomicU64::new(0),
            avx2: has_avx2(),
            version: 0,
            sweep: Sweep::default(),
        }
    }

    /// Whether the metric's topology lets the tree prune (false: it scans one leaf).
    pub fn prunes(&self) -> bool {
        self.bounder.prunes()
    }

    /// Which search the tree runs (for tests): "euclidean", "se2" (the flat search with
    /// SE(2)'s layout compiled in), "flat3", "flat" or "general".
    #[cfg(test)]
    pub(crate) fn search_kind(&self) -> &'static str {
        match &self.flat {
            _ if self.bounder.is_euclidean() => "euclidean",
            Some(f) if f.se2 => "se2",
            Some(f) if f.angle.len() == 3 => "flat3",
            Some(_) => "flat",
            None => "general",
        }
    }

    /// Whether nearest queries sweep the leaves now (`None`: this tree never does; for tests).
    #[cfg(test)]
    pub(crate) fn sweeping(&self) -> Option<bool> {
        let can = self.avx2 && self.flat.as_deref().is_some_and(|f| f.se2);
        can.then_some(self.sweep.valid && self.sweep.version == self.version)
    }

    /// Leaves reachable from the root (for tests).
    #[cfg(test)]
    pub(crate) fn leaf_count(&self) -> usize {
        let (mut stack, mut leaves) = (vec![self.root], 0);
        while let Some(n) = stack.pop().filter(|&n| n != NONE) {
            match self.nodes[n as usize] {
                Node::Inner { left, right, .. } => stack.extend([left, right]),
                Node::Leaf { .. } => leaves += 1,
            }
        }
        leaves
    }

    /// Turns the AVX2 build of the flat search off (for tests: the default build must give
    /// the same answers bit for bit).
    #[cfg(test)]
    pub(crate) fn without_avx2(mut self) -> Self {
        self.avx2 = false;
        self
    }

    /// Depth of the deepest leaf (0 for a single leaf).
    pub fn depth(&self) -> usize {
        fn rec(t: &[Node], n: u32) -> usize {
            match &t[n as usize] {
                Node::Leaf { .. } => 0,
                Node::Inner { left, right, .. } => 1 + rec(t, *left).max(rec(t, *right)),
            }
        }
        if self.root == NONE {
            0
        } else {
            rec(&self.nodes, self.root)
        }
    }

    fn dim(&self) -> usize {
        self.store.dim
    }

    fn new_node(&mut self, node: Node, lo: &[f64], hi: &[f64], size: usize) -> u32 {
        self.version += 1;
        self.nodes.push(node);
        self.sizes.push(size as u32);
        self.boxes.extend_from_slice(lo);
        self.boxes.extend_from_slice(hi);
        (self.nodes.len() - 1) as u32
    }

    fn node_box(&self, n: u32) -> (&[f64], &[f64]) {
        self.node_box_d::<0>(n)
    }

    /// [`Self::node_box`] for a dimension known at compile time (`D = 0`: the tree's).
    #[inline(always)]
    fn node_box_d<const D: usize>(&self, n: u32) -> (&[f64], &[f64]) {
        let d = if D == 0 { self.dim() } else { D };
        let b = &self.boxes[n as usize * 2 * d..(n as usize + 1) * 2 * d];
        b.split_at(d)
    }

    /// Room for a leaf of `len` points (and a little growth) at the end of the arena.
    fn alloc(&mut self, len: usize) -> (u32, u32) {
        let base = if self.leaf_size == usize::MAX { 16 } else { self.leaf_size + 1 };
        // Where the AVX2 leaf scan runs, leaves of the usual sizes get exactly a chunk's room
        // (it computes a whole chunk at once; elsewhere the scan's width is the room).
        let full = self.flat.is_some() && self.avx2 && (CHUNK / 2..=CHUNK).contains(&base);
        let base = if full { CHUNK } else { base };
        let cap = base.max(len);
        let start = self.leaf_ids.len();
        self.leaf_ids.resize(start + cap, NONE);
        self.leaf_pts.resize((start + cap) * self.pts_dim, 0.0);
        (start as u32, cap as u32)
    }

    /// A leaf's ids and its block of coordinate columns (stride `cap`).
    #[inline(always)]
    fn leaf(&self, start: u32, len: u32, cap: u32) -> (&[u32], &[f64]) {
        self.leaf_d::<0>(start, len, cap)
    }

    /// [`Self::leaf`] for a flat tree of a dimension known at compile time (`D = 0`: the
    /// tree's `pts_dim`; a flat tree stores all `D` coordinates).
    #[inline(always)]
    fn leaf_d<const D: usize>(&self, start: u32, len: u32, cap: u32) -> (&[u32], &[f64]) {
        let d = if D == 0 { self.pts_dim } else { D };
        let (s, l, c) = (start as usize, len as usize, cap as usize);
        (&self.leaf_ids[s..s + l], &self.leaf_pts[s * d..(s + c) * d])
    }

    /// Writes point `id` as the `i`-th point of the leaf at `start` (room `cap`): canonical
    /// coordinates for a flat metric, as given for a Euclidean one, none otherwise.
    fn put(&mut self, start: u32, cap: u32, i: usize, id: u32) {
        let (d, s, c) = (self.pts_dim, start as usize, cap as usize);
        self.leaf_ids[s + i] = id;
        let src = if self.flat.is_some() {
            &self.canon[id as usize * d..(id as usize + 1) * d]
        } else {
            &self.store.get(id as usize)[..d]
        };
        for (k, &x) in src.iter().enumerate() {
            self.leaf_pts[s * d + k * c + i] = x;
        }
    }

    /// Tight box of the canonical points with the given ids.
    fn bbox(&self, ids: &[u32]) -> (Vec<f64>, Vec<f64>) {
        let canon = &self.canon;
        let d = self.dim();
        let mut lo = vec![f64::INFINITY; d];
        let mut hi = vec![f64::NEG_INFINITY; d];
        for &i in ids {
            let c = &canon[i as usize * d..(i as usize + 1) * d];
            // Plain comparisons, not f64::min/max (coordinates are never NaN: every point
            // is checked on the way in), so the loop is a compare and a select per bound.
            for ((l, h), &x) in lo.iter_mut().zip(hi.iter_mut()).zip(c) {
                *l = if x < *l { x } else { *l };
                *h = if x > *h { x } else { *h };
            }
        }
        (lo, hi)
    }

    /// The coordinate of largest weighted spread, or None when all points coincide.
    fn split_axis(&self, lo: &[f64], hi: &[f64]) -> Option<usize> {
        let mut best = (0.0, None);
        for k in 0..self.dim() {
            let s = (hi[k] - lo[k]) * self.bounder.scale[k];
            if s > best.0 {
                best = (s, Some(k));
            }
        }
        best.1
    }

    /// Builds a subtree over `ids`.
    fn build(&mut self, ids: &mut [u32]) -> u32 {
        let (lo, hi) = self.bbox(ids);
        let axis = if ids.len() > self.leaf_size { self.split_axis(&lo, &hi) } else { None };
        let Some(axis) = axis else {
            let (start, cap) = self.alloc(ids.len());
            return self.new_leaf(ids, start, cap, &lo, &hi);
        };
        let split = self.median_split(ids, axis);
        let n = self.new_node(
            Node::Inner { axis: axis as u32, split, left: NONE, right: NONE },
            &lo,
            &hi,
            ids.len(),
        );
        let mid = ids.len() / 2;
        let (l, r) = ids.split_at_mut(mid);
        let left = self.build(l);
        let right = self.build(r);
        self.nodes[n as usize] = Node::Inner { axis: axis as u32, split, left, right };
        n
    }

    /// A leaf node of `ids` (box `lo`, `hi`) in the arena slots at `start` (room `cap`).
    fn new_leaf(&mut self, ids: &[u32], start: u32, cap: u32, lo: &[f64], hi: &[f64]) -> u32 {
        for (k, &i) in ids.iter().enumerate() {
            self.put(start, cap, k, i);
        }
        let leaf = Node::Leaf { start, len: ids.len() as u32, cap, no_split_below: 2 * ids.len() as u32 };
        let n = self.new_node(leaf, lo, hi, ids.len());
        for &i in ids {
            self.leaf_of[i as usize] = n;
        }
        n
    }

    /// Puts the lower half (by coordinate `axis`) of `ids` first; returns the median value.
    fn median_split(&self, ids: &mut [u32], axis: usize) -> f64 {
        let d = self.dim();
        let canon = &self.canon;
        let mid = ids.len() / 2;
        ids.select_nth_unstable_by(mid, |a, b| {
            canon[*a as usize * d + axis].total_cmp(&canon[*b as usize * d + axis])
        });
        canon[ids[mid] as usize * d + axis]
    }

    /// Rebuilds the whole tree from the live points.
    fn rebuild(&mut self) {
        self.version += 1;
        let mut ids: Vec<u32> =
            (0..self.store.alive.len() as u32).filter(|&i| self.store.alive[i as usize]).collect();
        self.nodes.clear();
        self.sizes.clear();
        self.garbage = 0;
        self.boxes.clear();
        self.leaf_ids.clear();
        self.leaf_pts.clear();
        self.leaf_of.resize(self.store.alive.len(), NONE);
        self.root = if ids.is_empty() { NONE } else { self.build(&mut ids) };
        self.built = ids.len();
        self.removed_since_build = 0;
    }

    fn widen(&mut self, n: u32, c: &[f64]) {
        let d = self.dim();
        let b = &mut self.boxes[n as usize * 2 * d..(n as usize + 1) * 2 * d];
        // SE(2)'s three coordinates unrolled (the iterator chain was 2% of an RRT-Connect).
        match d {
            3 => widen_box::<3>(b, c),
            _ => widen_box::<0>(b, c),
        }
        // A leaf of the sweep: its columns follow the box.
        if let Some(&o) = self.sweep.slot.get(n as usize).filter(|&&o| o != NONE) {
            for (k, col) in self.sweep.cols.iter_mut().enumerate() {
                col[o as usize] = b[k];
            }
        }
    }

    /// Rebuilds the sweep after the tree changed shape (see [`Sweep`]); a no-op unless the
    /// tree is a flat SE(2) one on AVX2, and leaves it invalid past [`SWEEP_MAX`] leaves.
    fn refresh_sweep(&mut self) {
        if self.sweep.version == self.version || !self.avx2 || !self.flat.as_deref().is_some_and(|f| f.se2) {
            return;
        }
        let sw = &mut self.sweep;
        (sw.version, sw.valid) = (self.version, false);
        sw.leaves.clear();
        sw.slot.clear();
        if self.root != NONE {
            let mut stack = vec![self.root];
            while let Some(n) = stack.pop() {
                match self.nodes[n as usize] {
                    Node::Inner { left, right, .. } => stack.extend([right, left]),
                    Node::Leaf { .. } => sw.leaves.push(n),
                }
                if sw.leaves.len() > SWEEP_MAX {
                    return;
                }
            }
        }
        let padded = sw.leaves.len().div_ceil(4) * 4;
        sw.slot.resize(self.nodes.len(), NONE);
        for (k, col) in sw.cols.iter_mut().enumerate() {
            col.clear();
            col.resize(padded, if k < 3 { f64::INFINITY } else { f64::NEG_INFINITY });
        }
        for (o, &n) in sw.leaves.iter().enumerate() {
            sw.slot[n as usize] = o as u32;
            let b = &self.boxes[n as usize * 6..n as usize * 6 + 6];
            for (k, col) in sw.cols.iter_mut().enumerate() {
                col[o] = b[k];
            }
        }
        sw.valid = true;
    }

    /// After leaf `n` split into leaves `left` and `right` (the tree at version `before`
    /// until then): `left` takes `n`'s ordinal, `right` a new one — the sweep stays current
    /// without a traversal. Otherwise (a split into more than two leaves, a sweep already
    /// stale) `refresh_sweep` rebuilds it.
    fn sweep_split(&mut self, n: u32, left: u32, right: u32, before: u64) {
        let leaves = |t: &Self, m: u32| matches!(t.nodes[m as usize], Node::Leaf { .. });
        let sw = &self.sweep;
        if !(sw.valid && sw.version == before && leaves(self, left) && leaves(self, right)) {
            return;
        }
        let sw = &mut self.sweep;
        let o = sw.slot[n as usize];
        sw.slot[n as usize] = NONE;
        sw.slot.resize(self.nodes.len(), NONE);
        if sw.leaves.len() == SWEEP_MAX {
            (sw.valid, sw.version) = (false, self.version);
            sw.slot.clear();
            return;
        }
        sw.leaves[o as usize] = left;
        sw.slot[left as usize] = o;
        let r = sw.leaves.len() as u32;
        sw.leaves.push(right);
        sw.slot[right as usize] = r;
        if sw.cols[0].len() < sw.leaves.len() {
            for (k, col) in sw.cols.iter_mut().enumerate() {
                col.extend([if k < 3 { f64::INFINITY } else { f64::NEG_INFINITY }; 4]);
            }
        }
        for (m, at) in [(left, o as usize), (right, r as usize)] {
            let b = &self.boxes[m as usize * 6..m as usize * 6 + 6];
            for (k, col) in sw.cols.iter_mut().enumerate() {
                col[at] = b[k];
            }
        }
        sw.version = self.version;
    }

    /// Stores `q` under a new id, with its canonical coordinates.
    fn push(&mut self, q: &[f64]) -> usize {
        let id = self.store.push(q);
        let d = self.dim();
        self.canon.resize(self.store.coords.len(), 0.0);
        let (store, canon) = (&self.store, &mut self.canon);
        let (q, c) = (store.get(id), &mut canon[id * d..(id + 1) * d]);
        self.bounder.canonical(q, c);
        self.leaf_of.resize(self.store.alive.len(), NONE);
        id
    }

    /// Inserts stored point `id` into the tree.
    fn insert(&mut self, id: usize) {
        let d = self.dim();
        let c = std::mem::take(&mut self.canon);
        let ci = &c[id * d..(id + 1) * d];
        if self.root == NONE {
            let (start, cap) = self.alloc(0);
            self.root = self.new_node(Node::Leaf { start, len: 0, cap, no_split_below: 0 }, ci, ci, 0);
        }
        let mut n = self.root;
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        loop {
            self.widen(n, ci);
            path.push(n);
            self.sizes[n as usize] += 1;
            match &self.nodes[n as usize] {
                Node::Inner { axis, split, left, right } => {
                    n = if ci[*axis as usize] < *split { *left } else { *right };
                }
                Node::Leaf { .. } => break,
            }
        }
        self.canon = c;
        let Node::Leaf { start, len, cap, no_split_below } = self.nodes[n as usize] else { unreachable!() };
        let (start, cap) = if len < cap {
            (start, cap)
        } else {
            // Full (a leaf that cannot split yet): move it to twice the room.
            let (s2, c2) = self.alloc(2 * cap as usize);
            let (s, l, c) = (start as usize, len as usize, cap as usize);
            self.leaf_ids.copy_within(s..s + l, s2 as usize);
            let d = self.pts_dim;
            for k in 0..d {
                let from = s * d + k * c;
                self.leaf_pts.copy_within(from..from + l, s2 as usize * d + k * c2 as usize);
            }
            (s2, c2)
        };
        self.put(start, cap, len as usize, id as u32);
        self.nodes[n as usize] = Node::Leaf { start, len: len + 1, cap, no_split_below };
        self.leaf_of[id] = n;
        if len as usize + 1 > self.leaf_size && len + 1 >= no_split_below {
            self.split_leaf(n);
        }
        self.rebalance(&path);
        self.path = path;
    }

    /// Whether a subtree of `size` points is too tall at `height` (α = 0.7 weight balance,
    /// two levels of slack so that ordinary incremental trees never trigger it).
    fn too_tall(&self, height: usize, size: u32) -> bool {
        // The bound is at least log2⌊size / leaf⌋ + 2: below that, no logarithm is needed.
        if height <= (size as usize / self.leaf_size).max(1).ilog2() as usize + 2 {
            return false;
        }
        const LOG2_INV_ALPHA: f64 = 0.514_573_172_829_758; // log2(1 / 0.7)
        let leaves = (size as f64 / self.leaf_size as f64).max(1.0);
        height as f64 > leaves.log2() / LOG2_INV_ALPHA + 2.0
    }

    /// After an insertion along `path` (root first, the leaf last): rebuilds the lowest
    /// subtree on it that is too tall for its size, if the leaf is too deep for the tree.
    fn rebalance(&mut self, path: &[u32]) {
        let depth = path.len() - 1;
        if self.leaf_size == usize::MAX || !self.too_tall(depth, self.sizes[self.root as usize]) {
            return;
        }
        for i in (0..depth).rev() {
            if self.too_tall(depth - i, self.sizes[path[i] as usize]) {
                self.rebuild_subtree(path[i]);
                return;
            }
        }
    }

    /// Rebuilds the subtree at node `n` in place from the points in its leaves.
    fn rebuild_subtree(&mut self, n: u32) {
        let mut ids = vec![];
        let mut stack = vec![n];
        let mut old = 0;
        while let Some(m) = stack.pop() {
            old += 1;
            match self.nodes[m as usize] {
                Node::Inner { left, right, .. } => stack.extend([left, right]),
                Node::Leaf { start, len, cap, .. } => ids.extend_from_slice(self.leaf(start, len, cap).0),
            }
        }
        let new = self.build(&mut ids);
        // The new root's contents move into slot n (its parent points there).
        self.nodes[n as usize] = self.nodes[new as usize].clone();
        self.sizes[n as usize] = self.sizes[new as usize];
        let d = self.dim();
        self.boxes.copy_within(new as usize * 2 * d..(new as usize + 1) * 2 * d, n as usize * 2 * d);
        if let Node::Leaf { .. } = self.nodes[n as usize] {
            for &i in &ids {
                self.leaf_of[i as usize] = n;
            }
        }
        self.garbage += old;
    }

    /// Splits an overflowing leaf at the median of its widest coordinate.
    fn split_leaf(&mut self, n: u32) {
        let Node::Leaf { start, len, cap, .. } = self.nodes[n as usize] else { return };
        let mut ids = self.leaf(start, len, cap).0.to_vec();
        let (lo, hi) = self.bbox(&ids);
        let Some(axis) = self.split_axis(&lo, &hi) else {
            if let Node::Leaf { no_split_below, len, .. } = &mut self.nodes[n as usize] {
                *no_split_below = 2 * *len;
            }
            return;
        };
        let before = self.version;
        let split = self.median_split(&mut ids, axis);
        let mid = ids.len() / 2;
        let (l, r) = ids.split_at_mut(mid);
        // The lower half (a leaf: it holds at most half the leaf size) stays in the old
        // leaf's slots, so a split takes new room for one leaf, not two.
        let left = if l.len() <= self.leaf_size {
            let (lo, hi) = self.bbox(l);
            self.new_leaf(l, start, cap, &lo, &hi)
        } else {
            self.build(l)
        };
        let right = self.build(r);
        self.nodes[n as usize] = Node::Inner { axis: axis as u32, split, left, right };
        self.sweep_split(n, left, right, before);
    }

    fn maybe_rebuild(&mut self) {
        if self.store.live > 2 * self.built.max(FULL_REBUILD_FROM / 2)
            || self.removed_since_build > self.built / 2 + 16
            || self.garbage > self.nodes.len() / 2 + 16
        {
            self.rebuild();
        }
    }

    /// Visits leaves in best-first order while their bound is within `threshold()`.
    #[inline]
    fn search<C: Collect>(&self, q: &[f64], c: &[f64], col: &C) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut evals = 0u64;
        // (node, lower bound, whether the bound is the node's own or inherited from its parent)
        let mut stack: Vec<(u32, f64, bool)> = Vec::with_capacity(64);
        let (lo, hi) = self.node_box(self.root);
        stack.push((self.root, self.bounder.lower_bound(c, lo, hi), true));
        while let Some((n, lb, own)) = stack.pop() {
            if col.done() {
                break;
            }
            let t = slack(col.threshold());
            if lb > t {
                continue;
            }
            if !own && t.is_finite() {
                let (lo, hi) = self.node_box(n);
                if self.bounder.lower_bound(c, lo, hi) > t {
                    continue;
                }
            }
            match &self.nodes[n as usize] {
                Node::Leaf { start, len, cap, .. } => {
                    let (ids, _) = self.leaf(*start, *len, *cap);
                    for &id in ids {
                        let p = self.store.get(id as usize);
                        if let Some(dist) = self.metric.distance_within(q, p, slack(col.threshold())) {
                            col.offer(id as usize, dist);
                        }
                    }
                    evals += ids.len() as u64;
                }
                Node::Inner { axis, split, left, right } => {
                    // The near child inherits the parent's bound (its box is inside the
                    // parent's); only the far child's box bound is computed.
                    let (near, far) =
                        if c[*axis as usize] < *split { (*left, *right) } else { (*right, *left) };
                    let (l1, h1) = self.node_box(far);
                    let bf = self.bounder.lower_bound(c, l1, h1);
                    stack.push((far, bf, true));
                    stack.push((near, lb, false));
                }
            }
        }
        evals
    }

    /// The flat weighted-L2 path: the same best-first walk as [`Self::search`] on squared
    /// bounds, leaves filtered on canonical coordinates, the metric's own distance (on the
    /// points as given) only for candidates that pass, so answers equal the linear scan's.
    #[inline(always)]
    fn search_flat<C: Collect, const D: usize, const A: u64, const AVX: bool>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut evals = 0u64;
        let bound = |n: u32| {
            let (lo, hi) = self.node_box_d::<D>(n);
            #[cfg(target_arch = "x86_64")]
            if AVX && D == 3 {
                // SAFETY: `AVX` is set only in the AVX2 build, run where the CPU has it.
                return unsafe { f.bound3_avx2::<A>(c, lo, hi) };
            }
            f.bound_sq::<D, A>(c, lo, hi)
        };
        // Depth first, near child first: the walk goes straight on into the near child and
        // stacks the far one (node, a lower bound on its ρ²); every stacked bound is inherited
        // or a plane's, so a popped node's own box is bounded too when a best is known.
        let mut stack = Stack::<(u32, f64)>::new();
        let (mut n, mut lb, mut own) = (self.root, bound(self.root), true);
        // The threshold (squared, with its slack) changes only in a leaf scan.
        let threshold = || {
            let t2 = threshold_sq(col);
            (t2, t2.is_finite())
        };
        let (mut t2, mut finite) = threshold();
        loop {
            if col.done() {
                break;
            }
            let pruned = lb > t2 || (!own && finite && bound(n) > t2);
            if !pruned {
                match &self.nodes[n as usize] {
                    Node::Leaf { start, len, cap, .. } => {
                        let (ids, block) = self.leaf_d::<D>(*start, *len, *cap);
                        let offer = |id: u32, _s: f64| {
                            let t = slack(col.threshold());
                            if let Some(dist) = self.metric.distance_within(q, self.store.get(id as usize), t)
                            {
                                col.offer(id as usize, dist);
                            }
                        };
                        let cap = *cap as usize;
                        scan_leaf::<D, A, AVX, _, _>(f, c, block, cap, ids, col, ROUND, offer);
                        evals += ids.len() as u64;
                        (t2, finite) = threshold();
                    }
                    Node::Inner { axis, split, left, right } => {
                        let a = *axis as usize;
                        let diff = c[a] - *split;
                        let (near, far) = if diff < 0.0 { (*left, *right) } else { (*right, *left) };
                        // The far child starts from an O(1) bound: its points lie across the
                        // split plane (left ≤ split ≤ right), so w·gap² along a real axis
                        // bounds ρ² from below, as does the parent's bound. Its box bound is
                        // computed only if it is popped with that bound still under the
                        // threshold.
                        let plane = f.plane_w[a] * diff * diff * (1.0 - 1e-12);
                        stack.push((far, if plane > lb { plane } else { lb }));
                        (n, own) = (near, false);
                        continue;
                    }
                }
            }
            match stack.pop() {
                Some((m, b)) => (n, lb, own) = (m, b, false),
                None => break,
            }
        }
        evals
    }

    /// What a flat leaf scan offers a point to: the metric's own distance from `q` (on the
    /// points as given), within the collector's threshold.
    #[inline(always)]
    fn offer<'a, C: Collect>(&'a self, q: &'a [f64], col: &'a C) -> impl Fn(u32, f64) + 'a {
        move |id: u32, _s: f64| {
            let t = slack(col.threshold());
            if let Some(dist) = self.metric.distance_within(q, self.store.get(id as usize), t) {
                col.offer(id as usize, dist);
            }
        }
    }

    /// [`Self::search_flat`] compiled for AVX2 (4 lanes in the leaf scan instead of SSE2's 2;
    /// no FMA, so every sum is the same as the SSE2 build's, bit for bit).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn search_flat_avx2<C: Collect, const D: usize, const A: u64>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        self.search_flat::<C, D, A, true>(f, q, c, col)
    }

    /// The flat search, on AVX2 where the CPU has it (detected once per tree).
    #[inline(always)]
    fn search_flat_best<C: Collect, const D: usize, const A: u64>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU reports AVX2.
            return unsafe { self.search_flat_avx2::<C, D, A>(f, q, c, col) };
        }
        self.search_flat::<C, D, A, false>(f, q, c, col)
    }

    /// Euclidean fast path (Arya & Mount's incremental distance): squared distances, and the
    /// bound of a far child updated in O(1) from its parent's along the split coordinate.
    /// `visit(id, squared distance)`; `threshold()` is in squared units too. The squared sum
    /// is accumulated in the same order as [`crate::space::Norm::distance`], so its square
    /// root is bit-identical to the metric's distance.
    fn search_l2<C: Collect>(&self, q: &[f64], col: &C) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut off = [0.0f64; 32];
        let mut off_vec;
        let off: &mut [f64] = if q.len() <= 32 {
            &mut off[..q.len()]
        } else {
            off_vec = vec![0.0; q.len()];
            &mut off_vec
        };
        let mut evals = 0;
        self.rec_l2(self.root, 0.0, off, q, col, &mut evals);
        evals
    }

    fn rec_l2<C: Collect>(&self, n: u32, rd: f64, off: &mut [f64], q: &[f64], col: &C, evals: &mut u64) {
        if col.done() {
            return;
        }
        match &self.nodes[n as usize] {
            Node::Leaf { start, len, cap, .. } => {
                let (ids, block) = self.leaf(*start, *len, *cap);
                let f = &self.ones;
                let offer = |id: u32, s: f64| col.offer_squared(id as usize, s);
                match q.len() {
                    2 => scan_leaf::<2, 0, false, _, _>(f, q, block, *cap as usize, ids, col, 1.0, offer),
                    3 => scan_leaf::<3, 0, false, _, _>(f, q, block, *cap as usize, ids, col, 1.0, offer),
                    _ => scan_leaf::<0, 0, false, _, _>(f, q, block, *cap as usize, ids, col, 1.0, offer),
                }
                *evals += ids.len() as u64;
            }
            Node::Inner { axis, split, left, right } => {
                let a = *axis as usize;
                let diff = q[a] - split;
                let (near, far) = if diff < 0.0 { (*left, *right) } else { (*right, *left) };
                self.rec_l2(near, rd, off, q, col, evals);
                let old = off[a];
                let nrd = rd - old * old + diff * diff;
                // Rounding of the incremental update, bounded by the magnitudes involved.
                let err = 1e-13 * (rd + old * old + diff * diff);
                let t = col.threshold();
                if nrd <= slack(t * t) + err {
                    off[a] = diff.abs();
                    self.rec_l2(far, nrd, off, q, col, evals);
                    off[a] = old;
                }
            }
        }
    }

    /// SE(2): a nearest query on a small tree sweeps its leaves ([`Sweep`]); the rest walk.
    #[inline(always)]
    fn search_se2<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if C::NEAREST && self.sweep.valid && self.sweep.version == self.version && self.root != NONE {
            // SAFETY: the sweep is built only where the CPU has AVX2.
            return unsafe { self.search_sweep_avx2(f, q, c, col) };
        }
        self.search_flat_best::<C, 3, SE2_MASK>(f, q, c, col)
    }

    /// The sweep's nearest query (see [`Sweep`]): the leaf the descent reaches, then every
    /// leaf whose box bound (squared, with the flat search's slack) is within the threshold.
    /// Any order gives the same answer (ties go by id); the bounds are those of
    /// [`Flat::bound3_avx2`], four leaves a register.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn search_sweep_avx2<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C) -> u64 {
        use std::arch::x86_64::*;
        let mut n = self.root;
        while let Node::Inner { axis, split, left, right } = &self.nodes[n as usize] {
            n = if c[*axis as usize] < *split { *left } else { *right };
        }
        let mut evals = 0u64;
        let mut scan = |n: u32| {
            if let Node::Leaf { start, len, cap, .. } = &self.nodes[n as usize] {
                let (ids, block) = self.leaf_d::<3>(*start, *len, *cap);
                let cap = *cap as usize;
                scan_leaf::<3, SE2_MASK, true, _, _>(f, c, block, cap, ids, col, ROUND, self.offer(q, col));
                evals += ids.len() as u64;
            }
        };
        scan(n);
        let sw = &self.sweep;
        let first = sw.slot[n as usize] as usize;
        let t2 = _mm256_set1_pd(threshold_sq(col));
        let (x, y, th) = (_mm256_set1_pd(c[0]), _mm256_set1_pd(c[1]), _mm256_set1_pd(c[2]));
        let (w0, w1, w2) = (_mm256_set1_pd(f.w[0]), _mm256_set1_pd(f.w[1]), _mm256_set1_pd(f.w[2]));
        let zero = _mm256_setzero_pd();
        let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
        let tau = _mm256_set1_pd(std::f64::consts::TAU);
        let slack_lanes = _mm256_set1_pd(ROUND);
        let real = |x: __m256d, l: __m256d, h: __m256d| {
            _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(l, x), _mm256_sub_pd(x, h)), zero)
        };
        let circ = |a: __m256d, b: __m256d| {
            let d = _mm256_and_pd(_mm256_sub_pd(a, b), abs);
            _mm256_min_pd(_mm256_sub_pd(tau, d), d)
        };
        let mut within = [0u64; SWEEP_MAX.div_ceil(64) + 1];
        let ld = |k: usize, g: usize| _mm256_loadu_pd(sw.cols[k].as_ptr().add(g));
        let padded = sw.cols[0].len();
        assert!(sw.cols.iter().all(|col| col.len() == padded) && padded <= SWEEP_MAX + 3);
        let mut g = 0;
        while g < padded {
            let gx = real(x, ld(0, g), ld(3, g));
            let gy = real(y, ld(1, g), ld(4, g));
            let (l, h) = (ld(2, g), ld(5, g));
            let inside =
                _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(th, l), _mm256_cmp_pd::<_CMP_LE_OQ>(th, h));
            let gt = _mm256_blendv_pd(_mm256_min_pd(circ(th, l), circ(th, h)), zero, inside);
            let v = |w: __m256d, g: __m256d| _mm256_mul_pd(_mm256_mul_pd(w, g), g);
            let b = _mm256_mul_pd(_mm256_add_pd(_mm256_add_pd(v(w0, gx), v(w1, gy)), v(w2, gt)), slack_lanes);
            let m = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(b, t2)) as u64;
            within[g / 64] |= m << (g % 64);
            g += 4;
        }
        // (Every reachable leaf has an ordinal while the sweep is current.)
        if let Some(w) = within.get_mut(first / 64) {
            *w &= !(1u64 << (first % 64));
        }
        let live = sw.leaves.len();
        for (wi, &word) in within.iter().enumerate() {
            let mut m = word;
            while m != 0 {
                let i = wi * 64 + m.trailing_zeros() as usize;
                m &= m - 1;
                if i >= live {
                    break;
                }
                // The threshold may have fallen since the mask was taken.
                let n = sw.leaves[i];
                let (lo, hi) = self.node_box_d::<3>(n);
                if f.bound3_avx2::<SE2_MASK>(c, lo, hi) <= threshold_sq(col) {
                    scan(n);
                }
            }
        }
        evals
    }

    /// Checks `q`, searches (Euclidean fast path or topology bounds) and counts.
    fn collect<C: Collect>(&self, q: &[f64], col: &C) -> Result<()> {
        self.metric.check(q)?;
        let evals = if self.bounder.is_euclidean() {
            self.search_l2(q, col)
        } else if let Some(f) = self.flat.as_deref().filter(|f| f.se2) {
            // Its layout is (x, y, θ), the one `canonical` writes out.
            let c = Bounder::canonical_xy_theta(q);
            self.search_se2(f, q, &c, col)
        } else {
            let d = q.len();
            let mut buf = [0.0f64; 16];
            let mut heap;
            let c: &mut [f64] = if d <= 16 {
                &mut buf[..d]
            } else {
                heap = vec![0.0; d];
                &mut heap
            };
            self.bounder.canonical(q, c);
            match &self.flat {
                Some(f) if d == 3 => self.search_flat_best::<C, 3, DYNAMIC>(f, q, c, col),
                Some(f) => self.search_flat_best::<C, 0, DYNAMIC>(f, q, c, col),
                None => self.search(q, c, col),
            }
        };
        super::count(&self.evals, evals);
        Ok(())
    }
}

impl<M: Metric> NearestNeighbors for KdTree<M> {
    fn dim(&self) -> usize {
        self.store.dim
    }

    fn add(&mut self, q: &[f64]) -> Result<usize> {
        self.metric.check(q)?;
        let id = self.push(q);
        self.insert(id);
        self.maybe_rebuild();
        self.refresh_sweep();
        Ok(id)
    }

    fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>> {
        check_batch(&self.metric, points)?;
        let ids: Vec<usize> = points.chunks_exact(self.store.dim).map(|q| self.push(q)).collect();
        if ids.len() > 16 || self.root == NONE {
            self.rebuild();
        } else {
            for &id in &ids {
                self.insert(id);
            }
            self.maybe_rebuild();
        }
        self.refresh_sweep();
        Ok(ids)
    }

    fn remove(&mut self, id: usize) -> Result<()> {
        self.store.kill(id)?;
        let d = self.pts_dim;
        let n = self.leaf_of[id];
        if let Node::Leaf { start, len, cap, .. } = &mut self.nodes[n as usize] {
            let (s, l, c) = (*start as usize, *len as usize, *cap as usize);
            let pos = self.leaf_ids[s..s + l]
                .iter()
                .position(|&i| i as usize == id)
                .expect("leaf_of is kept in sync");
            let last = l - 1;
            if pos != last {
                self.leaf_ids[s + pos] = self.leaf_ids[s + last];
                for k in 0..d {
                    self.leaf_pts[s * d + k * c + pos] = self.leaf_pts[s * d + k * c + last];
                }
            }
            *len -= 1;
        }
        self.leaf_of[id] = NONE;
        self.removed_since_build += 1;
        self.maybe_rebuild();
        self.refresh_sweep();
        Ok(())
    }

    fn nearest(&self, q: &[f64]) -> Result<Option<Neighbor>> {
        nearest_by(|c| self.collect(q, c))
    }

    fn k_nearest(&self, q: &[f64], k: usize) -> Result<Vec<Neighbor>> {
        k_nearest_by(k, |c| self.collect(q, c))
    }

    fn within_radius(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>> {
        within_radius_by(r, |c| self.collect(q, c))
    }

    fn within_radius_into(&self, q: &[f64], r: f64, out: &mut Vec<Neighbor>) -> Result<()> {
        within_radius_into_by(r, out, |c| self.collect(q, c))
    }

    fn within_radius_unsorted(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>> {
        within_radius_unsorted_by(r, |c| self.collect(q, c))
    }

    fn within_radius_at_most(&self, q: &[f64], r: f64, max: usize) -> Result<Option<Vec<Neighbor>>> {
        within_radius_at_most_by(r, max, |c| self.collect(q, c))
    }

    fn len(&self) -> usize {
        self.store.live
    }

    fn clear(&mut self) {
        self.store.clear();
        self.canon.clear();
        self.nodes.clear();
        self.sizes.clear();
        self.garbage = 0;
        self.boxes.clear();
        self.leaf_ids.clear();
        self.leaf_pts.clear();
        self.leaf_of.clear();
        self.root = NONE;
        self.built = 0;
        self.removed_since_build = 0;
        self.version += 1;
    }

    fn point(&self, id: usize) -> Option<&[f64]> {
        self.store.point(id)
    }

    fn distance_evaluations(&self) -> u64 {
        self.evals.load(Ordering::Relaxed)
    }
}
