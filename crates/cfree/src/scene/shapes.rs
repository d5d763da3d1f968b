//! One `[[robot]]` or `[[obstacles]]` entry to a shape and its pose: boxes (by corners or
//! half extents), spheres and circles, capsules, cylinders, polygons (prisms), convex hulls
//! and meshes (STL / OBJ, relative to the scene file), each with a position and an angle or a
//! quaternion. Every error names the file, the entry and the field. Cost: a mesh is loaded
//! and its tree built; other shapes are O(vertices).

use super::schema::FileShape;
use super::{bad, fixed};
use crate::collide::{Pose, Shape};
use crate::{Error, Result};
use std::path::Path;

pub(super) fn shape(origin: &str, field: &str, s: &FileShape, planar_default: bool) -> Result<(Shape, Pose)> {
    let named = |e: Error| bad(origin, field, s.shape.as_str(), &e.to_string());
    let f = |name: &str| format!("{field}.{name}");
    let num = |name: &str, v: Option<f64>| -> Result<f64> {
        let v = v.ok_or_else(|| bad(origin, &f(name), "nothing", &format!("a {} needs {name}", s.shape)))?;
        if !v.is_finite() || v < 0.0 {
            return Err(bad(origin, &f(name), v, "must be finite and ≥ 0"));
        }
        Ok(v)
    };
    let mut position = [0.0; 3];
    let shape = match s.shape.as_str() {
        "box" | "rectangle" => match (&s.min, &s.max, &s.half_extents) {
            (Some(lo), Some(hi), None) => {
                if lo.len() != hi.len() || !(2..=3).contains(&lo.len()) {
                    return Err(bad(
                        origin,
                        &f("min"),
                        format!("{lo:?} / {hi:?}"),
                        "min and max need 2 or 3 values each",
                    ));
                }
                let mut h = [0.5; 3];
                for i in 0..lo.len() {
                    if !(lo[i].is_finite() && hi[i].is_finite() && lo[i] <= hi[i]) {
                        return Err(bad(
                            origin,
                            &f("max"),
                            format!("{lo:?} / {hi:?}"),
                            "need finite min ≤ max",
                        ));
                    }
                    position[i] = 0.5 * (lo[i] + hi[i]);
                    h[i] = 0.5 * (hi[i] - lo[i]);
                }
                Shape::cuboid(h).map_err(named)?
            }
            (None, None, Some(h)) => {
                let h = match h.len() {
                    2 if planar_default => [h[0], h[1], 0.5],
                    _ => fixed::<3>(origin, &f("half_extents"), h)?,
                };
                if h.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                    return Err(bad(origin, &f("half_extents"), format!("{h:?}"), "must be finite and ≥ 0"));
                }
                Shape::cuboid(h).map_err(named)?
            }
            _ => {
                return Err(bad(origin, field, "box", "a box needs either min and max, or half_extents"));
            }
        },
        "sphere" | "circle" => Shape::sphere(num("radius", s.radius)?).map_err(named)?,
        "capsule" => {
            Shape::capsule(num("half_height", s.half_height)?, num("radius", s.radius)?).map_err(named)?
        }
        "cylinder" => {
            Shape::cylinder(num("half_height", s.half_height)?, num("radius", s.radius)?).map_err(named)?
        }
        "mesh" => {
            let file = s
                .file
                .as_ref()
                .ok_or_else(|| bad(origin, &f("file"), "nothing", "a mesh needs a file (.stl or .obj)"))?;
            // Relative to the scene file's folder.
            let path = match Path::new(origin).parent() {
                Some(dir) if Path::new(file).is_relative() => dir.join(file),
                _ => Path::new(file).to_path_buf(),
            };
            let mut mesh = crate::collide::load_mesh(&path)
                .map_err(|e| bad(origin, &f("file"), file, &e.to_string()))?;
            if let Some(k) = s.scale {
                if !(k > 0.0 && k.is_finite()) {
                    return Err(bad(origin, &f("scale"), k, "must be finite and > 0"));
                }
                let v: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| (*p * k).to_array()).collect();
                mesh = crate::collide::TriMesh::new(v, mesh.triangles().to_vec()).map_err(named)?;
            }
            if s.solid.unwrap_or(false) {
                mesh = mesh.solid();
            }
            Shape::mesh(mesh)
        }
        "polygon" | "convex_hull" => {
            let vs = s.vertices.as_ref().ok_or_else(|| {
                bad(origin, &f("vertices"), "nothing", &format!("a {} needs vertices", s.shape))
            })?;
            let want = if s.shape == "polygon" { 2 } else { 3 };
            for (i, v) in vs.iter().enumerate() {
                if v.len() != want || v.iter().any(|x| !x.is_finite()) {
                    return Err(bad(
                        origin,
                        &format!("{field}.vertices[{i}]"),
                        format!("{v:?}"),
                        &format!("need {want} finite values"),
                    ));
                }
            }
            if s.shape == "polygon" {
                let h = s.half_height.unwrap_or(0.5);
                let pts: Vec<[f64; 2]> = vs.iter().map(|v| [v[0], v[1]]).collect();
                Shape::prism(&pts, h).map_err(|e| bad(origin, &f("vertices"), vs.len(), &e.to_string()))?
            } else {
                let pts: Vec<[f64; 3]> = vs.iter().map(|v| [v[0], v[1], v[2]]).collect();
                Shape::convex_hull(&pts).map_err(|e| bad(origin, &f("vertices"), vs.len(), &e.to_string()))?
            }
        }
        other => return Err(bad(
            origin,
            &f("shape"),
            other,
            "expected one of: box, rectangle, sphere, circle, capsule, cylinder, polygon, convex_hull, mesh",
        )),
    };
    if let Some(p) = &s.position {
        if s.min.is_some() {
            return Err(bad(
                origin,
                &f("position"),
                format!("{p:?}"),
                "a box given by min and max has no position",
            ));
        }
        match p.len() {
            2 => position[..2].copy_from_slice(&fixed::<2>(origin, &f("position"), p)?),
            _ => position = fixed::<3>(origin, &f("position"), p)?,
        }
    }
    let rotation = match (s.angle, &s.quaternion) {
        (Some(_), Some(_)) => {
            return Err(bad(origin, &f("angle"), "angle and quaternion", "give one rotation"))
        }
        (Some(a), None) => {
            if !a.is_finite() {
                return Err(bad(origin, &f("angle"), a, "must be finite"));
            }
            glam::DQuat::from_rotation_z(a)
        }
        (None, Some(q)) => {
            let q = fixed::<4>(origin, &f("quaternion"), q)?;
            let r = glam::DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
            if (r.length() - 1.0).abs() > 1e-6 {
                return Err(bad(origin, &f("quaternion"), format!("{q:?}"), "must have unit norm"));
            }
            r.normalize()
        }
        (None, None) => glam::DQuat::IDENTITY,
    };
    Ok((shape, Pose { rotation, translation: glam::DVec3::from_array(position) }))
}
