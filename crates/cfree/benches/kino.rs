//! Propagation throughput: one control held for 10 steps of 0.1 s (50 RK4 sub-steps of
//! 0.02 s) on the kinematic car, per integrator; Rapier 2D physics steps and save/restore of
//! the push-box world and of a 100-body world. Run: `cargo bench -p cfree --bench kino`.

use cfree::kino::{
    propagate, Actuation, ControlSpace, Integrator, KinematicCar, OdeSimulator, PropagateOptions, RapierSim,
    Simulator,
};
use cfree::space::{AnySpace, RealVector};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use rapier2d_f64::prelude::*;

fn integrators(c: &mut Criterion) {
    let car = KinematicCar::new([0.0, 0.0], [10.0, 10.0], [0.0, 1.0], 0.6, 0.5).unwrap();
    let mut g = c.benchmark_group("propagate_car_10x0.1s");
    g.throughput(Throughput::Elements(1));
    for method in [Integrator::Euler, Integrator::Midpoint, Integrator::Rk4] {
        let mut sim = OdeSimulator::new(car.clone(), method, 0.02, &[1.0, 1.0, 0.0]).unwrap();
        let start = sim.save();
        let opts = PropagateOptions { dt: 0.1, contact_tolerance: None, record: false, deadline: None };
        g.bench_function(method.name(), |b| {
            b.iter(|| {
                propagate(&mut sim, Some(&start), black_box(&[0.8, 0.3]), 10, &opts, &mut |_| true).unwrap()
            })
        });
    }
    g.finish();
}

fn hundred_bodies() -> RapierSim {
    let mut w = PhysicsWorld::new();
    w.insert_collider(ColliderBuilder::cuboid(50.0, 0.5), None);
    let mut robot = None;
    for i in 0..100 {
        let (h, _) = w.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new((i % 10) as f64 * 1.1 - 5.0, 1.0 + (i / 10) as f64 * 1.1)),
            ColliderBuilder::cuboid(0.5, 0.5),
        );
        robot.get_or_insert(h);
    }
    let robot = robot.unwrap();
    let space =
        AnySpace::Real(RealVector::new(&[-100.0, -100.0, -10.0], &[100.0, 100.0, 10.0], 2.0).unwrap());
    let controls = ControlSpace::new(&[-1.0, -1.0], &[1.0, 1.0]).unwrap();
    let mut sim =
        RapierSim::new(w, robot, vec![robot], false, Actuation::Force, controls, 1.0 / 60.0, space).unwrap();
    sim.apply(&[0.0, 0.0]).unwrap();
    sim.step(1.0).unwrap(); // settle into a stack with contacts
    sim
}

fn rapier(c: &mut Criterion) {
    let mut g = c.benchmark_group("rapier2d");
    g.throughput(Throughput::Elements(1));
    for (name, mut sim) in
        [("push_box", RapierSim::push_box([2.0, 5.0], [4.0, 5.0]).unwrap()), ("100_bodies", hundred_bodies())]
    {
        sim.apply(&[1.0, 0.0]).unwrap();
        let saved = sim.save();
        g.bench_function(format!("{name}/step"), |b| b.iter(|| sim.step(1.0 / 60.0).unwrap()));
        g.bench_function(format!("{name}/save"), |b| b.iter(|| black_box(sim.save())));
        g.bench_function(format!("{name}/restore"), |b| b.iter(|| sim.restore(black_box(&saved)).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, integrators, rapier);
criterion_main!(benches);
