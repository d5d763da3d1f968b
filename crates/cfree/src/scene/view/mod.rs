//! The interactive viewer: one self-contained HTML page (`cfree plan --html`,
//! `cfree.plot.view`) showing a scene's obstacles, the robot moving along the path on a time
//! slider with play/pause, the tree or roadmap (as lines through the robot's reference
//! point), the path's trace, the start and the goal, with orbit / pan / zoom. Planar scenes
//! show as their prisms, from above to begin with.
//!
//! The page inlines a trimmed three.js build (`assets/viewer/three.bundle.min.js`, MIT, see
//! `LICENSE-three.txt`; `build-three.sh` rebuilds it), the viewer script and the data as one
//! JSON document (`<script type="application/json" id="cfree-data">`), so it opens offline
//! from the disk and inside a Jupyter iframe.
//!
//! The data (`"format": "cfree-view", "version": 1`): `obstacles` (each a shape and a pose),
//! `bodies` (each a list of parts — shape and pose on the body — and one pose per frame), the
//! `frames` along the path with their `times`, the reference point's `path`, the `tree`'s
//! points and segments, the `start` pose of each body, and the `goal`: the body it
//! constrains, that body's pose and the goal region (a ball, or a slab across x). Poses are
//! `[x, y, z, qx, qy, qz, qw]`; a rigid robot is one body, and an arm would be a body per
//! link with its own poses. Bulk arrays are little-endian `f32` / `u32`, base64: mesh
//! vertices and triangles (shared by index in `meshes`), body poses, times, tree and path
//! points.
//!
//! Cost: O(frames · bodies + tree segments + mesh triangles) to build. The page is 0.55 MB
//! of script plus, after base64's 4/3: 16 bytes per mesh vertex and per triangle (a
//! 40k-triangle mesh adds about 1 MB), 53 per frame and body, 16 per tree vertex and 11 per
//! tree segment (a 47k-vertex PRM* roadmap cut at [`MAX_TREE_SEGMENTS`] is about 3 MB). The
//! path is resampled to at most [`MAX_FRAMES`] frames.

mod encode;
mod layout;
#[cfg(test)]
mod tests;

use super::Scene;
use crate::collide::{aabb, Pose};
use crate::kino::KinoResult;
use crate::plan::{interpolate_path, PlanResult};
use crate::space::{AnySpace, Metric, Space};
use crate::{Error, Result};
use encode::*;
use layout::Layout;
use std::fmt::Write as _;

/// The three.js bundle the page inlines.
const THREE_JS: &str = include_str!("../../../assets/viewer/three.bundle.min.js");
/// The page's script.
const VIEWER_JS: &str = include_str!("../../../assets/viewer/viewer.js");
/// The page around them.
const TEMPLATE: &str = include_str!("../../../assets/viewer/viewer.html");

/// The most frames a page holds (a longer dense path is resampled more coarsely).
pub const MAX_FRAMES: usize = 4000;
/// The most tree or roadmap segments a page draws (the rest are left out, and counted).
pub const MAX_TREE_SEGMENTS: usize = 200_000;

/// What a page shows besides the scene: the robot's motion and the planner's tree.
#[derive(Debug, Clone, Default)]
pub struct ViewPath {
    /// A line of text under the title (the planner, the result).
    pub caption: String,
    /// Whether the plan solved the scene (the page says so).
    pub solved: bool,
    /// The states the slider walks through, dense enough to animate (just the start when
    /// unsolved).
    pub frames: Vec<Vec<f64>>,
    /// One time per frame, non-decreasing: seconds for a kinodynamic plan, the path
    /// length so far for a geometric one.
    pub times: Vec<f64>,
    /// Whether `times` are seconds (else path length).
    pub seconds: bool,
    /// States on the returned path (before densifying).
    pub waypoints: usize,
    /// Tree or roadmap vertices.
    pub tree_vertices: usize,
    /// Tree or roadmap edges.
    pub tree_edges: usize,
    /// The edges as lines through the robot's reference point (polylines for the car
    /// spaces and for kinodynamic trajectories).
    pub tree: TreeLines,
    /// The start state (a Rapier scene's file gives placements; its tree's root is the state).
    pub start: Vec<f64>,
}

/// A tree or roadmap as line segments between points, each vertex's point written once.
#[derive(Debug, Clone, Default)]
pub struct TreeLines {
    /// The points: the vertices' reference points, then the inner points of curved edges.
    pub points: Vec<[f64; 3]>,
    /// Segments as pairs of indices into `points`.
    pub segments: Vec<[u32; 2]>,
    /// How many of the planner's edges are drawn (all, unless [`MAX_TREE_SEGMENTS`] cut them).
    pub drawn_edges: usize,
}

impl TreeLines {
    /// Adds an edge from point `a` through `inner` (new points) to point `b`, unless the
    /// segment budget is spent; returns whether it was added.
    fn edge(&mut self, a: usize, inner: impl IntoIterator<Item = [f64; 3]>, b: Option<usize>) -> bool {
        if self.segments.len() >= MAX_TREE_SEGMENTS {
            return false;
        }
        let mut prev = a as u32;
        for p in inner {
            self.points.push(p);
            let i = self.points.len() as u32 - 1;
            self.segments.push([prev, i]);
            prev = i;
        }
        if let Some(b) = b {
            self.segments.push([prev, b as u32]);
        }
        self.drawn_edges += 1;
        true
    }
}

/// Whether a result's states of dimension `dim` are states of `scene`'s space.
fn fits(scene: &Scene, dim: usize) -> Result<()> {
    let d = scene.space.dim();
    if dim == d {
        Ok(())
    } else {
        Err(Error::invalid(
            "view state",
            format!("dimension {dim}"),
            format!(
                "the result does not fit scene '{}', whose {} states have {d} values",
                scene.name,
                scene.space.name()
            ),
        ))
    }
}

impl ViewPath {
    /// A geometric plan's view: the path densified at 0.4% of the space's extent (coarser
    /// when that gives over [`MAX_FRAMES`] frames), timed by the path length so far; the tree
    /// or roadmap's edges (interpolated on the car spaces).
    /// Errors when the result's states do not fit the scene's space.
    pub fn of_plan(scene: &Scene, r: &PlanResult, caption: &str) -> Result<ViewPath> {
        fits(scene, r.dim)?;
        let layout = Layout::of(scene);
        let point = |q: &[f64]| layout.point(scene, q);
        let space = &scene.space;
        let dim = r.dim.max(1);
        let states: Vec<Vec<f64>> = r.states().iter().map(|s| s.to_vec()).collect();
        let (frames, times) = if r.solved && !states.is_empty() {
            let length: f64 = states.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
            let step = (0.004 * space.max_extent()).max(length / MAX_FRAMES as f64 * 1.01);
            let mut frames = interpolate_path(space, &states, step);
            if frames.len() > MAX_FRAMES {
                let every = frames.len().div_ceil(MAX_FRAMES);
                let last = frames.last().cloned();
                frames = frames.into_iter().step_by(every).collect();
                if let Some(l) = last {
                    if frames.last() != Some(&l) {
                        frames.push(l);
                    }
                }
            }
            let mut times = vec![0.0];
            for w in frames.windows(2) {
                times.push(times.last().copied().unwrap_or(0.0) + space.distance(&w[0], &w[1]));
            }
            (frames, times)
        } else {
            (vec![scene.start.clone()], vec![0.0])
        };
        let curved = matches!(space, AnySpace::Dubins(_) | AnySpace::ReedsShepp(_));
        let verts: Vec<&[f64]> = r.data.vertices.chunks_exact(dim).collect();
        let mut tree = TreeLines { points: verts.iter().map(|q| point(q)).collect(), ..TreeLines::default() };
        for e in &r.data.edges {
            let added = if curved {
                let (a, b) = (verts[e[0]], verts[e[1]]);
                let dense = interpolate_path(space, &[a.to_vec(), b.to_vec()], 0.02 * space.max_extent());
                let inner = dense.len().saturating_sub(2);
                tree.edge(e[0], dense.iter().skip(1).take(inner).map(|q| point(q)), Some(e[1]))
            } else {
                tree.edge(e[0], [], Some(e[1]))
            };
            if !added {
                break;
            }
        }
        Ok(ViewPath {
            caption: caption.to_string(),
            solved: r.solved,
            frames,
            times,
            seconds: false,
            waypoints: states.len(),
            tree_vertices: verts.len(),
            tree_edges: r.data.edges.len(),
            tree,
            start: scene.start.clone(),
        })
    }

    /// A kinodynamic plan's view: every simulated step (`step_s` seconds each; the result
    /// must have been planned with `record`), the tree's edges as the trajectories they
    /// simulated.
    /// Errors when the result's states do not fit the scene's space.
    pub fn of_kino<T>(scene: &Scene, r: &KinoResult<T>, step_s: f64, caption: &str) -> Result<ViewPath> {
        if !r.tree.is_empty() {
            fits(scene, r.tree.dim)?;
        }
        let layout = Layout::of(scene);
        let point = |q: &[f64]| layout.point(scene, q);
        let t = &r.tree;
        let start = if t.is_empty() { scene.start.clone() } else { t.state(0).to_vec() };
        let (frames, times) = if r.solved && !r.trajectory.is_empty() {
            let mut frames = r.trajectory.clone();
            let mut times: Vec<f64> = (0..frames.len()).map(|i| i as f64 * step_s).collect();
            if frames.len() > MAX_FRAMES {
                let every = frames.len().div_ceil(MAX_FRAMES);
                frames = frames.into_iter().step_by(every).collect();
                times = times.into_iter().step_by(every).collect();
            }
            (frames, times)
        } else {
            (vec![start.clone()], vec![0.0])
        };
        // Each node's point, then each edge's simulated steps from its parent (the last step
        // is the node itself).
        let mut tree =
            TreeLines { points: (0..t.len()).map(|i| point(t.state(i))).collect(), ..TreeLines::default() };
        for i in 1..t.len() {
            if t.parents[i] == usize::MAX {
                continue;
            }
            let steps: Vec<&[f64]> = t.trajectories[i].chunks_exact(t.dim.max(1)).collect();
            let inner = steps.len().saturating_sub(1);
            if !tree.edge(t.parents[i], steps.into_iter().take(inner).map(point), Some(i)) {
                break;
            }
        }
        Ok(ViewPath {
            caption: caption.to_string(),
            solved: r.solved,
            frames,
            times,
            seconds: true,
            waypoints: r.states.len(),
            tree_vertices: t.len(),
            tree_edges: t.len().saturating_sub(1),
            tree,
            start,
        })
    }
}

/// The view's data as the JSON document the page reads (see the module's doc). Errors when
/// `view` has no frames, a time per frame is missing, the times decrease, or a state cannot
/// place the robot.
pub fn view_json(scene: &Scene, view: &ViewPath) -> Result<String> {
    if view.frames.is_empty() || view.frames.len() != view.times.len() {
        return Err(Error::invalid(
            "view frames",
            format!("{} frames, {} times", view.frames.len(), view.times.len()),
            "need at least one frame and one time per frame",
        ));
    }
    if view.times.iter().any(|t| !t.is_finite()) || view.times.windows(2).any(|w| w[0] > w[1]) {
        return Err(Error::invalid(
            "view times",
            format!("{:?}", &view.times[..view.times.len().min(8)]),
            "must be finite and non-decreasing",
        ));
    }
    let layout = Layout::of(scene);
    let mut meshes = Meshes::default();
    let (mut lo, mut hi) = (
        glam::DVec3::new(scene.extent.0[0], scene.extent.0[1], 0.0),
        glam::DVec3::new(scene.extent.1[0], scene.extent.1[1], 0.0),
    );
    // The bounds the camera frames: the workspace's xy extent (not the walls round it), the
    // z range of the obstacles, and the bodies along the path.
    let mut grow = |p: glam::DVec3, xy: bool| {
        if p.is_finite() {
            lo.z = lo.z.min(p.z);
            hi.z = hi.z.max(p.z);
            if xy {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
    };
    let mut obstacles = vec![];
    for (s, p) in &layout.obstacles {
        let b = aabb(s, p);
        grow(b.lo, false);
        grow(b.hi, false);
        obstacles.push(part_json(s, p, &mut meshes));
    }
    let mut bodies = vec![];
    let mut start_poses = vec![];
    let mut path = Vec::with_capacity(view.frames.len() * 3);
    for (b, body) in layout.bodies.iter().enumerate() {
        let parts: Vec<String> = body.parts.iter().map(|(s, p)| part_json(s, p, &mut meshes)).collect();
        let mut poses = Vec::with_capacity(view.frames.len() * 7);
        for q in &view.frames {
            let p = layout.pose(scene, b, q)?;
            poses.extend(pose7(&p));
            grow(p.translation, true);
            if b == 0 {
                path.extend(p.translation.to_array());
            }
        }
        let start = layout.pose(scene, b, &view.start)?;
        grow(start.translation, true);
        start_poses.push(nums(&pose7(&start)));
        bodies.push(format!(
            "{{\"name\":{},\"parts\":[{}],\"poses\":{}}}",
            string(&body.name),
            parts.join(","),
            f32s(poses)
        ));
    }
    // The goal: the goal body's pose at the goal state (or its start pose moved to the goal's
    // reference point when the goal is not a state that places it), and the goal region — a
    // ball of the tolerance round that point, or a slab across x when the goal constrains x
    // alone (the hill scene).
    let g = layout.goal_body;
    let goal = layout.pose(scene, g, &scene.goal).unwrap_or_else(|_| {
        let mut p = layout.pose(scene, g, &view.start).unwrap_or(Pose::IDENTITY);
        p.translation.x = scene.goal[0];
        p.translation.y = scene.goal.get(1).copied().unwrap_or(p.translation.y);
        p
    });
    let coords = scene.kino.as_ref().map(|k| k.goal_coords.len()).unwrap_or(0);
    let region = if scene.goal_tolerance > 0.0 {
        format!(
            "{{\"shape\":{},\"center\":{},\"radius\":{}}}",
            string(if coords == 1 { "slab" } else { "ball" }),
            nums(&goal.translation.to_array()),
            num(scene.goal_tolerance)
        )
    } else {
        "null".into()
    };
    let tree = &view.tree;
    if let Some(s) = tree.segments.iter().flatten().find(|&&i| i as usize >= tree.points.len()) {
        return Err(Error::invalid(
            "view tree segment",
            s,
            format!("indexes past the tree's {} points", tree.points.len()),
        ));
    }
    let space = scene.space.name();
    let mut j = String::new();
    let _ = write!(
        j,
        "{{\"format\":\"cfree-view\",\"version\":1,\"name\":{},\"description\":{},\"caption\":{},\"space\":{},\"planar\":{},\"solved\":{},",
        string(&scene.name),
        string(&scene.description),
        string(&view.caption),
        string(&space),
        layout.planar,
        view.solved
    );
    let _ = write!(
        j,
        "\"bounds\":{{\"lo\":{},\"hi\":{}}},\"meshes\":[{}],\"obstacles\":[{}],\"bodies\":[{}],",
        nums(&lo.to_array()),
        nums(&hi.to_array()),
        meshes.json.join(","),
        obstacles.join(","),
        bodies.join(",")
    );
    let _ = write!(
        j,
        "\"frames\":{},\"waypoints\":{},\"time_unit\":{},\"times\":{},\"path\":{},",
        view.frames.len(),
        view.waypoints,
        string(if view.seconds { "s" } else { "path length" }),
        f32s(view.times.iter().copied()),
        f32s(path)
    );
    let _ = write!(
        j,
        "\"start\":{{\"poses\":[{}]}},\"goal\":{{\"body\":{g},\"pose\":{},\"tolerance\":{},\"region\":{region}}},",
        start_poses.join(","),
        nums(&pose7(&goal)),
        num(scene.goal_tolerance)
    );
    let _ = write!(
        j,
        "\"tree\":{{\"vertices\":{},\"edges\":{},\"drawn_edges\":{},\"points\":{},\"segments\":{}}}}}",
        view.tree_vertices,
        view.tree_edges,
        tree.drawn_edges,
        f32s(tree.points.iter().flatten().copied()),
        u32s(tree.segments.iter().flatten().copied())
    );
    Ok(j)
}

/// The self-contained HTML page of the view (see the module's doc).
pub fn view_html(scene: &Scene, view: &ViewPath) -> Result<String> {
    let data = view_json(scene, view)?;
    let title =
        format!("cfree — {}", scene.name).replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let mut out = String::with_capacity(TEMPLATE.len() + THREE_JS.len() + VIEWER_JS.len() + data.len());
    // The template's slots, filled in order (the filling is never searched for slots).
    let mut rest = TEMPLATE;
    for (slot, fill) in [
        ("{{TITLE}}", title.as_str()),
        ("{{DATA}}", &data),
        ("{{THREE}}", THREE_JS),
        ("{{VIEWER}}", VIEWER_JS),
    ] {
        let at = rest.find(slot).expect("the viewer template has each slot once, in order");
        out.push_str(&rest[..at]);
        out.push_str(fill);
        rest = &rest[at + slot.len()..];
    }
    out.push_str(rest);
    Ok(out)
}
