//! Built-in scenes. `narrow_passage`: the lecture's experiment — unit square workspace, a
//! square robot of side 0.1 in SE(2), which must stay inside the square (walls around it), a
//! wall x ∈ [0.45, 0.55] across the whole height but for a gap of width 0.11 centred at
//! y = 0.8; start (0.1, 0.5, 0), goal (0.9, 0.5, 0). Shapes are 3D boxes of height 1 on the
//! z = 0 plane (for drawing and the 3D kernels); validity checks run on their planar
//! sections, which give the same answers (see `collide::planar::section`).

use crate::collide::{planar, Pose, Robot, Shape, World};
use crate::space::Se2;

/// A planning problem: the space, the obstacles, the robot, start and goal.
#[derive(Debug)]
pub struct Scene {
    /// The configuration space.
    pub space: Se2,
    /// Static obstacles.
    pub world: World,
    /// The robot's shapes on its body frame.
    pub robot: Robot,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// The obstacles and robot as planar shapes (their sections by z = 0).
    pub planar: (planar::World, planar::Robot),
}

impl Scene {
    /// Whether configuration `q` (x, y, θ) is collision-free.
    pub fn is_valid(&self, q: &[f64]) -> bool {
        let (w, r) = &self.planar;
        planar::Pose::from_se2(q).is_ok_and(|p| w.is_free_finite(r, &p))
    }

    /// The same check on the 3D shapes (for comparison; slower).
    pub fn is_valid_3d(&self, q: &[f64]) -> bool {
        Pose::from_se2(q).and_then(|p| self.world.is_free(&self.robot, &p)).unwrap_or(false)
    }
}

fn wall(lo: [f64; 2], hi: [f64; 2]) -> (Shape, Pose) {
    let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, 0.0];
    (
        Shape::cuboid([(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0, 0.5]).expect("valid sizes"),
        Pose::from_translation(c),
    )
}

/// The lecture's narrow-passage scene.
pub fn narrow_passage() -> Scene {
    let world = World::new(vec![
        wall([0.45, 0.0], [0.55, 0.745]),
        wall([0.45, 0.855], [0.55, 1.0]),
        wall([-1.0, -1.0], [0.0, 2.0]),
        wall([1.0, -1.0], [2.0, 2.0]),
        wall([-1.0, -1.0], [2.0, 0.0]),
        wall([-1.0, 1.0], [2.0, 2.0]),
    ])
    .expect("finite poses");
    let robot =
        Robot { parts: vec![(Shape::cuboid([0.05, 0.05, 0.05]).expect("valid sizes"), Pose::IDENTITY)] };
    let sections = |v: Vec<(&Shape, &Pose)>| -> Vec<(planar::Shape, planar::Pose)> {
        v.into_iter().map(|(s, p)| planar::section(s, p).expect("prisms on z = 0")).collect()
    };
    let planar_world = planar::World::new(sections(world.obstacles().collect())).expect("finite poses");
    let planar_robot = planar::Robot { parts: sections(robot.parts.iter().map(|(s, p)| (s, p)).collect()) };
    Scene {
        planar: (planar_world, planar_robot),
        space: Se2::new(&[0.0, 0.0], &[1.0, 1.0]).expect("valid bounds"),
        world,
        robot,
        start: vec![0.1, 0.5, 0.0],
        goal: vec![0.9, 0.5, 0.0],
    }
}
