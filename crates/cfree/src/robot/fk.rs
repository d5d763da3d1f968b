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
            // Joint k moves link k + 1 (links in topological order, see `model.rs`); the
            // parent comes first, so it is already written.
            let p = joint.parent * POSE_LEN;
            let parent: &[f64; POSE_LEN] = out[p..p + POSE_LEN].try_into().expect("12 numbers");
            let mut m = pose::mul(parent, &joint.origin);
            match joint.kind {
                JointKind::Fixed => {}
                JointKind::Revolute | JointKind::Continuous => {
                    rotate(&mut m, joint.axis, self.joint_value(k, q))
                }
                JointKind::Prismatic => {
                    let x = self.joint_value(k, q);
                    let a = joint.axis;
                    for i in 0..3 {
                        m[9 + i] += x * (m[3 * i] * a[0] + m[3 * i + 1] * a[1] + m[3 * i + 2] * a[2]);
                    }
                }
            }
            let c = joint.child * POSE_LEN;
            out[c..c + POSE_LEN].copy_from_slice(&m);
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
        if d == 0 || !qs.len().is_multiple_of(d) {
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

/// m ← m · Rot(axis, q): for a coordinate axis only the two columns it mixes change
/// (12 multiplications); any other axis composes Rodrigues' matrix.
#[inline]
fn rotate(m: &mut Iso, axis: [f64; 3], q: f64) {
    let (i, j, sign) = match axis {
        [x, 0.0, 0.0] if x.abs() == 1.0 => (1, 2, x),
        [0.0, y, 0.0] if y.abs() == 1.0 => (2, 0, y),
        [0.0, 0.0, z] if z.abs() == 1.0 => (0, 1, z),
        _ => {
            let r = pose::rotation(axis, q);
            let t = [m[9], m[10], m[11]];
            *m = pose::mul(m, &r);
            m[9..12].copy_from_slice(&t);
            return;
        }
    };
    // Rotation about axis e_k by θ = sign · q maps column i to c·col_i + s·col_j and column j
    // to −s·col_i + c·col_j, with (i, j, k) cyclic.
    let (s, c) = (sign * q).sin_cos();
    for r in 0..3 {
        let (a, b) = (m[3 * r + i], m[3 * r + j]);
        m[3 * r + i] = c * a + s * b;
        m[3 * r + j] = c * b - s * a;
    }
}
