//! Clearance queries for an arm's sphere model, so that arm motions can be certified
//! ([`crate::local::CertifiedValidator`]: every state on a motion proven free, not only the
//! states 1/32 rad apart that discrete validation checks).
//!
//! [`ArmClearance::clearance`] is a lower bound on
//! min( min over spheres and obstacles of (distance from the sphere's centre to the solid
//! obstacle − radius), min over the sphere pairs of the self-collision link pairs of
//! (centre distance − r₁ − r₂) / 2 ) — ≤ 0 exactly where [`super::Checker::is_valid`] says
//! false. The self term is halved because both spheres of a pair move: a motion along which no
//! sphere centre moves farther than d changes a centre distance by at most 2d. Distances are
//! exact in f64 ([`super::Obstacle::distance`]: oriented boxes, solid cylinders, spheres).
//! Terms that no state of the group can change are left out when > 0 (they cannot make a
//! motion collide) and kept when ≤ 0 (every state collides): the obstacle terms of spheres
//! that never move (a base on a table) and the self pairs with no moving joint on the tree
//! path between their links (a gripper's held fingers). Without that, a constant gap of a few
//! millimetres would bound every clearance and cost every motion hundreds of queries.
//!
//! Early exit with `enough`: a link–obstacle pair is skipped when a lower bound on its value is
//! ≥ `enough` (the bound is then taken instead of the exact value, so the answer stays ≤ the
//! true clearance and ≥ min(true, `enough`)): first a static gap computed once — every sphere
//! centre stays within a fixed radius of a fixed world point whatever the joints do, see
//! below — with each link's obstacles sorted by it, so the loop stops at the first gap ≥
//! `enough`; then the link's bounding sphere; then each sphere's distance to the obstacle's
//! bounding sphere. Self pairs cull the same way with the links' bounding spheres. Links that
//! never move (no planned joint above them) have a constant obstacle term, computed once.
//!
//! [`ArmClearance::motion_bound`]: an upper bound on how fast any sphere centre moves per unit
//! of the interpolation parameter along a → b (joint-space linear interpolation; a continuous
//! joint turns the short way, |Δ| = |wrap(b − a)|, as the group's SO(2) interpolates). Why it
//! holds: with every joint value moving at the constant rate Δ_j, a point p of the robot moves
//! with velocity Σ_j Δ_j a_j × (p − o_j) over the revolute joints (axis a_j through o_j) plus
//! Σ_j Δ_j a_j over the prismatic ones (the columns of the point's Jacobian), so
//! |v| ≤ Σ_j |Δ_j| · dist(p, axis_j) + Σ_prismatic |Δ_j|; a mimic joint moves at
//! multiplier · Δ of its source; held joints do not move. dist(p, axis_j) depends on the
//! joints below j, so it is bounded independently of them: walking from p's link up to j, p's
//! position in each joint's child frame is y = t + v with t fixed and |v| ≤ n (n = 0 at the
//! link). A fixed or held joint maps both through its constant transform (n unchanged); a
//! moving revolute joint keeps the axial part of t fixed and rotates the rest, so
//! t ← origin·((t·a) a), n ← n + |t − (t·a) a|; a moving prismatic joint with values in
//! [lo, hi] gives t ← origin·(t + mid·a), n ← n + (hi − lo)/2. Then
//! dist(p, axis_j) ≤ |t − (t·a_j) a_j| + n at joint j (exact at the last joint and through
//! fixed ones: the gripper's spheres). The bound per sphere, Σ_j |Δ_j| reach(j, sphere), is a
//! row of precomputed numbers dotted with |Δ|; the motion bound is the largest over the
//! spheres. The same walk to the root gives the static gap: the centre stays within n of the
//! world point t, given states within the joint limits (what the planners keep to).
//!
//! Cost: building is O(spheres × (joints + obstacles)), once per plan. A query is one f64
//! forward kinematics, the links' bounding spheres and the obstacles not culled (their spheres
//! to the world once per link), the self pairs likewise: with `enough` about half a motion's
//! sweep, most pairs stop at the static gap or a bounding sphere. A motion bound is
//! O(spheres × dof) multiply-adds.

use super::check::Robot;
use super::env::Environment;
use super::fk::POSE_LEN;
use super::model::JointKind;
use super::pose;
use crate::space::wrap_angle;

/// The clearance query and motion bound of a robot's sphere model among obstacles (see the
/// module doc); holds its scratch buffers.
#[derive(Debug, Clone)]
pub struct ArmClearance<'a> {
    robot: &'a Robot,
    env: &'a Environment,
    vars: Vec<f64>,
    poses: Vec<f64>,
    world: Vec<f64>,
    bounds: Vec<f64>,
    done: Vec<bool>,
    /// Moving links with spheres: the link and every obstacle with its static gap (a lower
    /// bound on the link's obstacle term over all states), smallest gap first.
    links: Vec<(usize, Vec<(usize, f64)>)>,
    /// The obstacle term of the links that never move (+∞ without obstacles or such links).
    fixed: f64,
    /// Per moving sphere: its index and its reach per group coordinate (`dim` numbers).
    reach: Vec<(usize, Vec<f64>)>,
    /// The self-collision pairs whose distance can change (a moving joint between them).
    pairs: Vec<(usize, usize)>,
    queries: u64,
}

#[inline]
fn dist(a: &[f64], b: &[f64]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[inline]
fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The part of `t` perpendicular to the unit `a`, and `t · a`.
#[inline]
fn split(t: [f64; 3], a: [f64; 3]) -> ([f64; 3], f64) {
    let ta = t[0] * a[0] + t[1] * a[1] + t[2] * a[2];
    ([t[0] - ta * a[0], t[1] - ta * a[1], t[2] - ta * a[2]], ta)
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = norm(a);
    if n > 0.0 {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        a
    }
}

impl<'a> ArmClearance<'a> {
    /// The clearance of `robot` among `env` (O(spheres × (joints + obstacles)) to build).
    pub fn new(robot: &'a Robot, env: &'a Environment) -> ArmClearance<'a> {
        let m = &robot.model;
        let s = &robot.spheres;
        let g = &robot.group;
        let dim = g.dim();
        // The group coordinate of each variable.
        let mut coord = vec![None; m.dof()];
        for (k, &v) in g.active.iter().enumerate() {
            coord[v] = Some(k);
        }
        // How joint j moves with the group: (coordinate, multiplier), None when it does not.
        let moves = |j: usize| -> Option<(usize, f64)> {
            let jt = &m.joints[j];
            if jt.kind == JointKind::Fixed {
                return None;
            }
            match (jt.variable, jt.mimic) {
                (Some(v), _) => coord[v].map(|k| (k, 1.0)),
                (None, Some((v, mul, _))) => coord[v].map(|k| (k, mul)),
                _ => None,
            }
        };
        // The range of a moving prismatic joint's value over states within the limits.
        let range = |j: usize| -> (f64, f64) {
            let jt = &m.joints[j];
            match jt.mimic {
                Some((v, mul, off)) => {
                    let src = &m.joints[m.variables[v]];
                    let (x, y) = (mul * src.lower + off, mul * src.upper + off);
                    (x.min(y), x.max(y))
                }
                None => (jt.lower, jt.upper),
            }
        };
        let mut fixed = f64::INFINITY;
        let mut links = Vec::new();
        let mut reach = Vec::new();
        for &l in &s.check_order {
            let mut gaps = vec![f64::INFINITY; env.obstacles.len()];
            let mut moving_link = false;
            for i in s.ranges[l].clone() {
                let mut t = [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]];
                let mut n = 0.0f64;
                let mut row = vec![0.0; dim];
                let mut link = l;
                while let Some(j) = m.links[link].parent_joint {
                    let jt = &m.joints[j];
                    let o = &jt.origin;
                    let a = unit(jt.axis);
                    match (moves(j), jt.kind) {
                        (Some((k, mul)), JointKind::Revolute | JointKind::Continuous) => {
                            let (w, ta) = split(t, a);
                            let wn = norm(w);
                            row[k] += mul.abs() * (wn + n);
                            t = pose::apply(o, [ta * a[0], ta * a[1], ta * a[2]]);
                            n += wn;
                        }
                        (Some((k, mul)), _) => {
                            row[k] += mul.abs();
                            let (lo, hi) = range(j);
                            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                            if mid.is_finite() && half.is_finite() {
                                t = pose::apply(o, [t[0] + mid * a[0], t[1] + mid * a[1], t[2] + mid * a[2]]);
                                n += half;
                            } else {
                                t = pose::apply(o, t);
                                n = f64::INFINITY;
                            }
                        }
                        (None, kind) => {
                            // Fixed, held or the mimic of a held joint: a constant transform.
                            let x = m.joint_value(j, &g.held);
                            let p = match kind {
                                JointKind::Fixed => t,
                                JointKind::Prismatic => [t[0] + x * a[0], t[1] + x * a[1], t[2] + x * a[2]],
                                _ => pose::apply(&pose::rotation(a, x), t),
                            };
                            t = pose::apply(o, p);
                        }
                    }
                    link = jt.parent;
                }
                // The root's frame is the world's (forward kinematics starts at the identity).
                let r = s.radii[i];
                if row.iter().any(|&x| x > 0.0) || n > 0.0 {
                    moving_link = true;
                    reach.push((i, row));
                    for (k, o) in env.obstacles.iter().enumerate() {
                        gaps[k] = gaps[k].min(dist(&t, &o.pose[9..12]) - n - r - o.bound);
                    }
                } else {
                    for o in &env.obstacles {
                        let d = o.distance(t) - r;
                        if d <= 0.0 {
                            fixed = fixed.min(d);
                        }
                    }
                }
            }
            if moving_link {
                let mut near: Vec<(usize, f64)> = gaps.into_iter().enumerate().collect();
                near.sort_by(|x, y| x.1.total_cmp(&y.1));
                links.push((l, near));
            }
        }
        // A self pair with no moving joint on the tree path between its links is one rigid
        // body in this group: its term never changes. So are the obstacle terms of spheres
        // that never move. Such a term cannot make a motion collide when it is > 0, and would
        // only shrink every clearance (a gripper's two held fingers a few millimetres apart
        // would cost every motion hundreds of queries): it is left out, and kept when ≤ 0
        // (then every state collides, as the checker says).
        let path_moves = |a: usize, b: usize| -> bool {
            let up = |mut l: usize| {
                let mut chain = vec![l];
                while let Some(j) = m.links[l].parent_joint {
                    l = m.joints[j].parent;
                    chain.push(l);
                }
                chain
            };
            let (ua, ub) = (up(a), up(b));
            let common = ua.iter().copied().find(|l| ub.contains(l)).unwrap_or(0);
            // The parent joints of the links below the common ancestor: the path's joints.
            let moving = |c: &[usize]| {
                c.iter()
                    .take_while(|&&l| l != common)
                    .any(|&l| m.links[l].parent_joint.is_some_and(|j| moves(j).is_some()))
            };
            moving(&ua) || moving(&ub)
        };
        let mut pairs = Vec::new();
        for &(a, b) in &s.self_pairs {
            if path_moves(a, b) {
                pairs.push((a, b));
                continue;
            }
            let mut poses = vec![0.0; m.links.len() * POSE_LEN];
            m.fk_unchecked(&g.held, &mut poses);
            let at = |i: usize, l: usize| {
                let t: &[f64; 12] = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
                pose::apply(t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]])
            };
            for i in s.ranges[a].clone() {
                for k in s.ranges[b].clone() {
                    let d = 0.5 * (dist(&at(i, a), &at(k, b)) - s.radii[i] - s.radii[k]);
                    if d <= 0.0 {
                        fixed = fixed.min(d);
                    }
                }
            }
        }
        ArmClearance {
            pairs,
            robot,
            env,
            vars: vec![0.0; m.dof()],
            poses: vec![0.0; m.links.len() * POSE_LEN],
            world: vec![0.0; s.len() * 3],
            bounds: vec![0.0; m.links.len() * 3],
            done: vec![false; m.links.len()],
            links,
            fixed,
            reach,
            queries: 0,
        }
    }

    /// Clearance queries answered so far.
    pub fn queries(&self) -> u64 {
        self.queries
    }

    /// Link `l`'s spheres to world coordinates, once per query.
    #[inline]
    fn place_spheres(&mut self, l: usize) {
        if self.done[l] {
            return;
        }
        self.done[l] = true;
        let s = &self.robot.spheres;
        let t: &[f64; 12] = self.poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
        for i in s.ranges[l].clone() {
            let c = [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]];
            self.world[3 * i..3 * i + 3].copy_from_slice(&pose::apply(t, c));
        }
    }

    /// The clearance of the group configuration `q` (see the module doc): ≤ the true value
    /// and ≥ min(true value, `enough`); −∞ for a configuration of the wrong length or with a
    /// non-finite value.
    pub fn clearance_of(&mut self, q: &[f64], enough: f64) -> f64 {
        self.queries += 1;
        let r = self.robot;
        if q.len() != r.group.dim() || q.iter().any(|v| !v.is_finite()) {
            return f64::NEG_INFINITY;
        }
        r.group.expand(q, &mut self.vars);
        r.model.fk_unchecked(&self.vars, &mut self.poses);
        let s = &r.spheres;
        self.done.fill(false);
        for &l in &s.check_order {
            let t: &[f64; 12] = self.poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
            let bw = pose::apply(t, s.bounds[l].0);
            self.bounds[3 * l..3 * l + 3].copy_from_slice(&bw);
        }
        let mut best = self.fixed;
        let links = std::mem::take(&mut self.links);
        for (l, near) in &links {
            let l = *l;
            let br = s.bounds[l].1;
            let bw = [self.bounds[3 * l], self.bounds[3 * l + 1], self.bounds[3 * l + 2]];
            for &(k, gap) in near {
                if gap >= enough {
                    // The rest are sorted: their gaps are at least this one.
                    best = best.min(gap);
                    break;
                }
                let o = &self.env.obstacles[k];
                let lb = o.bound_distance(bw) - br;
                if lb >= enough {
                    best = best.min(lb);
                    continue;
                }
                self.place_spheres(l);
                for i in s.ranges[l].clone() {
                    let c = [self.world[3 * i], self.world[3 * i + 1], self.world[3 * i + 2]];
                    let lb = o.bound_distance(c) - s.radii[i];
                    best = best.min(if lb >= enough { lb } else { o.distance(c) - s.radii[i] });
                }
            }
        }
        self.links = links;
        for p in 0..self.pairs.len() {
            let (a, b) = self.pairs[p];
            let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
            let lb = 0.5 * (dist(&self.bounds[3 * a..3 * a + 3], &self.bounds[3 * b..3 * b + 3]) - ra - rb);
            if lb >= enough {
                best = best.min(lb);
                continue;
            }
            self.place_spheres(a);
            self.place_spheres(b);
            let cb = &self.bounds[3 * b..3 * b + 3];
            for i in s.ranges[a].clone() {
                let wi = &self.world[3 * i..3 * i + 3];
                let lb = 0.5 * (dist(wi, cb) - s.radii[i] - rb);
                if lb >= enough {
                    best = best.min(lb);
                    continue;
                }
                for k in s.ranges[b].clone() {
                    let d = 0.5 * (dist(wi, &self.world[3 * k..3 * k + 3]) - s.radii[i] - s.radii[k]);
                    best = best.min(d);
                }
            }
        }
        best
    }

    /// The motion bound of a → b (see the module doc): an upper bound on any sphere centre's
    /// speed per unit of the interpolation parameter; +∞ for states of the wrong length or
    /// with a non-finite value.
    pub fn motion_bound_of(&self, a: &[f64], b: &[f64]) -> f64 {
        let g = &self.robot.group;
        let dim = g.dim();
        if a.len() != dim || b.len() != dim {
            return f64::INFINITY;
        }
        let mut buf = [0.0f64; 16];
        let mut heap = Vec::new();
        let delta: &mut [f64] = if dim <= 16 {
            &mut buf[..dim]
        } else {
            heap.resize(dim, 0.0);
            &mut heap
        };
        for k in 0..dim {
            let d = b[k] - a[k];
            delta[k] = if g.continuous[k] { wrap_angle(d).abs() } else { d.abs() };
            if !delta[k].is_finite() {
                return f64::INFINITY;
            }
        }
        let mut rate = 0.0f64;
        for (_, row) in &self.reach {
            // A joint that does not move adds nothing, even below an unbounded prismatic one
            // (an infinite reach): skip it rather than multiply ∞ by 0.
            let v: f64 = row.iter().zip(delta.iter()).filter(|(_, &d)| d > 0.0).map(|(r, d)| r * d).sum();
            rate = rate.max(v);
        }
        rate
    }
}
