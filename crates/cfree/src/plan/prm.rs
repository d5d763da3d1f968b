//! Roadmap planners: PRM, PRM* and Lazy PRM, over one reusable [`Roadmap`].
//!
//! - **PRM** (Kavraki, Švestka, Latombe & Overmars 1996): sample valid milestones, connect
//!   each to its k nearest (default 10, OMPL's) or to those within `radius`, skipping
//!   neighbours already in its connected component (the classic filter: the roadmap stays a
//!   forest of shortcuts-to-be, and the cost per milestone stays low); stop as soon as the
//!   start and the goal share a component, then A* on the roadmap.
//! - **PRM*** (Karaman & Frazzoli 2011): connect to k = ⌈e (1 + 1/d) ln n⌉ nearest, all
//!   of them (no component filter), until the time or iteration limit; the shortest path.
//! - **Lazy PRM** (Bohlin & Kavraki 2000): edges are not checked when added; when start and
//!   goal share a component, the A* path's edges are validated, the invalid ones removed
//!   and the search repeated; the verdicts are kept. Milestones *are* checked when sampled
//!   (one state check each, unlike OMPL's `LazyPRM`): in a narrow passage thousands of
//!   unchecked milestones inside the wall would otherwise cost one A* search each.
//!
//! Goals: every exact goal state is a milestone; a goal region's sampler gives a first goal
//! milestone before the search and one more each iteration up to its `max_samples` (OMPL's
//! PRM draws goal samples as it grows, up to `maxSampleCount`); milestones in the goal region
//! are goals. Milestones come from the valid-state sampler when the options name one.
//!
//! The roadmap is kept: [`Roadmap::solve`] answers further queries on the same world by
//! adding their start and goal and growing it only as much as needed.
//! Cost per milestone: one validity check (not Lazy), one k-nearest query, ≤ k motion checks.
//!
//! PRM* searches for the cheapest path under [`super::PlanOptions::objective`] (edge costs
//! computed on demand and cached for the query; path length uses the stored edge lengths),
//! each time the roadmap has grown by half since the last search once start and goal
//! share a component (total search cost within a constant of the last search's), records
//! every improvement, and stops when the best cost meets
//! [`super::PlanOptions::cost_threshold`]. PRM and Lazy PRM stop at their first path
//! (shortest in length), whatever the objective.

use super::ctx::Ctx;
use super::goal::{GoalRegion, FIRST_GOAL_TRIES};
use super::graph::{Components, Graph};
use super::warm::{Warm, WarmRoadmap};
use super::{finish, Outcome, PlanOptions, PlanResult, Planner, PlannerData, PlannerKind, Problem};
use crate::local::Known;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors, NnKind};
use crate::space::Space;
use crate::{Error, Result};
use std::collections::HashSet;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flavour {
    Prm,
    Star,
    Lazy,
}

impl Flavour {
    fn of(kind: PlannerKind) -> Result<Self> {
        Ok(match kind {
            PlannerKind::Prm => Flavour::Prm,
            PlannerKind::PrmStar => Flavour::Star,
            PlannerKind::LazyPrm => Flavour::Lazy,
            _ => {
                return Err(Error::UnknownName {
                    what: "roadmap planner".into(),
                    name: kind.name().into(),
                    expected: "prm, prmstar, lazyprm".into(),
                })
            }
        })
    }

    fn kind(self) -> PlannerKind {
        match self {
            Flavour::Prm => PlannerKind::Prm,
            Flavour::Star => PlannerKind::PrmStar,
            Flavour::Lazy => PlannerKind::LazyPrm,
        }
    }
}

/// A roadmap kept across queries (same space, same obstacles).
pub struct Roadmap<S: Space + Clone> {
    space: S,
    flavour: Flavour,
    nn: AnyNearestNeighbors<S>,
    graph: Graph,
    comps: Components,
    /// Lazy PRM's edges not yet validated (key: the smaller id first).
    unchecked: HashSet<(usize, usize)>,
    queries: u64,
    drawn: u64,
    /// PRM*'s edge costs under a non-length objective, for the current query.
    edge_costs: std::collections::HashMap<(usize, usize), f64>,
}

impl<S: Space + Clone> Roadmap<S> {
    /// An empty roadmap for the planner `opts.planner` (`prm`, `prmstar` or `lazyprm`).
    pub fn new(space: S, opts: &PlanOptions) -> Result<Self> {
        Ok(Self::with_flavour(space, Flavour::of(opts.planner)?, opts.nn))
    }

    fn with_flavour(space: S, flavour: Flavour, nn: NnKind) -> Self {
        let nn = AnyNearestNeighbors::from_kind(nn, space.clone());
        Roadmap {
            space,
            flavour,
            nn,
            graph: Graph::default(),
            comps: Components::default(),
            unchecked: HashSet::new(),
            queries: 0,
            drawn: 0,
            edge_costs: Default::default(),
        }
    }

    /// Number of milestones.
    pub fn len(&self) -> usize {
        self.nn.len()
    }

    /// Whether the roadmap has no milestones.
    pub fn is_empty(&self) -> bool {
        self.nn.is_empty()
    }

    /// The milestones and edges.
    pub fn data(&self) -> PlannerData {
        let mut vertices = vec![];
        for id in 0..self.len() {
            vertices.extend_from_slice(self.nn.point(id).expect("milestones are kept"));
        }
        PlannerData { vertices, edges: self.graph.edges() }
    }

    /// Answers one query, growing the roadmap as needed; statistics count this query only
    /// (`vertices` is the whole roadmap). Discrete validation only: options asking for
    /// [`super::Validation::Certified`] are an error naming `validation` (use
    /// [`Roadmap::solve_with_clearance`]).
    pub fn solve<V: FnMut(&[f64]) -> bool>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        opts: &PlanOptions,
    ) -> Result<PlanResult> {
        self.answer(problem, is_valid, None, opts)
    }

    /// [`Roadmap::solve`] with a clearance query: with [`super::Validation::Certified`] the
    /// edges this query adds, and the returned path, are proven free (edges kept from earlier
    /// queries were validated the way those queries asked).
    pub fn solve_with_clearance<'c, V: FnMut(&[f64]) -> bool>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        clearance: impl crate::local::Clearance + 'c,
        opts: &'c PlanOptions,
    ) -> Result<PlanResult> {
        self.answer(problem, is_valid, Some(Box::new(clearance)), opts)
    }

    fn answer<'c, V: FnMut(&[f64]) -> bool>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        clearance: Option<Box<dyn crate::local::Clearance + 'c>>,
        opts: &'c PlanOptions,
    ) -> Result<PlanResult> {
        let certified = opts.validation == super::Validation::Certified;
        if certified && clearance.is_none() {
            return Err(crate::Error::invalid(
                "validation",
                "certified",
                "needs a clearance query (Roadmap::solve_with_clearance); a boolean checker can only be validated discretely",
            ));
        }
        let mut o = opts.clone();
        o.planner = self.flavour.kind();
        let mut ctx = Ctx::resume(problem, is_valid, &o, self.queries, self.drawn)?;
        match (certified, clearance) {
            (true, Some(c)) => {
                ctx.cert = Some((crate::local::CertifiedValidator::new(problem.space.clone()), c))
            }
            (false, Some(c)) if opts.objective.needs_clearance() => ctx.objective_clearance = Some(c),
            _ => {}
        }
        ctx.check_objective()?;
        self.edge_costs.clear();
        self.queries += 1;
        let out = self.query(&mut ctx, problem);
        self.drawn += ctx.drawn;
        let out = out?;
        finish::finish(ctx, problem, out)
    }

    fn k_for(&self, opts: &PlanOptions) -> usize {
        match self.flavour {
            Flavour::Star => {
                let d = self.space.dim() as f64;
                let n = (self.len() + 1) as f64;
                ((std::f64::consts::E * (1.0 + 1.0 / d)) * n.ln()).ceil().max(1.0) as usize
            }
            _ if opts.k > 0 => opts.k,
            _ => 10,
        }
    }

    /// Whether the edge a – b is valid in both directions it may be travelled (one check
    /// for symmetric spaces). Both ends are milestones, valid already: only the interior is
    /// checked.
    fn edge_valid<V: FnMut(&[f64]) -> bool>(&self, ctx: &mut Ctx<'_, S, V>, a: &[f64], b: &[f64]) -> bool {
        ctx.motion_known(a, b, Known::Both)
            && (self.space.is_symmetric() || ctx.motion_known(b, a, Known::Both))
    }

    /// Adds a milestone (checked by the caller) and connects it.
    fn add_milestone<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        q: &[f64],
    ) -> Result<usize> {
        ctx.nn_queries += 1;
        let nbrs = if ctx.opts.radius > 0.0 && self.flavour != Flavour::Star {
            self.nn.within_radius(q, ctx.opts.radius)?
        } else {
            self.nn.k_nearest(q, self.k_for(ctx.opts))?
        };
        let id = self.nn.add(q)?;
        self.graph.add_vertex();
        self.comps.push();
        for nb in nbrs {
            if self.flavour == Flavour::Prm && self.comps.same(id, nb.id) {
                continue;
            }
            let w = self.space.distance(self.nn.point(nb.id).expect("kept"), q);
            let ok = match self.flavour {
                Flavour::Lazy => {
                    self.unchecked.insert(key(id, nb.id));
                    true
                }
                _ => {
                    let p = self.nn.point(nb.id).expect("kept").to_vec();
                    self.edge_valid(ctx, &p, q)
                }
            };
            if ok {
                self.graph.add_edge(id, nb.id, w);
                self.comps.union(id, nb.id);
            }
        }
        Ok(id)
    }

    fn query<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
    ) -> Result<Outcome> {
        // A start already in the roadmap (the same query continued) is not added twice.
        let s = match self.milestone_at(&problem.start)? {
            Some(v) => v,
            None => self.add_milestone(ctx, &problem.start)?,
        };
        let mut goals: Vec<usize> = (0..self.len()).filter(|&v| problem.in_goal(self.point(v))).collect();
        let exact = problem.goal_tolerance == 0.0 && !matches!(problem.goal_region, GoalRegion::Predicate(_));
        if exact {
            for g in ctx.goal_states.clone() {
                if !goals.iter().any(|&v| self.point(v) == g.as_slice()) {
                    goals.push(self.add_milestone(ctx, &g)?);
                }
            }
        }
        let d = self.space.dim();
        let mut q = vec![0.0; d];
        let max_goal_samples = match &problem.goal_region {
            GoalRegion::Predicate(p) if p.sampler.is_some() => p.max_samples.max(1),
            _ => 0,
        };
        if max_goal_samples > 0 && (0..FIRST_GOAL_TRIES).any(|_| ctx.new_goal_sample(problem, &mut q)) {
            goals.push(self.add_milestone(ctx, &q)?);
        }
        let mut next_lazy_search = 0usize;
        let mut next_star_search = 0usize;
        let mut best_cost = f64::INFINITY;
        let mut path = None;
        loop {
            let connected = goals.iter().any(|&g| self.comps.same(s, g));
            match self.flavour {
                Flavour::Star if connected && self.len() >= next_star_search => {
                    next_star_search = self.len() + self.len() / 2 + 1;
                    if let Some(p) = self.cheapest(ctx, problem, s, &goals) {
                        let pts: Vec<Vec<f64>> = p.iter().map(|&v| self.point(v).to_vec()).collect();
                        let c = ctx.path_cost(&pts);
                        if c < best_cost {
                            best_cost = c;
                            path = Some(p);
                            if ctx.improved_with(c, || pts.clone()) {
                                break;
                            }
                        }
                    }
                }
                Flavour::Prm if connected => {
                    path = self.shortest(problem, s, &goals);
                    break;
                }
                Flavour::Lazy if connected && self.len() >= next_lazy_search => {
                    path = self.lazy_search(ctx, problem, s, &goals)?;
                    if path.is_some() {
                        break;
                    }
                    next_lazy_search = self.len() + self.len() / 2 + 1;
                }
                _ => {}
            }
            if !ctx.room_for(self.len()) || !ctx.next_iteration() {
                break;
            }
            if ctx.goal_samples < max_goal_samples && ctx.new_goal_sample(problem, &mut q) {
                goals.push(self.add_milestone(ctx, &q)?);
            }
            if !ctx.sample_valid(0, &mut q) {
                continue;
            }
            let id = self.add_milestone(ctx, &q)?;
            if problem.in_goal(&q) {
                goals.push(id);
            }
        }
        if self.flavour == Flavour::Star && !ctx.opts.objective.satisfies(best_cost, ctx.opts.cost_threshold)
        {
            if let Some(p) = self.cheapest(ctx, problem, s, &goals) {
                let pts: Vec<Vec<f64>> = p.iter().map(|&v| self.point(v).to_vec()).collect();
                let c = ctx.path_cost(&pts);
                if c < best_cost {
                    ctx.improved(c);
                }
                path = Some(p);
            }
        }
        Ok(Outcome {
            path: path.map(|p| p.into_iter().map(|v| self.point(v).to_vec()).collect()),
            data: self.data(),
            nn: self.nn.name(),
        })
    }

    /// The milestone exactly at `q`, if any.
    fn milestone_at(&self, q: &[f64]) -> Result<Option<usize>> {
        Ok(self.nn.nearest(q)?.filter(|nb| self.point(nb.id) == q).map(|nb| nb.id))
    }

    fn point(&self, v: usize) -> &[f64] {
        self.nn.point(v).expect("milestones are kept")
    }

    fn shortest(&self, problem: &Problem<S>, s: usize, goals: &[usize]) -> Option<Vec<usize>> {
        let h = |v: usize| {
            let exact =
                problem.goal_tolerance == 0.0 && !matches!(problem.goal_region, GoalRegion::Predicate(_));
            if exact && self.space.is_symmetric() {
                problem.goal_distance(self.point(v)).unwrap_or(0.0)
            } else {
                0.0
            }
        };
        self.graph.astar(s, |v| goals.contains(&v), h)
    }

    /// The cheapest path under the objective (PRM*): [`Roadmap::shortest`] for path
    /// length, else A* over the objective's edge costs (cached) and heuristic.
    fn cheapest<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        s: usize,
        goals: &[usize],
    ) -> Option<Vec<usize>> {
        let obj = ctx.opts.objective.clone();
        if obj.is_length() {
            return self.shortest(problem, s, goals);
        }
        let (graph, nn, cache, space) = (&self.graph, &self.nn, &mut self.edge_costs, &self.space);
        let point = |v: usize| nn.point(v).expect("milestones are kept");
        let h = |v: usize| {
            if problem.goal_tolerance == 0.0 && space.is_symmetric() {
                obj.heuristic(space, point(v), &problem.goal)
            } else {
                obj.identity()
            }
        };
        let edge = |u: usize, v: usize, _w: f64| {
            *cache.entry(key(u, v)).or_insert_with(|| ctx.motion_cost(point(u), point(v)))
        };
        graph.astar_with(s, |v| goals.contains(&v), h, edge, |a, b| obj.combine(a, b), obj.identity())
    }

    fn lazy_search<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        s: usize,
        goals: &[usize],
    ) -> Result<Option<Vec<usize>>> {
        // Each round validates all the candidate path's unchecked edges and drops every
        // invalid one found, so one A* search removes many obstacles' worth of roadmap at
        // once (milestones are checked when sampled).
        while let Some(p) = self.shortest(problem, s, goals) {
            if ctx.out_of_time() {
                return Ok(None);
            }
            let mut clean = true;
            for w in p.windows(2) {
                if self.unchecked.remove(&key(w[0], w[1])) {
                    let (a, b) = (self.point(w[0]).to_vec(), self.point(w[1]).to_vec());
                    if !self.edge_valid(ctx, &a, &b) {
                        self.graph.remove_edge(w[0], w[1]);
                        clean = false;
                    }
                }
            }
            if clean {
                return Ok(Some(p));
            }
        }
        Ok(None)
    }
}

fn key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>, flavour: Flavour) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let mut rm = match ctx.warm.take() {
        Some(Warm::Roadmap(w)) if w.kind == flavour.kind() => Roadmap {
            nn: w.nn,
            graph: w.graph,
            comps: w.comps,
            unchecked: w.unchecked,
            ..Roadmap::with_flavour(problem.space.clone(), flavour, ctx.opts.nn)
        },
        _ => Roadmap::with_flavour(problem.space.clone(), flavour, ctx.opts.nn),
    };
    rm.edge_costs.clear();
    let out = rm.query(ctx, problem);
    if ctx.retain {
        let Roadmap { nn, graph, comps, unchecked, .. } = rm;
        let kind = flavour.kind();
        ctx.retained = Some(Warm::Roadmap(Box::new(WarmRoadmap { kind, nn, graph, comps, unchecked })));
    }
    out
}

/// One [`Planner`] per flavour of the roadmap, registered as `prm`, `lazyprm` and `prmstar`.
macro_rules! roadmap_planner {
    ($($P:ident => $flavour:expr),+) => {$(
        #[doc = concat!("The roadmap planner of flavour `", stringify!($flavour), "`.")]
        pub(crate) struct $P;

        impl Planner for $P {
            const GOAL_REGIONS: bool = true;
            const VALID_SAMPLER: bool = true;
            const RESUMES: bool = true;

            const OPTIMIZES: bool = $flavour as u8 == Flavour::Star as u8;

            fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
            where
                S: Space + Clone,
                V: FnMut(&[f64]) -> bool,
            {
                solve(ctx, problem, $flavour)
            }
        }
    )+};
}

roadmap_planner!(Prm => Flavour::Prm, LazyPrm => Flavour::Lazy, PrmStar => Flavour::Star);
