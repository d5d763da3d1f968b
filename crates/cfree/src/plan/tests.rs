//! RRT-Connect on the lecture's narrow-passage scene and on a trivial free space: solved,
//! every returned segment valid, start and goal kept, same seed → same path.

use super::scenes::narrow_passage;
use super::*;
use crate::local::MotionValidator;
use crate::sample::{AnyEngine, AnySource, SourceOptions};
use crate::space::{Metric, RealVector, Se2};

fn solve(seed: u64, nn: &str) -> (Option<Solution>, Se2) {
    let scene = narrow_passage();
    let source = AnySource::new("random", "pcg64", 3, SourceOptions { seed, ..Default::default() }).unwrap();
    let params = RrtConnectParams { nn: nn.into(), max_iterations: 200_000, ..Default::default() };
    let sol =
        rrt_connect(scene.space.clone(), source, &scene.start, &scene.goal, |q| scene.is_valid(q), &params)
            .unwrap();
    (sol, scene.space)
}

#[test]
fn solves_the_narrow_passage_with_a_valid_path() {
    let scene = narrow_passage();
    for (seed, nn) in [(1, "kdtree"), (2, "gnat"), (3, "linear")] {
        let (sol, space) = solve(seed, nn);
        let sol = sol.unwrap_or_else(|| panic!("seed {seed} ({nn}): not solved"));
        let path: Vec<&[f64]> = sol.path.chunks_exact(3).collect();
        assert_eq!(path[0], &[0.1, 0.5, 0.0]);
        assert_eq!(*path.last().unwrap(), &[0.9, 0.5, 0.0]);
        // An independent re-check at the planner's resolution (1% of the extent). States
        // between the checked ones are not covered — discrete validation, as in OMPL; a finer
        // re-check can find a grazing corner.
        let v = MotionValidator::new(space.clone(), 0.01).unwrap();
        let mut ok = |q: &[f64]| scene.is_valid(q);
        for w in path.windows(2) {
            assert!(v.check(w[0], w[1], &mut ok), "segment {:?} → {:?} collides", w[0], w[1]);
        }
        // The path crosses the wall's plane x = 0.5 inside the gap (y in [0.745, 0.855]).
        let crossings: Vec<f64> = path
            .windows(2)
            .filter(|w| (w[0][0] - 0.5) * (w[1][0] - 0.5) <= 0.0 && w[0][0] != w[1][0])
            .map(|w| w[0][1] + (w[1][1] - w[0][1]) * (0.5 - w[0][0]) / (w[1][0] - w[0][0]))
            .collect();
        assert!(
            !crossings.is_empty() && crossings.iter().all(|y| (0.745..=0.855).contains(y)),
            "{crossings:?}"
        );
        let len: f64 = path.windows(2).map(|w| space.distance(w[0], w[1])).sum();
        assert!((len - sol.length).abs() < 1e-9 && sol.vertices >= 2 && sol.checks > 0 && sol.nn_queries > 0);
    }
}

#[test]
fn same_seed_same_path_bit_for_bit() {
    let (a, _) = solve(7, "kdtree");
    let (b, _) = solve(7, "kdtree");
    let (c, _) = solve(7, "gnat");
    let (a, b, c) = (a.unwrap(), b.unwrap(), c.unwrap());
    assert_eq!(a, b);
    // The structure does not change the answer: all are exact.
    assert_eq!(a.path, c.path);
    let (d, _) = solve(8, "kdtree");
    assert_ne!(a.path, d.unwrap().path);
}

#[test]
fn free_space_connects_directly_and_bad_input_is_named() {
    let space = RealVector::unit_cube(2).unwrap();
    let src = AnyEngine::new("lcg", 1).unwrap();
    let params = RrtConnectParams { range: 10.0, ..Default::default() };
    let sol = rrt_connect(space.clone(), src.clone(), &[0.1, 0.1], &[0.9, 0.9], |_| true, &params)
        .unwrap()
        .unwrap();
    // One extension towards the first sample, then the goal tree connects in one step.
    assert_eq!(sol.path.len(), 6);
    assert_eq!((&sol.path[..2], &sol.path[4..]), (&[0.1, 0.1][..], &[0.9, 0.9][..]));
    assert!(sol.length >= space.distance(&[0.1, 0.1], &[0.9, 0.9]) - 1e-15);
    let blocked = |q: &[f64]| q[0] < 0.5;
    let none = rrt_connect(
        space.clone(),
        src.clone(),
        &[0.1, 0.1],
        &[0.2, 0.9],
        blocked,
        &RrtConnectParams { max_iterations: 50, ..Default::default() },
    );
    assert!(none.unwrap().is_some(), "both ends on the free side");
    let cut = rrt_connect(
        space.clone(),
        src.clone(),
        &[0.1, 0.1],
        &[0.9, 0.9],
        |q: &[f64]| (q[0] - 0.5).abs() > 0.01,
        &RrtConnectParams { max_iterations: 2000, ..Default::default() },
    );
    assert!(cut.unwrap().is_none(), "a wall across the square cannot be crossed");
    let e = rrt_connect(space.clone(), src.clone(), &[0.1, f64::NAN], &[0.9, 0.9], |_| true, &params)
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") && e.contains("NaN"), "{e}");
    let e =
        rrt_connect(space.clone(), src.clone(), &[0.1, 0.1], &[0.9, 0.9], |q: &[f64]| q[0] < 0.5, &params)
            .unwrap_err()
            .to_string();
    assert!(e.contains("goal") && e.contains("collision"), "{e}");
    let e = rrt_connect(
        space,
        src,
        &[0.1, 0.1],
        &[0.9, 0.9],
        |_| true,
        &RrtConnectParams { nn: "octree".into(), ..Default::default() },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("octree"), "{e}");
}
