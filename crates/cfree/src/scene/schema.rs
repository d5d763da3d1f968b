//! The TOML schema of a scene file, as serde reads it: one struct per table, unknown fields
//! refused (a typo is an error, not a silent default). Nothing here checks values; that is
//! `build.rs`'s job, except the names of the planner's choices, parsed here into their
//! kinds. Cost: one TOML parse.

use super::bad;
use crate::nn::NnKind;
use crate::sample::{EngineKind, SamplerKind};
use crate::{Error, Result};
use serde::Deserialize;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileScene {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) space: FileSpace,
    #[serde(default)]
    pub(super) robot: Vec<FileShape>,
    #[serde(default)]
    pub(super) obstacles: Vec<FileShape>,
    pub(super) query: FileQuery,
    pub(super) planner: Option<FilePlanner>,
    pub(super) system: Option<FileSystem>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct FileSystem {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) speed: Option<Vec<f64>>,
    pub(super) turn_rate: Option<f64>,
    pub(super) max_steer: Option<f64>,
    pub(super) wheelbase: Option<f64>,
    pub(super) max_speed: Option<f64>,
    pub(super) max_accel: Option<f64>,
    pub(super) max_steer_rate: Option<f64>,
    pub(super) integrator: Option<String>,
    pub(super) h: Option<f64>,
    pub(super) step: Option<f64>,
    pub(super) min_steps: Option<usize>,
    pub(super) max_steps: Option<usize>,
    pub(super) controls: Option<usize>,
    pub(super) contact_tolerance: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileSpace {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) weights: Option<Vec<f64>>,
    pub(super) radius: Option<f64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct FileShape {
    pub(super) shape: String,
    pub(super) half_extents: Option<Vec<f64>>,
    pub(super) min: Option<Vec<f64>>,
    pub(super) max: Option<Vec<f64>>,
    pub(super) radius: Option<f64>,
    pub(super) half_height: Option<f64>,
    pub(super) vertices: Option<Vec<Vec<f64>>>,
    pub(super) position: Option<Vec<f64>>,
    pub(super) angle: Option<f64>,
    pub(super) quaternion: Option<Vec<f64>>,
    pub(super) file: Option<String>,
    pub(super) scale: Option<f64>,
    pub(super) solid: Option<bool>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileQuery {
    pub(super) start: Vec<f64>,
    /// One goal state, or a list of goal states (any reached ends the search).
    pub(super) goal: Option<toml::Value>,
    /// Several goal states (the same as a list under `goal`).
    pub(super) goals: Option<toml::Value>,
    pub(super) goal_tolerance: Option<f64>,
    pub(super) goal_coords: Option<Vec<usize>>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct FilePlanner {
    pub(super) name: Option<String>,
    pub(super) sampler: Option<String>,
    pub(super) rng: Option<String>,
    pub(super) nn: Option<String>,
    pub(super) seed: Option<u64>,
    pub(super) deterministic: Option<bool>,
    pub(super) time_limit: Option<f64>,
    pub(super) max_iterations: Option<usize>,
    pub(super) range: Option<f64>,
    pub(super) goal_bias: Option<f64>,
    pub(super) resolution: Option<f64>,
    pub(super) k: Option<usize>,
    pub(super) radius: Option<f64>,
    pub(super) simplify: Option<bool>,
    pub(super) validation: Option<String>,
    pub(super) objective: Option<String>,
    pub(super) cost_threshold: Option<f64>,
    pub(super) selection_radius: Option<f64>,
    pub(super) pruning_radius: Option<f64>,
    pub(super) valid_sampler: Option<String>,
    pub(super) samples: Option<usize>,
}

impl FileQuery {
    /// The goal states `goal` or `goals` gives (at least one), each error naming the field.
    pub(super) fn goal_states(&self, origin: &str) -> Result<Vec<Vec<f64>>> {
        let (field, v) = match (&self.goal, &self.goals) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    origin,
                    "query.goals",
                    "given with query.goal",
                    "give goal or goals, not both",
                ))
            }
            (Some(v), None) => ("query.goal", v),
            (None, Some(v)) => ("query.goals", v),
            (None, None) => {
                return Err(bad(
                    origin,
                    "query.goal",
                    "missing",
                    "give goal = [..] (a state) or goals = [[..], [..]] (several goal states)",
                ))
            }
        };
        let number = |x: &toml::Value| match x {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let state = |v: &toml::Value| -> Option<Vec<f64>> { v.as_array()?.iter().map(number).collect() };
        let why = "a state [x, ..] or a list of states [[x, ..], [x, ..]] of numbers";
        let list = v.as_array().ok_or_else(|| bad(origin, field, v, why))?;
        if field == "query.goal" && list.iter().all(|x| number(x).is_some()) {
            return Ok(vec![list.iter().filter_map(number).collect()]);
        }
        if list.is_empty() {
            return Err(bad(origin, field, v, "needs at least one goal state"));
        }
        list.iter()
            .enumerate()
            .map(|(i, s)| state(s).ok_or_else(|| bad(origin, &format!("{field}[{i}]"), s, why)))
            .collect()
    }
}

/// The choices a `[planner]` table names, parsed (each error names the file and the field).
pub(super) struct PlannerNames {
    pub(super) sampler: Option<SamplerKind>,
    pub(super) rng: Option<EngineKind>,
    pub(super) nn: Option<NnKind>,
}

impl FilePlanner {
    pub(super) fn names(&self, origin: &str) -> Result<PlannerNames> {
        fn parse<T: std::str::FromStr<Err = Error>>(
            origin: &str,
            field: &str,
            v: &Option<String>,
        ) -> Result<Option<T>> {
            v.as_deref()
                .map(|name| {
                    name.parse()
                        .map_err(|e: Error| bad(origin, &format!("planner.{field}"), name, &e.to_string()))
                })
                .transpose()
        }
        Ok(PlannerNames {
            sampler: parse(origin, "sampler", &self.sampler)?,
            rng: parse(origin, "rng", &self.rng)?,
            nn: parse(origin, "nn", &self.nn)?,
        })
    }
}

/// An arm scene (`[robot] urdf = ...`, see `arm.rs`): the robot from files, obstacles as
/// shapes and/or a MotionBenchMaker scene, the query as joint vectors or a request.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileArmScene {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) robot: FileArmRobot,
    pub(super) world: Option<FileArmWorld>,
    #[serde(default)]
    pub(super) obstacles: Vec<FileShape>,
    pub(super) query: FileArmQuery,
    pub(super) planner: Option<FilePlanner>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileArmRobot {
    pub(super) urdf: String,
    pub(super) srdf: Option<String>,
    pub(super) spheres: Option<String>,
    /// An SRDF group name, `"base->tip"`, or a list of joint names.
    pub(super) group: Option<toml::Value>,
    /// Values of joints outside the group (fingers).
    #[serde(default)]
    pub(super) held: std::collections::BTreeMap<String, f64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct FileArmWorld {
    pub(super) mbm_scene: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct FileArmQuery {
    pub(super) start: Option<Vec<f64>>,
    pub(super) goal: Option<toml::Value>,
    pub(super) goals: Option<toml::Value>,
    pub(super) mbm_request: Option<String>,
}

impl FileArmQuery {
    /// The goal states as [`FileQuery::goal_states`] reads them.
    pub(super) fn goal_states(&self, origin: &str) -> Result<Vec<Vec<f64>>> {
        FileQuery {
            start: vec![],
            goal: self.goal.clone(),
            goals: self.goals.clone(),
            goal_tolerance: None,
            goal_coords: None,
        }
        .goal_states(origin)
    }
}
