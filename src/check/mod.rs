//! Stage 2: the syntax tree to the checked, SI-unit [`Mission`] IR.
//!
//! The checker resolves every item and field against the schema, converts every quantity to SI,
//! and enforces the language's rules (ranges, physical domains, limits, the thesis's
//! accessibility and controllability conditions, obstacles, endurance). It does not stop at the
//! first problem: it returns every independent diagnostic it found, and the IR only when none
//! of them is an error.

mod capability;
mod control;
pub mod docs;
mod environment;
pub mod error;
mod fields;
mod items;
mod limits;
mod places;
mod rules;
pub mod schema;
pub mod survey;
mod values;
mod vehicle;

pub use error::CheckError;

use crate::ir::Mission;
use crate::syntax::ast;
use miette::Diagnostic;

/// Where diagnostics are collected.
pub type Sink = Vec<CheckError>;

/// The outcome of checking: the IR when there are no errors, and every diagnostic (warnings
/// included) in source order.
#[derive(Debug, Clone)]
pub struct Checked {
    pub mission: Option<Mission>,
    pub diagnostics: Vec<CheckError>,
    /// How many points each survey that could be generated made (for the language server).
    pub surveys: Vec<survey::SurveyCount>,
}

/// Checks a parsed file. `source` is the text it was parsed from (diagnostics quote it).
pub fn check(source: &str, file: &ast::File) -> Checked {
    let mut reader = values::Reader {
        sink: Vec::new(),
        source,
    };
    let parts = items::lower_file(&mut reader, file);
    let (mission, surveys) = match parts {
        Some(parts) => rules::finish(&mut reader, parts),
        None => (None, Vec::new()),
    };
    let mut diagnostics = reader.sink;
    diagnostics.sort_by_key(|d| {
        d.labels()
            .and_then(|mut l| l.next())
            .map_or(0, |l| l.offset())
    });
    let has_error = diagnostics
        .iter()
        .any(|d| d.severity().unwrap_or(miette::Severity::Error) == miette::Severity::Error);
    Checked {
        mission: if has_error { None } else { mission },
        diagnostics,
        surveys,
    }
}

// Exact comparisons here are of values copied or zero by construction, not computed.
#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use crate::ir::{Shape, Task, TrajectoryMethod, VehicleKind};
    use std::f64::consts::PI;

    const VIADUCT: &str = include_str!("../../missions/viaduct-pier.mission");

    fn mission(src: &str) -> crate::ir::Mission {
        let outcome = crate::check_source(src);
        match outcome.mission {
            Some(m) => m,
            None => panic!("expected a clean mission, got {:#?}", outcome.problems),
        }
    }

    /// The codes of `src`'s problems, in order.
    pub(super) fn codes(src: &str) -> Vec<String> {
        crate::check_source(src)
            .problems
            .iter()
            .map(|p| p.code_string())
            .collect()
    }

    // Conversions multiply exact decimal factors by pi/180 or 60: a few ulps.
    const TOL: f64 = 1e-12;

    #[test]
    fn the_normative_example_lowers_to_si() {
        let m = mission(VIADUCT);
        assert_eq!(m.name, "Viaduct pier inspection");
        let Some(origin) = m.origin else {
            panic!("the example has an origin")
        };
        assert!((origin.lat_rad - 49.433_f64.to_radians()).abs() < TOL);
        assert!((origin.alt_m - 10.0).abs() < TOL);
        assert_eq!(m.vehicle.endurance_s, Some(18.0 * 60.0));
        let VehicleKind::Quadrotor(q) = &m.vehicle.kind else {
            panic!("quadrotor")
        };
        assert!((q.mass_kg - 1.6).abs() < TOL && (q.thrust_n.max - 30.0).abs() < TOL);
        let Some(v) = m.limits.vertical else {
            panic!("a 3D mission")
        };
        assert!((v.path_angle_rad.max - 20.0_f64.to_radians()).abs() < TOL);
        assert!((m.limits.turn_rate_radps.min + 30.0_f64.to_radians()).abs() < TOL);
        assert_eq!(m.wind.steady.len(), 3);
        assert!((m.wind.steady[1].from_s - 10.0).abs() < TOL);
        assert!((m.wind.gusts[0].peak_mps.z + 2.0).abs() < TOL);
        assert!((m.wind.venturi[0].factor - 1.4).abs() < TOL);
        assert!((m.obstacles.clearance_m - 2.0).abs() < TOL);
        assert!(
            matches!(m.obstacles.items[1].shape, Shape::Cylinder { radius_m, .. } if (radius_m - 3.0).abs() < TOL)
        );
        let Task::Inspect(points) = &m.task else {
            panic!("inspection mission")
        };
        assert_eq!(points.len(), 3);
        assert!((points[0].config.heading_rad - PI).abs() < TOL);
        assert!((points[2].dwell_s - 60.0).abs() < TOL);
        assert_eq!(m.planner.trajectory, TrajectoryMethod::Optimal);
        assert_eq!((m.planner.intervals, m.planner.seed), (60, 7));
        assert_eq!(m.control.q_diag, vec![100.0, 100.0, 1e4, 10.0, 10.0, 10.0]);
        assert_eq!(m.control.operating_points.len(), 2);
        assert!((m.supervision.arrival_tolerance_s - 3.0).abs() < TOL);
    }

    #[test]
    fn headings_are_normalised_and_units_convert() {
        let src = VIADUCT
            .replace(
                "heading 180 deg speed 0.5 m/s dwell 40 s",
                "heading -90 deg speed 1.8 km/h dwell 1 min",
            )
            .replace(
                "heading 0 deg speed 0.5 m/s",
                "heading 720 deg speed 0.5 m/s",
            );
        let m = mission(&src);
        let Task::Inspect(points) = &m.task else {
            panic!("inspection mission")
        };
        assert!((points[0].config.heading_rad - 1.5 * PI).abs() < TOL);
        assert!((points[0].config.speed_mps - 0.5).abs() < TOL);
        assert!((points[0].dwell_s - 60.0).abs() < TOL);
        assert!(points[1].config.heading_rad.abs() < TOL);
    }

    #[test]
    fn optional_items_take_their_documented_defaults() {
        let src = "mission \"m\" {\n  vehicle \"v\" point_mass {}\n  limits {\n    speed 1 m/s .. 2 m/s\n    turn_rate -1 deg/s .. 1 deg/s\n    accel -1 m/s^2 .. 1 m/s^2\n  }\n  base \"b\" at (0, 0, 5) m heading 0 deg speed 1 m/s\n  waypoint \"w\" at (10, 0, 5) m heading 0 deg speed 1 m/s\n}\n";
        let m = mission(src);
        assert!(m.limits.vertical.is_none(), "no path_angle limit: planar");
        assert_eq!(m.vehicle.endurance_s, None);
        assert!(m.origin.is_none() && m.wind.steady.is_empty() && m.obstacles.items.is_empty());
        assert_eq!(m.obstacles.clearance_m, super::items::DEFAULT_CLEARANCE_M);
        assert_eq!(m.planner, super::items::DEFAULT_PLANNER);
        assert_eq!(m.supervision, super::items::DEFAULT_SUPERVISION);
        assert_eq!(m.control.r_scale, 1e4);
        assert!(matches!(m.task, Task::Waypoints(ref w) if w.len() == 1));
    }

    #[test]
    fn independent_errors_are_all_reported() {
        let src = VIADUCT
            .replace("mass      1.6 kg", "mass      1.6 m")
            .replace("speed 0.5 m/s dwell 60 s", "speed 9 m/s dwell 60 s")
            .replace("seed         7", "seed         7.5")
            .replace("clearance 2 m", "clearance -2 m");
        let mut c = codes(&src);
        c.sort();
        assert_eq!(
            c,
            vec![
                "mission::not_an_integer",
                "mission::out_of_domain",
                "mission::outside_limits",
                "mission::unit_mismatch"
            ]
        );
    }

    #[test]
    fn wind_reaching_the_maximum_speed_is_an_error_and_gusts_warn() {
        let steady = VIADUCT.replace(
            "steady (1.5, 0, 0) m/s from 10 s",
            "steady (3, 0, 0) m/s from 10 s",
        );
        // 3 m/s times the Venturi factor 1.4 is 4.2 m/s, above the 4 m/s maximum.
        assert_eq!(codes(&steady), vec!["mission::wind_exceeds_speed"]);
        let gust = VIADUCT.replace("gust \"G1\" (0, 0, -2) m/s", "gust \"G1\" (0, 0, -3) m/s");
        // |(0.5, 0, -3)| * 1.4 = 4.26 m/s during the gust window (400 s, after the last segment).
        let outcome = crate::check_source(&gust);
        assert_eq!(outcome.problems.len(), 1);
        assert!(!outcome.has_errors() && outcome.mission.is_some());
        assert_eq!(
            outcome.problems[0].code_string(),
            "mission::gust_exceeds_speed"
        );
    }

    #[test]
    fn the_endurance_bound_is_a_lower_bound() {
        // P1-east is |(106, 40, 9)| = 113.65 m from home; ground speed at most 4 + 1.5 * 1.4 =
        // 6.1 m/s (18.63 s), climbing 9 m at most 4 sin 20 deg + 2.1 m/s (2.6 s): out and back
        // plus the 40 s dwell is 77.26 s. deck-mid gets a 1 s dwell so that only P1-east binds.
        let base = VIADUCT.replace("dwell 60 s", "dwell 1 s");
        let unreachable = |src: &str| {
            codes(src)
                .iter()
                .filter(|c| *c == "mission::unreachable_point")
                .count()
        };
        assert_eq!(
            unreachable(&base.replace("endurance 18 min", "endurance 77 s")),
            1
        );
        assert_eq!(
            unreachable(&base.replace("endurance 18 min", "endurance 78 s")),
            0
        );
    }
}
