//! File formats of geometry: reading meshes from STL ([`stl`]) and OBJ ([`obj`]) files
//! (URDF meshes and COLLADA are to come here too). A reader knows the format, not the mesh
//! type: it hands the vertices (`[f64; 3]`) and triangles (indices into them) to a
//! constructor such as [`crate::collide::TriMesh::new`], and reports errors, the
//! constructor's included, against the file and line. Cost: O(file size), one read.

pub mod obj;
pub mod stl;

use crate::{Error, Result};

/// An error at `line` of the mesh file `origin`.
fn file_err(origin: &str, line: usize, why: impl std::fmt::Display) -> Error {
    Error::invalid(format!("mesh file {origin}"), format!("line {line}"), why.to_string())
}

/// Reads an STL (binary or ASCII) or OBJ file, chosen by its extension, into what `build`
/// makes of its vertices and triangles.
pub fn load_mesh<T>(
    path: impl AsRef<std::path::Path>,
    build: impl FnOnce(Vec<[f64; 3]>, Vec<[u32; 3]>) -> Result<T>,
) -> Result<T> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error::invalid("mesh file", &origin, e.to_string()))?;
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("stl") => stl::parse(&bytes, &origin, build),
        Some("obj") => {
            obj::parse(std::str::from_utf8(&bytes).map_err(|e| file_err(&origin, 1, e))?, &origin, build)
        }
        _ => Err(Error::invalid("mesh file", &origin, "expected a .stl or .obj file")),
    }
}
