//! RRT-Connect on the lecture's narrow-passage scene, 20 seeds: prints the median time,
//! vertices and checks. `cargo run --release -p cfree --example narrow_passage`
use cfree::collide::{Pose, Robot, Shape, World};
use cfree::plan::{rrt_connect, RrtConnectParams};
use cfree::sample::{AnySource, SourceOptions};
use cfree::space::Se2;

fn main() {
    let bx = |lo: [f64; 2], hi: [f64; 2]| {
        let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, 0.0];
        (
            Shape::cuboid([(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0, 0.5]).unwrap(),
            Pose::from_translation(c),
        )
    };
    let world = World::new(vec![
        bx([0.45, 0.0], [0.55, 0.745]),
        bx([0.45, 0.855], [0.55, 1.0]),
        bx([-1.0, -1.0], [0.0, 2.0]),
        bx([1.0, -1.0], [2.0, 2.0]),
        bx([-1.0, -1.0], [2.0, 0.0]),
        bx([-1.0, 1.0], [2.0, 2.0]),
    ])
    .unwrap();
    let robot = Robot { parts: vec![(Shape::cuboid([0.05, 0.05, 0.05]).unwrap(), Pose::IDENTITY)] };
    let space = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let mut runs = vec![];
    for seed in 0..20 {
        let src = AnySource::new("random", "pcg64", 3, SourceOptions { seed, ..Default::default() }).unwrap();
        let t = std::time::Instant::now();
        let is_valid = |q: &[f64]| world.is_free(&robot, &Pose::from_se2(q).unwrap()).unwrap();
        let sol = rrt_connect(
            space.clone(),
            src,
            &[0.1, 0.5, 0.0],
            &[0.9, 0.5, 0.0],
            is_valid,
            &RrtConnectParams::default(),
        )
        .unwrap()
        .expect("solved");
        runs.push((t.elapsed().as_secs_f64() * 1e3, sol.vertices, sol.checks));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (ms, v, c) = runs[10];
    println!(
        "RRT-Connect, narrow passage, 20 seeds: median {ms:.2} ms, {v} vertices, {c} checks (20/20 solved)"
    );
}
