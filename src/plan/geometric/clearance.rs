//! The clearance check of a leg: on a grid four times finer than its samples (every sample is a
//! grid point), against every obstacle's clearance (+1e-7 m).

use super::timeline::{sample_step_s, Leg};
use super::Options;
use crate::plan::LegProblem;
use nalgebra::Vector3;

/// The index of the first obstacle whose clearance a grid point of `leg` violates (the grid of
/// the module documentation: four points per sampling step in each cell, every sample on it).
///
/// Not every grid point is evaluated: the distance to an obstacle is 1-Lipschitz in position,
/// and the position moves at most `L = (V + |W|) / cos(gamma)` per second of planar time (`V`
/// the cell's larger end speed, `gamma` the profile's steepest path angle), so a grid point
/// with slack `d - need` certifies the next `slack / (L h)` points clear (`h` the grid step):
/// the same answer as evaluating all of them, found by jumping ("sphere tracing" along the grid).
pub fn first_violation(problem: &LegProblem, leg: &Leg, options: &Options) -> Option<usize> {
    let obstacles = &problem.obstacles;
    if obstacles.items.is_empty() {
        return None;
    }
    // A margin far above the sampling's rounding, far below any clearance.
    let need = obstacles.clearance_m + 1e-7;
    // Least slack over the obstacles, or the first obstacle violated.
    let check = |p: &Vector3<f64>| -> Result<f64, usize> {
        let mut slack = f64::INFINITY;
        for (i, o) in obstacles.items.iter().enumerate() {
            let d = o.shape.distance(p) - need;
            if d < 0.0 {
                return Err(i);
            }
            slack = slack.min(d);
        }
        Ok(slack)
    };
    let step_s = sample_step_s(options.sample_step_s, leg);
    let profile = leg.profile();
    let gamma_max = profile
        .gamma0_rad
        .abs()
        .max(profile.plateau_rad.abs())
        .max(profile.gammaf_rad.abs());
    let cos_gamma = gamma_max.cos();
    let wind = leg.wind_mps.norm();
    let mut hit = None;
    let mut end = None;
    leg.for_each_cell(|cell, dt| {
        let n = 4.0 * (cell.tau_s / step_s).ceil().clamp(1.0, 1e7);
        let h = cell.tau_s / n;
        let v_end = cell.start[3] + cell.piece.accel_mps2 * cell.tau_s;
        // The bound on the motion per second of planar time, with 1e-9 relative to spare for
        // the rounding of the positions (~1e-12 m) against the certified distances.
        let lipschitz = (cell.start[3].max(v_end) + wind) / cos_gamma * (1.0 + 1e-9) + 1e-12;
        let mut i = 0.0;
        while i < n {
            let tau = h * i;
            let t = cell.t0_s + leg.cell_time(cell, tau);
            match check(&leg.sample(cell, tau, t, 0.0).position_m) {
                Err(o) => {
                    hit = Some(o);
                    return false;
                }
                Ok(slack) => {
                    // Points i + 1 ..= i + skip are at least `slack - skip h L >= 0` clear.
                    let skip = if lipschitz.is_finite() && h > 0.0 {
                        (slack / (lipschitz * h)).floor().min(1e7)
                    } else {
                        0.0
                    };
                    i += skip.max(0.0) + 1.0;
                }
            }
        }
        end = Some((*cell, cell.t0_s + dt));
        true
    });
    if hit.is_none() {
        if let Some((cell, t)) = end {
            hit = check(&leg.sample(&cell, cell.tau_s, t, 0.0).position_m).err();
        }
    }
    hit
}
