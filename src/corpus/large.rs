//! Large generated missions, for measuring how the stages scale with the number of points
//! (`benches/check.rs`, `benches/large.rs`, `examples/large.rs`): a viaduct 2 km long with 20
//! piers, a deck and a Venturi region, and as many inspection points as asked for, spread
//! around the piers in rings and levels, all clear of the obstacles. Deterministic: the same
//! count gives the same text.

use std::fmt::Write;

/// The viaduct mission with `points` inspection points (a quadrotor, `planner { trajectory
/// fast }`, a forecast with one step). Its text has `points + 51` lines. It checks with one
/// warning, `mission::limits_beyond_vehicle` (the turn rate is more than the quadrotor's tilt
/// gives at its top speed: planning uses less), kept so that the check benchmark's text stays
/// the one its figures were first measured on.
pub fn viaduct(points: usize) -> String {
    let mut s = String::from(
        "mission \"generated viaduct\" {\n\
         \x20 vehicle \"quad\" quadrotor {\n    mass 1.6 kg\n    inertia (0.02, 0.02, 0.04) kg*m^2\n\
         \x20   arm 0.25 m\n    thrust 0 N .. 30 N\n    endurance 10 h\n  }\n\
         \x20 limits {\n    speed 0.2 m/s .. 6 m/s\n    path_angle -20 deg .. 20 deg\n\
         \x20   climb_rate -15 deg/s .. 15 deg/s\n    turn_rate -30 deg/s .. 30 deg/s\n\
         \x20   accel -1.25 m/s^2 .. 1.25 m/s^2\n  }\n\
         \x20 wind {\n    steady (1, 0.5, 0) m/s from 0 s\n    steady (2, 0, 0) m/s from 600 s\n\
         \x20   gust \"G\" (0, 2, -1) m/s at 300 s for 30 s\n\
         \x20   venturi \"under deck\" factor 1.3 in box (0, -12, 0) m .. (2000, 12, 18) m\n  }\n\
         \x20 obstacles {\n    clearance 2 m\n    box \"deck\" (0, -12, 18) m .. (2000, 12, 22) m\n",
    );
    for pier in 0..20 {
        let _ = writeln!(
            s,
            "    cylinder \"pier {pier}\" center ({}, 0) m radius 3 m height 0 m .. 18 m",
            50 + pier * 100
        );
    }
    s.push_str("  }\n  base \"home\" at (0, -40, 0) m heading 90 deg speed 0.5 m/s\n");
    for i in 0..points {
        let pier = i % 20;
        let ring = (i / 20) % 10;
        let level = i / 200;
        let angle = (i as f64) * 0.7;
        let radius = 6.0 + ring as f64;
        let x = 50.0 + pier as f64 * 100.0 + radius * angle.cos();
        let y = radius * angle.sin();
        let z = 1.0 + (level % 15) as f64;
        let heading = (angle.to_degrees() + 180.0) % 360.0;
        let _ = writeln!(
            s,
            "  inspect \"p{i}\" at ({x:.2}, {y:.2}, {z:.1}) m heading {heading:.1} deg speed 0.5 m/s dwell 20 s"
        );
    }
    s.push_str("  planner {\n    trajectory fast\n    seed 1\n  }\n}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viaducts_check_with_their_one_warning_in_the_announced_lines() {
        for points in [1, 250] {
            let text = viaduct(points);
            assert_eq!(text.lines().count(), points + 51, "{points} points");
            let outcome = crate::check_source(&text);
            let mission = outcome.mission.expect("checks");
            let codes: Vec<_> = outcome.problems.iter().map(|p| p.code_string()).collect();
            assert_eq!(codes, ["mission::limits_beyond_vehicle"], "{points} points");
            match &mission.task {
                crate::ir::Task::Inspect(p) => assert_eq!(p.len(), points),
                other => panic!("{other:?}"),
            }
        }
    }
}
