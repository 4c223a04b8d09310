//! ArduPilot / Mission Planner waypoint files ("QGC WPL 110", the plain-text mission format of
//! the MAVLink file-format page), one per tour, from the tour's waypoints of [`super::tour`]
//! (the planned samples decimated; the same waypoints as the QGroundControl `.plan`).
//!
//! The first line is `QGC WPL 110`; each further line is one mission item, twelve fields
//! separated by tabs: index, current (1 on the first line only), frame, command, params 1-4,
//! latitude, longitude, altitude, autocontinue (always 1). The lines of a tour:
//! 0. the home position: `NAV_WAYPOINT` (16) at the base in `MAV_FRAME_GLOBAL` (0), its height
//!    in the origin's altitude reference (ArduPilot's convention: line 0 is home, which the
//!    autopilot replaces with its own on upload);
//! 1. `NAV_TAKEOFF` (22) over the base to the first waypoint's altitude, yaw the base's heading;
//! 2. `NAV_WAYPOINT` (16) at each waypoint, param 4 its compass heading;
//! 3. at an inspection point, after its waypoint: `CONDITION_YAW` (115) to the point's heading
//!    (absolute, shortest direction, at the plan's yaw rate on the spot), then
//!    `NAV_LOITER_TIME` (19) for its dwell at the same place when it has one (and it is not
//!    flown as a pass, `plan::loiter::for_node`);
//! 4. an inspection tour ends with `NAV_RETURN_TO_LAUNCH` (20) in place of the base's waypoint;
//!    a waypoint mission (no return planned) with `NAV_LAND` (21) at its last waypoint.
//!
//! The heading is given by `CONDITION_YAW` because ArduPilot, the autopilot that reads these
//! files, ignores the yaw of `NAV_WAYPOINT` (param 4) and faces the next waypoint between
//! points; param 4 still carries the heading (as in the `.plan`) for readers that honour it.
//! Positional items are in `MAV_FRAME_GLOBAL_RELATIVE_ALT` (3), altitude above the base; the
//! yaw and the return have no position (`MAV_FRAME_MISSION`, 2). Numbers are written in the
//! shortest form that reads back to the same `f64`, each checked finite first.

use super::geodesy::Geodetic;
use super::tour::{compass_deg, flight, origin_for, Flight};
use super::EmitError;
use crate::ir::Mission;
use crate::plan::compile::{NodeRole, Plan};
use std::fmt::Write;

/// The format's first line.
pub const HEADER: &str = "QGC WPL 110";

const MAV_CMD_NAV_WAYPOINT: u16 = 16;
const MAV_CMD_NAV_LOITER_TIME: u16 = 19;
const MAV_CMD_NAV_RETURN_TO_LAUNCH: u16 = 20;
const MAV_CMD_NAV_LAND: u16 = 21;
const MAV_CMD_NAV_TAKEOFF: u16 = 22;
const MAV_CMD_CONDITION_YAW: u16 = 115;
const MAV_FRAME_GLOBAL: u8 = 0;
const MAV_FRAME_MISSION: u8 = 2;
const MAV_FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;

/// One waypoint file per tour, in tour order.
pub fn plan_waypoints(plan: &Plan, mission: &Mission) -> Result<Vec<String>, EmitError> {
    let origin = origin_for(plan, mission, "waypoints")?;
    let yaw_rate_degps = crate::plan::hover::yaw_rate_radps(mission).to_degrees();
    plan.tours
        .iter()
        .enumerate()
        .map(|(k, tour)| {
            let flight = flight(plan, mission, &origin, k + 1, tour)?;
            tour_file(plan, &flight, k + 1, yaw_rate_degps)
        })
        .collect()
}

/// The lines of a file, numbered as they are pushed.
struct Lines {
    text: String,
    tour: usize,
    index: usize,
}

impl Lines {
    fn push(&mut self, frame: u8, command: u16, params: [f64; 7]) -> Result<(), EmitError> {
        let current = u8::from(self.index == 0);
        let _ = write!(self.text, "{}\t{current}\t{frame}\t{command}", self.index);
        for (i, p) in params.iter().enumerate() {
            if !p.is_finite() {
                return Err(EmitError::NonFinite {
                    path: format!(
                        "waypoints: tour {}, line {}, param {}",
                        self.tour,
                        self.index,
                        i + 1
                    ),
                });
            }
            let _ = write!(self.text, "\t{p}");
        }
        self.text.push_str("\t1\n");
        self.index += 1;
        Ok(())
    }

    /// A positional item at `g`, `relative_m` above the base.
    fn at(
        &mut self,
        command: u16,
        p: [f64; 4],
        g: &Geodetic,
        relative_m: f64,
    ) -> Result<(), EmitError> {
        let [p1, p2, p3, p4] = p;
        let params = [p1, p2, p3, p4, g.lat_deg(), g.lon_deg(), relative_m];
        self.push(MAV_FRAME_GLOBAL_RELATIVE_ALT, command, params)
    }
}

fn tour_file(
    plan: &Plan,
    flight: &Flight,
    tour: usize,
    yaw_rate_degps: f64,
) -> Result<String, EmitError> {
    let mut lines = Lines {
        text: format!("{HEADER}\n"),
        tour,
        index: 0,
    };
    let home = &flight.home;
    lines.push(
        MAV_FRAME_GLOBAL,
        MAV_CMD_NAV_WAYPOINT,
        [
            0.0,
            0.0,
            0.0,
            0.0,
            home.lat_deg(),
            home.lon_deg(),
            home.height_m,
        ],
    )?;
    let base_yaw = compass_deg(flight.base.config.heading_rad);
    lines.at(
        MAV_CMD_NAV_TAKEOFF,
        [0.0, 0.0, 0.0, base_yaw],
        home,
        flight.takeoff_m,
    )?;
    for stop in &flight.stops {
        let node = stop.node.map(|i| &plan.nodes[i]);
        if node.is_some_and(|n| n.role == NodeRole::Base) {
            lines.push(MAV_FRAME_MISSION, MAV_CMD_NAV_RETURN_TO_LAUNCH, [0.0; 7])?;
            continue;
        }
        let yaw = compass_deg(stop.heading_rad);
        lines.at(
            MAV_CMD_NAV_WAYPOINT,
            [0.0, 0.0, 0.0, yaw],
            &stop.geodetic,
            stop.relative_m,
        )?;
        if let Some(n) = node.filter(|n| n.role == NodeRole::Inspect) {
            lines.push(
                MAV_FRAME_MISSION,
                MAV_CMD_CONDITION_YAW,
                [yaw, yaw_rate_degps, 0.0, 0.0, 0.0, 0.0, 0.0],
            )?;
            if n.dwell_s > 0.0 && !n.passes() {
                lines.at(
                    MAV_CMD_NAV_LOITER_TIME,
                    [n.dwell_s, 0.0, 0.0, 0.0],
                    &stop.geodetic,
                    stop.relative_m,
                )?;
            }
        }
    }
    // A tour that does not come back (a waypoint mission) lands where it ends: the ground
    // level there is taken as the base's (altitude 0 in this frame).
    let returns = flight
        .stops
        .last()
        .and_then(|s| s.node)
        .is_some_and(|i| plan.nodes[i].role == NodeRole::Base);
    if let Some(last) = flight.stops.last().filter(|_| !returns) {
        let yaw = compass_deg(last.heading_rad);
        lines.at(MAV_CMD_NAV_LAND, [0.0, 0.0, 0.0, yaw], &last.geodetic, 0.0)?;
    }
    Ok(lines.text)
}
