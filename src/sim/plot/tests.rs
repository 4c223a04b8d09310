//! The figures of hand-made records (empty, one sample, two tours with a dwell and updates,
//! non-finite values) on the plan of `missions/example-3-1.mission`; real flights are in
//! `tests/integration/plots.rs`.

use super::*;
use crate::sim::flight::{fly, Flight};
use crate::sim::report::{Record, RecordSample};
use crate::wind::WindField;
use std::sync::OnceLock;

/// Example 3.1 checked, planned and flown once (its fast planar leg flies in well under a second
/// even in a debug build); the tests swap its record.
fn example() -> &'static (Mission, Plan, Flight) {
    static EXAMPLE: OnceLock<(Mission, Plan, Flight)> = OnceLock::new();
    EXAMPLE.get_or_init(|| {
        let source = include_str!("../../../missions/example-3-1.mission");
        let m = crate::check_source(source)
            .mission
            .expect("the example checks");
        let plan = crate::plan::compile(&m).expect("the example plans");
        let f = fly(&m, &plan, &WindField::new(&m.wind)).expect("the example flies");
        (m, plan, f)
    })
}

fn with_record(record: Record) -> Vec<Figure> {
    let (m, plan, f) = example();
    let flight = Flight {
        report: f.report.clone(),
        record,
    };
    figures(m, plan, &flight).expect("the figures draw")
}

fn sample(t_s: f64, tour: usize, dwelling: bool) -> RecordSample {
    let p = Vector3::new(t_s, 0.5 * t_s, 0.0);
    RecordSample {
        t_s,
        tour,
        position_m: p,
        reference_m: p + Vector3::new(0.1, 0.0, 0.0),
        flown: [0.0, 0.1 * t_s, 1.0],
        reference: [0.0, 0.1 * t_s + 0.01, 1.0],
        control: [0.0, 0.01, 0.0],
        error_m: 0.1,
        dwelling,
    }
}

/// Two tours: tour 0 flies 0..5 s, dwells 5..7 s, flies 7..10 s; tour 1 flies 20..25 s.
/// Updates: two periodic, one spatial.
fn two_tours() -> Record {
    let mut samples: Vec<RecordSample> = (0..=20)
        .map(|k| {
            let t = 0.5 * k as f64;
            sample(t, 0, t > 5.0 && t < 7.0)
        })
        .collect();
    samples.extend((40..=50).map(|k| sample(0.5 * k as f64, 1, false)));
    Record {
        samples,
        updates: vec![
            (1.0, UpdateKind::Periodic),
            (2.2, UpdateKind::Spatial),
            (21.0, UpdateKind::Periodic),
        ],
        replans: Vec::new(),
    }
}

fn figure<'a>(figures: &'a [Figure], name: &str) -> &'a str {
    &figures
        .iter()
        .find(|f| f.file_name == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .svg
}

/// The document parsed (it must be well-formed XML with an `<svg>` root).
fn parse(svg: &str) -> roxmltree::Document<'_> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc
}

/// Polylines of this stroke colour (`#RRGGBB`) and width.
fn polylines(svg: &str, stroke: &str, width: &str) -> usize {
    parse(svg)
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke") == Some(stroke) && n.attribute("stroke-width") == Some(width)
        })
        .count()
}

fn texts(svg: &str) -> Vec<String> {
    parse(svg)
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn colour(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

const NAMES: [&str; 6] = [
    "3d.svg",
    "xy.svg",
    "xz.svg",
    "angles.svg",
    "controls.svg",
    "errors.svg",
];

#[test]
fn an_empty_record_and_a_single_sample_draw_well_formed_figures() {
    for record in [
        Record::default(),
        Record {
            samples: vec![sample(0.0, 0, false)],
            updates: vec![(0.0, UpdateKind::Periodic)],
            replans: Vec::new(),
        },
    ] {
        let figures = with_record(record);
        let names: Vec<&str> = figures.iter().map(|f| f.file_name.as_str()).collect();
        assert_eq!(names, NAMES);
        for f in &figures {
            parse(&f.svg);
            assert!(
                !f.svg.contains("NaN") && !f.svg.contains("inf"),
                "{}",
                f.file_name
            );
        }
    }
}

#[test]
fn flown_paths_are_one_polyline_per_tour_and_the_reference_breaks_at_the_dwell() {
    let figures = with_record(two_tours());
    for name in ["xy.svg", "xz.svg", "3d.svg"] {
        let svg = figure(&figures, name);
        assert_eq!(polylines(svg, &colour(tour_colour(0)), "2"), 1, "{name}");
        assert_eq!(polylines(svg, &colour(tour_colour(1)), "2"), 1, "{name}");
        // Tour 0's reference is cut by the dwell (two runs), tour 1's is one.
        assert_eq!(polylines(svg, "#1E1E1E", "1"), 3, "{name}");
    }
    // The update instants: two periodic and one spatial marker on the flown path.
    let xy = parse(figure(&figures, "xy.svg"));
    let markers = |c: RGBColor| {
        xy.descendants()
            .filter(|n| n.has_tag_name("polygon") && n.attribute("fill") == Some(&colour(c)))
            .count()
    };
    // One more for each kind's legend glyph.
    assert_eq!(markers(update_colour(UpdateKind::Periodic)), 3);
    assert_eq!(markers(update_colour(UpdateKind::Spatial)), 2);
}

#[test]
fn the_angle_panels_draw_reference_flown_and_update_lines() {
    let figures = with_record(two_tours());
    let svg = figure(&figures, "angles.svg");
    // Per panel: flown and reference cut by the dwell (tour 0) and by the tours: 3 runs each.
    assert_eq!(polylines(svg, &colour(tour_colour(0)), "2"), 3 * 2);
    assert_eq!(polylines(svg, &colour(tour_colour(1)), "2"), 3);
    assert_eq!(polylines(svg, "#1E1E1E", "1"), 3 * 3);
    // Update lines: 2 periodic and 1 spatial in each of the three panels.
    assert_eq!(
        polylines(svg, &colour(update_colour(UpdateKind::Periodic)), "1"),
        3 * 2
    );
    assert_eq!(
        polylines(svg, &colour(update_colour(UpdateKind::Spatial)), "1"),
        3
    );
    let texts = texts(svg);
    for label in [
        "path angle gamma (deg)",
        "heading chi (deg)",
        "airspeed V (m/s)",
        "time (s)",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label} in {texts:?}");
    }
    for label in [
        "reference",
        "flown, tour 1",
        "flown, tour 2",
        "periodic update",
        "spatial update",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "legend {label} in {texts:?}"
        );
    }
}

#[test]
fn controls_and_errors_have_their_axes_and_series() {
    let figures = with_record(two_tours());
    let controls = figure(&figures, "controls.svg");
    // Controls are drawn while dwelling too: one run per tour in each panel.
    assert_eq!(polylines(controls, &colour(tour_colour(0)), "2"), 3);
    assert_eq!(polylines(controls, &colour(tour_colour(1)), "2"), 3);
    let texts_c = texts(controls);
    for label in [
        "path angle rate gamma' (deg/s)",
        "turn rate chi' (deg/s)",
        "acceleration V' (m/s^2)",
    ] {
        assert!(texts_c.iter().any(|t| t == label), "{label} in {texts_c:?}");
    }
    let errors = figure(&figures, "errors.svg");
    assert_eq!(polylines(errors, &colour(tour_colour(0)), "2"), 2);
    assert_eq!(polylines(errors, &colour(tour_colour(1)), "2"), 1);
    // The threshold delta_min as one horizontal line.
    assert_eq!(polylines(errors, "#008C46", "1"), 1);
    let texts_e = texts(errors);
    assert!(texts_e
        .iter()
        .any(|t| t == "position error |p - p_ref| (m)"));
    assert!(texts_e.iter().any(|t| t == "spatial threshold delta_min"));
}

#[test]
fn the_views_label_axes_and_points() {
    let figures = with_record(two_tours());
    for (name, axes) in [
        ("xy.svg", ["x (m, east)", "y (m, north)"]),
        ("xz.svg", ["x (m, east)", "z (m, up)"]),
        ("3d.svg", ["x (m, east)", "z (m, up)"]),
    ] {
        let texts = texts(figure(&figures, name));
        // Example 3.1's base and waypoint.
        for label in axes.iter().chain(&["initial", "desired"]) {
            assert!(
                texts.iter().any(|t| t == label),
                "{name}: {label} in {texts:?}"
            );
        }
    }
}

#[test]
fn non_finite_samples_are_left_out() {
    // plotters would map a NaN coordinate to pixel 0: such samples must cut the line instead.
    let mut record = two_tours();
    record.samples[3].position_m.x = f64::NAN;
    record.samples[3].reference_m.x = f64::NAN;
    record.samples[4].flown[0] = f64::INFINITY;
    record.samples[1].control[2] = f64::NEG_INFINITY;
    record.updates.push((f64::NAN, UpdateKind::Temporal));
    let figures = with_record(record);
    for f in &figures {
        parse(&f.svg);
    }
    let tour0 = colour(tour_colour(0));
    assert_eq!(polylines(figure(&figures, "xy.svg"), &tour0, "2"), 2);
    assert_eq!(polylines(figure(&figures, "xy.svg"), "#1E1E1E", "1"), 4);
    // The gamma panel's flown run is cut once more.
    assert_eq!(
        polylines(figure(&figures, "angles.svg"), &tour0, "2"),
        3 * 2 + 1
    );
    assert_eq!(
        polylines(figure(&figures, "controls.svg"), &tour0, "2"),
        3 + 1
    );
    // No temporal update line (its instant is not finite), nor a legend entry.
    let angles = figure(&figures, "angles.svg");
    assert_eq!(
        polylines(angles, &colour(update_colour(UpdateKind::Temporal)), "1"),
        0
    );
}

#[test]
fn headings_unwrap_across_north() {
    // 350 deg then 10 deg is a 20 deg turn, not a 340 deg one; the reference starts near it.
    let a = unwrapped_deg(
        [350f64.to_radians(), 10f64.to_radians(), 30f64.to_radians()],
        None,
    );
    let tolerance = 1e-9; // degrees: only rounding of to_degrees
    for (got, want) in a.iter().zip([350.0, 370.0, 390.0]) {
        assert!((got - want).abs() < tolerance, "{a:?}");
    }
    let b = unwrapped_deg([-5f64.to_radians()], Some(350.0));
    assert!((b[0] - 355.0).abs() < tolerance, "{b:?}");
}

#[test]
fn runs_split_on_gaps_and_keys() {
    let key = [0, 0, 0, 1, 1, 1];
    let keep = [true, false, true, true, true, false];
    assert_eq!(runs(6, |i| keep[i], |i| key[i]), vec![0..1, 2..3, 3..5]);
    assert!(runs(0, |_| true, |_| 0).is_empty());
}

#[test]
fn extents_are_never_empty() {
    assert_eq!(Extent::of([], 1.0), Extent { lo: -1.0, hi: 1.0 });
    let one = Extent::of([3.0, f64::NAN], 2.0);
    assert!(one.lo < 3.0 && one.hi > 3.0 && (one.span() - 2.0).abs() < 1e-12);
}

#[test]
fn the_plot_error_renders_with_its_code() {
    let e = PlotError::Draw {
        figure: "xy.svg".to_string(),
        message: "an error of the SVG backend".to_string(),
    };
    insta::assert_snapshot!(crate::diagnostic::render_diagnostic("flight", "", e, false));
}
