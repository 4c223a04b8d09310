//! QGroundControl `.plan` files (QGroundControl developer guide, "Plan File Format"), one per
//! tour: `fileType: "Plan"`, `version: 1`, the `mission` (version 2) with its `items`, an
//! empty `geoFence` and `rallyPoints`.
//!
//! Items of a tour, all `SimpleItem`s numbered from 1 (`doJumpId`), `autoContinue: true`:
//! 1. `MAV_CMD_NAV_TAKEOFF` (22) over the base, climbing to the first waypoint's altitude;
//! 2. `MAV_CMD_NAV_WAYPOINT` (16) at each waypoint of the tour ([`super::tour`]: the planned
//!    trajectory decimated so that the straight lines between waypoints stay within
//!    [`super::tour::tolerance_m`] of the planned samples); the sample's heading is its yaw;
//! 3. at an inspection point with a dwell, its waypoint and then `MAV_CMD_NAV_LOITER_TIME` (19)
//!    for the dwell (the waypoint carries the point's heading, which the loiter keeps), except
//!    for a dwell flown as a pass (`plan::loiter::for_node`);
//! 4. a tour that ends at the base (inspection missions) ends with
//!    `MAV_CMD_NAV_RETURN_TO_LAUNCH` (20) in place of the base's waypoint; a waypoint mission
//!    ends at its last waypoint (its plan has no return).
//!
//! Positions: local ENU -> WGS-84 ([`super::geodesy`]); frame `MAV_FRAME_GLOBAL_RELATIVE_ALT`
//! (3), altitude relative to the base (home), which is `plannedHomePosition` (its altitude is
//! the base's height in the origin's altitude reference); `AltitudeMode` 1 (relative),
//! `AMSLAltAboveTerrain` the item's altitude in that reference. The return to launch has no
//! position (`MAV_FRAME_MISSION`, 2, all parameters 0).

use super::geodesy::Geodetic;
use super::json::{pretty, Real};
use super::tour::{compass_deg, flight, origin_for, Flight};
use super::EmitError;
use crate::ir::{Mission, VehicleKind};
use crate::plan::compile::{NodeRole, Plan, Tour};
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

/// One `.plan` text per tour, in tour order.
pub fn plan_qgc(plan: &Plan, mission: &Mission) -> Result<Vec<String>, EmitError> {
    let origin = origin_for(plan, mission, "qgc")?;
    plan.tours
        .iter()
        .enumerate()
        .map(|(k, tour)| {
            let flight = flight(plan, mission, &origin, k + 1, tour)?;
            pretty(&tour_file(plan, mission, &flight, tour))
        })
        .collect()
}

fn tour_file(plan: &Plan, mission: &Mission, flight: &Flight, tour: &Tour) -> PlanFile {
    let Flight {
        base,
        home,
        takeoff_m: first_altitude,
        ref stops,
    } = *flight;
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
    for stop in stops {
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
        let (g, relative) = (&stop.geodetic, stop.relative_m);
        let (lat, lon, alt) = at(g, relative);
        let altitude = Some((g.height_m, relative));
        push(
            MAV_CMD_NAV_WAYPOINT,
            MAV_FRAME_GLOBAL_RELATIVE_ALT,
            [0.0, 0.0, 0.0, compass_deg(stop.heading_rad), lat, lon, alt],
            altitude,
        );
        if let Some(n) = node.filter(|n| n.dwell_s > 0.0 && !n.passes()) {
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
    PlanFile {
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
    }
}
