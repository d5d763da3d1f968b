//! The sphere collision model: each link's spheres (VAMP's spherized URDFs: `<collision>`
//! elements that are `<sphere>`s), each link's bounding sphere, and the link pairs checked for
//! self-collision.
//!
//! Self-collision pairs are every two links with spheres, except adjacent links and the SRDF's
//! `<disable_collisions>` pairs. Links joined by fixed joints form one rigid body; two links
//! are adjacent when they lie in one body or in two bodies joined by one moving joint (a
//! gripper fixed to the last link is adjacent to the link before the wrist joint: a sphere
//! model is coarser than the meshes an SRDF's pairs were computed on). A link's bounding sphere is centred on the mean of its sphere
//! centres, with radius max |c_i − c| + r_i, so one test culls a link. Cost: O(spheres² + links²)
//! to build, once.

use std::path::Path;

use super::model::{Geometry, JointKind, Model};
use super::pose;
use super::srdf::Srdf;
use crate::{Error, Result};

/// Spheres per link of a [`Model`], flat.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereModel {
    /// Sphere centres in their link's frame, 3 numbers each.
    pub centers: Vec<f64>,
    /// Sphere radii.
    pub radii: Vec<f64>,
    /// Per link, the range of its spheres in `centers` / `radii`.
    pub ranges: Vec<std::ops::Range<usize>>,
    /// Per link, its bounding sphere in the link's frame: centre and radius (radius < 0
    /// when the link has no sphere).
    pub bounds: Vec<([f64; 3], f64)>,
    /// Links with spheres, in the order collision checks visit them (tip first: the links
    /// that move most are likeliest to collide).
    pub check_order: Vec<usize>,
    /// Link pairs checked for self-collision.
    pub self_pairs: Vec<(usize, usize)>,
}

impl SphereModel {
    /// The spheres of `spheres` (a URDF of the same robot whose collision elements are
    /// spheres, e.g. `panda_spherized.urdf`; `model` itself when its collisions are spheres),
    /// mapped onto `model`'s links by name. Non-sphere collision geometry in `spheres` is an
    /// error naming the link. Self-collision pairs leave out adjacent links and `srdf`'s
    /// disabled pairs.
    pub fn new(model: &Model, spheres: &Model, srdf: Option<&Srdf>) -> Result<SphereModel> {
        let n = model.links.len();
        let mut per_link: Vec<Vec<([f64; 3], f64)>> = vec![Vec::new(); n];
        for l in &spheres.links {
            let k = model.link_index(&l.name).ok_or_else(|| {
                Error::invalid(
                    "sphere model link",
                    &l.name,
                    format!("{} has it but {} does not", spheres.source.display(), model.source.display()),
                )
            })?;
            for c in &l.collision {
                match c.geometry {
                    Geometry::Sphere { radius } if radius.is_finite() && radius >= 0.0 => {
                        per_link[k].push((pose::apply(&c.origin, [0.0; 3]), radius))
                    }
                    ref g => {
                        return Err(Error::invalid(
                            format!("collision of link '{}' in {}", l.name, spheres.source.display()),
                            format!("{g:?}"),
                            "a sphere model has only spheres of finite radius ≥ 0",
                        ))
                    }
                }
            }
        }
        let (mut centers, mut radii, mut ranges, mut bounds) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for s in &per_link {
            let start = radii.len();
            for (c, r) in s {
                centers.extend_from_slice(c);
                radii.push(*r);
            }
            ranges.push(start..radii.len());
            bounds.push(bounding(s));
        }
        let has = |l: usize| !per_link[l].is_empty();
        // Rigid bodies: links joined by fixed joints move as one (link 0 is the root and
        // parents come first). Two links are adjacent when they lie in one body, or in two
        // bodies joined by one moving joint.
        let mut body: Vec<usize> = (0..n).collect();
        for l in 1..n {
            if let Some(j) = model.links[l].parent_joint {
                if model.joints[j].kind == JointKind::Fixed {
                    body[l] = body[model.joints[j].parent];
                }
            }
        }
        let body_parent = |b: usize| model.links[b].parent_joint.map(|j| body[model.joints[j].parent]);
        let mut adjacent = vec![vec![false; n]; n];
        for a in 0..n {
            for c in 0..n {
                let (ba, bc) = (body[a], body[c]);
                adjacent[a][c] = ba == bc || body_parent(ba) == Some(bc) || body_parent(bc) == Some(ba);
            }
        }
        if let Some(s) = srdf {
            for (a, b) in &s.disabled {
                // Pairs naming links this model lacks are skipped: SRDFs often name links of
                // other variants of the robot.
                if let (Some(i), Some(k)) = (model.link_index(a), model.link_index(b)) {
                    adjacent[i][k] = true;
                    adjacent[k][i] = true;
                }
            }
        }
        let mut self_pairs = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                if has(a) && has(b) && !adjacent[a][b] {
                    self_pairs.push((a, b));
                }
            }
        }
        let check_order = (0..n).rev().filter(|&l| has(l)).collect();
        Ok(SphereModel { centers, radii, ranges, bounds, check_order, self_pairs })
    }

    /// [`SphereModel::new`] from a spherized URDF file.
    pub fn from_urdf_file(model: &Model, path: impl AsRef<Path>, srdf: Option<&Srdf>) -> Result<SphereModel> {
        let spheres = Model::from_urdf_file(path)?;
        Self::new(model, &spheres, srdf)
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.radii.len()
    }

    /// Whether there are no spheres.
    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }
}

fn bounding(s: &[([f64; 3], f64)]) -> ([f64; 3], f64) {
    if s.is_empty() {
        return ([0.0; 3], -1.0);
    }
    let mut c = [0.0; 3];
    for (p, _) in s {
        for i in 0..3 {
            c[i] += p[i] / s.len() as f64;
        }
    }
    let r = s
        .iter()
        .map(|(p, r)| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt() + r)
        .fold(0.0, f64::max);
    (c, r)
}
