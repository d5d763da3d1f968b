//! Planning groups: the joint variables a planner moves, the others held at given values
//! (MotionBenchMaker's finger joints), and the group's configuration space.
//!
//! A group is an SRDF group (joints, chains, links, nested groups), a base → tip chain, or a
//! list of joint names. Its space is R^n over the joint limits with the Euclidean metric when
//! every joint is bounded (what VAMP and OMPL's joint-space planning use); with a continuous
//! joint it is a compound whose continuous joints are SO(2) (angles wrap), weight 1 each, L2.
//! Cost: building is O(joints); [`Group::expand`] is O(variables), no allocation.

use super::model::{JointKind, Model};
use super::srdf::{GroupMember, Srdf};
use crate::space::{AnySpace, Compound, RealVector, So2, Space};
use crate::{Error, Result};

/// The moving part of a robot: which variables plan, and the values of the rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The group's name (the SRDF group, `base->tip`, or `joints`).
    pub name: String,
    /// Variable index of each planned joint, in group order.
    pub active: Vec<usize>,
    /// Names of the planned joints.
    pub joint_names: Vec<String>,
    /// Every variable's value; the active ones are overwritten by each configuration.
    pub held: Vec<f64>,
    /// Lower limit of each planned joint.
    pub lower: Vec<f64>,
    /// Upper limit of each planned joint.
    pub upper: Vec<f64>,
    /// Whether each planned joint is continuous.
    pub continuous: Vec<bool>,
}

impl Group {
    /// A group of the named joints, in that order. Errors: an unknown joint, a fixed or
    /// mimic joint (it has no variable of its own), a joint named twice, an empty list.
    pub fn from_joints(model: &Model, name: &str, joints: &[&str]) -> Result<Group> {
        if joints.is_empty() {
            return Err(Error::invalid("group joints", "[]", "a planning group needs at least one joint"));
        }
        let mut active = Vec::with_capacity(joints.len());
        for &jn in joints {
            let j = model.joint_named(jn)?;
            let v = model.joints[j].variable.ok_or_else(|| {
                let why = if model.joints[j].kind == JointKind::Fixed {
                    "is fixed"
                } else {
                    "mimics another joint"
                };
                Error::invalid("group joint", jn, format!("{why}: it cannot be planned"))
            })?;
            if active.contains(&v) {
                return Err(Error::invalid("group joint", jn, "is named twice"));
            }
            active.push(v);
        }
        let mut g = Group {
            name: name.to_string(),
            active: Vec::new(),
            joint_names: Vec::new(),
            held: model.neutral(),
            lower: Vec::new(),
            upper: Vec::new(),
            continuous: Vec::new(),
        };
        for v in active {
            let j = &model.joints[model.variables[v]];
            g.active.push(v);
            g.joint_names.push(j.name.clone());
            g.lower.push(j.lower);
            g.upper.push(j.upper);
            g.continuous.push(j.kind == JointKind::Continuous);
        }
        Ok(g)
    }

    /// Every planned joint on the path from link `base` to link `tip`, base first (fixed and
    /// mimic joints on the way left out, as in an SRDF chain).
    pub fn chain(model: &Model, base: &str, tip: &str) -> Result<Group> {
        let names = chain_joints(model, base, tip)?;
        let refs: Vec<&str> = names
            .iter()
            .filter(|n| model.joint_index(n).is_some_and(|j| model.joints[j].variable.is_some()))
            .map(String::as_str)
            .collect();
        Self::from_joints(model, &format!("{base}->{tip}"), &refs)
    }

    /// The SRDF group `name`: its joints, chains, links' parent joints and nested groups,
    /// fixed and mimic joints left out.
    pub fn from_srdf(model: &Model, srdf: &Srdf, name: &str) -> Result<Group> {
        let mut names = Vec::new();
        collect(model, srdf, name, &mut names, 0)?;
        let mut seen = Vec::new();
        let refs: Vec<&str> = names
            .iter()
            .filter(|n| {
                let j = model.joint_index(n).expect("collected joints exist");
                let keep = model.joints[j].variable.is_some() && !seen.contains(n);
                seen.push(*n);
                keep
            })
            .map(String::as_str)
            .collect();
        Self::from_joints(model, name, &refs)
    }

    /// Number of planned joints.
    pub fn dim(&self) -> usize {
        self.active.len()
    }

    /// Holds variable `joint` at `value` (a joint outside the group, e.g. a finger).
    /// Errors: an unknown joint, one without a variable, a non-finite value.
    pub fn set_held(&mut self, model: &Model, joint: &str, value: f64) -> Result<()> {
        let j = model.joint_named(joint)?;
        if !value.is_finite() {
            return Err(Error::invalid(format!("value of joint '{joint}'"), value, "must be finite"));
        }
        if let Some(v) = model.joints[j].variable {
            self.held[v] = value;
        }
        Ok(())
    }

    /// The full variable vector for the group configuration `q` into `out` (length
    /// [`Model::dof`]).
    #[inline]
    pub fn expand(&self, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.held);
        for (&v, &x) in self.active.iter().zip(q) {
            out[v] = x;
        }
    }

    /// The group's configuration space: R^n (L2) over the limits, or a compound with SO(2)
    /// for continuous joints.
    pub fn space(&self) -> Result<AnySpace> {
        if !self.continuous.iter().any(|&c| c) {
            return Ok(AnySpace::Real(RealVector::new(&self.lower, &self.upper, 2.0)?));
        }
        let parts: Vec<(Box<dyn Space>, f64)> = (0..self.dim())
            .map(|i| -> Result<(Box<dyn Space>, f64)> {
                if self.continuous[i] {
                    Ok((Box::new(So2::new()), 1.0))
                } else {
                    Ok((Box::new(RealVector::new(&self.lower[i..=i], &self.upper[i..=i], 2.0)?), 1.0))
                }
            })
            .collect::<Result<_>>()?;
        Ok(AnySpace::Compound(Compound::new(parts, 2.0)?))
    }
}

fn chain_joints(model: &Model, base: &str, tip: &str) -> Result<Vec<String>> {
    let b = model.link_named(base)?;
    let mut l = model.link_named(tip)?;
    let mut out = Vec::new();
    while l != b {
        let j = model.links[l].parent_joint.ok_or_else(|| {
            Error::invalid(
                "chain",
                format!("{base} -> {tip}"),
                format!("link '{base}' is not an ancestor of link '{tip}'"),
            )
        })?;
        out.push(model.joints[j].name.clone());
        l = model.joints[j].parent;
    }
    out.reverse();
    Ok(out)
}

fn collect(model: &Model, srdf: &Srdf, name: &str, out: &mut Vec<String>, depth: usize) -> Result<()> {
    if depth > 32 {
        return Err(Error::invalid(
            "SRDF group",
            name,
            "groups nest more than 32 deep (a group that contains itself?)",
        ));
    }
    for m in srdf.group(name)? {
        match m {
            GroupMember::Joint(j) => {
                model.joint_named(j)?;
                out.push(j.clone());
            }
            GroupMember::Chain { base, tip } => out.extend(chain_joints(model, base, tip)?),
            GroupMember::Link(l) => {
                if let Some(j) = model.links[model.link_named(l)?].parent_joint {
                    out.push(model.joints[j].name.clone());
                }
            }
            GroupMember::Group(g) => collect(model, srdf, g, out, depth + 1)?,
        }
    }
    Ok(())
}
