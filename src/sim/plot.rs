//! The flight's SVG figures (`missionc sim --plot DIR`), after the thesis's simulation figures
//! (3.3.3, Figures 3.17-3.19; 4.4, Figures 4.2-4.6): a 3D view, x-y and x-z views with the
//! obstacles, the reference and flown (gamma, chi, V) over time, the control inputs and the
//! position error.
//!
//! Pure: [`figures`] returns the SVG documents as strings (plotters' SVG backend writing into a
//! `String`); the CLI writes the files. plotters is built without its font features: its SVG
//! backend writes text as `<text>` elements that the viewer renders, and lays labels out with a
//! crude width estimate, so no system font library is needed.
//!
//! Conventions of every figure: flown paths in their tour's colour ([`tour_colour`]), the
//! reference in thin translucent black; the reference (and the error) is not drawn while the
//! vehicle dwells (the record holds no reference then); non-finite values are left out.

mod three_d;
mod time;
mod views;

#[cfg(test)]
mod tests;

use super::flight::supervisor::UpdateKind;
use super::flight::Flight;
use crate::ir::Mission;
use crate::plan::Plan;
use nalgebra::Vector3;
use plotters::style::RGBColor;
use std::ops::Range;

/// One SVG document and the file name it is meant for.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub file_name: String,
    pub svg: String,
}

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum PlotError {
    #[error("cannot draw the figure {figure}: {message}")]
    #[diagnostic(
        code(sim::plot),
        help("the flight itself is fine (see the report); please report this mission")
    )]
    Draw { figure: String, message: String },
}

/// What a drawing function returns: plotters' errors, boxed (each is generic in the backend).
type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A figure's drawing function: the scene into an SVG string.
type Draw = fn(&Scene, &mut String) -> Drawn;

/// Every figure of a flown mission, in a fixed order: `3d.svg`, `xy.svg`, `xz.svg`,
/// `angles.svg`, `controls.svg`, `errors.svg`. An empty record gives empty (but well-formed)
/// charts.
pub fn figures(mission: &Mission, plan: &Plan, flight: &Flight) -> Result<Vec<Figure>, PlotError> {
    let scene = Scene {
        mission,
        plan,
        flight,
    };
    let drawers: [(&str, Draw); 6] = [
        ("3d.svg", three_d::three_d),
        ("xy.svg", views::xy),
        ("xz.svg", views::xz),
        ("angles.svg", time::angles),
        ("controls.svg", time::controls),
        ("errors.svg", time::errors),
    ];
    drawers
        .into_iter()
        .map(|(name, draw)| {
            let mut svg = String::new();
            draw(&scene, &mut svg).map_err(|e| PlotError::Draw {
                figure: name.to_string(),
                message: e.to_string(),
            })?;
            Ok(Figure {
                file_name: name.to_string(),
                svg,
            })
        })
        .collect()
}

/// What the figures are drawn from.
struct Scene<'a> {
    mission: &'a Mission,
    plan: &'a Plan,
    flight: &'a Flight,
}

/// The font of every label (the viewer picks the face).
const FONT: &str = "sans-serif";

/// The reference's lines: thin, near-black (not the axes' black), translucent.
const REFERENCE: RGBColor = RGBColor(30, 30, 30);
const REFERENCE_OPACITY: f64 = 0.6;

/// A legend's line sample: a bar 16 px long and `2 half_height_px` thick.
fn swatch<C: plotters::style::Color>(
    colour: C,
    half_height_px: i32,
) -> impl Fn((i32, i32)) -> plotters::element::Rectangle<(i32, i32)> {
    move |(x, y)| {
        plotters::element::Rectangle::new(
            [(x, y - half_height_px), (x + 16, y + half_height_px)],
            colour.filled(),
        )
    }
}

/// The reference's runs (one thin line per run, labelled once) and the flown runs (one colour
/// and label per tour), each point projected by `at` onto the chart: what the 3D, x-y and x-z
/// views share. Dwell is not on the reference; non-finite samples break the lines.
fn draw_paths<CT>(
    chart: &mut plotters::chart::ChartContext<'_, plotters::backend::SVGBackend<'_>, CT>,
    s: &[super::report::RecordSample],
    at: impl Fn(&Vector3<f64>) -> CT::From,
) -> Drawn
where
    CT: plotters::coord::CoordTranslate,
    CT::From: Clone + 'static,
{
    use plotters::style::Color;
    let reference = REFERENCE.mix(REFERENCE_OPACITY);
    let reference_runs = runs(
        s.len(),
        |i| !s[i].dwelling && finite(s[i].reference_m.as_slice()),
        |i| s[i].tour,
    );
    for (k, r) in reference_runs.into_iter().enumerate() {
        let line = s[r].iter().map(|x| at(&x.reference_m));
        let anno = chart.draw_series(plotters::series::LineSeries::new(
            line,
            reference.stroke_width(1),
        ))?;
        if k == 0 {
            anno.label("reference").legend(swatch(reference, 1));
        }
    }
    let mut labelled = Vec::new();
    for r in runs(
        s.len(),
        |i| finite(s[i].position_m.as_slice()),
        |i| s[i].tour,
    ) {
        let tour = s[r.start].tour;
        let colour = tour_colour(tour);
        let line = s[r].iter().map(|x| at(&x.position_m));
        let anno = chart.draw_series(plotters::series::LineSeries::new(
            line,
            colour.stroke_width(2),
        ))?;
        if !labelled.contains(&tour) {
            labelled.push(tour);
            anno.label(format!("flown, tour {}", tour + 1))
                .legend(swatch(colour, 2));
        }
    }
    Ok(())
}

/// The flown path's colour of tour `k` (Tableau 10, cycled).
fn tour_colour(k: usize) -> RGBColor {
    const TABLEAU: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    TABLEAU[k % TABLEAU.len()]
}

/// The colour marking an update of this kind.
fn update_colour(kind: UpdateKind) -> RGBColor {
    match kind {
        UpdateKind::Periodic => RGBColor(150, 150, 150),
        UpdateKind::Spatial => RGBColor(200, 0, 0),
        UpdateKind::Temporal => RGBColor(120, 0, 160),
    }
}

fn update_name(kind: UpdateKind) -> &'static str {
    match kind {
        UpdateKind::Periodic => "periodic update",
        UpdateKind::Spatial => "spatial update",
        UpdateKind::Temporal => "temporal update",
    }
}

/// The update kinds that occur at a finite instant, in a fixed order (for legends).
fn update_kinds(updates: &[(f64, UpdateKind)]) -> Vec<UpdateKind> {
    [
        UpdateKind::Periodic,
        UpdateKind::Spatial,
        UpdateKind::Temporal,
    ]
    .into_iter()
    .filter(|k| updates.iter().any(|(t, u)| u == k && t.is_finite()))
    .collect()
}

/// The smallest and largest of finite values, widened by 5 % on each side (and to at least
/// `min_span`) so that no axis range is empty; `(-1, 1)` without any finite value.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    fn of(values: impl IntoIterator<Item = f64>, min_span: f64) -> Extent {
        let (lo, hi) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo > hi {
            return Extent { lo: -1.0, hi: 1.0 };
        }
        let pad = (0.05 * (hi - lo)).max(0.5 * (min_span - (hi - lo)).max(0.0));
        Extent {
            lo: lo - pad,
            hi: hi + pad,
        }
    }

    fn span(&self) -> f64 {
        self.hi - self.lo
    }

    /// Widened about its centre to `span` (if larger).
    fn widened_to(self, span: f64) -> Extent {
        let extra = 0.5 * (span - self.span()).max(0.0);
        Extent {
            lo: self.lo - extra,
            hi: self.hi + extra,
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// The chart corner where the legend hides the fewest of `points`: the one whose quarter-size
/// box (a third of each axis) holds the fewest; upper right on ties.
fn quiet_corner(
    points: impl IntoIterator<Item = (f64, f64)>,
    x: Extent,
    y: Extent,
) -> plotters::chart::SeriesLabelPosition {
    use plotters::chart::SeriesLabelPosition::{LowerLeft, LowerRight, UpperLeft, UpperRight};
    let corners = [UpperRight, UpperLeft, LowerRight, LowerLeft];
    let mut counts = [0usize; 4];
    for (a, b) in points {
        let (u, v) = ((a - x.lo) / x.span(), (b - y.lo) / y.span());
        let (left, right, low, high) = (u < 1.0 / 3.0, u > 2.0 / 3.0, v < 1.0 / 3.0, v > 2.0 / 3.0);
        for (k, inside) in [high && right, high && left, low && right, low && left]
            .into_iter()
            .enumerate()
        {
            counts[k] += usize::from(inside);
        }
    }
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    corners[best].clone()
}

/// Maximal runs of consecutive indices of `0..n` on which `keep` holds and `key` is constant.
fn runs<K: PartialEq>(
    n: usize,
    keep: impl Fn(usize) -> bool,
    key: impl Fn(usize) -> K,
) -> Vec<Range<usize>> {
    let mut out: Vec<Range<usize>> = Vec::new();
    for i in (0..n).filter(|&i| keep(i)) {
        match out.last_mut() {
            Some(r) if r.end == i && key(r.start) == key(i) => r.end = i + 1,
            _ => out.push(i..i + 1),
        }
    }
    out
}

/// The flown position at mission time `t` (linear between records; `None` outside the record).
fn flown_at(flight: &Flight, t: f64) -> Option<Vector3<f64>> {
    let s = &flight.record.samples;
    let j = s.partition_point(|x| x.t_s <= t);
    let a = &s[j.checked_sub(1)?];
    let p = match s.get(j) {
        Some(b) if a.tour == b.tour && b.t_s > a.t_s => {
            a.position_m + (b.position_m - a.position_m) * ((t - a.t_s) / (b.t_s - a.t_s))
        }
        _ => a.position_m,
    };
    Some(p).filter(|p| finite(p.as_slice()))
}

/// Whether every coordinate is finite.
fn finite(p: &[f64]) -> bool {
    p.iter().all(|v| v.is_finite())
}

/// Angles `a` (rad) unwrapped to degrees: each value moved by whole turns to lie within half a
/// turn of the previous one, the first one within half a turn of `near` (deg), so that a
/// heading crossing 0 or a reference written in `[-pi, pi)` draws as one continuous line.
fn unwrapped_deg(a: impl IntoIterator<Item = f64>, near: Option<f64>) -> Vec<f64> {
    let mut prev = near;
    a.into_iter()
        .map(|x| {
            let d = x.to_degrees();
            if !d.is_finite() {
                return d;
            }
            let v = match prev {
                Some(p) => d + 360.0 * ((p - d) / 360.0).round(),
                None => d,
            };
            prev = Some(v);
            v
        })
        .collect()
}
