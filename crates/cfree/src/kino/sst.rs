//! SST, Stable Sparse RRT (Li, Littlefield & Bekris 2016; OMPL's `ompl::control::SST`): an
//! asymptotically near-optimal kinodynamic planner that needs no steering function.
//!
//! Each iteration samples a state (the goal with probability goal bias), selects the
//! cheapest *active* node within the selection radius δ_BN of it (the nearest active node
//! when none is that close: best-first selection), restores that node's saved simulator
//! state and holds a random control for a random whole number of steps in
//! [min_steps, max_steps] (the best of `controls` tries towards the sample); only a
//! propagation valid for all its steps is kept, as OMPL keeps them. *Witnesses* cover the
//! state space with balls of the pruning radius δ_s, each represented by the cheapest node
//! that reached it: the new node is added only when it opens a new witness or is cheaper
//! than its witness's representative. The old representative then becomes *inactive* (never
//! selected again), and inactive leaves are pruned up the tree, so the tree stays sparse.
//! The planner is anytime: it keeps improving the best trajectory's cost (its duration, or
//! the summed state distances with [`KinoObjective::Length`]), recording every improvement
//! ([`KinoResult::best_costs`]), until the time or iteration limit, or until the cost meets
//! [`KinoOptions::cost_threshold`].
//!
//! Differences from OMPL 1.5.2: its control SST never marks the old representative inactive
//! (so it never prunes and selects dominated nodes too); this one prunes as the paper's
//! algorithm does. OMPL samples one control per iteration (`controls` = 1 here).
//!
//! Cost per iteration: one radius query (plus a nearest query when it is empty) on the
//! active nodes, one nearest query on the witnesses, `controls` propagations of up to
//! max_steps simulator steps and validity checks, and an O(depth) walk when it prunes.
//! Memory: the surviving nodes' states and saved simulator states (pruned nodes free
//! theirs) and one point per witness.

use super::planner::{KinoObjective, KinoOptions, KinoPlannerKind, KinoProblem, KinoResult, KinoTree};
use super::propagate::Edge;
use super::run::Run;
use super::Simulator;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::space::Space;
use crate::{Error, Result};

/// OMPL's default selection radius δ_BN.
pub const DEFAULT_SELECTION_RADIUS: f64 = 0.2;
/// OMPL's default pruning radius δ_s.
pub const DEFAULT_PRUNING_RADIUS: f64 = 0.1;

const NONE: usize = usize::MAX;

struct Node<T> {
    /// The saved simulator state (`None` once pruned).
    saved: Option<T>,
    parent: usize,
    edge: Option<Edge>,
    trajectory: Vec<f64>,
    /// Accumulated cost from the start.
    cost: f64,
    children: usize,
    /// Its id in the active set's nearest-neighbour structure (`NONE` once inactive).
    active_id: usize,
    pruned: bool,
}

/// A path frozen when it was found (its nodes may be pruned later).
struct Chain {
    states: Vec<Vec<f64>>,
    edges: Vec<Edge>,
    trajectory: Vec<Vec<f64>>,
    goal_distance: f64,
    cost: f64,
}

fn chain<T, S: Space>(
    nodes: &[Node<T>],
    states: &[f64],
    dim: usize,
    end: usize,
    problem: &KinoProblem<S>,
) -> Chain {
    let mut ids = vec![end];
    while nodes[*ids.last().unwrap()].parent != NONE {
        ids.push(nodes[*ids.last().unwrap()].parent);
    }
    ids.reverse();
    let state = |i: usize| states[i * dim..(i + 1) * dim].to_vec();
    let mut trajectory = vec![state(0)];
    for &i in ids.iter().skip(1) {
        trajectory.extend(nodes[i].trajectory.chunks(dim).map(|c| c.to_vec()));
    }
    Chain {
        states: ids.iter().map(|&i| state(i)).collect(),
        edges: ids.iter().skip(1).map(|&i| nodes[i].edge.clone().expect("a child has an edge")).collect(),
        trajectory,
        goal_distance: problem.goal_distance(&states[end * dim..(end + 1) * dim]),
        cost: nodes[end].cost,
    }
}

fn check_sst_options(opts: &KinoOptions) -> Result<(f64, f64)> {
    let radius = |what: &str, v: Option<f64>, default: f64| match v {
        None => Ok(default),
        Some(r) if r > 0.0 && r.is_finite() => Ok(r),
        Some(r) => Err(Error::invalid(what, r, "must be finite and > 0")),
    };
    let selection = radius("selection radius", opts.selection_radius, DEFAULT_SELECTION_RADIUS)?;
    let pruning = radius("pruning radius", opts.pruning_radius, DEFAULT_PRUNING_RADIUS)?;
    if let Some(eps) = opts.contact_tolerance {
        return Err(Error::invalid(
            "contact tolerance",
            eps,
            "SST keeps whole propagations only (as OMPL's does): it locates no contacts",
        ));
    }
    if !opts.restore {
        return Err(Error::invalid(
            "restore",
            false,
            "SST expands the node it selects: it must restore that node's saved state",
        ));
    }
    let est_only = [
        ("range", opts.range != 0.0, format!("{}", opts.range)),
        ("projection", !opts.projection.is_empty(), format!("{:?}", opts.projection)),
        ("cell", opts.cell != 0.0, format!("{}", opts.cell)),
    ];
    if let Some((what, _, v)) = est_only.into_iter().find(|(_, given, _)| *given) {
        return Err(Error::invalid(what, v, "is an EST option; sst does not take it"));
    }
    Ok((selection, pruning))
}

/// SST from `problem.start` (the simulator is in it; [`super::plan`] checked the query).
pub(super) fn plan<S, Sim, V>(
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
    debug_assert_eq!(opts.planner, KinoPlannerKind::Sst);
    let (selection_radius, pruning_radius) = check_sst_options(opts)?;
    let mut run = Run::begin(problem, sim, is_valid, opts, None)?;
    let space = problem.space.clone();
    let dim = run.dim;
    let goal_bias = opts.goal_bias.unwrap_or(0.05);
    let objective: KinoObjective = opts.objective;

    // The active nodes (what selection sees) and the witnesses, each with its representative.
    let mut active = AnyNearestNeighbors::from_kind(opts.nn, space.clone());
    let mut active_node: Vec<usize> = vec![];
    let mut witnesses = AnyNearestNeighbors::from_kind(opts.nn, space.clone());
    let mut witness_rep: Vec<usize> = vec![];

    let start_saved = sim.save();
    let root_id = active.add(&problem.start)?;
    debug_assert_eq!(root_id, 0);
    active_node.push(0);
    witnesses.add(&problem.start)?;
    witness_rep.push(0);
    let mut nodes = vec![Node {
        saved: Some(start_saved.clone()),
        parent: NONE,
        edge: None,
        trajectory: vec![],
        cost: 0.0,
        children: 0,
        active_id: root_id,
        pruned: false,
    }];
    let mut states = problem.start.clone();

    let mut solution: Option<Chain> = None;
    let mut best_costs: Vec<(f64, usize, f64)> = vec![];
    // The node nearest the goal while nothing reached it, and its path if it was pruned.
    let mut approx = (problem.goal_distance(&problem.start), 0usize);
    let mut approx_frozen: Option<Chain> = None;
    let mut iterations = 0usize;
    let mut threshold_met = false;
    let mut target = vec![0.0; dim];
    let mut near_buf = vec![];
    while iterations < opts.max_iterations && !threshold_met {
        if run.should_stop(iterations, opts) {
            break;
        }
        iterations += 1;
        run.target(problem, goal_bias, &mut target);
        // Best-first selection: the cheapest active node within δ_BN, else the nearest.
        near_buf.clear();
        active.within_radius_into(&target, selection_radius, &mut near_buf)?;
        let mut pick: Option<(f64, usize)> = None;
        for n in &near_buf {
            let c = nodes[active_node[n.id]].cost;
            if pick.is_none_or(|(bc, _)| c < bc) {
                pick = Some((c, active_node[n.id]));
            }
        }
        let near = match pick {
            Some((_, i)) => i,
            None => match active.nearest(&target)? {
                Some(n) => active_node[n.id],
                None => break, // unreachable: the root is never inactive
            },
        };
        // SST keeps whole propagations only (not blocked, not cut by the deadline).
        let from = nodes[near].saved.as_ref();
        let Some((_, p)) = run.best_control(sim, from, &target, opts, |p, steps| p.edge.steps >= steps)
        else {
            continue;
        };
        let from_state = &states[near * dim..(near + 1) * dim];
        let cost =
            nodes[near].cost + objective.edge_cost(&space, from_state, &p.end, p.edge.duration(opts.step));
        // The witness of the new state: the nearest within δ_s, or a new one.
        let witness = match witnesses.nearest(&p.end)? {
            Some(w) if w.distance <= pruning_radius => w.id,
            _ => {
                let w = witnesses.add(&p.end)?;
                debug_assert_eq!(w, witness_rep.len());
                witness_rep.push(NONE);
                w
            }
        };
        let old = witness_rep[witness];
        if old != NONE && cost >= nodes[old].cost {
            continue; // dominated: its witness already has a cheaper representative
        }
        let id = nodes.len();
        let aid = active.add(&p.end)?;
        debug_assert_eq!(aid, active_node.len());
        active_node.push(id);
        witness_rep[witness] = id;
        states.extend_from_slice(&p.end);
        nodes[near].children += 1;
        let dg = problem.goal_distance(&p.end);
        nodes.push(Node {
            saved: Some(p.saved),
            parent: near,
            edge: Some(p.edge),
            trajectory: p.trajectory,
            cost,
            children: 0,
            active_id: aid,
            pruned: false,
        });
        if dg <= problem.goal_tolerance {
            if solution.as_ref().is_none_or(|s| cost < s.cost) {
                solution = Some(chain(&nodes, &states, dim, id, problem));
                best_costs.push((run.started.elapsed().as_secs_f64(), iterations, cost));
                threshold_met = opts.cost_threshold.is_some_and(|t| cost <= t);
            }
        } else if solution.is_none() && dg < approx.0 {
            approx = (dg, id);
            approx_frozen = None;
        }
        // The old representative is dominated: inactive, and pruned while an inactive leaf.
        if old != NONE {
            let node = &mut nodes[old];
            if node.active_id != NONE {
                active.remove(node.active_id)?;
                node.active_id = NONE;
            }
            let mut x = old;
            while x != 0 && nodes[x].active_id == NONE && nodes[x].children == 0 && !nodes[x].pruned {
                if solution.is_none() && x == approx.1 && approx_frozen.is_none() {
                    approx_frozen = Some(chain(&nodes, &states, dim, x, problem));
                }
                let n = &mut nodes[x];
                n.pruned = true;
                n.saved = None;
                n.trajectory = vec![];
                let parent = n.parent;
                nodes[parent].children -= 1;
                x = parent;
            }
        }
    }

    let solved = solution.is_some();
    let path = match solution {
        Some(c) => c,
        None => approx_frozen.unwrap_or_else(|| chain(&nodes, &states, dim, approx.1, problem)),
    };
    let duration = path.edges.iter().map(|e| e.duration(opts.step)).sum();
    // The surviving tree, renumbered.
    let mut new_id = vec![NONE; nodes.len()];
    let mut kept = 0;
    for (i, n) in nodes.iter().enumerate() {
        if !n.pruned {
            new_id[i] = kept;
            kept += 1;
        }
    }
    let mut tree = KinoTree { dim, ..Default::default() };
    for (i, n) in nodes.iter_mut().enumerate() {
        if n.pruned {
            continue;
        }
        tree.states.extend_from_slice(&states[i * dim..(i + 1) * dim]);
        tree.parents.push(if n.parent == NONE { NONE } else { new_id[n.parent] });
        tree.edges.push(n.edge.take());
        tree.trajectories.push(std::mem::take(&mut n.trajectory));
    }
    Ok(KinoResult {
        solved,
        goal_distance: path.goal_distance,
        states: path.states,
        edges: path.edges,
        start_saved,
        trajectory: path.trajectory,
        duration,
        cost: if solved { path.cost } else { f64::INFINITY },
        threshold_met,
        best_costs,
        time: run.started.elapsed().as_secs_f64(),
        iterations,
        vertices: kept,
        propagations: run.propagations,
        sim_steps: run.sim_steps,
        checks: run.checks,
        tree,
        planner: KinoPlannerKind::Sst.name(),
        nn: active.name(),
    })
}
