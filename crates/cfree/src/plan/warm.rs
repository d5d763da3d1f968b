//! A planner's retained search, as it passes between a [`super::Session`] and the planner
//! (through `Ctx::warm` in, `Ctx::retained` out): trees as their nearest-neighbour
//! structures and parent arrays, a roadmap as its milestones, edges and components. Plain
//! data, moved (never copied) between solves.

use super::graph::{Components, Graph};
use super::PlannerKind;
use crate::nn::AnyNearestNeighbors;
use crate::space::Space;
use std::collections::HashSet;

/// A tree planner's retained search: its trees (nodes, parents), per-node numbers it keeps
/// (RRT*'s costs, EST's neighbour counts), whose turn it is (RRT-Connect).
pub(crate) struct WarmTrees<S: Space + Clone> {
    pub trees: Vec<(AnyNearestNeighbors<S>, Vec<usize>)>,
    pub aux: Vec<Vec<f64>>,
    pub turn: usize,
}

/// A roadmap planner's retained roadmap.
pub(crate) struct WarmRoadmap<S: Space + Clone> {
    pub kind: PlannerKind,
    pub nn: AnyNearestNeighbors<S>,
    pub graph: Graph,
    pub comps: Components,
    pub unchecked: HashSet<(usize, usize)>,
}

/// A planner's retained search.
pub(crate) enum Warm<S: Space + Clone> {
    Trees(WarmTrees<S>),
    Roadmap(Box<WarmRoadmap<S>>),
}
