//! `sim::plot::figures` on real flights: the thesis's updated-planning scenario (re-plans in a
//! changing wind) and a small waypoint mission beside two obstacles.

use missionc::ir::Mission;
use missionc::plan::Plan;
use missionc::sim::flight::{fly, Flight};
use missionc::sim::plot::{figures, Figure};
use missionc::wind::WindField;

fn flown(source: &str) -> (Mission, Plan, Flight) {
    let m = missionc::check_source(source)
        .mission
        .expect("the mission checks");
    let plan = missionc::plan::compile(&m).expect("the mission plans");
    let f = fly(&m, &plan, &WindField::new(&m.wind)).expect("the mission flies");
    (m, plan, f)
}

fn doc(f: &Figure) -> roxmltree::Document<'_> {
    let d = roxmltree::Document::parse(&f.svg)
        .unwrap_or_else(|e| panic!("{} is not well-formed: {e}", f.file_name));
    assert_eq!(d.root_element().tag_name().name(), "svg");
    d
}

fn count(d: &roxmltree::Document, tag: &str, attr: &str, value: &str) -> usize {
    d.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute(attr) == Some(value))
        .count()
}

fn has_text(d: &roxmltree::Document, text: &str) -> bool {
    d.descendants()
        .any(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(text))
}

fn get<'a>(figures: &'a [Figure], name: &str) -> &'a Figure {
    figures
        .iter()
        .find(|f| f.file_name == name)
        .unwrap_or_else(|| panic!("no {name}"))
}

#[test]
fn the_updated_planning_flight_draws_its_re_plans() {
    // The thesis scenario with the fast generator instead of collocation: the same wind shifts
    // and re-plans, at a fraction of a debug build's time (collocation re-plans take minutes).
    let source = include_str!("../../missions/updated-planning.mission");
    assert!(source.contains("trajectory optimal"));
    let (m, plan, f) = flown(&source.replace("trajectory optimal", "trajectory fast"));
    assert!(!f.record.updates.is_empty(), "the scenario re-plans");
    let figures = figures(&m, &plan, &f).expect("the figures draw");
    assert_eq!(figures.len(), 6);
    for fig in &figures {
        let d = doc(fig);
        // Every figure has at least its title and axis labels as text.
        assert!(d.descendants().filter(|n| n.has_tag_name("text")).count() >= 3);
    }
    let angles = doc(get(&figures, "angles.svg"));
    for label in [
        "path angle gamma (deg)",
        "heading chi (deg)",
        "airspeed V (m/s)",
        "time (s)",
    ] {
        assert!(has_text(&angles, label), "{label}");
    }
    // One flown and one reference line per panel (a single tour, no dwell), and one vertical
    // line per update in each of the three panels (periodic grey, spatial red, temporal purple).
    assert_eq!(count(&angles, "polyline", "stroke", "#1F77B4"), 3);
    assert_eq!(count(&angles, "polyline", "stroke", "#1E1E1E"), 3);
    let update_lines = ["#969696", "#C80000", "#7800A0"]
        .iter()
        .map(|c| count(&angles, "polyline", "stroke", c))
        .sum::<usize>();
    assert_eq!(update_lines, 3 * f.record.updates.len());
    let xy = doc(get(&figures, "xy.svg"));
    for label in ["x (m, east)", "y (m, north)", "initial", "final"] {
        assert!(has_text(&xy, label), "{label}");
    }
}

const BESIDE_OBSTACLES: &str = r#"
mission "Beside two obstacles" {
  vehicle "kinematic UAV" point_mass {
  }
  limits {
    speed     0.1 m/s .. 2 m/s
    turn_rate -30 deg/s .. 30 deg/s
    accel     -0.5 m/s^2 .. 0.5 m/s^2
  }
  obstacles {
    clearance 1 m
    box "hangar <A&B>" (2, 6, 0) m .. (6, 9, 3) m
    cylinder "mast" center (8, -4) m radius 1 m height 0 m .. 6 m
  }
  base "start" at (0, 0, 0) m heading 0 deg speed 1 m/s
  waypoint "end" at (12, 0, 0) m heading 0 deg speed 1 m/s
  planner {
    trajectory fast
  }
}
"#;

#[test]
fn obstacles_are_drawn_in_every_view() {
    let (m, plan, f) = flown(BESIDE_OBSTACLES);
    assert_eq!(m.obstacles.items.len(), 2);
    let figures = figures(&m, &plan, &f).expect("the figures draw");
    for name in ["xy.svg", "xz.svg"] {
        let d = doc(get(&figures, name));
        // One filled footprint (or side projection) per obstacle, in the obstacle grey.
        assert_eq!(count(&d, "polygon", "fill", "#A0A0A0"), 2, "{name}");
        assert_eq!(count(&d, "polyline", "stroke", "#5A5A5A"), 2, "{name}");
        // The names, escaped in the document and read back whole.
        assert!(has_text(&d, "hangar <A&B>"), "{name}");
        assert!(has_text(&d, "mast"), "{name}");
    }
    // Wireframes: a box's 12 edges, a cylinder's two rims and 4 vertical lines.
    let d = doc(get(&figures, "3d.svg"));
    assert_eq!(count(&d, "polyline", "stroke", "#5A5A5A"), 12 + 6);
}
