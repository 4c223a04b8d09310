//! `missionc plan --format qgc|geojson|csv`: structure, geodesy, determinism, diagnostics
//! (`waypoints` and `kml` in `waypoints_kml.rs`).

use missionc::emit::geodesy::{geodetic_to_enu, Geodetic};
use missionc::emit::{emit, EmitError, Format};
use missionc::ir::Mission;
use missionc::plan::Plan;
use nalgebra::Vector3;
use serde_json::Value;

/// Every format of `missionc plan`.
pub const ALL: [Format; 6] = [
    Format::Json,
    Format::Qgc,
    Format::Waypoints,
    Format::Kml,
    Format::GeoJson,
    Format::Csv,
];

pub const FIVE_POINTS: &str = include_str!("../data/emit/five-points.mission");

/// The mission with an `origin` line after its opening line.
pub fn with_origin(source: &str) -> String {
    let at = source
        .find("mission \"")
        .and_then(|m| source[m..].find('\n').map(|n| m + n + 1))
        .expect("a mission block");
    format!(
        "{}  origin lat 48.629 deg lon 2.441 deg alt 35 m\n{}",
        &source[..at],
        &source[at..]
    )
}

pub fn planned(source: &str) -> (Mission, Plan) {
    let mission = missionc::check_source(source).mission.expect("checks");
    let plan = missionc::plan::compile(&mission).expect("plans");
    (mission, plan)
}

pub fn render(source: &str, e: EmitError) -> String {
    missionc::diagnostic::render_diagnostic("mission.mission", source, e, false)
}

pub fn origin(mission: &Mission) -> Geodetic {
    Geodetic::from(mission.origin.expect("an origin"))
}

/// A `[lon, lat, h]` or `(lat, lon, h)` back in the local frame.
pub fn local(o: &Geodetic, lat_deg: f64, lon_deg: f64, h: f64) -> Vector3<f64> {
    geodetic_to_enu(
        o,
        &Geodetic {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
            height_m: h,
        },
    )
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn every_format_is_byte_identical_on_a_second_run() {
    let (m1, p1) = planned(FIVE_POINTS);
    let (m2, p2) = planned(FIVE_POINTS);
    for format in ALL {
        let a = emit(&p1, &m1, format).expect("emits");
        assert_eq!(a, emit(&p2, &m2, format).expect("emits"), "{format:?}");
    }
}

#[test]
fn qgc_plans_take_off_fly_the_decimated_legs_loiter_and_return() {
    let (mission, plan) = planned(FIVE_POINTS);
    let files = emit(&plan, &mission, Format::Qgc).expect("emits");
    assert_eq!(files.len(), plan.tours.len());
    let o = origin(&mission);
    let tolerance = missionc::emit::tour::tolerance_m(&mission);
    let base_z = plan.nodes[0].config.position_m.z;
    for (text, tour) in files.iter().zip(&plan.tours) {
        let v: Value = serde_json::from_str(text).expect("JSON");
        assert_eq!(v["fileType"], "Plan");
        assert_eq!(v["version"], 1);
        assert_eq!(v["mission"]["version"], 2);
        assert_eq!(v["mission"]["vehicleType"], 2);
        assert_eq!(v["geoFence"]["version"], 2);
        assert_eq!(v["rallyPoints"]["points"], serde_json::json!([]));
        let home = &v["mission"]["plannedHomePosition"];
        let h = local(&o, f(&home[0]), f(&home[1]), f(&home[2]));
        // The geodetic round trip is exact to ~1e-9 m; 1e-6 m leaves room for rounding.
        assert!((h - plan.nodes[0].config.position_m).norm() < 1e-6);
        let items = v["mission"]["items"].as_array().expect("items");
        let commands: Vec<u64> = items
            .iter()
            .map(|i| i["command"].as_u64().unwrap_or(0))
            .collect();
        assert_eq!(commands.first(), Some(&22));
        assert_eq!(commands.last(), Some(&20), "an inspection tour returns");
        let dwells = tour.nodes[1..tour.nodes.len() - 1].len();
        assert_eq!(commands.iter().filter(|&&c| c == 19).count(), dwells);
        let samples: Vec<Vector3<f64>> = tour
            .legs
            .iter()
            .flat_map(|l| l.trajectory.samples.iter().map(|s| s.position_m))
            .collect();
        for (k, item) in items.iter().enumerate() {
            assert_eq!(item["doJumpId"], k + 1);
            assert_eq!(item["type"], "SimpleItem");
            assert_eq!(item["autoContinue"], true);
            let params = item["params"].as_array().expect("params");
            assert_eq!(params.len(), 7);
            match commands[k] {
                16 | 19 => {
                    assert_eq!(item["frame"], 3);
                    assert_eq!(item["AltitudeMode"], 1);
                    let p = local(
                        &o,
                        f(&params[4]),
                        f(&params[5]),
                        f(&params[6]) + f(&home[2]),
                    );
                    // Every waypoint is a planned sample (the decimation keeps samples).
                    let nearest = samples
                        .iter()
                        .map(|s| (s - p).norm())
                        .fold(f64::MAX, f64::min);
                    assert!(nearest < 1e-6, "item {k} is {nearest} m from the plan");
                    assert!((f(&item["Altitude"]) - f(&params[6])).abs() < 1e-12);
                    assert!(p.z - base_z > -tolerance);
                }
                20 => assert_eq!(item["frame"], 2),
                22 => assert!(f(&params[6]) > 0.0),
                c => panic!("unexpected command {c}"),
            }
            if commands[k] == 19 {
                // A loiter is at its waypoint, for the point's dwell.
                assert_eq!(commands[k - 1], 16);
                assert_eq!(items[k - 1]["params"][4], params[4]);
                assert!(f(&params[0]) > 0.0);
            }
        }
    }
}

#[test]
fn geojson_has_a_point_per_node_and_a_line_per_leg_in_wgs84() {
    let (mission, plan) = planned(FIVE_POINTS);
    let text = emit(&plan, &mission, Format::GeoJson)
        .expect("emits")
        .remove(0);
    let v: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["type"], "FeatureCollection");
    let features = v["features"].as_array().expect("features");
    let legs: usize = plan.tours.iter().map(|t| t.legs.len()).sum();
    assert_eq!(features.len(), plan.nodes.len() + legs);
    let o = origin(&mission);
    for (feature, node) in features.iter().zip(&plan.nodes) {
        assert_eq!(feature["geometry"]["type"], "Point");
        assert_eq!(feature["properties"]["name"], node.name.as_str());
        let c = &feature["geometry"]["coordinates"];
        // RFC 7946: longitude first. Exact to the round trip's ~1e-9 m.
        let p = local(&o, f(&c[1]), f(&c[0]), f(&c[2]));
        assert!((p - node.config.position_m).norm() < 1e-6);
        if node.dwell_s > 0.0 {
            assert!(feature["properties"]["tour"].as_u64().is_some());
            assert!(feature["properties"]["arrival_s"].as_f64().is_some());
        }
    }
    let lines = &features[plan.nodes.len()..];
    let flat: Vec<_> = plan.tours.iter().flat_map(|t| &t.legs).collect();
    for (line, leg) in lines.iter().zip(flat) {
        assert_eq!(line["geometry"]["type"], "LineString");
        let coords = line["geometry"]["coordinates"]
            .as_array()
            .expect("coordinates");
        assert_eq!(coords.len(), leg.trajectory.samples.len());
        assert_eq!(
            line["properties"]["from"],
            plan.nodes[leg.from].name.as_str()
        );
        assert!((f(&line["properties"]["duration_s"]) - leg.trajectory.duration_s()).abs() < 1e-12);
    }
}

#[test]
fn csv_has_one_row_per_sample_of_every_leg() {
    let (mission, plan) = planned(FIVE_POINTS);
    let text = emit(&plan, &mission, Format::Csv).expect("emits").remove(0);
    let samples: usize = plan
        .tours
        .iter()
        .flat_map(|t| &t.legs)
        .map(|l| l.trajectory.samples.len())
        .sum();
    assert_eq!(text.lines().count(), samples + 1);
    let last = text.lines().last().expect("rows");
    let cells: Vec<&str> = last.split(',').collect();
    let tour = plan.tours.last().expect("tours");
    let leg = tour.legs.last().expect("legs");
    assert_eq!(cells[0], plan.tours.len().to_string());
    assert_eq!(cells[1], tour.legs.len().to_string());
    let mission_time: f64 = cells[5].parse().expect("a number");
    // start + t of the last sample: one addition, exact up to one rounding.
    assert!((mission_time - (leg.start_s + leg.trajectory.duration_s())).abs() < 1e-9);
}

#[test]
fn formats_without_the_origin_they_need_are_diagnosed() {
    let source = include_str!("../../missions/tracking-line.mission");
    let (mission, plan) = planned(source);
    for format in [Format::Qgc, Format::Waypoints, Format::Kml, Format::GeoJson] {
        let e = emit(&plan, &mission, format).expect_err("no origin");
        assert!(matches!(e, EmitError::NoOrigin { .. }), "{e:?}");
    }
    let e = emit(&plan, &mission, Format::GeoJson).expect_err("no origin");
    insta::assert_snapshot!("emit__no_origin", render(source, e));
    // The other formats need none.
    assert!(emit(&plan, &mission, Format::Csv).is_ok());
}

#[test]
fn a_track_mission_has_no_qgc_plan_but_a_geojson_reference() {
    let source = with_origin(include_str!("../../missions/tracking-line.mission"));
    let (mission, plan) = planned(&source);
    let e = emit(&plan, &mission, Format::Qgc).expect_err("a track");
    insta::assert_snapshot!("emit__qgc_track", render(&source, e));
    let text = emit(&plan, &mission, Format::GeoJson)
        .expect("emits")
        .remove(0);
    let v: Value = serde_json::from_str(&text).expect("JSON");
    let last = v["features"]
        .as_array()
        .and_then(|f| f.last())
        .expect("features");
    assert_eq!(last["properties"]["feature"], "reference");
}

#[test]
fn a_first_waypoint_at_the_base_altitude_cannot_take_off() {
    // Thesis example 3.1: planar, base and waypoint at 0 m.
    let source = with_origin(include_str!("../../missions/example-3-1.mission"));
    let (mission, plan) = planned(&source);
    let e = emit(&plan, &mission, Format::Qgc).expect_err("no altitude");
    assert!(
        matches!(e, EmitError::TakeoffAltitude { tour: 1, .. }),
        "{e:?}"
    );
    insta::assert_snapshot!("emit__takeoff_altitude", render(&source, e));
}

#[test]
fn non_finite_numbers_are_internal_errors_in_every_format() {
    let (mission, mut plan) = planned(FIVE_POINTS);
    plan.tours[0].legs[0].trajectory.samples[1].position_m.y = f64::NAN;
    for format in ALL {
        let e = emit(&plan, &mission, format).expect_err("NaN");
        assert!(
            matches!(e, EmitError::NonFinite { .. }),
            "{format:?}: {e:?}"
        );
    }
    let e = emit(&plan, &mission, Format::Json).expect_err("NaN");
    assert_eq!(
        e,
        EmitError::NonFinite {
            path: "tours[0].legs[0].samples[1].position_m[1]".into()
        }
    );
    insta::assert_snapshot!("emit__non_finite", render(FIVE_POINTS, e));
    // The one error no input reaches (serde_json failing on our own types), rendered.
    let e = EmitError::Serialise("key must be a string".into());
    insta::assert_snapshot!("emit__serialise", render(FIVE_POINTS, e));
}
