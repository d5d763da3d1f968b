//! Control-based RRT and EST over a [`Simulator`] (the algorithms are described in
//! `planner.rs`, with the options): one tree of saved simulator states, grown by the best of
//! `controls` random propagations towards a target — RRT's nearest node towards a sample,
//! EST's node picked by its grid cell's density towards a state near it. Cost per iteration:
//! one nearest query (RRT) or one grid pick (EST), and `controls` propagations.

use super::planner::{KinoOptions, KinoPlannerKind, KinoProblem, KinoResult, KinoTree};
use super::propagate::Edge;
use super::run::Run;
use super::Simulator;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::plan::est::Fenwick;
use crate::sample::{AnyEngine, Engine};
use crate::space::Space;
use crate::{Error, Result};
use std::collections::HashMap;

/// EST's density grid: cells over projected coordinates, each weighted 1 / its node count.
struct Grid {
    coords: Vec<usize>,
    cell: f64,
    index: HashMap<Vec<i64>, usize>,
    members: Vec<Vec<usize>>,
    weights: Fenwick,
}

impl Grid {
    fn new<S: Space>(projection: &[usize], cell: f64, space: &S) -> Result<Self> {
        let dim = space.dim();
        let coords: Vec<usize> =
            if projection.is_empty() { (0..dim.min(2)).collect() } else { projection.to_vec() };
        if let Some(&i) = coords.iter().find(|&&i| i >= dim) {
            return Err(Error::invalid("projection", i, format!("the state has {dim} coordinates")));
        }
        let cell = if cell > 0.0 { cell } else { space.max_extent() / 30.0 };
        Ok(Grid { coords, cell, index: HashMap::new(), members: vec![], weights: Fenwick::default() })
    }

    fn add(&mut self, x: &[f64], id: usize) {
        let key: Vec<i64> = self.coords.iter().map(|&i| (x[i] / self.cell).floor() as i64).collect();
        match self.index.get(&key) {
            Some(&c) => {
                self.members[c].push(id);
                self.weights.set(c, 1.0 / self.members[c].len() as f64);
            }
            None => {
                self.index.insert(key, self.members.len());
                self.members.push(vec![id]);
                self.weights.push(1.0);
            }
        }
    }

    fn pick(&self, rng: &mut AnyEngine) -> usize {
        let c = self.weights.find(rng.next_unit() * self.weights.tree_total());
        let m = &self.members[c];
        m[((rng.next_unit() * m.len() as f64) as usize).min(m.len() - 1)]
    }
}

struct Node<T> {
    saved: T,
    parent: usize,
    edge: Option<Edge>,
    trajectory: Vec<f64>,
}

/// Control-based RRT or EST ([`super::plan`] checked the query with [`check_query`]).
pub(super) fn plan_tree<S, Sim, V>(
    problem: &KinoProblem<S>,
    sim: &mut Sim,
    is_valid: V,
    opts: &KinoOptions,
) -> Result<KinoResult<Sim::Saved>>
where
    S: Space + Clone,
    Sim: Simulator + ?Sized,
    V: FnMut(&[f64]) -> bool,
{
    let mut run = Run::begin(problem, sim, is_valid, opts, opts.contact_tolerance)?;
    let space = problem.space.clone();
    let dim = run.dim;
    let mut nn = AnyNearestNeighbors::from_kind(opts.nn, space.clone());
    let est = opts.planner == KinoPlannerKind::Est;
    let goal_bias = opts.goal_bias.unwrap_or(0.05);
    let range = if opts.range > 0.0 { opts.range } else { 0.2 * space.max_extent() };
    let mut grid = est.then(|| Grid::new(&opts.projection, opts.cell, &space)).transpose()?;
    let near_box = crate::plan::near::NearBox::new(&space);

    let start_saved = sim.save();
    let mut nodes =
        vec![Node { saved: start_saved.clone(), parent: usize::MAX, edge: None, trajectory: vec![] }];
    let mut states = problem.start.clone();
    nn.add(&problem.start)?; // RRT's; EST picks nodes from its grid
    if let Some(g) = grid.as_mut() {
        g.add(&problem.start, 0);
    }

    let mut best = (problem.goal_distance(&problem.start), 0usize);
    let mut iterations = 0usize;
    let mut target = vec![0.0; dim];
    while best.0 > problem.goal_tolerance && iterations < opts.max_iterations {
        if run.should_stop(iterations, opts) {
            break;
        }
        iterations += 1;
        // The node to expand and the state to aim for.
        let near = if let Some(g) = grid.as_ref() {
            let i = g.pick(&mut run.rng);
            if run.rng.next_unit() < goal_bias {
                run.aim_at_goal(problem, &mut target);
            } else {
                let from = &states[i * dim..(i + 1) * dim];
                if let Some(near) = near_box.as_ref() {
                    // OMPL's sampleUniformNear: each coordinate within its share of ±range,
                    // inside its bounds.
                    near.sample(range, || run.rng.next_unit(), from, &mut target);
                    space.enforce_bounds(&mut target);
                } else {
                    run.sampler.sample(&mut target);
                    let d = space.distance(from, &target);
                    if d > range {
                        let mut t = vec![0.0; dim];
                        space.interpolate(from, &target, range / d, &mut t);
                        target.copy_from_slice(&t);
                    }
                }
            }
            i
        } else {
            run.target(problem, goal_bias, &mut target);
            nn.nearest(&target)?.map(|n| n.id).unwrap_or(0)
        };
        let from = opts.restore.then_some(&nodes[near].saved);
        let chosen = run.best_control(sim, from, &target, opts, |p, _| {
            p.edge.steps >= opts.min_steps || p.edge.tail != 0.0
        });
        let Some((_, p)) = chosen else { continue };
        let id = nodes.len();
        if !est {
            nn.add(&p.end)?;
        }
        states.extend_from_slice(&p.end);
        let dg = problem.goal_distance(&p.end);
        if dg < best.0 {
            best = (dg, id);
        }
        if let Some(g) = grid.as_mut() {
            g.add(&p.end, id);
        }
        nodes.push(Node { saved: p.saved, parent: near, edge: Some(p.edge), trajectory: p.trajectory });
    }

    // The path to the best node.
    let mut chain = vec![best.1];
    while nodes[*chain.last().unwrap()].parent != usize::MAX {
        chain.push(nodes[*chain.last().unwrap()].parent);
    }
    chain.reverse();
    let state = |i: usize| states[i * dim..(i + 1) * dim].to_vec();
    let path_states: Vec<Vec<f64>> = chain.iter().map(|&i| state(i)).collect();
    let edges: Vec<Edge> = chain.iter().skip(1).map(|&i| nodes[i].edge.clone().unwrap()).collect();
    let mut trajectory = vec![problem.start.clone()];
    for &i in chain.iter().skip(1) {
        trajectory.extend(nodes[i].trajectory.chunks(dim).map(|c| c.to_vec()));
    }
    let duration = edges.iter().map(|e| e.duration(opts.step)).sum();
    let solved = best.0 <= problem.goal_tolerance;
    let cost = if solved {
        path_states
            .windows(2)
            .zip(&edges)
            .map(|(w, e)| opts.objective.edge_cost(&space, &w[0], &w[1], e.duration(opts.step)))
            .sum()
    } else {
        f64::INFINITY
    };
    let time = run.started.elapsed().as_secs_f64();
    let tree = KinoTree {
        parents: nodes.iter().map(|n| n.parent).collect(),
        edges: nodes.iter().map(|n| n.edge.clone()).collect(),
        trajectories: nodes.iter_mut().map(|n| std::mem::take(&mut n.trajectory)).collect(),
        states,
        dim,
    };
    Ok(KinoResult {
        solved,
        goal_distance: best.0,
        states: path_states,
        edges,
        start_saved,
        trajectory,
        duration,
        cost,
        threshold_met: solved && opts.cost_threshold.is_some_and(|t| cost <= t),
        best_costs: if solved { vec![(time, iterations, cost)] } else { vec![] },
        time,
        iterations,
        vertices: nodes.len(),
        propagations: run.propagations,
        sim_steps: run.sim_steps,
        checks: run.checks,
        tree,
        planner: opts.planner.name(),
        nn: nn.name(),
    })
}
