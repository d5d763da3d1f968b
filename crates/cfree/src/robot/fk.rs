//! Forward kinematics: the pose of every link in the root's frame, for one configuration or a
//! batch, written into flat caller-owned buffers (12 numbers per link, [`super::pose`]'s
//! layout).
//!
//! One pass over the links in topological order: T_child = T_parent · T_origin · M(q_j), with
//! M a Rodrigues rotation (revolute, continuous), a translation (prismatic) or the identity
//! (fixed); a mimic joint takes multiplier · q + offset of the joint it follows. Cost per
//! configuration: one composition (36 multiplications) and one sin/cos per moving joint,
//! O(links); no allocation per call. The batched form loops over configurations.

use super::model::{JointKind, Model};
use super::pose::{self, Iso, IDENTITY};
use crate::{Error, Result};

/// Numbers per link pose in a forward-kinematics buffer.
pub const POSE_LEN: usize = 12;

impl Model {
    /// The value of joint `j` for the variables `q`.
    #[inline]
    pub fn joint_value(&self, j: usize, q: &[f64]) -> f64 {
        let joint = &self.joints[j];
        match (joint.variable, joint.mimic) {
            (Some(v), _) => q[v],
            (None, Some((v, m, o))) => m * q[v] + o,
            (None, None) => 0.0,
        }
    }

    /// Link poses for the variables `q` (length [`Model::dof`]) into `out` (length
    /// links × [`POSE_LEN`]), without checks: the caller guarantees the lengths.
    #[inline]
    pub(crate) fn fk_unchecked(&self, q: &[f64], out: &mut [f64]) {
        out[..POSE_LEN].copy_from_slice(&IDENTITY);
        for (k, joint) in self.joints.iter().enumerate() {
            // Joint k moves link k + 1 (links in topological order, see `model.rs`).
            let local: Iso = match joint.kind {
                JointKind::Fixed => joint.origin,
                JointKind::Revolute | JointKind::Continuous => {
                    pose::mul(&joint.origin, &pose::rotation(joint.axis, self.joint_value(k, q)))
                }
                JointKind::Prismatic => {
                    pose::mul(&joint.origin, &pose::translation(joint.axis, self.joint_value(k, q)))
                }
            };
            let p = joint.parent * POSE_LEN;
            let mut parent = [0.0; POSE_LEN];
            parent.copy_from_slice(&out[p..p + POSE_LEN]);
            let c = joint.child * POSE_LEN;
            out[c..c + POSE_LEN].copy_from_slice(&pose::mul(&parent, &local));
        }
    }

    fn check_q(&self, q: &[f64], what: &str) -> Result<()> {
        for (i, v) in q.iter().enumerate() {
            if !v.is_finite() {
                let name = &self.joints[self.variables[i % self.dof().max(1)]].name;
                return Err(Error::invalid(
                    format!("{what}[{i}] (joint '{name}')"),
                    v,
                    "joint values must be finite",
                ));
            }
        }
        Ok(())
    }

    /// The pose of every link for the variables `q` (length [`Model::dof`], in the order of
    /// [`Model::variable_names`]) into `out` (length links × [`POSE_LEN`]).
    ///
    /// Errors: wrong lengths, a non-finite value (naming the joint).
    pub fn fk(&self, q: &[f64], out: &mut [f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::invalid(
                "configuration length",
                q.len(),
                format!("robot '{}' has {} joint variables", self.name, self.dof()),
            ));
        }
        let need = self.links.len() * POSE_LEN;
        if out.len() != need {
            return Err(Error::invalid("pose buffer length", out.len(), format!("need links × 12 = {need}")));
        }
        self.check_q(q, "q")?;
        self.fk_unchecked(q, out);
        Ok(())
    }

    /// [`Model::fk`] for `qs.len() / dof` configurations row after row, into `out` (length
    /// n × links × [`POSE_LEN`]).
    pub fn fk_batch(&self, qs: &[f64], out: &mut [f64]) -> Result<()> {
        let d = self.dof();
        if d == 0 || qs.len() % d != 0 {
            return Err(Error::invalid(
                "configurations length",
                qs.len(),
                format!("need a multiple of the {d} joint variables"),
            ));
        }
        let n = qs.len() / d;
        let per = self.links.len() * POSE_LEN;
        if out.len() != n * per {
            return Err(Error::invalid(
                "pose buffer length",
                out.len(),
                format!("need n × links × 12 = {}", n * per),
            ));
        }
        self.check_q(qs, "q")?;
        for (q, o) in qs.chunks_exact(d).zip(out.chunks_exact_mut(per)) {
            self.fk_unchecked(q, o);
        }
        Ok(())
    }
}
