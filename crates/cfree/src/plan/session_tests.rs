//! Sessions: a continued search grows and counts on, the same seed gives the same sequence
//! of solves, clear() equals a fresh session, a PRM roadmap serves several queries (paths
//! re-checked exactly), the intermediate-solution callback sees non-increasing costs and can
//! stop the planner, planners that cannot continue are refused by name, time limits hold.

use super::*;
use crate::local::MotionValidator;
use crate::plan::{plan, PlanOptions, Problem, SolutionHook};
use crate::space::RealVector;
use std::sync::{Arc, Mutex};

/// A wall at x = 0.5 with a gap at y ∈ [0.78, 0.82] (off every query's straight line).
fn gap(q: &[f64]) -> bool {
    (q[0] - 0.5).abs() > 0.03 || (q[1] - 0.8).abs() < 0.02
}

fn problem() -> Problem<RealVector> {
    Problem::new(RealVector::unit_cube(2).unwrap(), &[0.1, 0.1], &[0.9, 0.9])
}

fn opts(planner: &str, seed: u64) -> PlanOptions {
    PlanOptions { planner: planner.parse().unwrap(), seed, ..Default::default() }
}

/// Every segment of the path valid under an independent re-check at the planners'
/// resolution (0.01, the default), and its ends the query's.
fn assert_free(r: &PlanResult, start: &[f64], goal: &[f64]) {
    assert!(r.solved);
    let p = r.states();
    assert_eq!(p[0], start);
    assert_eq!(*p.last().unwrap(), goal);
    let v = MotionValidator::new(RealVector::unit_cube(2).unwrap(), 0.01).unwrap();
    for w in p.windows(2) {
        assert!(v.check(w[0], w[1], &mut gap), "{:?} → {:?} collides", w[0], w[1]);
    }
}

#[test]
fn solving_again_continues_the_search() {
    for planner in ["rrt", "rrtconnect", "est", "rrtstar", "prm", "lazyprm", "prmstar", "informedrrtstar"] {
        // Too few iterations to cross the gap the first time (a wall with no gap for the
        // tree planners' first solve would be unsolvable; this one is solved later).
        let o = PlanOptions { max_iterations: 5, ..opts(planner, 1) };
        let mut s = Session::new(problem(), o);
        let a = s.solve(gap, f64::INFINITY).unwrap();
        let mut solved = a.solved;
        let mut last = a.vertices;
        // Optimising planners go on a few solves past their first solution.
        let mut after = if planner.parse::<PlannerKind>().unwrap().optimizes() { 5 } else { 0 };
        for k in 0..2000 {
            if solved {
                if after == 0 {
                    break;
                }
                after -= 1;
            }
            let r = s.solve(gap, f64::INFINITY).unwrap();
            // Informed RRT* prunes its tree (rrt_star/prune.rs): its search may shrink.
            assert!(r.vertices >= last || planner == "informedrrtstar", "{planner}: the search shrank");
            last = r.vertices;
            solved |= r.solved;
            if r.solved {
                assert_free(&r, &[0.1, 0.1], &[0.9, 0.9]);
            }
            assert!(k < 1999 || solved, "{planner}: not solved in 2000 continued solves");
        }
        assert!(solved, "{planner}");
        assert!(s.search().vertices() > a.vertices, "{planner}: the search did not grow");
        assert!(s.search().iterations() > a.iterations, "{planner}: iterations are not cumulative");
        assert!(s.search().solves() >= 2);
    }
}

#[test]
fn same_seed_same_sequence_and_clear_is_fresh() {
    for planner in ["rrtconnect", "rrtstar", "prm", "est"] {
        let run = |s: &mut Session<RealVector>| -> Vec<(Vec<f64>, usize, usize)> {
            (0..3)
                .map(|_| {
                    let r = s.solve(gap, f64::INFINITY).unwrap();
                    (r.path.clone(), r.iterations, r.vertices)
                })
                .collect()
        };
        let o = PlanOptions { max_iterations: 300, ..opts(planner, 7) };
        let (mut a, mut b) = (Session::new(problem(), o.clone()), Session::new(problem(), o.clone()));
        let (ra, rb) = (run(&mut a), run(&mut b));
        assert_eq!(ra, rb, "{planner}: same seed, another sequence");
        // The first solve is cfree::plan's.
        let p = plan(&problem(), gap, &o).unwrap();
        assert_eq!((p.path.clone(), p.iterations, p.vertices), ra[0], "{planner}");
        a.clear();
        assert!(!a.search().holds_search());
        assert_eq!(run(&mut a), ra, "{planner}: clear() then solve is not a fresh session's");
    }
}

#[test]
fn a_prm_roadmap_answers_several_queries() {
    for planner in ["prm", "lazyprm"] {
        let mut s = Session::new(problem(), PlanOptions { max_iterations: 50_000, ..opts(planner, 3) });
        let first = s.solve(gap, f64::INFINITY).unwrap();
        assert_free(&first, &[0.1, 0.1], &[0.9, 0.9]);
        let queries = [([0.2, 0.8], [0.8, 0.2]), ([0.05, 0.5], [0.95, 0.5]), ([0.3, 0.1], [0.7, 0.95])];
        let mut kept = s.search().vertices();
        let mut new_iterations = 0;
        for (start, goal) in queries {
            s.set_start_goal(&start, &goal);
            let r = s.solve(gap, f64::INFINITY).unwrap();
            assert_free(&r, &start, &goal);
            // The roadmap is kept: only the query's start, goal and what it needed added.
            assert!(r.vertices >= kept, "{planner}: the roadmap was dropped");
            kept = r.vertices;
            new_iterations += r.iterations;
        }
        assert!(
            new_iterations < first.iterations * queries.len(),
            "{planner}: {new_iterations} samples for {} queries, the first took {}",
            queries.len(),
            first.iterations
        );
        // clear_query keeps the roadmap too.
        s.clear_query();
        assert!(s.search().holds_search() && s.search().vertices() == kept);
    }
}

#[test]
fn the_solution_callback_sees_improvements_and_can_stop() {
    let seen: Arc<Mutex<Vec<(usize, f64)>>> = Default::default();
    let log = seen.clone();
    let hook = SolutionHook::new(move |path, cost| {
        log.lock().unwrap().push((path.len(), cost));
        true
    });
    for planner in ["rrtstar", "prmstar", "rrtconnect"] {
        seen.lock().unwrap().clear();
        let o = PlanOptions { max_iterations: 3000, on_solution: Some(hook.clone()), ..opts(planner, 2) };
        let r = plan(&problem(), gap, &o).unwrap();
        let v = seen.lock().unwrap().clone();
        assert!(!v.is_empty(), "{planner}: never called");
        assert!(v.iter().all(|&(n, c)| n >= 2 && c.is_finite()), "{planner}: {v:?}");
        assert!(v.windows(2).all(|w| w[1].1 <= w[0].1), "{planner}: costs rose: {v:?}");
        assert_eq!(v.len(), r.best_costs.len(), "{planner}");
        assert!((v.last().unwrap().1 - r.raw_cost).abs() <= 1e-9 * r.raw_cost, "{planner}");
    }
    // A callback returning false stops RRT* at its first solution.
    let stop = SolutionHook::new(|_, _| false);
    let o = PlanOptions { max_iterations: 20_000, on_solution: Some(stop), ..opts("rrtstar", 2) };
    let r = plan(&problem(), gap, &o).unwrap();
    assert!(r.solved && r.best_costs.len() == 1 && r.iterations < 20_000);
}

#[test]
fn planners_that_cannot_continue_are_refused_by_name() {
    for planner in ["kpiece", "lbkpiece", "bitrrt"] {
        let mut s = Session::new(problem(), PlanOptions { max_iterations: 100, ..opts(planner, 1) });
        s.solve(gap, f64::INFINITY).unwrap();
        let e = s.solve(gap, f64::INFINITY).unwrap_err().to_string();
        assert!(e.contains("planner") && e.contains(planner) && e.contains("continue"), "{e}");
        // clear() makes it a fresh search again.
        s.clear();
        s.solve(gap, f64::INFINITY).unwrap();
    }
    // Another planner on a held search, a tree continued from another start: named.
    let mut s = Session::new(problem(), PlanOptions { max_iterations: 100, ..opts("rrt", 1) });
    s.solve(gap, f64::INFINITY).unwrap();
    s.options_mut().planner = PlannerKind::Est;
    let e = s.solve(gap, f64::INFINITY).unwrap_err().to_string();
    assert!(e.contains("est") && e.contains("rrt"), "{e}");
    s.options_mut().planner = PlannerKind::Rrt;
    let mut search = Search::new();
    let o = PlanOptions { max_iterations: 100, ..opts("rrt", 1) };
    search.plan(&problem(), gap, &o).unwrap();
    let moved = Problem::new(RealVector::unit_cube(2).unwrap(), &[0.2, 0.1], &[0.9, 0.9]);
    let e = search.plan(&moved, gap, &o).unwrap_err().to_string();
    assert!(e.contains("start") && e.contains("clear"), "{e}");
    // A bad time limit is named; the search survives it.
    let e = s.solve(gap, f64::NAN).unwrap_err().to_string();
    assert!(e.contains("time limit"), "{e}");
    assert!(s.search().holds_search());
}

#[test]
fn a_time_limit_holds_on_a_continued_search() {
    // No gap: never solved; each solve stops at its limit.
    let wall = |q: &[f64]| (q[0] - 0.5).abs() > 0.03;
    for planner in ["rrtconnect", "prm", "rrtstar"] {
        let o = PlanOptions { max_iterations: usize::MAX, ..opts(planner, 1) };
        let mut s = Session::new(problem(), o);
        for _ in 0..2 {
            let t = std::time::Instant::now();
            let r = s.solve(wall, 0.05).unwrap();
            assert!(!r.solved);
            // 0.05 s asked; a loaded machine may add scheduling delays, never seconds.
            assert!(t.elapsed().as_secs_f64() < 3.0, "{planner}: {:?}", t.elapsed());
        }
        assert!((s.search().time() - 0.1).abs() < 3.0 && s.search().time() >= 0.1);
    }
}
