//! Errors of the route solver (`RouteError`) and of the VRPLIB reader (`VrplibError`). Codes are
//! stable (`route::...`); messages say what was found, the help line what to change.

use crate::span::Span;
use miette::Diagnostic;
use thiserror::Error;

/// Why an instance has no solution, or cannot be solved as given.
#[derive(Debug, Clone, Error, Diagnostic, PartialEq)]
pub enum RouteError {
    #[error(
        "point {id} cannot be served by any tour: going there, serving it and coming back takes \
         {round_trip:.3}, the endurance (maximum tour duration) is {limit}"
    )]
    #[diagnostic(
        code(route::unservable_point),
        help("raise the endurance, or drop the point (or move the base closer to it)")
    )]
    UnservablePoint {
        /// The point's label (the VRPLIB node id for files).
        id: usize,
        round_trip: f64,
        limit: f64,
    },

    #[error(
        "the endurance {limit} is too small for any tour: the shortest out-and-back tour, to point \
         {id}, takes {round_trip:.3}"
    )]
    #[diagnostic(
        code(route::endurance_too_small),
        help("the endurance must at least cover the shortest out-and-back trip")
    )]
    EnduranceTooSmall {
        limit: f64,
        id: usize,
        round_trip: f64,
    },

    #[error("point {id} demands {demand}, more than the vehicle capacity {capacity}")]
    #[diagnostic(
        code(route::over_capacity),
        help("no single tour can carry this demand: raise the capacity or split the point")
    )]
    OverCapacity {
        id: usize,
        demand: f64,
        capacity: f64,
    },

    #[error("{vehicles} vehicle(s) of capacity {capacity} cannot carry the total demand {demand}")]
    #[diagnostic(
        code(route::fleet_too_small),
        help("raise the number of vehicles or the capacity")
    )]
    FleetTooSmall {
        vehicles: usize,
        capacity: f64,
        demand: f64,
    },

    #[error("no feasible solution with at most {vehicles} tour(s) was found")]
    #[diagnostic(
        code(route::no_feasible_solution),
        help("the fleet bound may be too tight for the endurance and capacity; give the search more time or allow more tours")
    )]
    NoFeasibleSolution { vehicles: usize },

    #[error("invalid routing instance: {reason}")]
    #[diagnostic(
        code(route::invalid_instance),
        help("the matrix must be square, with finite non-negative entries, and every per-point vector one entry per point")
    )]
    InvalidInstance { reason: String },
}

/// A problem in a VRPLIB file, with a span into its text.
#[derive(Debug, Clone, Error, Diagnostic, PartialEq)]
pub enum VrplibError {
    #[error("malformed VRPLIB: {message}")]
    #[diagnostic(code(route::parse))]
    Parse {
        message: String,
        #[label("{label}")]
        span: Span,
        label: String,
        #[help]
        help: String,
    },

    #[error("missing {what}")]
    #[diagnostic(code(route::missing))]
    Missing {
        what: String,
        #[label("required by this instance")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("unsupported {what} `{found}`")]
    #[diagnostic(code(route::unsupported))]
    Unsupported {
        what: String,
        found: String,
        #[label("not supported")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("inconsistent VRPLIB: {message}")]
    #[diagnostic(code(route::inconsistent))]
    Inconsistent {
        message: String,
        #[label("{label}")]
        span: Span,
        label: String,
        #[help]
        help: String,
    },
}

/// Renders any route diagnostic with miette, like `diagnostic::render` does for missions; the
/// source is optional (solver errors have no span).
pub fn render<D>(file_name: &str, source: Option<&str>, diagnostic: &D, color: bool) -> String
where
    D: Diagnostic + Clone + Send + Sync + 'static,
{
    use miette::{GraphicalReportHandler, GraphicalTheme, NamedSource};
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_links(false);
    let mut report = miette::Report::new(diagnostic.clone());
    if let Some(text) = source {
        report = report.with_source_code(NamedSource::new(file_name, text.to_string()));
    }
    let mut out = String::new();
    match handler.render_report(&mut out, report.as_ref()) {
        Ok(()) => out,
        Err(_) => format!("{diagnostic}\n"),
    }
}
