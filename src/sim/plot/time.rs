//! The figures over time: `angles.svg` (reference and flown gamma, chi, V in three stacked
//! panels, the update instants as vertical lines: the reference jumps there when a re-plan
//! starts from the measured configuration), `controls.svg` (the commanded rates) and
//! `errors.svg` (the distance to the reference, with the spatial threshold delta_min).

use super::{
    quiet_corner, runs, tour_colour, unwrapped_deg, update_colour, update_kinds, update_name,
    Drawn, Extent, Scene, FONT, REFERENCE, REFERENCE_OPACITY,
};
use crate::ir::VehicleKind;
use crate::sim::report::RecordSample;
use plotters::prelude::*;

const WIDTH_PX: u32 = 1000;
const PANEL_PX: u32 = 260;

/// A unit conversion of a plotted value.
type Convert = fn(f64) -> f64;

/// One polyline of a panel.
struct Series {
    label: Option<String>,
    colour: RGBAColor,
    width: u32,
    points: Vec<(f64, f64)>,
}

/// One chart of a figure: its y axis and its lines; horizontal lines `(value, label)`.
struct Panel {
    y_desc: String,
    series: Vec<Series>,
    levels: Vec<(f64, String)>,
}

/// The series of `values` (one per sample, non-finite where not drawn): one polyline per run of
/// drawn samples within a tour. The flown runs are in their tour's colour, labelled on the
/// first run of each tour (with the tour's number when there are several); the reference's
/// are black, labelled once.
fn series(samples: &[RecordSample], values: &[f64], label: &str, reference: bool) -> Vec<Series> {
    let mut seen: Vec<usize> = Vec::new();
    let multi_tour = samples.iter().any(|s| s.tour != samples[0].tour);
    runs(
        samples.len(),
        |i| values[i].is_finite(),
        |i| samples[i].tour,
    )
    .into_iter()
    .map(|r| {
        let tour = samples[r.start].tour;
        let first = if reference {
            seen.is_empty()
        } else {
            !seen.contains(&tour)
        };
        seen.push(tour);
        let (colour, width) = if reference {
            (REFERENCE.mix(REFERENCE_OPACITY), 1)
        } else {
            (tour_colour(tour).to_rgba(), 2)
        };
        let label = first.then(|| match (reference, multi_tour) {
            (false, true) => format!("{label}, tour {}", tour + 1),
            _ => label.to_string(),
        });
        Series {
            label,
            colour,
            width,
            points: r.map(|i| (samples[i].t_s, values[i])).collect(),
        }
    })
    .collect()
}

/// `value` of every sample where `keep` holds, non-finite elsewhere.
fn values(
    samples: &[RecordSample],
    keep: impl Fn(&RecordSample) -> bool,
    value: impl Fn(&RecordSample) -> f64,
) -> Vec<f64> {
    samples
        .iter()
        .map(|s| if keep(s) { value(s) } else { f64::NAN })
        .collect()
}

/// Heading in degrees, unwrapped along each run of drawn samples; the reference's runs start
/// within half a turn of the flown heading.
fn headings(samples: &[RecordSample]) -> (Vec<f64>, Vec<f64>) {
    let mut flown = vec![f64::NAN; samples.len()];
    let mut reference = vec![f64::NAN; samples.len()];
    for r in runs(samples.len(), |i| !samples[i].dwelling, |i| samples[i].tour) {
        let f = unwrapped_deg(samples[r.clone()].iter().map(|s| s.flown[1]), None);
        let near = f.iter().copied().find(|v| v.is_finite());
        let g = unwrapped_deg(samples[r.clone()].iter().map(|s| s.reference[1]), near);
        for (k, i) in r.enumerate() {
            flown[i] = f[k];
            reference[i] = g[k];
        }
    }
    (flown, reference)
}

pub(super) fn angles(scene: &Scene, svg: &mut String) -> Drawn {
    let s = &scene.flight.record.samples;
    let flying = |x: &RecordSample| !x.dwelling;
    let (chi_flown, chi_reference) = headings(s);
    let angle = |k: usize, reference: bool| {
        values(s, flying, move |x| {
            let v = if reference {
                x.reference[k]
            } else {
                x.flown[k]
            };
            if k == 2 {
                v
            } else {
                v.to_degrees()
            }
        })
    };
    let panel = |y_desc: &str, flown: Vec<f64>, reference: Vec<f64>| {
        let mut series = series(s, &reference, "reference", true);
        series.extend(self::series(s, &flown, "flown", false));
        Panel {
            y_desc: y_desc.to_string(),
            series,
            levels: Vec::new(),
        }
    };
    let panels = [
        panel("path angle gamma (deg)", angle(0, false), angle(0, true)),
        panel("heading chi (deg)", chi_flown, chi_reference),
        panel("airspeed V (m/s)", angle(2, false), angle(2, true)),
    ];
    stacked(
        scene,
        "Reference and flown path angle, heading and airspeed (not drawn while dwelling)",
        &panels,
        true,
        svg,
    )
}

pub(super) fn controls(scene: &Scene, svg: &mut String) -> Drawn {
    let s = &scene.flight.record.samples;
    let deg = f64::to_degrees;
    let id = |v: f64| v;
    let axes: [(&str, Convert); 3] = match scene.mission.vehicle.kind {
        VehicleKind::Airship(_) => [
            ("thrust rate T' (N/s)", id),
            ("bank rate sigma' (deg/s)", deg),
            ("incidence rate alpha' (deg/s)", deg),
        ],
        _ => [
            ("path angle rate gamma' (deg/s)", deg),
            ("turn rate chi' (deg/s)", deg),
            ("acceleration V' (m/s^2)", id),
        ],
    };
    let panels: Vec<Panel> = axes
        .iter()
        .enumerate()
        .map(|(k, (y_desc, convert))| Panel {
            y_desc: y_desc.to_string(),
            series: series(
                s,
                &values(s, |_| true, |x| convert(x.control[k])),
                "commanded",
                false,
            ),
            levels: Vec::new(),
        })
        .collect();
    stacked(
        scene,
        "Control inputs (commanded rates)",
        &panels,
        false,
        svg,
    )
}

pub(super) fn errors(scene: &Scene, svg: &mut String) -> Drawn {
    let s = &scene.flight.record.samples;
    let error = values(s, |x| !x.dwelling, |x| x.error_m);
    let tolerance = scene.plan.supervision.position_tolerance_m;
    let panels = [Panel {
        y_desc: "position error |p - p_ref| (m)".to_string(),
        series: series(s, &error, "position error", false),
        levels: vec![(tolerance, "spatial threshold delta_min".to_string())],
    }];
    stacked(
        scene,
        "Position error to the reference (not drawn while dwelling)",
        &panels,
        true,
        svg,
    )
}

/// Panels stacked over a shared time axis; with `updates`, the update instants as vertical
/// lines in every panel.
fn stacked(scene: &Scene, title: &str, panels: &[Panel], updates: bool, svg: &mut String) -> Drawn {
    let samples = &scene.flight.record.samples;
    // A lone panel (the error) gets more height than a stacked one.
    let height = (PANEL_PX * panels.len() as u32).max(400) + 40;
    let root = SVGBackend::with_string(svg, (WIDTH_PX, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let area = root.titled(title, (FONT, 20))?;
    let t = Extent::of(samples.iter().map(|s| s.t_s), 1.0);
    let record_updates = if updates {
        &scene.flight.record.updates[..]
    } else {
        &[]
    };
    for (index, (panel, area)) in panels
        .iter()
        .zip(area.split_evenly((panels.len(), 1)))
        .enumerate()
    {
        let y = Extent::of(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(panel.levels.iter().map(|l| l.0)),
            1e-3,
        );
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(t.range(), y.range())?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(panel.y_desc.as_str())
            .axis_desc_style((FONT, 14))
            .label_style((FONT, 12))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for kind in update_kinds(record_updates) {
            let colour = update_colour(kind).mix(0.7);
            let instants = record_updates
                .iter()
                .filter(|(at, k)| *k == kind && at.is_finite());
            for (n, (at, _)) in instants.enumerate() {
                let anno = chart.draw_series(LineSeries::new(
                    [(*at, y.lo), (*at, y.hi)],
                    colour.stroke_width(1),
                ))?;
                if n == 0 {
                    anno.label(update_name(kind)).legend(move |(x, y)| {
                        Rectangle::new([(x + 7, y - 6), (x + 8, y + 6)], colour.filled())
                    });
                }
            }
        }
        for (value, label) in &panel.levels {
            let colour = RGBColor(0, 140, 70);
            chart
                .draw_series(LineSeries::new(
                    [(t.lo, *value), (t.hi, *value)],
                    colour.stroke_width(1),
                ))?
                .label(label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y), (x + 16, y + 1)], colour.filled()));
        }
        for s in &panel.series {
            let colour = s.colour;
            let anno = chart.draw_series(LineSeries::new(
                s.points.iter().copied(),
                colour.stroke_width(s.width),
            ))?;
            if let Some(label) = &s.label {
                let h = s.width as i32;
                anno.label(label.as_str()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - h / 2), (x + 16, y + h - h / 2)], colour.filled())
                });
            }
        }
        // One legend, on the first panel: the others draw the same kinds of line.
        if index == 0 && panel.series.iter().any(|s| s.label.is_some()) {
            let drawn = panel.series.iter().flat_map(|s| s.points.iter().copied());
            chart
                .configure_series_labels()
                .position(quiet_corner(drawn, t, y))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(120, 120, 120))
                .label_font((FONT, 12))
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}
