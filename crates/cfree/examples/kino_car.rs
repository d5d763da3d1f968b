//! Control-based RRT / EST / SST on the kinodynamic car scene of `bench/kino/ompl_kino_car.cpp`,
//! 20 seeds. RRT and EST stop at their first solution: prints the median time, vertices and
//! propagations, and how many runs solved it. SST runs the whole time limit (in OMPL's SE(2)
//! metric, ‖Δxy‖ + |Δθ|, minimising OMPL's default path length over the tree's states, as
//! OMPL 1.5.2's `ompl::control::SST` does): prints how many solved, the median time to the
//! first solution and the median cost (length, and duration) at the limit.
//! `cargo run --release -p cfree --example kino_car [rrt|est|sst] [TIME_LIMIT_S] [CONTROLS] [INTEGRATOR] [NN]`
use cfree::kino::{
    plan, Integrator, KinematicCar, KinoObjective, KinoOptions, KinoPlannerKind, KinoProblem, OdeSimulator,
    System,
};
use cfree::nn::NnKind;
use cfree::space::{AnySpace, Compound, RealVector, So2, Space};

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
    let sst = planner == KinoPlannerKind::Sst;
    // OMPL's SE(2) distance for SST, whose radii and cost are measured in it.
    let space = if sst {
        let xy: Box<dyn Space> = Box::new(RealVector::new(&[0.0, 0.0], &[10.0, 10.0], 2.0).unwrap());
        AnySpace::Compound(Compound::new(vec![(xy, 1.0), (Box::new(So2::new()), 1.0)], 1.0).unwrap())
    } else {
        car.state_space().clone()
    };
    let problem = KinoProblem::new(space, &start, &[9.0, 9.0, 0.0], 0.5).with_goal_coords(&[0, 1]);
    let (mut ms, mut verts, mut props, mut costs, mut durations) = (vec![], vec![], vec![], vec![], vec![]);
    let mut solved = 0;
    let mut nn_name = "";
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
            objective: if sst { KinoObjective::Length } else { KinoObjective::Duration },
            ..Default::default()
        };
        let t = std::time::Instant::now();
        let r = plan(&problem, &mut sim, |q| free_at(q[0], q[1]), &opts).unwrap();
        let elapsed = t.elapsed().as_secs_f64() * 1e3;
        nn_name = r.nn;
        // SST: the time of its first solution (a run that never solves counts as the limit).
        ms.push(if sst { r.best_costs.first().map_or(limit * 1e3, |c| c.0 * 1e3) } else { elapsed });
        verts.push(r.vertices as f64);
        props.push(r.propagations as f64);
        costs.push(r.cost);
        durations.push(if r.solved { r.duration } else { f64::INFINITY });
        solved += r.solved as usize;
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    if sst {
        println!(
            "cfree control sst (k={controls}, {}, {nn_name}), car scene, 20 seeds, {limit} s each: median first solution {:.2} ms, median cost at {limit} s: length {:.3}, duration {:.2} s, {:.0} vertices, {:.0} propagations ({solved}/20 solved)",
            integrator.name(),
            med(&mut ms),
            med(&mut costs),
            med(&mut durations),
            med(&mut verts),
            med(&mut props)
        );
        return;
    }
    println!(
        "cfree control {planner} (k={controls}, {}), car scene, 20 seeds: median {:.2} ms, {:.0} vertices, {:.0} propagations ({solved}/20 solved)",
        integrator.name(),
        med(&mut ms),
        med(&mut verts),
        med(&mut props)
    );
}
