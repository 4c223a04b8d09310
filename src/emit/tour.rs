//! A tour as a ground station flies it, shared by the mission formats ([`super::qgc`],
//! [`super::waypoints`]): the take-off over the base, then straight lines between waypoints.
//!
//! The waypoints ([`Stop`]s) are the planned samples of the tour's legs decimated by
//! [`super::decimate`] within [`tolerance_m`]; a leg's last sample is its node, with the node's
//! heading. Positions are converted by [`super::geodesy`]; altitudes are relative to the base
//! (home). This module also holds what every such format refuses: a mission without `origin`
//! (`emit::no_origin`), a non-finite number in the plan (`emit::non_finite`), a track mission
//! (`emit::qgc_track`) and a first waypoint not above the base (`emit::takeoff_altitude`).

use super::geodesy::{enu_to_geodetic, Geodetic};
use super::{decimate, mission_head, origin_of, EmitError};
use crate::ir::Mission;
use crate::plan::compile::{Plan, PlanNode, Tour};
use nalgebra::Vector3;

/// How far the straight lines between waypoints may stray from the planned samples: half the
/// smaller of the obstacle clearance (so they keep at least half of it) and the supervision's
/// position tolerance (so that flying them does not by itself trigger a re-plan).
pub fn tolerance_m(mission: &Mission) -> f64 {
    let position = mission.supervision.position_tolerance_m;
    let clearance = mission.obstacles.clearance_m;
    0.5 * if clearance > 0.0 {
        clearance.min(position)
    } else {
        position
    }
}

/// Compass yaw (degrees clockwise from north, in `[0, 360)`) of an ENU heading (radians
/// from east toward north).
pub fn compass_deg(heading_rad: f64) -> f64 {
    (90.0 - heading_rad.to_degrees()).rem_euclid(360.0)
}

/// A waypoint before it is an item: where, facing where, and what happens there.
pub struct Stop {
    pub position_m: Vector3<f64>,
    /// Geodetic position of `position_m`.
    pub geodetic: Geodetic,
    /// Height above the base, m (the ellipsoidal heights' difference).
    pub relative_m: f64,
    pub heading_rad: f64,
    /// The node reached here, if any.
    pub node: Option<usize>,
}

/// One tour ready to be written: where it takes off, to which altitude, and its waypoints.
pub struct Flight<'p> {
    /// The base of the tour.
    pub base: &'p PlanNode,
    /// The base's geodetic position (home).
    pub home: Geodetic,
    /// The take-off's altitude above the base: the first waypoint's, m.
    pub takeoff_m: f64,
    pub stops: Vec<Stop>,
}

/// The origin of a mission format, after the checks every such format makes (module doc).
pub fn origin_for(
    plan: &Plan,
    mission: &Mission,
    format: &'static str,
) -> Result<Geodetic, EmitError> {
    let origin = Geodetic::from(origin_of(mission, format)?);
    // The decimation would silently drop a NaN sample.
    super::json::check_finite(plan)?;
    if plan.reference.is_some() {
        return Err(EmitError::QgcTrack {
            format,
            span: mission_head(mission),
        });
    }
    Ok(origin)
}

/// Tour `number` (1-based) as a [`Flight`], or `emit::takeoff_altitude`.
pub fn flight<'p>(
    plan: &'p Plan,
    mission: &Mission,
    origin: &Geodetic,
    number: usize,
    tour: &Tour,
) -> Result<Flight<'p>, EmitError> {
    let base = &plan.nodes[tour.nodes[0]];
    let home = enu_to_geodetic(origin, &base.config.position_m);
    let stops = stops(plan, tour, tolerance_m(mission), origin, &home);
    // Judged in the local frame: on the ellipsoid, a point of the base's tangent plane is higher
    // than the base by d^2 / 2R (0.8 mm at 100 m), which is no altitude to take off to.
    let climb_m = stops
        .first()
        .map_or(0.0, |s| s.position_m.z - base.config.position_m.z);
    if climb_m <= 0.0 {
        return Err(EmitError::TakeoffAltitude {
            tour: number,
            altitude_m: climb_m,
            span: mission.base.span.into(),
        });
    }
    Ok(Flight {
        base,
        home,
        takeoff_m: stops.first().map_or(0.0, |s| s.relative_m),
        stops,
    })
}

fn stops(
    plan: &Plan,
    tour: &Tour,
    tolerance_m: f64,
    origin: &Geodetic,
    home: &Geodetic,
) -> Vec<Stop> {
    let mut out = Vec::new();
    for leg in &tour.legs {
        let s = &leg.trajectory.samples;
        let points: Vec<Vector3<f64>> = s.iter().map(|x| x.position_m).collect();
        let kept = decimate::simplify(&points, tolerance_m);
        // The first sample of a leg is where the previous one ended (or the base).
        for &i in kept.iter().skip(1) {
            let arrival = i + 1 == s.len();
            let geodetic = enu_to_geodetic(origin, &s[i].position_m);
            out.push(Stop {
                position_m: s[i].position_m,
                geodetic,
                relative_m: geodetic.height_m - home.height_m,
                heading_rad: if arrival {
                    plan.nodes[leg.to].config.heading_rad
                } else {
                    s[i].heading_rad
                },
                node: arrival.then_some(leg.to),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compass_yaw_of_enu_headings() {
        // East is 90 deg, north 0, west 270, south 180: exact up to one rounding of to_degrees.
        for (chi, yaw) in [
            (0.0, 90.0),
            (90.0, 0.0),
            (180.0, 270.0),
            (270.0, 180.0),
            (450.0, 0.0),
        ] {
            let got = compass_deg(f64::to_radians(chi));
            let d = (got - yaw).abs();
            assert!(d.min(360.0 - d) < 1e-9, "{chi} -> {got}");
        }
    }
}
