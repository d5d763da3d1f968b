//! Planners. **First part**: RRT-Connect (Kuffner & LaValle 2000) over any space, any
//! sampler and engine, any nearest-neighbour structure chosen by name, with a validity
//! callback and the straight-line motion validator. RRT, PRM, EST, RRT*, PRM*, Lazy PRM,
//! scenes and `cfree plan` come with the planning issue.

mod rrt_connect;
pub mod scenes;

pub use rrt_connect::{rrt_connect, RrtConnectParams, Solution};

#[cfg(test)]
mod tests;
