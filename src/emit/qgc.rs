//! QGroundControl `.plan` files (QGroundControl developer guide, "Plan File Format"), one per
//! tour: `fileType: "Plan"`, `version: 1`, the `mission` (version 2) with its `items`, an
//! empty `geoFence` and `rallyPoints`.
//!
//! Items of a tour, all `SimpleItem`s numbered from 1 (`doJumpId`), `autoContinue: true`:
//! 1. `MAV_CMD_NAV_TAKEOFF` (22) over the base, climbing to the first waypoint's altitude;
//! 2. `MAV_CMD_NAV_WAYPOINT` (16) at each kept sample of the legs: the planned trajectory
//!    decimated ([`super::decimate`]) so that the straight lines between waypoints stay within
//!    [`tolerance_m`] of the planned samples; the heading of the sample is the waypoint's yaw;
//! 3. at an inspection point with a dwell, its waypoint and then `MAV_CMD_NAV_LOITER_TIME` (19)
//!    for the dwell (the waypoint carries the point's heading, which the loiter keeps);
//! 4. a tour that ends at the base (inspection missions) ends with
//!    `MAV_CMD_NAV_RETURN_TO_LAUNCH` (20) in place of the base's waypoint; a waypoint mission
//!    ends at its last waypoint (its plan has no return).
//!
//! Positions: local ENU -> WGS-84 ([`super::geodesy`]); frame `MAV_FRAME_GLOBAL_RELATIVE_ALT`
//! (3), altitude relative to the base (home), which is `plannedHomePosition` (its altitude is
//! the base's height in the origin's altitude reference); `AltitudeMode` 1 (relative),
//! `AMSLAltAboveTerrain` the item's altitude in that reference. The return to launch has no
//! position (`MAV_FRAME_MISSION`, 2, all parameters 0).

use super::geodesy::{enu_to_geodetic, Geodetic};
use super::json::{pretty, Real};
use super::{decimate, mission_head, origin_of, EmitError};
use crate::ir::{Mission, VehicleKind};
use crate::plan::compile::{NodeRole, Plan, Tour};
use nalgebra::Vector3;
use serde::Serialize;

const MAV_CMD_NAV_WAYPOINT: u16 = 16;
const MAV_CMD_NAV_LOITER_TIME: u16 = 19;
const MAV_CMD_NAV_RETURN_TO_LAUNCH: u16 = 20;
const MAV_CMD_NAV_TAKEOFF: u16 = 22;
const MAV_FRAME_MISSION: u8 = 2;
const MAV_FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;
/// QGroundControl's `AltitudeModeRelative`.
const ALTITUDE_MODE_RELATIVE: u8 = 1;
/// `MAV_AUTOPILOT_PX4`: PX4 flies both multirotors and airships (`MAV_TYPE_AIRSHIP`).
const MAV_AUTOPILOT_PX4: u8 = 12;
const MAV_TYPE_QUADROTOR: u8 = 2;
const MAV_TYPE_AIRSHIP: u8 = 7;

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct PlanFile {
    file_type: &'static str,
    geo_fence: GeoFence,
    ground_station: &'static str,
    mission: QgcMission,
    rally_points: RallyPoints,
    version: u8,
}

#[derive(Serialize)]
struct GeoFence {
    circles: [(); 0],
    polygons: [(); 0],
    version: u8,
}

#[derive(Serialize)]
struct RallyPoints {
    points: [(); 0],
    version: u8,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct QgcMission {
    cruise_speed: Real,
    firmware_type: u8,
    global_plan_altitude_mode: u8,
    hover_speed: Real,
    items: Vec<Item>,
    /// Latitude (deg), longitude (deg), altitude (m).
    planned_home_position: [Real; 3],
    vehicle_type: u8,
    version: u8,
}

#[derive(Serialize)]
struct Item {
    #[serde(flatten)]
    altitude: Option<Altitude>,
    #[serde(rename = "autoContinue")]
    auto_continue: bool,
    command: u16,
    #[serde(rename = "doJumpId")]
    do_jump_id: usize,
    frame: u8,
    params: [Real; 7],
    #[serde(rename = "type")]
    kind: &'static str,
}

/// QGroundControl reads these three together or not at all.
#[derive(Serialize)]
struct Altitude {
    #[serde(rename = "AMSLAltAboveTerrain")]
    amsl: Real,
    #[serde(rename = "Altitude")]
    relative: Real,
    #[serde(rename = "AltitudeMode")]
    mode: u8,
}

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
fn compass_deg(heading_rad: f64) -> f64 {
    (90.0 - heading_rad.to_degrees()).rem_euclid(360.0)
}

/// One `.plan` text per tour, in tour order.
pub fn plan_qgc(plan: &Plan, mission: &Mission) -> Result<Vec<String>, EmitError> {
    let origin = Geodetic::from(origin_of(mission, "qgc")?);
    // The decimation would silently drop a NaN sample.
    super::json::check_finite(plan)?;
    if plan.reference.is_some() {
        return Err(EmitError::QgcTrack {
            span: mission_head(mission),
        });
    }
    plan.tours
        .iter()
        .enumerate()
        .map(|(k, tour)| pretty(&tour_file(plan, mission, &origin, k + 1, tour)?))
        .collect()
}

/// A waypoint before it is an item: where, facing where, and what happens there.
struct Stop {
    position_m: Vector3<f64>,
    heading_rad: f64,
    /// The node reached here, if any.
    node: Option<usize>,
}

fn stops(plan: &Plan, tour: &Tour, tolerance_m: f64) -> Vec<Stop> {
    let mut out = Vec::new();
    for leg in &tour.legs {
        let s = &leg.trajectory.samples;
        let points: Vec<Vector3<f64>> = s.iter().map(|x| x.position_m).collect();
        let kept = decimate::simplify(&points, tolerance_m);
        // The first sample of a leg is where the previous one ended (or the base).
        for &i in kept.iter().skip(1) {
            let arrival = i + 1 == s.len();
            out.push(Stop {
                position_m: s[i].position_m,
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

fn tour_file(
    plan: &Plan,
    mission: &Mission,
    origin: &Geodetic,
    number: usize,
    tour: &Tour,
) -> Result<PlanFile, EmitError> {
    let base = &plan.nodes[tour.nodes[0]];
    let home = enu_to_geodetic(origin, &base.config.position_m);
    let stops = stops(plan, tour, tolerance_m(mission));
    let place = |p: &Vector3<f64>| {
        let g = enu_to_geodetic(origin, p);
        (g, g.height_m - home.height_m)
    };
    // Judged in the local frame: on the ellipsoid, a point of the base's tangent plane is higher
    // than the base by d^2 / 2R (0.8 mm at 100 m), which is no altitude to take off to.
    let climb_m = stops
        .first()
        .map_or(0.0, |s| s.position_m.z - base.config.position_m.z);
    let first_altitude = stops.first().map_or(0.0, |s| place(&s.position_m).1);
    if climb_m <= 0.0 {
        return Err(EmitError::TakeoffAltitude {
            tour: number,
            altitude_m: climb_m,
            span: mission.base.span.into(),
        });
    }
    let mut items = Vec::new();
    let mut push = |command: u16, frame: u8, params: [f64; 7], altitude: Option<(f64, f64)>| {
        items.push(Item {
            altitude: altitude.map(|(amsl, relative)| Altitude {
                amsl: Real(amsl),
                relative: Real(relative),
                mode: ALTITUDE_MODE_RELATIVE,
            }),
            auto_continue: true,
            command,
            do_jump_id: items.len() + 1,
            frame,
            params: params.map(Real),
            kind: "SimpleItem",
        });
    };
    let at = |g: &Geodetic, relative: f64| (g.lat_deg(), g.lon_deg(), relative);
    let (lat, lon, _) = at(&home, 0.0);
    push(
        MAV_CMD_NAV_TAKEOFF,
        MAV_FRAME_GLOBAL_RELATIVE_ALT,
        [
            0.0,
            0.0,
            0.0,
            compass_deg(base.config.heading_rad),
            lat,
            lon,
            first_altitude,
        ],
        Some((home.height_m + first_altitude, first_altitude)),
    );
    for stop in &stops {
        let node = stop.node.map(|i| &plan.nodes[i]);
        if node.is_some_and(|n| n.role == NodeRole::Base) {
            push(
                MAV_CMD_NAV_RETURN_TO_LAUNCH,
                MAV_FRAME_MISSION,
                [0.0; 7],
                None,
            );
            continue;
        }
        let (g, relative) = place(&stop.position_m);
        let (lat, lon, alt) = at(&g, relative);
        let altitude = Some((g.height_m, relative));
        push(
            MAV_CMD_NAV_WAYPOINT,
            MAV_FRAME_GLOBAL_RELATIVE_ALT,
            [0.0, 0.0, 0.0, compass_deg(stop.heading_rad), lat, lon, alt],
            altitude,
        );
        if let Some(n) = node.filter(|n| n.dwell_s > 0.0) {
            push(
                MAV_CMD_NAV_LOITER_TIME,
                MAV_FRAME_GLOBAL_RELATIVE_ALT,
                [n.dwell_s, 0.0, 0.0, 0.0, lat, lon, alt],
                altitude,
            );
        }
    }
    // The ground station's time estimates: the tour's flown length over its travel time.
    let (length_m, travel_s) = tour.legs.iter().fold((0.0, 0.0), |(l, t), leg| {
        let s = &leg.trajectory.samples;
        let len: f64 = s
            .windows(2)
            .map(|w| (w[1].position_m - w[0].position_m).norm())
            .sum();
        (l + len, t + leg.trajectory.duration_s())
    });
    let speed = if travel_s > 0.0 {
        length_m / travel_s
    } else {
        0.0
    };
    Ok(PlanFile {
        file_type: "Plan",
        geo_fence: GeoFence {
            circles: [],
            polygons: [],
            version: 2,
        },
        ground_station: "missionc",
        mission: QgcMission {
            cruise_speed: Real(speed),
            firmware_type: MAV_AUTOPILOT_PX4,
            global_plan_altitude_mode: ALTITUDE_MODE_RELATIVE,
            hover_speed: Real(speed),
            items,
            planned_home_position: [
                Real(home.lat_deg()),
                Real(home.lon_deg()),
                Real(home.height_m),
            ],
            vehicle_type: match mission.vehicle.kind {
                VehicleKind::Airship(_) => MAV_TYPE_AIRSHIP,
                VehicleKind::PointMass | VehicleKind::Quadrotor(_) => MAV_TYPE_QUADROTOR,
            },
            version: 2,
        },
        rally_points: RallyPoints {
            points: [],
            version: 2,
        },
        version: 1,
    })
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
