//! The flight report as one self-contained HTML page (`missionc sim FILE --report OUT.html`,
//! `docs/simulation.md`): the summary, a table per tour with a row per point (outcome, time,
//! distance, dwell accuracy), the figures of [`super::plot`] inline, and with `--monte-carlo`
//! the success rate and the error percentiles.
//!
//! Self-contained means a page that shows the same offline, on any machine: the style is
//! inline, the figures are inline SVG, and nothing else is loaded: no script, no font, no
//! image, no link. The page says so to the browser too: its Content-Security-Policy allows
//! inline style and nothing else, so a resource that slipped in would be refused (and logged
//! as an error, which the browser check of `tests/consumers/report/` fails on).
//!
//! Pure: [`page`] returns the text and the CLI writes it (atomically, `sim::write` when it
//! cannot). Every text is escaped ([`markup::escape`]) and every number checked finite before
//! it is written ([`markup::number`], `sim::non_finite` otherwise). The same flight gives the
//! same bytes: the page holds no date. The markup is also well-formed XML (void elements
//! closed with `/>`), which lets the tests read it with an XML parser.

mod markup;
mod sections;

use super::flight::Flight;
use super::monte_carlo::MonteCarloReport;
use super::plot::PlotError;
use crate::ir::Mission;
use crate::plan::Plan;
use markup::escape;

/// Why the report page could not be written.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ReportError {
    #[error("internal error: the flight report holds a non-finite number at `{field}`")]
    #[diagnostic(
        code(sim::non_finite),
        help("this is a bug in missionc: please report it with the mission file")
    )]
    NonFinite { field: String },
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plot(#[from] PlotError),
    /// Raised by the command line, which writes the files.
    #[error("cannot write {path}: {reason}")]
    #[diagnostic(
        code(sim::write),
        help("`--report` names a file in an existing folder you may write to, `--plot` a folder that can be created there")
    )]
    Write { path: String, reason: String },
}

/// The Monte Carlo runs shown with the flight, and the seed they were drawn from.
#[derive(Debug, Clone, Copy)]
pub struct MonteCarlo<'a> {
    pub report: &'a MonteCarloReport,
    pub seed: u64,
}

/// The report page of `flight` (the plan flown in the mission's own wind) and, when given,
/// of the Monte Carlo runs of the same plan.
pub fn page(
    mission: &Mission,
    plan: &Plan,
    flight: &Flight,
    monte_carlo: Option<MonteCarlo>,
) -> Result<String, ReportError> {
    let figures = super::plot::figures(mission, plan, flight)?;
    let title = format!("{}: flight report", mission.name);
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\"/>\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n\
         <meta name=\"generator\" content=\"missionc {}\"/>\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n",
        env!("CARGO_PKG_VERSION"),
        escape(&title),
    );
    html += &sections::header(mission, &flight.report);
    // With Monte Carlo runs, the flight is the one of the mission's own gusts among others.
    let caption = match monte_carlo {
        Some(_) => "The flight in the mission's own wind",
        None => "The flight",
    };
    html += &sections::summary(mission, &flight.report, caption)?;
    if let Some(mc) = monte_carlo {
        html += &sections::monte_carlo(mc)?;
    }
    html += &sections::tours(&flight.report)?;
    html += &sections::figures(&figures);
    html += &format!(
        "<footer>Written by <code>missionc sim</code> {}: one file, nothing loaded from \
         elsewhere.</footer>\n</main>\n</body>\n</html>\n",
        env!("CARGO_PKG_VERSION")
    );
    Ok(html)
}

/// What the page may load: inline style, nothing else (no script, font, image or frame).
const CSP: &str =
    "default-src 'none'; style-src 'unsafe-inline'; base-uri 'none'; form-action 'none'";

/// The page's style sheet.
const STYLE: &str = include_str!("html/style.css");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_policy_and_the_style_load_nothing() {
        assert!(!STYLE.contains("url(") && !STYLE.contains("@import"));
        assert!(!STYLE.contains("@font-face"));
        assert!(CSP.starts_with("default-src 'none';") && !CSP.contains("script"));
    }
}
