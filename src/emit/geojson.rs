//! The plan as an RFC 7946 GeoJSON `FeatureCollection`, for any map: positions are
//! `[longitude, latitude, height]` in WGS-84 (degrees, metres above the ellipsoid), converted
//! from the local frame by [`super::geodesy`], so the mission needs its `origin`.
//!
//! Features, in this order:
//! - one `Point` per node (the base first, then the points as written), properties `feature:
//!   "node"`, `name`, `kind` (`base|inspect|waypoint`), `dwell_s`, `heading_rad` (ENU, from
//!   east toward north), `position_m` (local), and for a visited point `tour` (1-based) and
//!   `arrival_s` (mission time);
//! - one `LineString` per leg, its samples' positions, properties `feature: "leg"`, `tour`,
//!   `leg` (1-based within the tour), `from`, `to`, `start_s` (mission time), `duration_s`,
//!   `method` (`optimal|fast`);
//! - a track mission: one `LineString` of the reference's samples, `feature: "reference"`,
//!   `start_s` 0 and `duration_s`.
//!
//! The types are this module's own (the `geojson` crate writes `f64`s through serde_json,
//! which would turn a NaN into `null`): every number is a [`Real`].

use super::geodesy::{enu_to_geodetic, Geodetic};
use super::json::{node_kind, pretty, Method, NodeKind, Real};
use super::{origin_of, EmitError};
use crate::ir::{Mission, TrajectoryMethod};
use crate::plan::compile::Plan;
use crate::plan::Trajectory;
use nalgebra::Vector3;
use serde::Serialize;

#[derive(Serialize)]
struct FeatureCollection {
    #[serde(rename = "type")]
    kind: &'static str,
    features: Vec<Feature>,
}

#[derive(Serialize)]
struct Feature {
    #[serde(rename = "type")]
    kind: &'static str,
    geometry: Geometry,
    properties: Properties,
}

#[derive(Serialize)]
#[serde(tag = "type")]
enum Geometry {
    Point { coordinates: [Real; 3] },
    LineString { coordinates: Vec<[Real; 3]> },
}

#[derive(Serialize)]
#[serde(tag = "feature", rename_all = "snake_case")]
enum Properties {
    Node {
        name: String,
        kind: NodeKind,
        dwell_s: Real,
        heading_rad: Real,
        position_m: [Real; 3],
        #[serde(skip_serializing_if = "Option::is_none")]
        tour: Option<usize>,
        #[serde(skip_serializing_if = "Option::is_none")]
        arrival_s: Option<Real>,
    },
    Leg {
        tour: usize,
        leg: usize,
        from: String,
        to: String,
        start_s: Real,
        duration_s: Real,
        method: Method,
    },
    Reference {
        start_s: Real,
        duration_s: Real,
    },
}

fn lon_lat_height(origin: &Geodetic, p: &Vector3<f64>) -> [Real; 3] {
    let g = enu_to_geodetic(origin, p);
    [Real(g.lon_deg()), Real(g.lat_deg()), Real(g.height_m)]
}

fn line(origin: &Geodetic, t: &Trajectory) -> Geometry {
    Geometry::LineString {
        coordinates: t
            .samples
            .iter()
            .map(|s| lon_lat_height(origin, &s.position_m))
            .collect(),
    }
}

fn feature(geometry: Geometry, properties: Properties) -> Feature {
    Feature {
        kind: "Feature",
        geometry,
        properties,
    }
}

/// The feature collection (module doc), pretty-printed and newline-terminated.
pub fn plan_geojson(plan: &Plan, mission: &Mission) -> Result<String, EmitError> {
    let origin = Geodetic::from(origin_of(mission, "geojson")?);
    // Where each point is first reached (the base is where every tour starts: no arrival).
    let mut visit: Vec<Option<(usize, f64)>> = vec![None; plan.nodes.len()];
    for (k, tour) in plan.tours.iter().enumerate() {
        for leg in &tour.legs {
            if plan.nodes[leg.to].role != crate::plan::compile::NodeRole::Base {
                let arrival = leg.start_s + leg.trajectory.duration_s();
                visit[leg.to].get_or_insert((k + 1, arrival));
            }
        }
    }
    let mut features: Vec<Feature> = plan
        .nodes
        .iter()
        .zip(&visit)
        .map(|(n, v)| {
            let p = &n.config.position_m;
            feature(
                Geometry::Point {
                    coordinates: lon_lat_height(&origin, p),
                },
                Properties::Node {
                    name: n.name.clone(),
                    kind: node_kind(n.role),
                    dwell_s: Real(n.dwell_s),
                    heading_rad: Real(n.config.heading_rad),
                    position_m: [Real(p.x), Real(p.y), Real(p.z)],
                    tour: v.map(|(k, _)| k),
                    arrival_s: v.map(|(_, t)| Real(t)),
                },
            )
        })
        .collect();
    for (k, tour) in plan.tours.iter().enumerate() {
        for (l, leg) in tour.legs.iter().enumerate() {
            features.push(feature(
                line(&origin, &leg.trajectory),
                Properties::Leg {
                    tour: k + 1,
                    leg: l + 1,
                    from: plan.nodes[leg.from].name.clone(),
                    to: plan.nodes[leg.to].name.clone(),
                    start_s: Real(leg.start_s),
                    duration_s: Real(leg.trajectory.duration_s()),
                    method: match leg.method {
                        TrajectoryMethod::Optimal => Method::Optimal,
                        TrajectoryMethod::Fast => Method::Fast,
                    },
                },
            ));
        }
    }
    if let Some(r) = &plan.reference {
        features.push(feature(
            line(&origin, r),
            Properties::Reference {
                start_s: Real(0.0),
                duration_s: Real(r.duration_s()),
            },
        ));
    }
    pretty(&FeatureCollection {
        kind: "FeatureCollection",
        features,
    })
}
