//! State validity for an arm with a sphere model: forward kinematics, then every link's
//! spheres against the obstacles and the self-collision pairs, with early exit.
//!
//! Order: links tip first ([`SphereModel::check_order`]); for each, its spheres go to world
//! coordinates and its bounding sphere is tested against each obstacle's before the spheres
//! are; then the self-collision pairs, bounding spheres first. Cost per state: FK (O(links))
//! plus O(spheres) transforms plus, in the worst case, spheres × obstacles exact tests and
//! the pairs' sphere products; the bounding spheres cut most of that. The checker owns its
//! scratch buffers: no allocation per call.

use std::path::Path;

use super::env::Environment;
use super::fk::POSE_LEN;
use super::group::Group;
use super::model::{Geometry, Model};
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
    checks: u64,
}

impl<'a> Checker<'a> {
    /// A checker of `robot` among `env`.
    pub fn new(robot: &'a Robot, env: &'a Environment) -> Checker<'a> {
        Checker {
            robot,
            env,
            vars: vec![0.0; robot.model.dof()],
            poses: vec![0.0; robot.model.links.len() * POSE_LEN],
            world: vec![0.0; robot.spheres.len() * 3],
            bounds: vec![0.0; robot.model.links.len() * 3],
            checks: 0,
        }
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
        for &l in &s.check_order {
            let t: &[f64; 12] = self.poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
            let (bc, br) = s.bounds[l];
            let bw = pose::apply(t, bc);
            self.bounds[3 * l..3 * l + 3].copy_from_slice(&bw);
            let range = s.ranges[l].clone();
            for i in range.clone() {
                let c = [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]];
                self.world[3 * i..3 * i + 3].copy_from_slice(&pose::apply(t, c));
            }
            for o in &self.env.obstacles {
                if !o.hits_sphere(bw, br) {
                    continue;
                }
                for i in range.clone() {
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

#[inline]
fn dist2(a: &[f64], b: &[f64]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}
