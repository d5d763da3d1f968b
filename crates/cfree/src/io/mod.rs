//! File formats of geometry: reading meshes from STL ([`stl`]), OBJ ([`obj`]) and COLLADA
//! ([`dae`]) files. A reader knows the format, not the mesh
//! type: it hands the vertices (`[f64; 3]`) and triangles (indices into them) to a
//! constructor such as [`crate::collide::TriMesh::new`], and reports errors, the
//! constructor's included, against the file and line. Cost: O(file size), one read.

pub mod dae;
pub mod obj;
pub mod stl;

use crate::{Error, Result};

/// An error at `line` of the mesh file `origin`.
fn file_err(origin: &str, line: usize, why: impl std::fmt::Display) -> Error {
    Error::invalid(format!("mesh file {origin}"), format!("line {line}"), why.to_string())
}

/// The largest mesh file read (bytes): 512 MiB, about 10 million binary-STL triangles.
pub const MAX_MESH_BYTES: u64 = 512 << 20;

/// Reads a file of at most `limit` bytes: a longer one (or an endless one, `/dev/zero`) is an
/// error naming `what` and the path once `limit + 1` bytes have been read, not a read without
/// end. Costs one read of at most `limit + 1` bytes.
pub fn read_limited(path: &std::path::Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    use std::io::Read;
    let origin = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| Error::invalid(what, &origin, e.to_string()))?;
    let mut bytes = vec![];
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| Error::invalid(what, &origin, e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(Error::invalid(what, &origin, format!("is larger than the limit of {limit} bytes")));
    }
    Ok(bytes)
}

/// Reads an STL (binary or ASCII), OBJ or COLLADA (`.dae`) file, chosen by its extension, into what `build`
/// makes of its vertices and triangles.
pub fn load_mesh<T>(
    path: impl AsRef<std::path::Path>,
    build: impl FnOnce(Vec<[f64; 3]>, Vec<[u32; 3]>) -> Result<T>,
) -> Result<T> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let bytes = read_limited(path, MAX_MESH_BYTES, "mesh file")?;
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("stl") => stl::parse(&bytes, &origin, build),
        Some("obj") => {
            obj::parse(std::str::from_utf8(&bytes).map_err(|e| file_err(&origin, 1, e))?, &origin, build)
        }
        Some("dae") => {
            dae::parse(std::str::from_utf8(&bytes).map_err(|e| file_err(&origin, 1, e))?, &origin, build)
        }
        _ => Err(Error::invalid("mesh file", &origin, "expected a .stl, .obj or .dae file")),
    }
}
