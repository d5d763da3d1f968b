//! What the viewer draws of a scene ([`Layout`]): the fixed obstacles and the moving bodies
//! (a rigid robot, a Rapier scene's pushed box, an arm's links), and how a state places each
//! body. Cost: O(bodies) per state, and one forward kinematics per state for an arm.

use super::super::{KinoModel, Placement, Scene};
use crate::collide::{Pose, Shape};
use crate::{Error, Result};

/// How a body's pose follows from a state.
#[derive(Debug, Clone, Copy)]
pub(super) enum Placed {
    /// The scene's robot pose ([`Scene::pose`]).
    Robot,
    /// `[x, y, θ]` at this offset of the state.
    Se2(usize),
    /// `[x, y, z]` at this offset of the state.
    Point(usize),
    /// An arm scene's link (its index in the model), placed by forward kinematics.
    Link(usize),
}

/// One moving body: its parts on the body frame and how the state places it.
pub(super) struct Body {
    pub(super) name: String,
    pub(super) parts: Vec<(Shape, Pose)>,
    pub(super) placed: Placed,
}

/// What the page draws of a scene: the fixed obstacles and the moving bodies (the first is
/// the robot, whose origin is the reference point of the path and the tree), and which body
/// the goal region constrains.
pub(super) struct Layout {
    pub(super) obstacles: Vec<(Shape, Pose)>,
    pub(super) bodies: Vec<Body>,
    pub(super) planar: bool,
    pub(super) goal_body: usize,
}

pub(super) fn cuboid(h: [f64; 3], at: [f64; 3]) -> (Shape, Pose) {
    (Shape::Cuboid { half_extents: h }, Pose::from_translation(at))
}

impl Layout {
    /// The scene's own obstacles and robot; a Rapier scene's bodies and fixed colliders as
    /// `kino::RapierSim::push_box` / `hill` and `kino::Rapier3Sim::push_box` build them.
    pub(super) fn of(scene: &Scene) -> Layout {
        let walls2 = [
            ([5.0, -0.5], [5.5, 0.5]),
            ([5.0, 10.5], [5.5, 0.5]),
            ([-0.5, 5.0], [0.5, 5.5]),
            ([10.5, 5.0], [0.5, 5.5]),
        ];
        if let Some(arm) = &scene.arm {
            return arm_layout(arm);
        }
        match scene.kino.as_ref().map(|k| &k.model) {
            None | Some(KinoModel::Ode { .. }) => Layout {
                obstacles: scene.world.obstacles().map(|(s, p)| (s.clone(), *p)).collect(),
                bodies: vec![Body {
                    name: "robot".into(),
                    parts: scene.robot.parts.clone(),
                    placed: Placed::Robot,
                }],
                planar: !matches!(scene.placement, Placement::Spatial | Placement::Point(3)),
                goal_body: 0,
            },
            Some(KinoModel::RapierPushBox) => Layout {
                obstacles: walls2.iter().map(|(c, h)| cuboid([h[0], h[1], 0.3], [c[0], c[1], 0.0])).collect(),
                bodies: vec![
                    Body {
                        name: "robot".into(),
                        parts: vec![(Shape::Sphere { radius: 0.3 }, Pose::IDENTITY)],
                        placed: Placed::Se2(0),
                    },
                    Body {
                        name: "box".into(),
                        parts: vec![cuboid([0.4, 0.4, 0.3], [0.0; 3])],
                        placed: Placed::Se2(3),
                    },
                ],
                planar: true,
                goal_body: 1,
            },
            Some(KinoModel::Rapier3PushBox) => {
                let mut obstacles = vec![cuboid([6.0, 6.0, 0.5], [5.0, 5.0, -0.5])];
                for (c, h) in [
                    ([5.0, -0.25, 0.25], [5.5, 0.25, 0.25]),
                    ([5.0, 10.25, 0.25], [5.5, 0.25, 0.25]),
                    ([-0.25, 5.0, 0.25], [0.25, 5.5, 0.25]),
                    ([10.25, 5.0, 0.25], [0.25, 5.5, 0.25]),
                ] {
                    obstacles.push(cuboid(h, c));
                }
                Layout {
                    obstacles,
                    bodies: vec![
                        Body {
                            name: "robot".into(),
                            parts: vec![(Shape::Sphere { radius: 0.3 }, Pose::IDENTITY)],
                            placed: Placed::Point(0),
                        },
                        Body {
                            name: "box".into(),
                            parts: vec![cuboid([0.4; 3], [0.0; 3])],
                            placed: Placed::Point(3),
                        },
                    ],
                    planar: false,
                    goal_body: 1,
                }
            }
            Some(KinoModel::RapierHill) => {
                // The valley y = 1 + cos(x π / 5), a polyline of 100 segments: thin slabs.
                let y = |x: f64| 1.0 + (x * std::f64::consts::PI / 5.0).cos();
                let obstacles = (0..100)
                    .map(|i| {
                        let (x0, x1) = (i as f64 * 0.1, (i + 1) as f64 * 0.1);
                        let (dx, dy) = (x1 - x0, y(x1) - y(x0));
                        let mut pose =
                            Pose::from_se2(&[(x0 + x1) / 2.0, (y(x0) + y(x1)) / 2.0, dy.atan2(dx)])
                                .unwrap_or(Pose::IDENTITY);
                        // Below the line, so that the wheel rolls on the slab's top.
                        pose.translation -= pose.rotation * glam::DVec3::new(0.0, 0.02, 0.0);
                        (Shape::Cuboid { half_extents: [dx.hypot(dy) / 2.0, 0.02, 0.3] }, pose)
                    })
                    .collect();
                Layout {
                    obstacles,
                    bodies: vec![Body {
                        name: "wheel".into(),
                        // A disc and a spoke, so that its turning shows.
                        parts: vec![
                            (Shape::Cylinder { half_height: 0.1, radius: 0.3 }, Pose::IDENTITY),
                            cuboid([0.14, 0.03, 0.12], [0.15, 0.0, 0.0]),
                        ],
                        placed: Placed::Se2(0),
                    }],
                    planar: true,
                    goal_body: 0,
                }
            }
        }
    }

    /// Body `b`'s pose at state `q`.
    pub(super) fn pose(&self, scene: &Scene, b: usize, q: &[f64]) -> Result<Pose> {
        let at = |i: usize, n: usize| {
            q.get(i..i + n).ok_or_else(|| {
                Error::invalid("view state", format!("{q:?}"), format!("needs {n} values from index {i}"))
            })
        };
        let p = match self.bodies[b].placed {
            Placed::Robot => scene.pose(q),
            Placed::Se2(i) => Pose::from_se2(at(i, 3)?),
            Placed::Point(i) => {
                let v = at(i, 3)?;
                Ok(Pose::from_translation([v[0], v[1], v[2]]))
            }
            Placed::Link(l) => match &scene.arm {
                Some(arm) => link_pose(arm, q, l),
                None => Err(Error::invalid("view body", l, "a link body needs an arm scene")),
            },
        };
        p.map_err(|e| Error::invalid("view state", format!("{q:?}"), e.to_string()))
    }

    /// The reference point of a state: the robot's origin.
    pub(super) fn point(&self, scene: &Scene, q: &[f64]) -> [f64; 3] {
        match self.pose(scene, 0, q) {
            Ok(p) => p.translation.to_array(),
            Err(_) => [q[0], q.get(1).copied().unwrap_or(0.0), 0.0],
        }
    }
}

/// An arm scene's page: its obstacles, and a body per link that has spheres (the link's
/// spheres on its frame), tip first, so that the reference point of the path and the tree is
/// the tip link's origin.
pub(super) fn arm_layout(arm: &super::super::ArmScene) -> Layout {
    use crate::robot::Shape as S;
    let obstacles = arm
        .env
        .obstacles
        .iter()
        .map(|o| {
            let shape = match o.shape {
                S::Box { half } => Shape::Cuboid { half_extents: half },
                S::Sphere { radius } => Shape::Sphere { radius },
                S::Cylinder { radius, half_length } => Shape::Cylinder { half_height: half_length, radius },
            };
            (shape, iso_pose(&o.pose))
        })
        .collect();
    let s = &arm.robot.spheres;
    let bodies = s
        .check_order
        .iter()
        .filter(|&&l| !s.ranges[l].is_empty())
        .map(|&l| Body {
            name: arm.robot.model.links[l].name.clone(),
            parts: s.ranges[l]
                .clone()
                .map(|i| {
                    let c = [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]];
                    (Shape::Sphere { radius: s.radii[i] }, Pose::from_translation(c))
                })
                .collect(),
            placed: Placed::Link(l),
        })
        .collect();
    Layout { obstacles, bodies, planar: false, goal_body: 0 }
}

/// A 12-number transform (rotation rows, translation) as a [`Pose`].
pub(super) fn iso_pose(r: &crate::robot::Iso) -> Pose {
    let m = glam::DMat3::from_cols_array(&[r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]]);
    Pose {
        rotation: glam::DQuat::from_mat3(&m).normalize(),
        translation: glam::DVec3::new(r[9], r[10], r[11]),
    }
}

/// Link `l`'s pose at the arm's group configuration `q` (forward kinematics).
pub(super) fn link_pose(arm: &super::super::ArmScene, q: &[f64], l: usize) -> Result<Pose> {
    let (m, g) = (&arm.robot.model, &arm.robot.group);
    if q.len() != g.dim() {
        return Err(Error::invalid(
            "view state",
            format!("{q:?}"),
            format!("the arm has {} joints", g.dim()),
        ));
    }
    let mut vars = vec![0.0; m.dof()];
    g.expand(q, &mut vars);
    let mut poses = vec![0.0; m.links.len() * crate::robot::POSE_LEN];
    m.fk(&vars, &mut poses)?;
    let p: &crate::robot::Iso = poses[l * 12..l * 12 + 12].try_into().expect("12 numbers");
    Ok(iso_pose(p))
}
