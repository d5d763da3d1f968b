//! Test helper: small COLLADA (`.dae`) documents and OMPL.app problems (`.cfg`) written from
//! string templates (OMPL.app's own files may not be copied into the repository). Boxes as
//! `<triangles>`, `<polylist>` or `<polygons>`; documents with a unit, an up axis, nodes with
//! transforms and `<library_nodes>`. Shared by the core's and the CLI's tests
//! (`#[path]`-included). Cost: string building only.

#![allow(dead_code)]

/// The 8 corners of the box `[lo, hi]` and its 6 faces as counter-clockwise quads (seen
/// from outside).
pub fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> (Vec<[f64; 3]>, Vec<Vec<usize>>) {
    let v = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    let f = vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ];
    (v, f)
}

fn nums(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(" ")
}

/// One `<geometry id=…>`: positions and the faces as `prim` (`triangles`: each face fanned;
/// `polylist`; `polygons`).
pub fn geometry(id: &str, v: &[[f64; 3]], faces: &[Vec<usize>], prim: &str) -> String {
    let pos = nums(v.iter().flatten().copied());
    let body = match prim {
        "triangles" => {
            let t: Vec<usize> =
                faces.iter().flat_map(|f| (1..f.len() - 1).flat_map(move |k| [f[0], f[k], f[k + 1]])).collect();
            format!(
                "<triangles count=\"{}\"><input semantic=\"VERTEX\" source=\"#{id}-v\" offset=\"0\"/><p>{}</p></triangles>",
                t.len() / 3,
                nums(t.iter().map(|&i| i as f64))
            )
        }
        "polylist" => format!(
            "<polylist count=\"{}\"><input semantic=\"VERTEX\" source=\"#{id}-v\" offset=\"0\"/><vcount>{}</vcount><p>{}</p></polylist>",
            faces.len(),
            nums(faces.iter().map(|f| f.len() as f64)),
            nums(faces.iter().flatten().map(|&i| i as f64))
        ),
        "polygons" => format!(
            "<polygons count=\"{}\"><input semantic=\"VERTEX\" source=\"#{id}-v\" offset=\"0\"/>{}</polygons>",
            faces.len(),
            faces.iter().map(|f| format!("<p>{}</p>", nums(f.iter().map(|&i| i as f64)))).collect::<String>()
        ),
        other => panic!("no primitive {other}"),
    };
    format!(
        "<geometry id=\"{id}\"><mesh><source id=\"{id}-p\"><float_array id=\"{id}-a\" count=\"{n}\">{pos}</float_array>\
         <technique_common><accessor source=\"#{id}-a\" count=\"{c}\" stride=\"3\"><param name=\"X\" type=\"float\"/>\
         <param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\
         <vertices id=\"{id}-v\"><input semantic=\"POSITION\" source=\"#{id}-p\"/></vertices>{body}</mesh></geometry>\n",
        n = 3 * v.len(),
        c = v.len()
    )
}

/// A box geometry.
pub fn box_geometry(id: &str, lo: [f64; 3], hi: [f64; 3], prim: &str) -> String {
    let (v, f) = cuboid(lo, hi);
    geometry(id, &v, &f, prim)
}

/// A COLLADA document: `<unit meter>`, `<up_axis>`, the geometries, the visual scene's nodes
/// and (optionally) `<library_nodes>`.
pub fn document(meter: f64, up: &str, geometries: &str, nodes: &str, library_nodes: &str) -> String {
    let lib = if library_nodes.is_empty() {
        String::new()
    } else {
        format!("<library_nodes>{library_nodes}</library_nodes>")
    };
    format!(
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n\
         <asset><unit name=\"u\" meter=\"{meter}\"/><up_axis>{up}</up_axis></asset>\n\
         <library_geometries>\n{geometries}</library_geometries>\n{lib}\n\
         <library_visual_scenes><visual_scene id=\"scene\">{nodes}</visual_scene></library_visual_scenes>\n\
         <scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n"
    )
}

/// A node placing geometry `id` with the transform elements `transforms` (e.g.
/// `<translate>1 2 3</translate>`).
pub fn node(transforms: &str, id: &str) -> String {
    format!("<node>{transforms}<instance_geometry url=\"#{id}\"/></node>")
}

/// Boxes `[lo, hi]` (in the frame the document's up axis and unit give, i.e. as OMPL.app sees
/// them) written as a `Z_UP` file in centimetres (`meter = 0.01`), each its own geometry
/// and node, the primitives cycling through triangles, polylist and polygons: the unit and
/// up-axis conversions must be undone for the boxes to land where asked.
pub fn boxes_z_up_cm(boxes: &[([f64; 3], [f64; 3])]) -> String {
    // World (X, Y, Z) = 0.01 · (x, z, −y)  ⇔  file (x, y, z) = 100 · (X, −Z, Y).
    let file = |p: [f64; 3]| [100.0 * p[0], -100.0 * p[2], 100.0 * p[1]];
    let (mut geoms, mut nodes) = (String::new(), String::new());
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        let (a, b) = (file(*lo), file(*hi));
        let flo = [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])];
        let fhi = [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])];
        let prim = ["triangles", "polylist", "polygons"][i % 3];
        geoms += &box_geometry(&format!("g{i}"), flo, fhi, prim);
        nodes += &node("", &format!("g{i}"));
    }
    document(0.01, "Z_UP", &geoms, &nodes, "")
}

/// A temporary folder of its own for `test`.
pub fn temp_dir(test: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cfree-omplapp-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The 3D problem: a wall x ∈ [4, 5] across the box [0, 10]³ with a 2 × 2 window at y, z ∈
/// [4, 6] (four boxes, one file), a unit cube robot written 20 units off its centre inside a
/// translated node (OMPL.app centres it), start (2, 5, 5) and goal (8, 5, 5) either side.
/// Writes `problem3d.cfg`, `wall_env.dae` and `cube_robot.dae` into `dir`; returns the `.cfg`.
pub fn write_problem_3d(dir: &std::path::Path) -> std::path::PathBuf {
    let wall = [
        ([4.0, 0.0, 0.0], [5.0, 4.0, 10.0]),
        ([4.0, 6.0, 0.0], [5.0, 10.0, 10.0]),
        ([4.0, 4.0, 0.0], [5.0, 6.0, 4.0]),
        ([4.0, 4.0, 6.0], [5.0, 6.0, 10.0]),
    ];
    std::fs::write(dir.join("wall_env.dae"), boxes_z_up_cm(&wall)).unwrap();
    let robot = document(
        1.0,
        "Y_UP",
        &box_geometry("cube", [-0.5, -0.5, -0.5], [0.5, 0.5, 0.5], "polylist"),
        &node("<translate>20 20 20</translate>", "cube"),
        "",
    );
    std::fs::write(dir.join("cube_robot.dae"), robot).unwrap();
    let cfg = "# A window in a wall (cfree's test problem)\n[problem]\nname = window3d\nrobot = cube_robot.dae\n\
               world = wall_env.dae\nstart.x = 2.0\nstart.y = 5.0\nstart.z = 5.0\nstart.theta = 0\nstart.axis.x = 1\n\
               start.axis.y = 0\nstart.axis.z = 0\ngoal.x = 8.0\ngoal.y = 5.0\ngoal.z = 5.0\ngoal.theta = 1.5707963\n\
               goal.axis.x = 0\ngoal.axis.y = 0\ngoal.axis.z = 1\nvolume.min.x = 0\nvolume.min.y = 0\nvolume.min.z = 0\n\
               volume.max.x = 10\nvolume.max.y = 10\nvolume.max.z = 10\n\n[benchmark]\ntime_limit=10.0\nmem_limit=1000.0\n\
               run_count=3\n\n[planner]\nrrtconnect=\nkpiece=\n";
    let p = dir.join("problem3d.cfg");
    std::fs::write(&p, cfg).unwrap();
    p
}

/// The 2D problem, OMPL.app style (flat prisms z ∈ [0, 1]): a wall x ∈ [4, 5] across
/// [0, 10]² with a gap y ∈ [4, 6], a 3 × 0.5 bar robot written at (30, 30); start (2, 5, 0),
/// goal (8, 5, π/2). Writes `problem2d.cfg`, `gap_env.dae`, `bar_robot.dae`; returns the
/// `.cfg`.
pub fn write_problem_2d(dir: &std::path::Path) -> std::path::PathBuf {
    let wall = [([4.0, 0.0, 0.0], [5.0, 4.0, 1.0]), ([4.0, 6.0, 0.0], [5.0, 10.0, 1.0])];
    std::fs::write(dir.join("gap_env.dae"), boxes_z_up_cm(&wall)).unwrap();
    let robot = boxes_z_up_cm(&[([28.5, 29.75, 0.0], [31.5, 30.25, 1.0])]);
    std::fs::write(dir.join("bar_robot.dae"), robot).unwrap();
    let cfg = "[problem]\nname = gap2d\nrobot = bar_robot.dae\nworld = gap_env.dae\nstart.x = 2\nstart.y = 5\n\
               start.theta = 0\ngoal.x = 8\ngoal.y = 5\ngoal.theta = 1.5707963\nvolume.min.x = 0\nvolume.min.y = 0\n\
               volume.max.x = 10\nvolume.max.y = 10\n[benchmark]\ntime_limit = 10\n[planner]\nrrtconnect =\n";
    let p = dir.join("problem2d.cfg");
    std::fs::write(&p, cfg).unwrap();
    p
}
