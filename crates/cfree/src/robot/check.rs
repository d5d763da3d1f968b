//! State validity for an arm with a sphere model: forward kinematics, then every link's
//! spheres against the obstacles and the self-collision pairs, with early exit.
//!
//! Order: links tip first ([`SphereModel::check_order`]); for each, its bounding sphere is
//! tested against each obstacle within its reach, and only when it meets one do its spheres
//! go to world coordinates and get tested; then the self-collision pairs, bounding spheres first. Cost per state: FK (O(links))
//! plus O(spheres) transforms plus, in the worst case, spheres × obstacles exact tests and
//! the pairs' sphere products; the bounding spheres cut most of that. The checker owns its
//! scratch buffers: no allocation per call.

use std::path::Path;

use super::env::Environment;
use super::fk::POSE_LEN;
use super::group::Group;
use super::model::{Geometry, JointKind, Model};
use super::pose;
use super::spheres::SphereModel;
use super::srdf::Srdf;
use crate::{Error, Result};

/// A robot ready to plan: its kinematic tree, planning group and sphere model.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The kinematic tree.
    pub model: Model,
    /// The planning group (other joints held).
    pub group: Group,
    /// The sphere collision model.
    pub spheres: SphereModel,
    /// The SRDF, when one was given.
    pub srdf: Option<Srdf>,
}

impl Robot {
    /// Loads a robot: the URDF `urdf`, optionally an SRDF (groups, disabled collision pairs),
    /// the planning group `group` (an SRDF group; without one, the SRDF's first group, or
    /// every joint variable without an SRDF), and `spheres`, a spherized URDF of the same
    /// robot (without one, `urdf`'s own collision elements, which must then be spheres).
    pub fn from_urdf(
        urdf: impl AsRef<Path>,
        srdf: Option<&Path>,
        group: Option<&str>,
        spheres: Option<&Path>,
    ) -> Result<Robot> {
        let model = Model::from_urdf_file(urdf)?;
        let srdf = srdf.map(Srdf::from_file).transpose()?;
        let group = match (group, &srdf) {
            (Some(g), Some(s)) => Group::from_srdf(&model, s, g)?,
            (None, Some(s)) if !s.groups.is_empty() => Group::from_srdf(&model, s, &s.groups[0].0)?,
            (Some(g), None) => {
                return Err(Error::invalid(
                    "group",
                    g,
                    "a named group needs an SRDF (or build the Group from joint names)",
                ))
            }
            (None, _) => {
                let names = model.variable_names();
                Group::from_joints(&model, "all", &names)?
            }
        };
        let spheres = match spheres {
            Some(p) => SphereModel::from_urdf_file(&model, p, srdf.as_ref())?,
            None => {
                if let Some(l) = model
                    .links
                    .iter()
                    .find(|l| l.collision.iter().any(|c| !matches!(c.geometry, Geometry::Sphere { .. })))
                {
                    return Err(Error::invalid(
                        "spheres",
                        "none",
                        format!(
                            "link '{}' of {} has non-sphere collision geometry: give a spherized URDF",
                            l.name,
                            model.source.display()
                        ),
                    ));
                }
                SphereModel::new(&model, &model, srdf.as_ref())?
            }
        };
        Ok(Robot { model, group, spheres, srdf })
    }

    /// A robot from parts already built.
    pub fn new(model: Model, group: Group, spheres: SphereModel) -> Robot {
        Robot { model, group, spheres, srdf: None }
    }
}

/// Answers "is this group configuration collision-free?" for one robot among one set of
/// obstacles; holds the scratch buffers.
#[derive(Debug, Clone)]
pub struct Checker<'a> {
    robot: &'a Robot,
    env: &'a Environment,
    vars: Vec<f64>,
    poses: Vec<f64>,
    world: Vec<f64>,
    bounds: Vec<f64>,
    done: Vec<bool>,
    checks: u64,
    /// Per link in check order: the link and the obstacles within its reach.
    pub(crate) plan: Vec<(usize, Vec<usize>)>,
    /// A link that never moves (no planned joint above it) meets an obstacle: nothing is valid.
    always_invalid: bool,
}

impl<'a> Checker<'a> {
    /// A checker of `robot` among `env`.
    ///
    /// It keeps, for each link, only the obstacles the link can reach: with P the world
    /// position of the first planned joint above the link (fixed, as nothing above it moves)
    /// and L the sum of the joint offsets from there plus the prismatic travel plus the
    /// distance of the link's bounding centre from its frame, the link's bounding sphere
    /// stays within L of P (triangle inequality), so an obstacle whose bounding sphere lies
    /// farther than L + r_link from P is never met. Links above every planned joint never
    /// move: their obstacle tests run here, once.
    pub fn new(robot: &'a Robot, env: &'a Environment) -> Checker<'a> {
        let m = &robot.model;
        let s = &robot.spheres;
        let mut poses = vec![0.0; m.links.len() * POSE_LEN];
        m.fk_unchecked(&robot.group.held, &mut poses);
        // Which variables move in this group (mimics of planned joints move too).
        let mut moving = vec![false; m.dof()];
        for &v in &robot.group.active {
            moving[v] = true;
        }
        let joint_moves = |j: usize| -> bool {
            let jt = &m.joints[j];
            match (jt.variable, jt.mimic) {
                (Some(v), _) | (None, Some((v, _, _))) => moving[v],
                _ => false,
            }
        };
        let mut plan = Vec::new();
        let mut always_invalid = false;
        for &l in &s.check_order {
            // Walk up from the link: the reach accumulated until the topmost moving joint.
            let (bc, br) = s.bounds[l];
            let mut reach = (bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2]).sqrt();
            let mut pivot: Option<[f64; 3]> = None;
            let mut acc = reach;
            let mut link = l;
            while let Some(j) = m.links[link].parent_joint {
                let jt = &m.joints[j];
                let o = &jt.origin;
                acc += (o[9] * o[9] + o[10] * o[10] + o[11] * o[11]).sqrt();
                if jt.kind == JointKind::Prismatic && joint_moves(j) {
                    acc += match jt.mimic {
                        Some((v, mul, off)) => {
                            let src = &m.joints[m.variables[v]];
                            mul.abs() * src.lower.abs().max(src.upper.abs()) + off.abs()
                        }
                        None => jt.lower.abs().max(jt.upper.abs()),
                    };
                }
                if joint_moves(j) {
                    // The joint frame's origin in the world: the parent's pose times the offset.
                    let p = jt.parent * POSE_LEN;
                    let parent: &[f64; 12] = poses[p..p + POSE_LEN].try_into().expect("12 numbers");
                    let t = pose::apply(parent, [o[9], o[10], o[11]]);
                    pivot = Some(t);
                    // The offset itself is fixed relative to the parent: measure from its end.
                    reach = acc - (o[9] * o[9] + o[10] * o[10] + o[11] * o[11]).sqrt();
                }
                link = jt.parent;
            }
            let t: &[f64; 12] = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
            let near: Vec<usize> = match pivot {
                Some(p) => (0..env.obstacles.len())
                    .filter(|&k| {
                        let o = &env.obstacles[k];
                        let d = dist2(&p, &o.pose[9..12]).sqrt();
                        d <= reach + br + o.bound + 1e-9 * (1.0 + d)
                    })
                    .collect(),
                None => {
                    // Never moves: test it once, here.
                    for i in s.ranges[l].clone() {
                        let c =
                            pose::apply(t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]]);
                        always_invalid |= env.hits_sphere(c, s.radii[i]);
                    }
                    Vec::new()
                }
            };
            plan.push((l, near));
        }
        Checker {
            robot,
            env,
            vars: vec![0.0; m.dof()],
            poses,
            world: vec![0.0; s.len() * 3],
            bounds: vec![0.0; m.links.len() * 3],
            done: vec![false; m.links.len()],
            checks: 0,
            plan,
            always_invalid,
        }
    }

    /// Whether a link that never moves meets an obstacle (then no state is valid).
    pub(crate) fn always_invalid(&self) -> bool {
        self.always_invalid
    }

    /// States checked so far.
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// The link poses of the last checked state (links × 12).
    pub fn poses(&self) -> &[f64] {
        &self.poses
    }

    /// Whether the group configuration `q` is free of collisions with the obstacles and
    /// between the robot's links. A configuration of the wrong length or with a non-finite
    /// value is not valid.
    pub fn is_valid(&mut self, q: &[f64]) -> bool {
        self.checks += 1;
        let r = self.robot;
        if q.len() != r.group.dim() || q.iter().any(|v| !v.is_finite()) {
            return false;
        }
        r.group.expand(q, &mut self.vars);
        r.model.fk_unchecked(&self.vars, &mut self.poses);
        let s = &r.spheres;
        if self.always_invalid {
            return false;
        }
        self.done.fill(false);
        for (l, near) in &self.plan {
            let l = *l;
            let t: &[f64; 12] = self.poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
            let (bc, br) = s.bounds[l];
            let bw = pose::apply(t, bc);
            self.bounds[3 * l..3 * l + 3].copy_from_slice(&bw);
            for &k in near {
                let o = &self.env.obstacles[k];
                if !o.hits_sphere(bw, br) {
                    continue;
                }
                spheres_to_world(s, &self.poses, &mut self.world, &mut self.done, l);
                for i in s.ranges[l].clone() {
                    let c = [self.world[3 * i], self.world[3 * i + 1], self.world[3 * i + 2]];
                    if o.hits_sphere(c, s.radii[i]) {
                        return false;
                    }
                }
            }
        }
        for &(a, b) in &s.self_pairs {
            let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
            if dist2(&self.bounds[3 * a..3 * a + 3], &self.bounds[3 * b..3 * b + 3]) > (ra + rb) * (ra + rb) {
                continue;
            }
            spheres_to_world(s, &self.poses, &mut self.world, &mut self.done, a);
            spheres_to_world(s, &self.poses, &mut self.world, &mut self.done, b);
            let cb = &self.bounds[3 * b..3 * b + 3];
            for i in s.ranges[a].clone() {
                // Each sphere of `a` against `b`'s bounding sphere, before `b`'s spheres.
                let wi = &self.world[3 * i..3 * i + 3];
                if dist2(wi, cb) > (s.radii[i] + rb) * (s.radii[i] + rb) {
                    continue;
                }
                for k in s.ranges[b].clone() {
                    let rr = s.radii[i] + s.radii[k];
                    if dist2(wi, &self.world[3 * k..3 * k + 3]) <= rr * rr {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// [`Checker::is_valid`] for `qs.len() / dim` configurations row after row, into `out`.
    pub fn is_valid_batch(&mut self, qs: &[f64], out: &mut [bool]) -> Result<()> {
        let d = self.robot.group.dim();
        if qs.len() != out.len() * d {
            return Err(Error::invalid(
                "configurations length",
                qs.len(),
                format!("need {} rows of {d}", out.len()),
            ));
        }
        for (q, o) in qs.chunks_exact(d).zip(out.iter_mut()) {
            *o = self.is_valid(q);
        }
        Ok(())
    }
}

/// Link `l`'s spheres to world coordinates, once per state (`done` marks the links done).
#[inline]
fn spheres_to_world(s: &SphereModel, poses: &[f64], world: &mut [f64], done: &mut [bool], l: usize) {
    if done[l] {
        return;
    }
    done[l] = true;
    let t: &[f64; 12] = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
    for i in s.ranges[l].clone() {
        let c = [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]];
        world[3 * i..3 * i + 3].copy_from_slice(&pose::apply(t, c));
    }
}

#[inline]
fn dist2(a: &[f64], b: &[f64]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}
