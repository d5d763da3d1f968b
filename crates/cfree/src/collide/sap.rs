//! Sweep and prune: the broad phase for a world of many moving objects. The boxes are kept
//! sorted by their lower bound along one axis (the one their centres spread most along);
//! a sweep over that order tests each box only against those that start before it ends, on
//! the other two axes. Moving boxes re-sort by insertion sort, which is linear when the
//! order barely changes between steps (temporal coherence), so a simulation or a planner
//! that moves a few objects a little pays O(n + k) per step for k overlapping pairs.

use super::Aabb;
use crate::{Error, Result};

/// Sweep-and-prune over a set of axis-aligned boxes, indexed 0..n.
#[derive(Debug, Clone)]
pub struct SweepAndPrune {
    boxes: Vec<Aabb>,
    order: Vec<u32>,
    axis: usize,
}

fn check(i: usize, b: &Aabb) -> Result<()> {
    let ok = b.lo.is_finite() && b.hi.is_finite() && b.lo.cmple(b.hi).all();
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(format!("box {i}"), format!("{b:?}"), "needs finite corners with lo ≤ hi"))
    }
}

impl SweepAndPrune {
    /// The structure over `boxes` (finite, lo ≤ hi on every axis).
    pub fn new(boxes: Vec<Aabb>) -> Result<Self> {
        for (i, b) in boxes.iter().enumerate() {
            check(i, b)?;
        }
        // The axis of largest spread of the centres separates the most pairs.
        let n = boxes.len().max(1) as f64;
        let mean = boxes.iter().fold(glam::DVec3::ZERO, |s, b| s + (b.lo + b.hi) * 0.5) / n;
        let var = boxes.iter().fold(glam::DVec3::ZERO, |s, b| {
            let d = (b.lo + b.hi) * 0.5 - mean;
            s + d * d
        });
        let axis = if var.x >= var.y && var.x >= var.z {
            0
        } else if var.y >= var.z {
            1
        } else {
            2
        };
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        order.sort_by(|&a, &b| boxes[a as usize].lo[axis].total_cmp(&boxes[b as usize].lo[axis]));
        Ok(SweepAndPrune { boxes, order, axis })
    }

    /// Number of boxes.
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// Whether there are no boxes.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// The sweep axis (0, 1, 2 for x, y, z).
    pub fn axis(&self) -> usize {
        self.axis
    }

    /// Box `i`.
    pub fn get(&self, i: usize) -> Option<&Aabb> {
        self.boxes.get(i)
    }

    /// Moves box `i` to `b`; the order is repaired on the next query.
    pub fn set(&mut self, i: usize, b: Aabb) -> Result<()> {
        if i >= self.boxes.len() {
            return Err(Error::invalid("box index", i, format!("must be < {} boxes", self.boxes.len())));
        }
        check(i, &b)?;
        self.boxes[i] = b;
        Ok(())
    }

    /// Insertion sort of the order by lower bound: O(n + swaps).
    fn resort(&mut self) {
        let (boxes, axis) = (&self.boxes, self.axis);
        let key = |k: u32| boxes[k as usize].lo[axis];
        for i in 1..self.order.len() {
            let v = self.order[i];
            let kv = key(v);
            let mut j = i;
            while j > 0 && key(self.order[j - 1]) > kv {
                self.order[j] = self.order[j - 1];
                j -= 1;
            }
            self.order[j] = v;
        }
    }

    /// Every overlapping pair (i < j; touching counts), in sweep order.
    pub fn pairs(&mut self) -> Vec<(u32, u32)> {
        self.resort();
        let (a, o) = (self.axis, &self.order);
        let (u, w) = ((a + 1) % 3, (a + 2) % 3);
        let mut out = Vec::new();
        for (k, &i) in o.iter().enumerate() {
            let bi = &self.boxes[i as usize];
            for &j in &o[k + 1..] {
                let bj = &self.boxes[j as usize];
                if bj.lo[a] > bi.hi[a] {
                    break;
                }
                if bj.lo[u] <= bi.hi[u]
                    && bi.lo[u] <= bj.hi[u]
                    && bj.lo[w] <= bi.hi[w]
                    && bi.lo[w] <= bj.hi[w]
                {
                    out.push((i.min(j), i.max(j)));
                }
            }
        }
        out
    }

    /// The boxes that overlap `q` (touching counts), in sweep order.
    pub fn overlapping(&mut self, q: &Aabb) -> Result<Vec<u32>> {
        check(0, q).map_err(|_| {
            Error::invalid("query box", format!("{q:?}"), "needs finite corners with lo ≤ hi")
        })?;
        self.resort();
        let a = self.axis;
        // Boxes starting after q ends cannot overlap: the sweep stops there.
        let end = self.order.partition_point(|&k| self.boxes[k as usize].lo[a] <= q.hi[a]);
        Ok(self.order[..end].iter().copied().filter(|&k| self.boxes[k as usize].overlaps(q)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::{Engine, Pcg64};
    use glam::DVec3;
    use rand_core::SeedableRng;

    fn random_box(rng: &mut Pcg64) -> Aabb {
        let c = DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) * 10.0;
        let e = DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) * 0.6;
        Aabb { lo: c - e, hi: c + e }
    }

    fn brute(boxes: &[Aabb]) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if boxes[i].overlaps(&boxes[j]) {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }

    #[test]
    fn pairs_and_queries_match_the_brute_force_as_boxes_move() {
        let mut rng = Pcg64::seed_from_u64(9);
        let mut boxes: Vec<Aabb> = (0..600).map(|_| random_box(&mut rng)).collect();
        let mut sap = SweepAndPrune::new(boxes.clone()).unwrap();
        for step in 0..20 {
            let mut got = sap.pairs();
            got.sort_unstable();
            let want = brute(&boxes);
            assert_eq!(got, want, "step {step}");
            assert!(step > 0 || want.len() > 100, "{} pairs", want.len());
            let q = random_box(&mut rng);
            let mut hits = sap.overlapping(&q).unwrap();
            hits.sort_unstable();
            let direct: Vec<u32> =
                (0..boxes.len() as u32).filter(|&k| boxes[k as usize].overlaps(&q)).collect();
            assert_eq!(hits, direct);
            // Move a tenth of the boxes a little, and one far.
            for _ in 0..60 {
                let i = (rng.next_unit() * boxes.len() as f64) as usize;
                let d = (DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) - 0.5) * 0.5;
                boxes[i] = Aabb { lo: boxes[i].lo + d, hi: boxes[i].hi + d };
                sap.set(i, boxes[i]).unwrap();
            }
            boxes[3] = random_box(&mut rng);
            sap.set(3, boxes[3]).unwrap();
        }
        // Touching boxes pair; an empty set has no pairs.
        let t = vec![
            Aabb { lo: DVec3::ZERO, hi: DVec3::ONE },
            Aabb { lo: DVec3::new(1.0, 0.0, 0.0), hi: DVec3::new(2.0, 1.0, 1.0) },
        ];
        assert_eq!(SweepAndPrune::new(t).unwrap().pairs(), vec![(0, 1)]);
        assert!(SweepAndPrune::new(vec![]).unwrap().pairs().is_empty());
    }

    #[test]
    fn bad_boxes_are_refused_by_index() {
        let good = Aabb { lo: DVec3::ZERO, hi: DVec3::ONE };
        let inverted = Aabb { lo: DVec3::ONE, hi: DVec3::ZERO };
        let nan = Aabb { lo: DVec3::new(f64::NAN, 0.0, 0.0), hi: DVec3::ONE };
        let e = SweepAndPrune::new(vec![good, inverted]).unwrap_err().to_string();
        assert!(e.contains("box 1") && e.contains("lo ≤ hi"), "{e}");
        let mut s = SweepAndPrune::new(vec![good]).unwrap();
        assert!(s.set(0, nan).unwrap_err().to_string().contains("box 0"));
        assert!(s.set(5, good).unwrap_err().to_string().contains("< 1 boxes"));
        assert!(s.overlapping(&inverted).unwrap_err().to_string().contains("query box"));
        assert_eq!(s.get(0), Some(&good));
    }
}
