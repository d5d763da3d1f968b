//! The kinematic tree read from a URDF: links, joints (revolute, continuous, prismatic,
//! fixed; mimic joints), limits, and the joint variables.
//!
//! The file is read by the `urdf-rs` crate; its joint types are checked first with
//! `roxmltree` so that an unknown, floating, planar or spherical joint is an error naming the
//! joint (and its line) rather than a deserialiser message. The tree is checked for one root,
//! no link with two parent joints (a kinematic loop) and no joint naming an unknown link.
//! Links are stored in topological order (a link's parent comes before it; link 0 is the
//! root) so forward kinematics is one pass. Cost: O(links + joints) to build, once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::pose::{self, Iso};
use crate::{Error, Result};

/// How a joint moves its child link relative to its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Rotation about the axis within `[lower, upper]`.
    Revolute,
    /// Rotation about the axis without limits (an angle, wraps).
    Continuous,
    /// Translation along the axis within `[lower, upper]`.
    Prismatic,
    /// No motion.
    Fixed,
}

/// Collision geometry of a link, in the link's frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A sphere of `radius` centred on the origin of `pose`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A box with full side lengths `size`.
    Box {
        /// Full side lengths along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder of `radius` and `length` about the local z axis, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length along z.
        length: f64,
    },
    /// A capsule of `radius` about a segment of `length` along z.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the core segment.
        length: f64,
    },
    /// A mesh file (resolved against the URDF's folder), with a scale.
    Mesh {
        /// The file, resolved.
        path: PathBuf,
        /// Scale along x, y, z.
        scale: [f64; 3],
    },
}

/// One `<collision>` element: geometry placed in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Pose of the geometry in the link frame.
    pub origin: Iso,
    /// The geometry.
    pub geometry: Geometry,
}

/// A rigid body of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its URDF name.
    pub name: String,
    /// Index of the joint whose child it is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// Its `<collision>` elements.
    pub collision: Vec<Collision>,
}

/// A joint of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Iso,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Lower limit (−∞ for continuous).
    pub lower: f64,
    /// Upper limit (+∞ for continuous).
    pub upper: f64,
    /// `(variable, multiplier, offset)`: this joint's value is multiplier × variable + offset.
    pub mimic: Option<(usize, f64, f64)>,
    /// Index of its own variable (moving joints that do not mimic another).
    pub variable: Option<usize>,
}

/// A robot's kinematic tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// The file it was read from (empty for a string).
    pub source: PathBuf,
    /// Links in topological order, the root first.
    pub links: Vec<Link>,
    /// Joints; joint `j` moves link `joints[j].child`.
    pub joints: Vec<Joint>,
    /// The joint of each variable, in the order of the links.
    pub variables: Vec<usize>,
}

fn urdf_error(source: &Path, why: impl Into<String>) -> Error {
    Error::invalid("URDF", source.display(), why)
}

/// The joint types of the file, each with its name and line, read with `roxmltree`.
fn check_joint_types(text: &str, source: &Path) -> Result<()> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| urdf_error(source, format!("not well-formed XML: {e}")))?;
    for node in doc.root_element().children().filter(|n| n.has_tag_name("joint")) {
        let name = node.attribute("name").unwrap_or("?");
        let line = doc.text_pos_at(node.range().start).row;
        match node.attribute("type") {
            Some("revolute" | "continuous" | "prismatic" | "fixed") => {}
            Some(t @ ("floating" | "planar" | "spherical")) => {
                return Err(urdf_error(
                    source,
                    format!(
                        "joint '{name}' (line {line}) is {t}: only revolute, continuous, prismatic and fixed joints are supported \
                         (plan a mobile base as a separate space)"
                    ),
                ))
            }
            Some(t) => return Err(urdf_error(source, format!("joint '{name}' (line {line}) has unknown type '{t}'"))),
            None => return Err(urdf_error(source, format!("joint '{name}' (line {line}) has no type"))),
        }
    }
    Ok(())
}

impl Model {
    /// Reads a URDF file. Mesh paths (`package://…`, relative) resolve against the file's
    /// folder; a mesh file need not exist until a mesh model is built from it.
    ///
    /// Errors (naming the file and the joint or link): a missing or unreadable file, XML that
    /// is not a URDF, an unknown, floating, planar or spherical joint, a kinematic loop (a
    /// link with two parent joints, or links not reachable from the root), two roots, a joint
    /// naming an unknown link, a mimic of an unknown joint, inverted or non-finite limits.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|e| urdf_error(path, format!("cannot be read: {e}")))?;
        Self::from_urdf_str(&text, path)
    }

    /// Reads URDF text; `source` names it in errors and is the folder meshes resolve against.
    pub fn from_urdf_str(text: &str, source: &Path) -> Result<Model> {
        check_joint_types(text, source)?;
        let robot = urdf_rs::read_from_string(text)
            .map_err(|e| urdf_error(source, format!("not a valid URDF: {e}")))?;
        let dir = source.parent().map(Path::to_path_buf).unwrap_or_default();
        build(robot, source, &dir)
    }

    /// Index of the link named `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The link named `name`, or an error naming it and the file.
    pub fn link_named(&self, name: &str) -> Result<usize> {
        self.link_index(name).ok_or_else(|| {
            Error::invalid(
                "link",
                name,
                format!("robot '{}' ({}) has no such link", self.name, self.source.display()),
            )
        })
    }

    /// The joint named `name`, or an error naming it and the file.
    pub fn joint_named(&self, name: &str) -> Result<usize> {
        self.joint_index(name).ok_or_else(|| {
            Error::invalid(
                "joint",
                name,
                format!("robot '{}' ({}) has no such joint", self.name, self.source.display()),
            )
        })
    }

    /// Number of joint variables (moving joints that mimic no other).
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// Names of the variables, in order.
    pub fn variable_names(&self) -> Vec<&str> {
        self.variables.iter().map(|&j| self.joints[j].name.as_str()).collect()
    }

    /// A neutral configuration: 0 clamped into each variable's limits.
    pub fn neutral(&self) -> Vec<f64> {
        self.variables.iter().map(|&j| 0.0f64.clamp(self.joints[j].lower, self.joints[j].upper)).collect()
    }
}

fn mesh_path(filename: &str, dir: &Path) -> PathBuf {
    let rest = match filename.strip_prefix("package://") {
        // `package://<pkg>/meshes/...` or `package://meshes/...`: relative to the robot's folder.
        Some(r) => match r.find("meshes/") {
            Some(i) => &r[i..],
            None => r,
        },
        None => filename.strip_prefix("file://").unwrap_or(filename),
    };
    let p = Path::new(rest);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    }
}

fn geometry(g: &urdf_rs::Geometry, dir: &Path) -> Geometry {
    match g {
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Geometry::Cylinder { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Geometry::Capsule { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            Geometry::Mesh { path: mesh_path(filename, dir), scale: scale.map(|s| s.0).unwrap_or([1.0; 3]) }
        }
    }
}

fn build(robot: urdf_rs::Robot, source: &Path, dir: &Path) -> Result<Model> {
    let err = |why: String| urdf_error(source, why);
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if by_name.insert(l.name.as_str(), i).is_some() {
            return Err(err(format!("link '{}' is defined twice", l.name)));
        }
    }
    if robot.links.is_empty() {
        return Err(err("the robot has no link".into()));
    }
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    // parent joint of each link (URDF index).
    let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, jt) in robot.joints.iter().enumerate() {
        if joint_names.insert(jt.name.as_str(), j).is_some() {
            return Err(err(format!("joint '{}' is defined twice", jt.name)));
        }
        let p = *by_name.get(jt.parent.link.as_str()).ok_or_else(|| {
            err(format!("joint '{}' names parent link '{}', which is not defined", jt.name, jt.parent.link))
        })?;
        let c = *by_name.get(jt.child.link.as_str()).ok_or_else(|| {
            err(format!("joint '{}' names child link '{}', which is not defined", jt.name, jt.child.link))
        })?;
        if let Some(other) = parent_of[c] {
            return Err(err(format!(
                "kinematic loop: link '{}' is the child of joints '{}' and '{}' (a URDF must be a tree)",
                jt.child.link, robot.joints[other].name, jt.name
            )));
        }
        parent_of[c] = Some(j);
        children[p].push(j);
    }
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&l| parent_of[l].is_none()).collect();
    match roots.len() {
        1 => {}
        0 => {
            return Err(err("kinematic loop: every link has a parent joint, so there is no root link".into()))
        }
        _ => {
            let names: Vec<&str> = roots.iter().take(4).map(|&l| robot.links[l].name.as_str()).collect();
            return Err(err(format!(
                "{} root links ({}{}): a URDF must be one tree (join them with a fixed joint)",
                roots.len(),
                names.join(", "),
                if roots.len() > 4 { ", …" } else { "" }
            )));
        }
    }
    // Breadth-first order from the root.
    let mut order = vec![roots[0]];
    let mut i = 0;
    while i < order.len() {
        for &j in &children[order[i]] {
            order.push(by_name[robot.joints[j].child.link.as_str()]);
        }
        i += 1;
    }
    if order.len() != robot.links.len() {
        let lost = (0..robot.links.len()).find(|l| !order.contains(l)).unwrap_or(0);
        return Err(err(format!(
            "kinematic loop: link '{}' is not reachable from the root '{}'",
            robot.links[lost].name, robot.links[roots[0]].name
        )));
    }
    let mut new_index = vec![0usize; robot.links.len()];
    for (n, &l) in order.iter().enumerate() {
        new_index[l] = n;
    }
    // Joints in the order of their child links (joint k moves link k + 1).
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_new = vec![0usize; robot.joints.len()];
    for &l in order.iter().skip(1) {
        let j = parent_of[l].expect("non-root links have a parent joint");
        joint_new[j] = joints.len();
        let jt = &robot.joints[j];
        let kind = match jt.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref t => return Err(err(format!("joint '{}' has unsupported type {t:?}", jt.name))),
        };
        let a = jt.axis.xyz.0;
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if kind != JointKind::Fixed && !(n > 0.0 && n.is_finite()) {
            return Err(err(format!("joint '{}' has axis {a:?}, which is not a direction", jt.name)));
        }
        let axis = if n > 0.0 && n.is_finite() { [a[0] / n, a[1] / n, a[2] / n] } else { [1.0, 0.0, 0.0] };
        let (lower, upper) = match kind {
            JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            JointKind::Fixed => (0.0, 0.0),
            _ => (jt.limit.lower, jt.limit.upper),
        };
        if kind != JointKind::Continuous
            && kind != JointKind::Fixed
            && !(lower.is_finite() && upper.is_finite() && lower <= upper)
        {
            return Err(err(format!(
                "joint '{}' has limits [{lower}, {upper}]: need finite lower ≤ upper",
                jt.name
            )));
        }
        let o = &jt.origin;
        joints.push(Joint {
            name: jt.name.clone(),
            kind,
            parent: new_index[by_name[jt.parent.link.as_str()]],
            child: new_index[l],
            origin: pose::from_xyz_rpy(o.xyz.0, o.rpy.0),
            axis,
            lower,
            upper,
            mimic: None,
            variable: None,
        });
    }
    // Variables: moving joints without a mimic, in link order; then mimics resolve to them.
    let mut variables = Vec::new();
    for (k, j) in joints.iter_mut().enumerate() {
        let src = &robot.joints[joint_names[j.name.as_str()]];
        if j.kind != JointKind::Fixed && src.mimic.is_none() {
            j.variable = Some(variables.len());
            variables.push(k);
        }
    }
    for k in 0..joints.len() {
        if joints[k].kind == JointKind::Fixed {
            continue;
        }
        let src = &robot.joints[joint_names[joints[k].name.as_str()]];
        if let Some(m) = &src.mimic {
            let target = *joint_names.get(m.joint.as_str()).ok_or_else(|| {
                err(format!("joint '{}' mimics joint '{}', which is not defined", joints[k].name, m.joint))
            })?;
            let t = &joints[joint_new[target]];
            let var = t.variable.ok_or_else(|| {
                err(format!(
                    "joint '{}' mimics joint '{}', which is fixed or itself a mimic (a mimic must follow a moving joint)",
                    joints[k].name, m.joint
                ))
            })?;
            joints[k].mimic = Some((var, m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)));
        }
    }
    let links = order
        .iter()
        .map(|&l| {
            let src = &robot.links[l];
            Link {
                name: src.name.clone(),
                parent_joint: parent_of[l].map(|j| joint_new[j]),
                collision: src
                    .collision
                    .iter()
                    .map(|c| Collision {
                        origin: pose::from_xyz_rpy(c.origin.xyz.0, c.origin.rpy.0),
                        geometry: geometry(&c.geometry, dir),
                    })
                    .collect(),
            }
        })
        .collect();
    Ok(Model { name: robot.name, source: source.to_path_buf(), links, joints, variables })
}
