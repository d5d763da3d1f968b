//! Control-based RRT / EST on the kinodynamic car scene of `bench/kino/ompl_kino_car.cpp`,
//! 20 seeds: prints the median time, vertices and propagations, and how many runs solved it.
//! `cargo run --release -p cfree --example kino_car [rrt|est] [TIME_LIMIT_S] [CONTROLS] [INTEGRATOR] [NN]`
use cfree::kino::{
    plan, Integrator, KinematicCar, KinoOptions, KinoPlannerKind, KinoProblem, OdeSimulator, System,
};
use cfree::nn::NnKind;

fn free_at(x: f64, y: f64) -> bool {
    !((x > 3.0 && x < 3.5 && y < 6.0) || (x > 6.5 && x < 7.0 && y > 4.0))
}

fn main() {
    let arg = |i: usize| std::env::args().nth(i);
    let planner: KinoPlannerKind = arg(1).as_deref().unwrap_or("rrt").parse().unwrap();
    let limit: f64 = arg(2).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let controls: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let integrator = Integrator::from_name(&arg(4).unwrap_or_else(|| "rk4".into())).unwrap();
    let nn: NnKind = arg(5).as_deref().unwrap_or("kdtree").parse().unwrap();
    let car = KinematicCar::new([0.0, 0.0], [10.0, 10.0], [0.0, 1.0], 0.6, 0.5).unwrap();
    let start = [1.0, 1.0, 0.0];
    let problem =
        KinoProblem::new(car.state_space().clone(), &start, &[9.0, 9.0, 0.0], 0.5).with_goal_coords(&[0, 1]);
    let (mut ms, mut verts, mut props) = (vec![], vec![], vec![]);
    let mut solved = 0;
    for seed in 1..=20 {
        let mut sim = OdeSimulator::new(car.clone(), integrator, 0.02, &start).unwrap();
        let opts = KinoOptions {
            planner,
            seed,
            time_limit: limit,
            max_iterations: usize::MAX,
            controls,
            step: 0.1,
            min_steps: 1,
            max_steps: 10,
            record: false,
            nn,
            ..Default::default()
        };
        let t = std::time::Instant::now();
        let r = plan(&problem, &mut sim, |q| free_at(q[0], q[1]), &opts).unwrap();
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        verts.push(r.vertices as f64);
        props.push(r.propagations as f64);
        solved += r.solved as usize;
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "cfree control {planner} (k={controls}, {}), car scene, 20 seeds: median {:.2} ms, {:.0} vertices, {:.0} propagations ({solved}/20 solved)",
        integrator.name(),
        med(&mut ms),
        med(&mut verts),
        med(&mut props)
    );
}
