//! Obstacles for arm planning: boxes, exact cylinders and spheres placed in the world, and the
//! exact sphere-vs-obstacle tests the sphere model needs.
//!
//! A sphere (c, r) meets a solid shape when the distance from c to the shape is ≤ r
//! (touching counts). In the shape's frame (p = Rᵀ(c − t)): a box with half extents h is at
//! distance |p − clamp(p, −h, h)|; a cylinder of radius R and half length H about z at
//! distance √(max(ρ − R, 0)² + max(|p_z| − H, 0)²), ρ = √(p_x² + p_y²) — exact, not a
//! capsule; a sphere at |p − c'| − r'. Each obstacle keeps a bounding sphere for a first
//! cheap test. Cost per query: one test per obstacle (a rotation and a clamp), O(obstacles).
//!
//! [`Obstacle::distance`] is the same distance as a number (exact in f64, 0 inside the solid),
//! for the clearance queries of certified arm motions (`clearance.rs`); the tests compare it
//! with a sampled oracle.

use super::pose::{self, Iso};
use crate::{Error, Result};

/// One solid obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with half extents along its frame's axes.
    Box {
        /// Half side lengths.
        half: [f64; 3],
    },
    /// A cylinder about its frame's z axis.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Half the length along z.
        half_length: f64,
    },
    /// A sphere centred on its frame's origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
}

/// An obstacle: a shape placed by a pose, named.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name (a MoveIt collision object id, with the primitive's index when it has several).
    pub name: String,
    /// Pose of the shape in the world.
    pub pose: Iso,
    /// The shape.
    pub shape: Shape,
    /// Bounding sphere radius about the pose's origin.
    pub bound: f64,
}

impl Obstacle {
    /// An obstacle; errors on non-finite or negative sizes and non-finite poses, naming it.
    pub fn new(name: impl Into<String>, pose: Iso, shape: Shape) -> Result<Obstacle> {
        let name = name.into();
        let sizes: Vec<f64> = match shape {
            Shape::Box { half } => half.to_vec(),
            Shape::Cylinder { radius, half_length } => vec![radius, half_length],
            Shape::Sphere { radius } => vec![radius],
        };
        if sizes.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err(Error::invalid(
                format!("size of obstacle '{name}'"),
                format!("{sizes:?}"),
                "sizes must be finite and ≥ 0",
            ));
        }
        if pose.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                format!("pose of obstacle '{name}'"),
                format!("{pose:?}"),
                "must be finite",
            ));
        }
        let bound = match shape {
            Shape::Box { half } => (half[0] * half[0] + half[1] * half[1] + half[2] * half[2]).sqrt(),
            Shape::Cylinder { radius, half_length } => (radius * radius + half_length * half_length).sqrt(),
            Shape::Sphere { radius } => radius,
        };
        Ok(Obstacle { name, pose, shape, bound })
    }

    /// Whether the sphere (c, r) meets this obstacle (exactly; touching counts).
    #[inline(always)]
    pub fn hits_sphere(&self, c: [f64; 3], r: f64) -> bool {
        let t = [self.pose[9], self.pose[10], self.pose[11]];
        let d = [c[0] - t[0], c[1] - t[1], c[2] - t[2]];
        let rb = r + self.bound;
        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > rb * rb {
            return false;
        }
        match self.shape {
            Shape::Sphere { radius } => {
                let s = r + radius;
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= s * s
            }
            Shape::Box { half } => {
                let p = pose::apply_inverse(&self.pose, c);
                let mut g = 0.0;
                for i in 0..3 {
                    let e = (p[i].abs() - half[i]).max(0.0);
                    g += e * e;
                }
                g <= r * r
            }
            Shape::Cylinder { radius, half_length } => {
                let p = pose::apply_inverse(&self.pose, c);
                let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
                let er = (rho - radius).max(0.0);
                let ez = (p[2].abs() - half_length).max(0.0);
                er * er + ez * ez <= r * r
            }
        }
    }
}

impl Obstacle {
    /// The exact distance from the point `c` to this solid obstacle (0 on or inside it): a
    /// box |p − clamp(p, −h, h)|, a cylinder √(max(ρ − R, 0)² + max(|p_z| − H, 0)²), a
    /// sphere max(|c − t| − r, 0), p = Rᵀ(c − t) in the obstacle's frame.
    #[inline]
    pub fn distance(&self, c: [f64; 3]) -> f64 {
        match self.shape {
            Shape::Sphere { radius } => {
                let d = [c[0] - self.pose[9], c[1] - self.pose[10], c[2] - self.pose[11]];
                ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - radius).max(0.0)
            }
            Shape::Box { half } => {
                let p = pose::apply_inverse(&self.pose, c);
                let mut g = 0.0;
                for i in 0..3 {
                    let e = (p[i].abs() - half[i]).max(0.0);
                    g += e * e;
                }
                g.sqrt()
            }
            Shape::Cylinder { radius, half_length } => {
                let p = pose::apply_inverse(&self.pose, c);
                let er = ((p[0] * p[0] + p[1] * p[1]).sqrt() - radius).max(0.0);
                let ez = (p[2].abs() - half_length).max(0.0);
                (er * er + ez * ez).sqrt()
            }
        }
    }

    /// A lower bound on [`Obstacle::distance`] from the bounding sphere alone:
    /// |c − t| − bound (negative near or inside it).
    #[inline(always)]
    pub fn bound_distance(&self, c: [f64; 3]) -> f64 {
        let d = [c[0] - self.pose[9], c[1] - self.pose[10], c[2] - self.pose[11]];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - self.bound
    }
}

/// The obstacles of a scene.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Environment {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

impl Environment {
    /// Whether the sphere (c, r) meets any obstacle.
    #[inline]
    pub fn hits_sphere(&self, c: [f64; 3], r: f64) -> bool {
        self.obstacles.iter().any(|o| o.hits_sphere(c, r))
    }
}
