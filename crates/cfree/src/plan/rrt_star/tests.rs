//! RRT* and Informed RRT* with OMPL's refinements: pruning keeps exactly the nodes that can
//! still improve the solution (and their ancestors), never the best path's; Informed RRT*
//! with pruning reaches the OptimalPlanning demo's threshold with a valid path, costs never
//! rising, the same seed giving the same answer, and a resumed search keeping its best cost.
//! Cost: well under a second in release.

use super::{prune, StarTree, Tree};
use crate::local::MotionValidator;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors, NnKind};
use crate::plan::{plan, PlanOptions, PlanResult, Problem, Session};
use crate::space::{Metric, RealVector};

fn disc_free(q: &[f64]) -> bool {
    ((q[0] - 0.5).powi(2) + (q[1] - 0.5).powi(2)).sqrt() > 0.25
}

/// OMPL's OptimalPlanning demo problem.
fn demo() -> Problem<RealVector> {
    Problem::new(RealVector::unit_cube(2).unwrap(), &[0.0, 0.0], &[1.0, 1.0])
}

/// A random tree of `n` nodes in the unit square (each node's parent an earlier node),
/// costs by length.
fn random_tree(n: usize, seed: u64) -> StarTree<RealVector> {
    let space = RealVector::unit_cube(2).unwrap();
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut unit = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let nn = || AnyNearestNeighbors::from_kind(NnKind::KdTree, space.clone());
    let mut tree = Tree::new(nn(), &[0.0, 0.0]).unwrap();
    let (mut cost, mut edge, mut children) = (vec![0.0], vec![0.0], vec![vec![]]);
    for id in 1..n {
        let q = [unit(), unit()];
        let p = ((unit() * id as f64) as usize).min(id - 1);
        let e = space.distance(tree.point(p), &q);
        tree.add(&q, p).unwrap();
        cost.push(cost[p] + e);
        edge.push(e);
        children.push(vec![]);
        children[p].push(id);
    }
    StarTree { tree, cost, edge, children, goals: vec![] }
}

#[test]
fn pruning_keeps_exactly_the_useful_nodes_and_the_best_path() {
    let space = RealVector::unit_cube(2).unwrap();
    for seed in 0..20 {
        let mut star = random_tree(300, seed);
        let n = star.tree.len();
        // The best goal: some deep node; the goal region: the nodes near (1, 1).
        let best_goal = (0..n).max_by(|&a, &b| star.cost[a].total_cmp(&star.cost[b])).unwrap();
        star.goals = (0..n)
            .filter(|&v| v == best_goal || space.distance(star.tree.point(v), &[1.0, 1.0]) < 0.2)
            .collect();
        let before: Vec<Vec<f64>> = (0..n).map(|v| star.tree.point(v).to_vec()).collect();
        let parent_before = star.tree.parent.clone();
        let best_path = star.tree.path_from_root(best_goal);
        let best_cost = star.cost[best_goal];
        let keep = |q: &[f64]| q[0] + q[1] < 1.0;
        // Expected: a node stays iff it, or a descendant, is kept (or it is the best goal / root).
        let mut want = vec![false; n];
        for v in 0..n {
            if v == 0 || v == best_goal || keep(&before[v]) {
                let mut u = v;
                loop {
                    want[u] = true;
                    if parent_before[u] == u {
                        break;
                    }
                    u = parent_before[u];
                }
            }
        }
        let fresh = AnyNearestNeighbors::from_kind(NnKind::KdTree, space.clone());
        let removed = prune::prune(&mut star, fresh, best_goal, &keep).unwrap();
        let kept: Vec<&Vec<f64>> = (0..n).filter(|&v| want[v]).map(|v| &before[v]).collect();
        assert_eq!(removed, n - kept.len(), "seed {seed}");
        assert!(removed > 0, "seed {seed}: nothing pruned");
        assert_eq!(star.tree.len(), kept.len());
        assert_eq!(star.tree.nn.len(), kept.len());
        for (id, q) in kept.iter().enumerate() {
            assert_eq!(star.tree.point(id), q.as_slice(), "seed {seed}: renumbered out of order");
        }
        // Costs and edges consistent with the parents; children the inverse of parents.
        for v in 1..star.tree.len() {
            let p = star.tree.parent[v];
            assert!((star.cost[v] - star.cost[p] - star.edge[v]).abs() < 1e-12);
            assert!((star.edge[v] - space.distance(star.tree.point(p), star.tree.point(v))).abs() < 1e-12);
            assert!(star.children[p].contains(&v));
        }
        assert_eq!(star.children.iter().map(Vec::len).sum::<usize>(), star.tree.len() - 1);
        // The best path and its cost survive; the goals are the kept goal nodes.
        let g = star.goals.iter().copied().find(|&g| star.cost[g] == best_cost).expect("best goal kept");
        assert_eq!(star.tree.path_from_root(g), best_path, "seed {seed}");
        for &g in &star.goals {
            assert!(space.distance(star.tree.point(g), &[1.0, 1.0]) < 0.2 || star.cost[g] == best_cost);
        }
        // Nearest queries see only the kept nodes.
        let nb = star.tree.nn.nearest(&[0.9, 0.05]).unwrap().unwrap();
        let lin = (0..kept.len())
            .min_by(|&a, &b| {
                space.distance(kept[a], &[0.9, 0.05]).total_cmp(&space.distance(kept[b], &[0.9, 0.05]))
            })
            .unwrap();
        assert_eq!(nb.id, lin);
        // Pruning again with everything kept removes nothing.
        let m = star.tree.len();
        let fresh = AnyNearestNeighbors::from_kind(NnKind::KdTree, space.clone());
        assert_eq!(prune::prune(&mut star, fresh, g, &|_| true).unwrap(), 0);
        assert_eq!(star.tree.len(), m);
    }
}

#[test]
fn prune_is_due_after_the_threshold_fraction() {
    assert!(prune::due(f64::INFINITY, 2.0));
    assert!(prune::due(2.0, 1.8));
    assert!(!prune::due(2.0, 1.95));
    assert!(!prune::due(2.0, 2.0 * (1.0 - 0.9 * prune::PRUNE_THRESHOLD)));
    assert!(prune::due(2.0, 2.0 * (1.0 - 1.1 * prune::PRUNE_THRESHOLD)));
}

fn without_time(mut r: PlanResult) -> PlanResult {
    r.time = 0.0;
    r.best_costs.iter_mut().for_each(|c| c.0 = 0.0);
    r
}

fn demo_opts(planner: &str, seed: u64) -> PlanOptions {
    PlanOptions {
        planner: planner.parse().unwrap(),
        seed,
        max_iterations: 20_000,
        cost_threshold: Some(1.51),
        ..Default::default()
    }
}

#[test]
fn informed_rrt_star_prunes_and_reaches_the_demo_threshold() {
    let p = demo();
    let v = MotionValidator::new(p.space.clone(), 0.01).unwrap();
    for seed in 0..3 {
        let o = demo_opts("informedrrtstar", seed);
        let r = plan(&p, disc_free, &o).unwrap();
        assert!(r.solved && r.threshold_met && r.raw_cost <= 1.51, "seed {seed}: {}", r.raw_cost);
        // The optimum is ≈ 1.5045 (two tangents and an arc); discrete checks may clip a little.
        assert!(r.raw_cost > 1.50, "seed {seed}: {}", r.raw_cost);
        let s = r.states();
        assert_eq!(s[0], [0.0, 0.0]);
        assert_eq!(*s.last().unwrap(), [1.0, 1.0]);
        for w in s.windows(2) {
            assert!(v.check(w[0], w[1], &mut disc_free), "seed {seed}: {:?} → {:?}", w[0], w[1]);
        }
        for w in r.best_costs.windows(2) {
            assert!(w[1].2 < w[0].2 && w[1].1 >= w[0].1, "seed {seed}: {:?}", r.best_costs);
        }
        assert!((r.best_costs.last().unwrap().2 - r.raw_cost).abs() < 1e-9);
        // Pruned: fewer nodes than the accepted samples (RRT* keeps every one).
        let star = plan(
            &p,
            disc_free,
            &PlanOptions { cost_threshold: None, max_iterations: r.iterations, ..demo_opts("rrtstar", seed) },
        )
        .unwrap();
        assert!(
            r.vertices < star.vertices,
            "seed {seed}: {} vertices against RRT*'s {}",
            r.vertices,
            star.vertices
        );
        // Same seed, same answer.
        assert_eq!(without_time(r), without_time(plan(&p, disc_free, &o).unwrap()), "seed {seed}");
    }
}

#[test]
fn a_resumed_pruned_search_keeps_its_best_cost() {
    // Informed RRT* prunes, so its search may shrink between solves; its best cost never
    // rises and every solve's path is valid.
    let o = PlanOptions { max_iterations: 300, cost_threshold: None, ..demo_opts("informedrrtstar", 5) };
    let mut s = Session::new(demo(), o);
    let mut best = f64::INFINITY;
    for _ in 0..8 {
        let r = s.solve(disc_free, f64::INFINITY).unwrap();
        if r.solved {
            assert!(r.raw_cost <= best + 1e-12, "{} after {best}", r.raw_cost);
            best = r.raw_cost;
        }
    }
    assert!(best < 1.52, "{best}");
    assert!(s.search().iterations() >= 8 * 300 - 8);
}
