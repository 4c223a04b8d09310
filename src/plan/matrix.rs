//! The travel-time matrix of an inspection mission (thesis 3.3.4): the fast generator's
//! minimum time between every ordered pair of nodes (the base, then the inspection points),
//! obstacle-aware, in the forecast wind at a given mission time. Asymmetric: the time from q_i
//! to q_j depends on both configurations (position, heading, path angle, speed) and the wind.
//!
//! Computed in parallel (rayon, one task per row); each entry is independent, so the matrix is
//! the same whatever the thread count.

use super::geometric::{self, GeometricError};
use super::LegProblem;
use crate::ir::{Mission, Node};
use crate::wind::WindField;
use miette::Diagnostic;
use rayon::prelude::*;
use thiserror::Error;

/// Why the matrix could not be computed: the first pair (in row-major order) the fast
/// generator could not connect.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
#[error("no trajectory from `{from}` to `{to}`: {source}")]
#[diagnostic(
    code(plan::matrix::leg),
    help("the fast generator must connect every ordered pair of points; check the two points' configurations against the limits, the wind and the obstacles")
)]
pub struct MatrixError {
    pub from: String,
    pub to: String,
    #[source]
    #[diagnostic_source]
    pub source: GeometricError,
}

/// `t[i][j]`: the fast generator's time (s) from `nodes[i]` to `nodes[j]`, 0 on the diagonal.
/// The forecast wind is taken at mission time `start_s` (legs are planned with the wind of
/// their planned time; the matrix, computed before the tours exist, with the wind of the
/// mission's start).
pub fn travel_times(
    mission: &Mission,
    nodes: &[&Node],
    wind: &WindField,
    start_s: f64,
) -> Result<Vec<Vec<f64>>, MatrixError> {
    let rows: Vec<Result<Vec<f64>, MatrixError>> = nodes
        .par_iter()
        .enumerate()
        .map(|(i, from)| {
            nodes
                .iter()
                .enumerate()
                .map(|(j, to)| {
                    if i == j {
                        return Ok(0.0);
                    }
                    let problem = LegProblem {
                        from: from.config,
                        to: to.config,
                        limits: &mission.limits,
                        wind,
                        start_s,
                        obstacles: &mission.obstacles,
                    };
                    geometric::leg_time(&problem).map_err(|source| MatrixError {
                        from: from.name.clone(),
                        to: to.name.clone(),
                        source,
                    })
                })
                .collect()
        })
        .collect();
    rows.into_iter().collect()
}

/// The base followed by the mission's inspection points (or waypoints), the order of the
/// matrix's rows and columns.
pub fn mission_nodes(mission: &Mission) -> Vec<&Node> {
    let mut nodes = vec![&mission.base];
    match &mission.task {
        crate::ir::Task::Inspect(points) | crate::ir::Task::Waypoints(points) => {
            nodes.extend(points.iter())
        }
        crate::ir::Task::Track(_) => {}
    }
    nodes
}
