//! The planar figures: `xy.svg` (top view, equal aspect) and `xz.svg` (side view). Obstacles
//! are drawn as their footprints seen from above and as their projection on the x-z plane from
//! the side. The helpers on the scene's extent are shared with `three_d`.

use super::{
    draw_paths, finite, flown_at, quiet_corner, update_colour, update_kinds, update_name, Drawn,
    Extent, Scene, FONT,
};
use crate::ir::Shape;
use crate::plan::compile::NodeRole;
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// Segments of the circle outlines (footprints and wireframes).
const CIRCLE_SEGMENTS: usize = 48;
/// Smallest axis span, m: keeps a single point or a planar mission's z axis readable.
const MIN_SPAN_M: f64 = 2.0;

/// Every finite point of the figure's content: flown, reference, nodes, obstacle corners.
pub(super) fn content(scene: &Scene) -> Vec<Vector3<f64>> {
    let s = &scene.flight.record.samples;
    let mut points: Vec<Vector3<f64>> = s.iter().map(|x| x.position_m).collect();
    points.extend(s.iter().filter(|x| !x.dwelling).map(|x| x.reference_m));
    points.extend(scene.plan.nodes.iter().map(|n| n.config.position_m));
    for o in &scene.mission.obstacles.items {
        match o.shape {
            Shape::Box(b) => points.extend([b.min_m, b.max_m]),
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => points.extend([
                Vector3::new(center_m.x - radius_m, center_m.y - radius_m, z_min_m),
                Vector3::new(center_m.x + radius_m, center_m.y + radius_m, z_max_m),
            ]),
        }
    }
    points.retain(|p| finite(p.as_slice()));
    points
}

pub(super) fn extent(points: &[Vector3<f64>], axis: usize) -> Extent {
    Extent::of(points.iter().map(|p| p[axis]), MIN_SPAN_M)
}

/// The closed outline of a circle of radius `r` about `(cx, cy)`.
pub(super) fn circle(cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    (0..=CIRCLE_SEGMENTS)
        .map(|k| {
            let a = TAU * k as f64 / CIRCLE_SEGMENTS as f64;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// A planar view: `a` and `b` are the axes (0 = x, 1 = y, 2 = z).
struct View {
    a: usize,
    b: usize,
    title: &'static str,
    equal_aspect: bool,
}

const WIDTH_PX: u32 = 900;
const MARGIN_PX: u32 = 15;
const X_LABELS_PX: u32 = 45;
const Y_LABELS_PX: u32 = 60;

pub(super) fn xy(scene: &Scene, svg: &mut String) -> Drawn {
    let view = View {
        a: 0,
        b: 1,
        title: "Top view (x-y): flown and reference paths",
        equal_aspect: true,
    };
    planar(scene, &view, svg)
}

pub(super) fn xz(scene: &Scene, svg: &mut String) -> Drawn {
    let view = View {
        a: 0,
        b: 2,
        title: "Side view (x-z): flown and reference paths",
        equal_aspect: false,
    };
    planar(scene, &view, svg)
}

fn planar(scene: &Scene, view: &View, svg: &mut String) -> Drawn {
    let points = content(scene);
    let (mut ea, mut eb) = (extent(&points, view.a), extent(&points, view.b));
    // The canvas's height follows the data's aspect (within 400..900 px), so that an equal
    // aspect fills it; the ranges are then widened to the exact pixel ratio of the plot area.
    let plot_w = f64::from(WIDTH_PX - Y_LABELS_PX - 2 * MARGIN_PX);
    let overhead = f64::from(X_LABELS_PX + 2 * MARGIN_PX + 40);
    let height = (plot_w * eb.span() / ea.span() + overhead).clamp(400.0, 900.0) as u32;
    let root = SVGBackend::with_string(svg, (WIDTH_PX, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let area = root.titled(view.title, (FONT, 20))?;
    if view.equal_aspect {
        let (w, h) = frame(&area)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?
            .plotting_area()
            .dim_in_pixel();
        let scale = (ea.span() / f64::from(w.max(1))).max(eb.span() / f64::from(h.max(1)));
        ea = ea.widened_to(scale * f64::from(w));
        eb = eb.widened_to(scale * f64::from(h));
    }
    let mut chart = frame(&area).build_cartesian_2d(ea.range(), eb.range())?;
    let names = ["x (m, east)", "y (m, north)", "z (m, up)"];
    chart
        .configure_mesh()
        .x_desc(names[view.a])
        .y_desc(names[view.b])
        .axis_desc_style((FONT, 15))
        .label_style((FONT, 12))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let (a, b) = (view.a, view.b);
    let obstacle_fill = RGBColor(160, 160, 160).mix(0.45);
    for o in &scene.mission.obstacles.items {
        let outline: Vec<(f64, f64)> = match (o.shape, b) {
            (Shape::Box(bx), _) => {
                let (lo, hi) = ((bx.min_m[a], bx.min_m[b]), (bx.max_m[a], bx.max_m[b]));
                vec![lo, (hi.0, lo.1), hi, (lo.0, hi.1), lo]
            }
            (
                Shape::Cylinder {
                    center_m, radius_m, ..
                },
                1,
            ) => circle(center_m.x, center_m.y, radius_m),
            (
                Shape::Cylinder {
                    center_m,
                    radius_m,
                    z_min_m,
                    z_max_m,
                },
                _,
            ) => {
                let (x0, x1) = (center_m.x - radius_m, center_m.x + radius_m);
                vec![
                    (x0, z_min_m),
                    (x1, z_min_m),
                    (x1, z_max_m),
                    (x0, z_max_m),
                    (x0, z_min_m),
                ]
            }
        };
        let top_left = outline
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(x, y), p| {
                (x.min(p.0), y.max(p.1))
            });
        chart.draw_series([Polygon::new(outline.clone(), obstacle_fill.filled())])?;
        chart.draw_series([PathElement::new(outline, RGBColor(90, 90, 90))])?;
        chart.draw_series([EmptyElement::at(top_left)
            + Text::new(
                o.name.clone(),
                (3, 3),
                (FONT, 12).into_font().color(&RGBColor(70, 70, 70)),
            )])?;
    }
    let s = &scene.flight.record.samples;
    draw_paths(&mut chart, s, |p| (p[a], p[b]))?;
    let updates = &scene.flight.record.updates;
    for kind in update_kinds(updates) {
        let colour = update_colour(kind);
        let at = updates
            .iter()
            .filter(|(_, k)| *k == kind)
            .filter_map(|(t, _)| flown_at(scene.flight, *t));
        chart
            .draw_series(at.map(|p| TriangleMarker::new((p[a], p[b]), 5, colour.filled())))?
            .label(update_name(kind))
            .legend(move |(x, y)| TriangleMarker::new((x + 8, y), 5, colour.filled()));
    }
    for n in &scene.plan.nodes {
        let p = n.config.position_m;
        if !finite(p.as_slice()) {
            continue;
        }
        let marker = match n.role {
            NodeRole::Base => Rectangle::new([(-5, -5), (5, 5)], BLACK.filled()).into_dyn(),
            NodeRole::Inspect => Circle::new((0, 0), 5, BLACK.filled()).into_dyn(),
            NodeRole::Waypoint => Circle::new((0, 0), 5, BLACK.stroke_width(2)).into_dyn(),
        };
        chart.draw_series([EmptyElement::at((p[a], p[b]))
            + marker
            + Text::new(n.name.clone(), (7, -16), (FONT, 13))])?;
    }
    if !s.is_empty() {
        let mut drawn: Vec<(f64, f64)> = s
            .iter()
            .flat_map(|x| {
                [
                    (x.position_m[a], x.position_m[b]),
                    (x.reference_m[a], x.reference_m[b]),
                ]
            })
            .collect();
        drawn.extend(
            scene
                .plan
                .nodes
                .iter()
                .map(|n| (n.config.position_m[a], n.config.position_m[b])),
        );
        chart
            .configure_series_labels()
            .position(quiet_corner(drawn, ea, eb))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .label_font((FONT, 13))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The chart's frame (margins, label areas) on `area`.
fn frame<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
) -> ChartBuilder<'a, 'b, SVGBackend<'b>> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABELS_PX)
        .y_label_area_size(Y_LABELS_PX);
    builder
}
