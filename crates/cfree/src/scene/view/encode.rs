//! The page's JSON encoding: base64 of little-endian `f32` / `u32` arrays, JSON strings and
//! numbers, shapes (meshes shared by index) and poses. Cost: linear in what is written.

use crate::collide::{Pose, Shape};
use std::fmt::Write as _;
use std::sync::Arc;

/// Standard base64 with padding.
pub(super) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        s.push(A[(n >> 18) as usize & 63] as char);
        s.push(A[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 { A[(n >> 6) as usize & 63] as char } else { '=' });
        s.push(if c.len() > 2 { A[n as usize & 63] as char } else { '=' });
    }
    s
}

pub(super) fn f32s(v: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = v.into_iter().flat_map(|x| (x as f32).to_le_bytes()).collect();
    format!("\"{}\"", base64(&bytes))
}

pub(super) fn u32s(v: impl IntoIterator<Item = u32>) -> String {
    let bytes: Vec<u8> = v.into_iter().flat_map(|x| x.to_le_bytes()).collect();
    format!("\"{}\"", base64(&bytes))
}

/// A JSON string; `</` is written `<\/` so that the text cannot close the page's script tag.
pub(super) fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    let mut prev = '\0';
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '/' if prev == '<' => out.push_str("\\/"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
        prev = c;
    }
    out.push('"');
    out
}

/// A JSON number (`null` when not finite).
pub(super) fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

pub(super) fn nums(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(","))
}

pub(super) fn pose7(p: &Pose) -> [f64; 7] {
    let (t, r) = (p.translation, p.rotation);
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w]
}

/// Meshes by identity, each written once.
#[derive(Default)]
pub(super) struct Meshes {
    pub(super) keys: Vec<usize>,
    pub(super) json: Vec<String>,
}

impl Meshes {
    pub(super) fn add(&mut self, key: usize, positions: &[glam::DVec3], triangles: &[[u32; 3]]) -> usize {
        if let Some(i) = self.keys.iter().position(|&k| k == key) {
            return i;
        }
        self.keys.push(key);
        self.json.push(format!(
            "{{\"vertices\":{},\"triangles\":{},\"positions\":{},\"indices\":{}}}",
            positions.len(),
            triangles.len(),
            f32s(positions.iter().flat_map(|p| p.to_array())),
            u32s(triangles.iter().flatten().copied())
        ));
        self.json.len() - 1
    }
}

pub(super) fn shape_json(shape: &Shape, meshes: &mut Meshes) -> String {
    match shape {
        Shape::Sphere { radius } => format!("{{\"type\":\"sphere\",\"radius\":{}}}", num(*radius)),
        Shape::Capsule { half_height, radius } => format!(
            "{{\"type\":\"capsule\",\"radius\":{},\"half_height\":{}}}",
            num(*radius),
            num(*half_height)
        ),
        Shape::Cylinder { half_height, radius } => format!(
            "{{\"type\":\"cylinder\",\"radius\":{},\"half_height\":{}}}",
            num(*radius),
            num(*half_height)
        ),
        Shape::Cuboid { half_extents } => {
            format!("{{\"type\":\"box\",\"half_extents\":{}}}", nums(half_extents))
        }
        Shape::Mesh(m) => {
            let i = meshes.add(Arc::as_ptr(m) as usize, m.vertices(), m.triangles());
            format!("{{\"type\":\"mesh\",\"mesh\":{i}}}")
        }
        Shape::ConvexHull(h) => {
            let i = meshes.add(Arc::as_ptr(h) as usize, h.points(), &h.polytope().faces);
            format!("{{\"type\":\"mesh\",\"mesh\":{i}}}")
        }
    }
}

pub(super) fn part_json(s: &Shape, p: &Pose, meshes: &mut Meshes) -> String {
    format!("{{\"shape\":{},\"pose\":{}}}", shape_json(s, meshes), nums(&pose7(p)))
}
