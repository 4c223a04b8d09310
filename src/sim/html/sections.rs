//! The sections of the report page, each a piece of HTML: the header, the summary, the Monte
//! Carlo runs, the tours with their points, the figures.

use super::markup::{badge, escape, number, optional, Table};
use super::{MonteCarlo, ReportError};
use crate::ir::{Mission, VehicleKind};
use crate::sim::monte_carlo::Percentiles;
use crate::sim::plot::Figure;
use crate::sim::report::{PointOutcome, PointReport, Report, TourReport};

type Html = Result<String, ReportError>;

/// The mission's name and the verdict.
pub fn header(mission: &Mission, r: &Report) -> String {
    let kind = match mission.vehicle.kind {
        VehicleKind::PointMass => "point mass",
        VehicleKind::Quadrotor(_) => "quadrotor",
        VehicleKind::Airship(_) => "airship",
    };
    format!(
        "<header>\n<h1>{}</h1>\n<p class=\"verdict\">{} <span class=\"vehicle\">{} ({kind})</span></p>\n</header>\n",
        escape(&mission.name),
        badge(r.success, "success", "failed"),
        escape(&mission.vehicle.name),
    )
}

/// The whole flight in one table of figures.
pub fn summary(mission: &Mission, r: &Report, caption: &str) -> Html {
    let mut t = Table::new("summary", caption, &[]);
    let text = |s: &str| vec![escape(s)];
    t.row(
        "points inspected",
        &text(&format!("{} of {}", r.points_inspected, r.points_total)),
    );
    if !r.unvisited.is_empty() {
        t.row_classed("bad", "not visited", &text(&r.unvisited.join(", ")));
    }
    if let Some(track_s) = r.track_s {
        t.row("track flown (s)", &[number(track_s, 1, "track_s")?]);
    } else {
        let planned: f64 = r.tours.iter().map(|t| t.planned_s).sum();
        let flown: f64 = r.tours.iter().map(|t| t.flown_s).sum();
        t.row("tours", &text(&r.tours.len().to_string()));
        t.row(
            "planned in the air (s)",
            &[number(planned, 1, "tours[].planned_s")?],
        );
        t.row(
            "flown in the air (s)",
            &[number(flown, 1, "tours[].flown_s")?],
        );
    }
    t.row(
        "position error, max (m)",
        &[number(r.max_position_error_m, 2, "max_position_error_m")?],
    );
    t.row(
        "position error, rms (m)",
        &[number(r.rms_position_error_m, 2, "rms_position_error_m")?],
    );
    t.row(
        "updates, periodic / anticipated",
        &text(&format!(
            "{} / {}",
            r.periodic_updates, r.anticipated_updates
        )),
    );
    match r.min_clearance_m {
        Some(c) => {
            let cell = number(c, 2, "min_clearance_m")?;
            if r.collision {
                t.row_classed("bad", "COLLISION, clearance (m)", &[cell]);
            } else {
                t.row("minimum obstacle clearance (m)", &[cell]);
            }
        }
        None => t.row("obstacles", &text("none")),
    }
    let rates = match mission.vehicle.kind {
        VehicleKind::Airship(_) => "actuator rates",
        _ => "path-angle rate, turn rate, acceleration",
    };
    let mut chatter = Vec::new();
    for (k, c) in r.chatter_per_s.iter().enumerate() {
        chatter.push(number(*c, 2, &format!("chatter_per_s[{k}]"))?);
    }
    t.row(
        &format!("chatter, sign changes per s ({rates})"),
        &[chatter.join(" / ")],
    );
    Ok(format!(
        "<section id=\"summary\">\n{}</section>\n",
        t.finish()
    ))
}

/// The success rate, the percentiles and every run.
pub fn monte_carlo(mc: MonteCarlo) -> Html {
    let r = mc.report;
    let diverged = r.outcomes.iter().filter(|o| o.diverged).count();
    let rate = number(100.0 * r.success_rate, 1, "success_rate")?;
    let mut html = format!(
        "<section id=\"monte-carlo\">\n<h2>Monte Carlo: {rate} % of {} runs succeed</h2>\n\
         <p>The plan flown {} times with seeded random gusts in place of the mission's \
         (seed {}): {} runs succeed{}. The percentiles are over the runs that did not diverge.</p>\n",
        r.runs,
        r.runs,
        mc.seed,
        r.successes,
        match diverged {
            0 => String::new(),
            n => format!(", {n} diverged"),
        },
    );
    let mut q = Table::new(
        "percentiles",
        "Position error over the runs (m)",
        &["", "p50", "p90", "p99", "max"],
    );
    let cells = |p: &Percentiles, field: &str| -> Result<Vec<String>, ReportError> {
        [p.p50, p.p90, p.p99, p.max]
            .iter()
            .zip(["p50", "p90", "p99", "max"])
            .map(|(x, name)| number(*x, 2, &format!("{field}.{name}")))
            .collect()
    };
    q.row(
        "max",
        &cells(&r.max_position_error_m, "max_position_error_m")?,
    );
    q.row(
        "rms",
        &cells(&r.rms_position_error_m, "rms_position_error_m")?,
    );
    html += &q.finish();
    let mut runs = Table::new(
        "runs",
        "Every run",
        &[
            "run",
            "seed",
            "outcome",
            "max error (m)",
            "rms error (m)",
            "clearance (m)",
        ],
    );
    for (k, o) in r.outcomes.iter().enumerate() {
        let field = |name: &str| format!("outcomes[{k}].{name}");
        let outcome = if o.diverged {
            badge(false, "", "diverged")
        } else {
            badge(o.success, "success", "failed")
        };
        let (max, rms) = if o.diverged {
            ("\u{2014}".to_string(), "\u{2014}".to_string())
        } else {
            (
                number(o.max_position_error_m, 2, &field("max_position_error_m"))?,
                number(o.rms_position_error_m, 2, &field("rms_position_error_m"))?,
            )
        };
        let clearance = optional(o.min_clearance_m, 2, &field("min_clearance_m"))?;
        runs.row(
            &(k + 1).to_string(),
            &[o.seed.to_string(), outcome, max, rms, clearance],
        );
    }
    html += &format!(
        "<details>\n<summary>Every run ({})</summary>\n{}</details>\n</section>\n",
        r.runs,
        runs.finish()
    );
    Ok(html)
}

/// A table per tour: its figures, then a row per point.
pub fn tours(r: &Report) -> Html {
    if r.tours.is_empty() {
        return Ok(String::new());
    }
    let mut html = String::from("<section id=\"tours\">\n<h2>Tours</h2>\n");
    for (k, t) in r.tours.iter().enumerate() {
        html += &tour(k, t)?;
    }
    Ok(html + "</section>\n")
}

fn tour(k: usize, t: &TourReport) -> Html {
    let field = |name: &str| format!("tours[{k}].{name}");
    let done = t.points.iter().filter(|p| p.counts()).count();
    let mut html = format!(
        "<h3>Tour {}: {done} of {} points{}</h3>\n",
        k + 1,
        t.points.len(),
        if t.back_at_base {
            ""
        } else {
            ", NOT back at the base"
        }
    );
    let mut figures = Table::new(
        "tour",
        "Times and updates",
        &[
            "",
            "start (s)",
            "planned (s)",
            "flown (s)",
            "endurance margin (s)",
            "updates, periodic / anticipated",
            "failed re-plans",
            "safety stops",
            "max error (m)",
        ],
    );
    figures.row(
        &format!("tour {}", k + 1),
        &[
            number(t.start_s, 1, &field("start_s"))?,
            number(t.planned_s, 1, &field("planned_s"))?,
            number(t.flown_s, 1, &field("flown_s"))?,
            optional(t.endurance_margin_s, 1, &field("endurance_margin_s"))?,
            format!("{} / {}", t.periodic_updates, t.anticipated_updates),
            t.failed_updates.to_string(),
            t.safety_stops.to_string(),
            number(t.max_position_error_m, 2, &field("max_position_error_m"))?,
        ],
    );
    html += &figures.finish();
    let mut points = Table::new(
        "points",
        "Points",
        &[
            "point",
            "kind",
            "outcome",
            "time (s)",
            "distance (m)",
            "dwell within (m)",
            "heading error (deg)",
        ],
    );
    for (j, p) in t.points.iter().enumerate() {
        let (class, cells) = point(p, &format!("tours[{k}].points[{j}]"))?;
        points.row_classed(class, &p.name, &cells);
    }
    Ok(html + &points.finish())
}

/// A point's row class and cells.
fn point(p: &PointReport, field: &str) -> Result<(&'static str, Vec<String>), ReportError> {
    let outcome = match p.outcome {
        PointOutcome::Reached => "reached",
        PointOutcome::Overshot => "overshot",
        PointOutcome::Missed => "missed",
    };
    let class = if p.counts() { "" } else { "bad" };
    let f = |name: &str| format!("{field}.{name}");
    Ok((
        class,
        vec![
            (if p.waypoint { "waypoint" } else { "inspection" }).to_string(),
            badge(p.counts(), outcome, outcome),
            number(p.at_s, 1, &f("at_s"))?,
            number(p.distance_m, 2, &f("distance_m"))?,
            optional(p.dwell_farthest_m, 2, &f("dwell_farthest_m"))?,
            optional(
                p.dwell_heading_error_rad.map(f64::to_degrees),
                1,
                &f("dwell_heading_error_rad"),
            )?,
        ],
    ))
}

/// The figures, inline, each with its caption.
pub fn figures(figures: &[Figure]) -> String {
    let mut html =
        String::from("<section id=\"figures\">\n<h2>Figures</h2>\n<div class=\"figures\">\n");
    for f in figures {
        let caption = match f.file_name.as_str() {
            "3d.svg" => "3D view: flown and reference paths, points, obstacles",
            "xy.svg" => "Top view (x-y), with the updates on the flown path",
            "xz.svg" => "Side view (x-z), with the updates on the flown path",
            "angles.svg" => "Path angle, heading and speed: reference and flown",
            "controls.svg" => "The commanded rates",
            "errors.svg" => "Distance to the reference",
            other => other,
        };
        // The figures are plotters' SVG documents, their text already escaped; inline in HTML
        // an `svg` element needs no XML prologue (there is none) and keeps its namespace.
        html += &format!(
            "<figure>\n{}<figcaption>{}</figcaption>\n</figure>\n",
            f.svg,
            escape(caption)
        );
    }
    html + "</div>\n</section>\n"
}
