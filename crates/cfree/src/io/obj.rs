//! Wavefront OBJ: vertices (`v`) and faces (`f`, fanned into triangles); normals, texture
//! coordinates, groups and materials are ignored. Cost: O(file size).

use super::file_err;
use crate::Result;

/// Parses OBJ text: `v x y z` and `f a b c …` (1-based or negative indices, `a/t/n` forms;
/// polygons are fanned into triangles), handed to `build`; other statements are ignored.
pub fn parse<T>(
    text: &str,
    origin: &str,
    build: impl FnOnce(Vec<[f64; 3]>, Vec<[u32; 3]>) -> Result<T>,
) -> Result<T> {
    let (mut v, mut f) = (vec![], vec![]);
    for (i, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let c: Vec<f64> = w
                    .take(3)
                    .map(|s| s.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| file_err(origin, i + 1, format!("bad vertex: {e}")))?;
                if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                    return Err(file_err(origin, i + 1, "a vertex needs 3 finite numbers"));
                }
                v.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let mut idx = vec![];
                for s in w {
                    let k: i64 = s
                        .split('/')
                        .next()
                        .unwrap_or("")
                        .parse()
                        .map_err(|_| file_err(origin, i + 1, format!("bad face index '{s}'")))?;
                    let k = if k < 0 { v.len() as i64 + k } else { k - 1 };
                    if k < 0 || k >= v.len() as i64 {
                        return Err(file_err(
                            origin,
                            i + 1,
                            format!("face index {s} refers to no vertex (have {})", v.len()),
                        ));
                    }
                    idx.push(k as u32);
                }
                if idx.len() < 3 {
                    return Err(file_err(origin, i + 1, "a face needs at least 3 vertices"));
                }
                for k in 1..idx.len() - 1 {
                    f.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    build(v, f).map_err(|e| file_err(origin, text.lines().count(), e))
}
