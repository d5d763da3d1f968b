//! STL, binary and ASCII: the triangles of a file as vertex coordinates and index triples.
//! Binary files are told from ASCII ones by their size (84 + 50 n bytes for n triangles),
//! as a binary header may begin with "solid" too. Cost: O(file size).

use super::file_err;
use crate::Result;

/// Parses STL bytes: binary (80-byte header, count, 50 bytes a triangle) or ASCII
/// (`solid … facet … vertex x y z … endsolid`), and hands the vertices (not merged: three
/// a triangle) and triangles to `build`; its error is reported against the file.
pub fn parse<T>(
    bytes: &[u8],
    origin: &str,
    build: impl FnOnce(Vec<[f64; 3]>, Vec<[u32; 3]>) -> Result<T>,
) -> Result<T> {
    let ascii = bytes.starts_with(b"solid") && {
        let n = if bytes.len() >= 84 {
            u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize
        } else {
            0
        };
        bytes.len() != 84 + 50 * n
    };
    let mut v = vec![];
    if ascii {
        let text = std::str::from_utf8(bytes).map_err(|e| file_err(origin, 1, e))?;
        let mut in_facet = 0;
        for (i, line) in text.lines().enumerate() {
            let mut w = line.split_whitespace();
            match w.next() {
                Some("vertex") => {
                    let c: Vec<f64> = w
                        .map(|s| s.parse::<f64>())
                        .collect::<std::result::Result<_, _>>()
                        .map_err(|e| file_err(origin, i + 1, format!("bad vertex: {e}")))?;
                    if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                        return Err(file_err(origin, i + 1, "a vertex needs 3 finite numbers"));
                    }
                    v.push([c[0], c[1], c[2]]);
                    in_facet += 1;
                }
                Some("endfacet") => {
                    if in_facet != 3 {
                        return Err(file_err(
                            origin,
                            i + 1,
                            format!("a facet needs 3 vertices (got {in_facet})"),
                        ));
                    }
                    in_facet = 0;
                }
                Some("solid" | "facet" | "outer" | "endloop" | "endsolid") | None => {}
                Some(other) => return Err(file_err(origin, i + 1, format!("unexpected '{other}'"))),
            }
        }
        if in_facet != 0 {
            return Err(file_err(origin, text.lines().count(), "the last facet is not closed"));
        }
    } else {
        if bytes.len() < 84 {
            return Err(file_err(
                origin,
                1,
                format!("a binary STL needs an 84-byte header (got {} bytes)", bytes.len()),
            ));
        }
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() < 84 + 50 * n {
            return Err(file_err(
                origin,
                1,
                format!("{n} triangles need {} bytes (got {})", 84 + 50 * n, bytes.len()),
            ));
        }
        for t in 0..n {
            let base = 84 + 50 * t + 12;
            for k in 0..3 {
                let f = |o: usize| {
                    let b = &bytes[base + 12 * k + 4 * o..base + 12 * k + 4 * o + 4];
                    f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
                };
                let p = [f(0), f(1), f(2)];
                if p.iter().any(|x| !x.is_finite()) {
                    return Err(file_err(origin, 1, format!("triangle {t} has a non-finite vertex")));
                }
                v.push(p);
            }
        }
    }
    let tris = (0..v.len() as u32 / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    build(v, tris).map_err(|e| file_err(origin, 1, e))
}
