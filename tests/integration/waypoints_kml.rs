//! `missionc plan --format waypoints|kml`: structure, positions against the plan, the end of a
//! tour, diagnostics. (The real readers of these files run in `tests/consumers/`.)

use crate::formats::{local, origin, planned, render, with_origin, FIVE_POINTS};
use missionc::emit::{emit, kml, waypoints, EmitError, Format};
use missionc::ir::Shape;
use missionc::plan::Plan;
use nalgebra::Vector3;

const DECK_PASS: &str = include_str!("../data/emit/deck-pass.mission");

/// The round trip through geodetic coordinates is exact to ~1e-9 m; 1e-6 m leaves room for
/// rounding.
const EXACT_M: f64 = 1e-6;

/// One item: frame, command, the seven params.
#[derive(Debug, Clone, Copy)]
struct Item {
    frame: u8,
    command: u16,
    params: [f64; 7],
}

/// A waypoint file's items, its layout checked on the way.
fn items(text: &str) -> Vec<Item> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(waypoints::HEADER));
    assert!(text.ends_with('\n'));
    lines
        .enumerate()
        .map(|(i, line)| {
            let fields: Vec<&str> = line.split('\t').collect();
            assert_eq!(fields.len(), 12, "line {i}: {line}");
            assert_eq!(fields[0], i.to_string());
            assert_eq!(fields[1], if i == 0 { "1" } else { "0" });
            assert_eq!(fields[11], "1");
            let mut params = [0.0_f64; 7];
            for (p, f) in params.iter_mut().zip(&fields[4..11]) {
                *p = f.parse().expect("a number");
                assert!(p.is_finite());
            }
            Item {
                frame: fields[2].parse().expect("a frame"),
                command: fields[3].parse().expect("a command"),
                params,
            }
        })
        .collect()
}

/// A frame-3 item's position in the local frame, `home_h` the home line's altitude.
fn position(
    plan_origin: &missionc::emit::geodesy::Geodetic,
    home_h: f64,
    i: &Item,
) -> Vector3<f64> {
    local(plan_origin, i.params[4], i.params[5], home_h + i.params[6])
}

fn samples(plan: &Plan, tour: usize) -> Vec<Vector3<f64>> {
    plan.tours[tour]
        .legs
        .iter()
        .flat_map(|l| l.trajectory.samples.iter().map(|s| s.position_m))
        .collect()
}

fn nearest(points: &[Vector3<f64>], p: &Vector3<f64>) -> f64 {
    points
        .iter()
        .map(|s| (s - p).norm())
        .fold(f64::MAX, f64::min)
}

#[test]
fn waypoint_files_take_off_fly_yaw_loiter_and_return() {
    let (mission, plan) = planned(FIVE_POINTS);
    let files = emit(&plan, &mission, Format::Waypoints).expect("emits");
    let qgc = emit(&plan, &mission, Format::Qgc).expect("emits");
    assert_eq!(files.len(), 2);
    let o = origin(&mission);
    for (k, (text, tour)) in files.iter().zip(&plan.tours).enumerate() {
        let items = items(text);
        let home = items[0];
        assert_eq!((home.frame, home.command), (0, 16));
        let h = local(&o, home.params[4], home.params[5], home.params[6]);
        assert!((h - plan.nodes[0].config.position_m).norm() < EXACT_M);
        let takeoff = items[1];
        assert_eq!((takeoff.frame, takeoff.command), (3, 22));
        assert!(takeoff.params[6] > 0.0);
        assert_eq!(takeoff.params[6].to_bits(), items[2].params[6].to_bits());
        let last = items[items.len() - 1];
        assert_eq!((last.frame, last.command, last.params), (2, 20, [0.0; 7]));
        let planned = samples(&plan, k);
        let points = &tour.nodes[1..tour.nodes.len() - 1];
        let mut yaws = 0;
        for (i, item) in items.iter().enumerate().skip(2) {
            match item.command {
                16 => {
                    assert_eq!(item.frame, 3);
                    let p = position(&o, home.params[6], item);
                    assert!(nearest(&planned, &p) < EXACT_M, "line {i} is off the plan");
                }
                115 => {
                    // After the point's waypoint, to its heading; then its dwell at the same place.
                    yaws += 1;
                    assert_eq!(item.frame, 2);
                    let (before, after) = (items[i - 1], items[i + 1]);
                    assert_eq!(before.command, 16);
                    assert_eq!(item.params[0].to_bits(), before.params[3].to_bits());
                    assert!(item.params[1] > 0.0 && item.params[2..] == [0.0; 5]);
                    assert_eq!((after.command, after.frame), (19, 3));
                    assert_eq!(after.params[4..], before.params[4..]);
                    let p = position(&o, home.params[6], &before);
                    let node = points
                        .iter()
                        .map(|&n| &plan.nodes[n])
                        .find(|n| (n.config.position_m - p).norm() < EXACT_M)
                        .expect("at an inspection point");
                    assert_eq!(after.params[0].to_bits(), node.dwell_s.to_bits());
                    let yaw = (90.0 - node.config.heading_rad.to_degrees()).rem_euclid(360.0);
                    assert!((item.params[0] - yaw).abs() < 1e-9);
                }
                19 | 20 => {}
                c => panic!("tour {}: unexpected command {c}", k + 1),
            }
        }
        assert_eq!(yaws, points.len());
        assert_eq!(
            items.iter().filter(|i| i.command == 19).count(),
            points.len()
        );
        // The same waypoints as the QGroundControl plan's (one decimation for both).
        let v: serde_json::Value = serde_json::from_str(&qgc[k]).expect("JSON");
        let plan_items = v["mission"]["items"].as_array().expect("items");
        let from_plan: Vec<f64> = plan_items
            .iter()
            .filter(|i| i["command"] == 16)
            .flat_map(|i| (4..7).map(move |j| i["params"][j].as_f64().unwrap_or(f64::NAN)))
            .collect();
        let from_file: Vec<f64> = items[2..]
            .iter()
            .filter(|i| i.command == 16)
            .flat_map(|i| i.params[4..].to_vec())
            .collect();
        assert_eq!(from_file, from_plan);
    }
}

#[test]
fn a_waypoint_mission_lands_at_its_last_waypoint() {
    let (mission, plan) = planned(DECK_PASS);
    let mut files = emit(&plan, &mission, Format::Waypoints).expect("emits");
    assert_eq!(files.len(), 1);
    let items = items(&files.remove(0));
    let commands: Vec<u16> = items.iter().map(|i| i.command).collect();
    assert_eq!(&commands[..2], &[16, 22]);
    assert_eq!(commands.last(), Some(&21));
    assert!(commands[2..commands.len() - 1].iter().all(|&c| c == 16));
    let (land, last) = (items[items.len() - 1], items[items.len() - 2]);
    assert_eq!(land.frame, 3);
    assert_eq!(land.params[3..6], last.params[3..6]);
    assert_eq!(
        land.params[6].to_bits(),
        0.0_f64.to_bits(),
        "on the ground: 0 m"
    );
    let o = origin(&mission);
    let end = position(&o, items[0].params[6], &last);
    let w3 = plan.nodes.last().expect("nodes");
    assert!((end - w3.config.position_m).norm() < EXACT_M);
}

#[test]
fn waypoints_refuse_a_track_and_a_take_off_to_the_base_altitude() {
    let source = with_origin(include_str!("../../missions/tracking-line.mission"));
    let (mission, plan) = planned(&source);
    let e = emit(&plan, &mission, Format::Waypoints).expect_err("a track");
    assert!(
        matches!(
            e,
            EmitError::QgcTrack {
                format: "waypoints",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(render(&source, e).contains("`--format waypoints` writes tours of waypoints"));
    let source = with_origin(include_str!("../../missions/example-3-1.mission"));
    let (mission, plan) = planned(&source);
    let e = emit(&plan, &mission, Format::Waypoints).expect_err("no altitude");
    assert!(
        matches!(e, EmitError::TakeoffAltitude { tour: 1, .. }),
        "{e:?}"
    );
}

/// `lon,lat,alt` tuples back in the local frame.
fn coordinates(o: &missionc::emit::geodesy::Geodetic, node: roxmltree::Node) -> Vec<Vector3<f64>> {
    let c = node
        .descendants()
        .find(|n| n.has_tag_name("coordinates"))
        .and_then(|n| n.text())
        .expect("coordinates");
    c.split(' ')
        .map(|t| {
            let v: Vec<f64> = t.split(',').map(|x| x.parse().expect("a number")).collect();
            assert_eq!(v.len(), 3, "{t}");
            local(o, v[1], v[0], v[2])
        })
        .collect()
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Vec<roxmltree::Node<'a, 'i>> {
    node.children().filter(|n| n.has_tag_name(tag)).collect()
}

fn name<'a>(node: roxmltree::Node<'a, '_>) -> &'a str {
    child(node, "name")
        .first()
        .and_then(|n| n.text())
        .unwrap_or("")
}

#[test]
fn kml_has_a_path_per_tour_a_point_per_node_and_the_obstacles() {
    for source in [FIVE_POINTS, DECK_PASS] {
        let (mission, plan) = planned(source);
        let text = emit(&plan, &mission, Format::Kml).expect("emits").remove(0);
        let doc = roxmltree::Document::parse(&text).expect("XML");
        let root = doc.root_element();
        assert_eq!(
            root.tag_name().namespace(),
            Some("http://www.opengis.net/kml/2.2")
        );
        let document = child(root, "Document")[0];
        assert_eq!(name(document), mission.name);
        assert_eq!(child(document, "Style").len(), plan.tours.len() + 1);
        let folders = child(document, "Folder");
        let names: Vec<&str> = folders.iter().map(|&f| name(f)).collect();
        assert_eq!(names, ["Paths", "Points", "Obstacles"]);
        let o = origin(&mission);
        for n in doc.descendants().filter(|n| n.has_tag_name("altitudeMode")) {
            assert_eq!(n.text(), Some("absolute"));
        }
        let paths = child(folders[0], "Placemark");
        assert_eq!(paths.len(), plan.tours.len());
        for (k, p) in paths.iter().enumerate() {
            let style = child(*p, "styleUrl")[0].text();
            assert_eq!(style, Some(format!("#tour-{}", k + 1).as_str()));
            let got = coordinates(&o, *p);
            // Each leg after the first starts where the previous one ended: its first sample
            // is not repeated.
            let want: Vec<Vector3<f64>> = plan.tours[k]
                .legs
                .iter()
                .enumerate()
                .flat_map(|(l, leg)| leg.trajectory.samples.iter().skip(usize::from(l > 0)))
                .map(|s| s.position_m)
                .collect();
            assert_eq!(got.len(), want.len());
            assert!(got.iter().zip(&want).all(|(a, b)| (a - b).norm() < EXACT_M));
        }
        let points = child(folders[1], "Placemark");
        assert_eq!(points.len(), plan.nodes.len());
        for (p, node) in points.iter().zip(&plan.nodes) {
            assert_eq!(name(*p), node.name);
            assert!((coordinates(&o, *p)[0] - node.config.position_m).norm() < EXACT_M);
            let dwell = p
                .descendants()
                .find(|d| d.attribute("name") == Some("dwell_s"))
                .and_then(|d| d.descendants().find(|v| v.has_tag_name("value")))
                .and_then(|v| v.text());
            assert_eq!(dwell, Some(node.dwell_s.to_string().as_str()));
        }
        let obstacles = child(folders[2], "Placemark");
        assert_eq!(obstacles.len(), mission.obstacles.items.len());
        for (p, obstacle) in obstacles.iter().zip(&mission.obstacles.items) {
            assert_eq!(name(*p), obstacle.name);
            let polygons: Vec<_> = p
                .descendants()
                .filter(|n| n.has_tag_name("Polygon"))
                .collect();
            let (ring, z_min, z_max) = kml::outline(&obstacle.shape);
            let standing = z_min <= mission.base.config.position_m.z;
            assert_eq!(polygons.len(), if standing { 1 } else { ring.len() + 1 });
            assert_eq!(child(*p, "MultiGeometry").len(), usize::from(!standing));
            for polygon in &polygons {
                let extruded =
                    child(*polygon, "extrude").first().and_then(|e| e.text()) == Some("1");
                assert_eq!(extruded, standing);
                let vertices = coordinates(&o, *polygon);
                assert_eq!(vertices.first(), vertices.last(), "a closed ring");
                for v in &vertices {
                    let at_end = (v.z - z_min).abs().min((v.z - z_max).abs());
                    assert!(at_end < EXACT_M && (!standing || (v.z - z_max).abs() < EXACT_M));
                    if let Shape::Cylinder {
                        center_m, radius_m, ..
                    } = obstacle.shape
                    {
                        let corner =
                            radius_m / (std::f64::consts::PI / kml::CYLINDER_SIDES as f64).cos();
                        assert!(((v.xy() - center_m).norm() - corner).abs() < EXACT_M);
                    }
                    let on_outline = ring.iter().any(|c| (c - v.xy()).norm() < EXACT_M);
                    assert!(on_outline, "{v:?}");
                }
            }
        }
    }
}

#[test]
fn kml_of_a_track_draws_its_reference_and_escapes_names() {
    let source = with_origin(include_str!("../../missions/tracking-line.mission"))
        .replace("\"Tracking a line-form reference\"", "\"Line <1> & 'co'\"");
    let (mission, plan) = planned(&source);
    let text = emit(&plan, &mission, Format::Kml).expect("emits").remove(0);
    assert!(text.contains("<name>Line &lt;1&gt; &amp; &apos;co&apos;</name>"));
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let document = child(doc.root_element(), "Document")[0];
    assert_eq!(name(document), "Line <1> & 'co'");
    let folders = child(document, "Folder");
    assert_eq!(folders.len(), 2, "no obstacles, no folder for them");
    let paths = child(folders[0], "Placemark");
    assert_eq!(paths.len(), 1);
    assert_eq!(name(paths[0]), "Reference");
    let reference = plan.reference.as_ref().expect("a track");
    let got = coordinates(&origin(&mission), paths[0]);
    assert_eq!(got.len(), reference.samples.len());
    let last = reference.samples.last().expect("samples");
    assert!((got[got.len() - 1] - last.position_m).norm() < EXACT_M);
}

#[test]
fn an_output_that_cannot_be_written_is_a_coded_error() {
    // Raised by the command line (the library writes nothing); rendered here for its snapshot.
    let e = EmitError::Write {
        path: "out/missing/flight-tour1.waypoints".into(),
        reason: "No such file or directory (os error 2)".into(),
    };
    insta::assert_snapshot!("emit__write", render(FIVE_POINTS, e));
}
