//! `3d.svg`: plotters' 3D chart of the flown and reference paths, the points, and the obstacles
//! as wireframes.

use super::views::{circle, content, extent};
use super::{draw_paths, finite, Drawn, Extent, Scene, FONT};
use crate::ir::Shape;
use nalgebra::Vector3;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// Plotters' 3D chart has its vertical axis second: our (x, y, z) is drawn at (y, z, x), a
/// cyclic permutation, so that the view stays right-handed (swapping two axes would mirror it).
fn up(p: &Vector3<f64>) -> (f64, f64, f64) {
    (p.y, p.z, p.x)
}

pub(super) fn three_d(scene: &Scene, svg: &mut String) -> Drawn {
    let points = content(scene);
    let (ex, ey, ez) = (extent(&points, 0), extent(&points, 1), extent(&points, 2));
    let root = SVGBackend::with_string(svg, (900, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let area = root.titled("3D view: flown and reference paths", (FONT, 20))?;
    let mut chart = ChartBuilder::on(&area).margin(20).build_cartesian_3d(
        ey.range(),
        ez.range(),
        ex.range(),
    )?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style((FONT, 11))
        .light_grid_style(RGBColor(235, 235, 235))
        .max_light_lines(4)
        .draw()?;
    // Axis titles beside the edges plotters ticks at this yaw: east along the edge at the
    // largest north, north along the one at the largest east, up on the vertical at both.
    let axis_font = (FONT, 15).into_font();
    let mid = |e: Extent| 0.5 * (e.lo + e.hi);
    for (text, at, offset) in [
        ("x (m, east)", (ey.hi, ez.lo, mid(ex)), (30, 30)),
        ("y (m, north)", (mid(ey), ez.lo, ex.hi), (-110, 30)),
        ("z (m, up)", (ey.lo, ez.hi, ex.hi), (-30, -30)),
    ] {
        chart.draw_series([EmptyElement::at(at) + Text::new(text, offset, axis_font.clone())])?;
    }
    let grey = RGBColor(90, 90, 90);
    for o in &scene.mission.obstacles.items {
        for edge in wireframe(&o.shape) {
            chart.draw_series([PathElement::new(
                edge.iter().map(up).collect::<Vec<_>>(),
                grey,
            )])?;
        }
    }
    let s = &scene.flight.record.samples;
    draw_paths(&mut chart, s, up)?;
    for n in scene
        .plan
        .nodes
        .iter()
        .filter(|n| finite(n.config.position_m.as_slice()))
    {
        chart.draw_series([EmptyElement::at(up(&n.config.position_m))
            + Circle::new((0, 0), 4, BLACK.filled())
            + Text::new(n.name.clone(), (6, -14), (FONT, 12))])?;
    }
    if !s.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .label_font((FONT, 13))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The edges of an obstacle: a box's twelve, a cylinder's two rims and four vertical lines.
fn wireframe(shape: &Shape) -> Vec<Vec<Vector3<f64>>> {
    match *shape {
        Shape::Box(b) => {
            let corner = |i: usize| {
                Vector3::from_fn(|axis, _| {
                    if i >> axis & 1 == 0 {
                        b.min_m[axis]
                    } else {
                        b.max_m[axis]
                    }
                })
            };
            // Corners differing in one bit share an edge.
            (0..8)
                .flat_map(|i| (0..3).map(move |axis| (i, i | 1 << axis)))
                .filter(|(i, j)| i != j)
                .map(|(i, j)| vec![corner(i), corner(j)])
                .collect()
        }
        Shape::Cylinder {
            center_m,
            radius_m,
            z_min_m,
            z_max_m,
        } => {
            let rim = |z: f64| {
                circle(center_m.x, center_m.y, radius_m)
                    .into_iter()
                    .map(|(x, y)| Vector3::new(x, y, z))
                    .collect()
            };
            let mut edges: Vec<Vec<Vector3<f64>>> = vec![rim(z_min_m), rim(z_max_m)];
            for k in 0..4 {
                let a = TAU * k as f64 / 4.0;
                let (x, y) = (
                    center_m.x + radius_m * a.cos(),
                    center_m.y + radius_m * a.sin(),
                );
                edges.push(vec![
                    Vector3::new(x, y, z_min_m),
                    Vector3::new(x, y, z_max_m),
                ]);
            }
            edges
        }
    }
}
