//! Issue 7's end-to-end acceptance over every mission in `missions/`: the mission plans; its
//! plan follows the JSON Schema; every tour stays within the endurance budget; every point is
//! visited once (waypoints in order); every sample respects the limits, reaches its leg's
//! configurations and keeps the clearance (`plan::trajectory::verify`, independent of the
//! planners); and the plan, flown in closed loop (`sim`), succeeds.
//!
//! The missions are taken from the directory, so a new example is covered without listing it.
//! They are planned and flown in parallel (one thread each): the bridge and the viaduct take
//! tens of seconds in the test profile.

use crate::examples::example_files;
use missionc::control::rclf::wrap_angle;
use missionc::ir::{Mission, Task};
use missionc::plan::compile::{NodeRole, Plan};
use missionc::plan::hover::yaw_rate_radps;
use missionc::plan::trajectory::{verify, Tolerance};
use missionc::plan::Trajectory;
use missionc::sim::flight::fly;
use missionc::wind::WindField;

#[test]
fn every_example_mission_plans_validly_and_flies() {
    let files = example_files();
    assert!(files.len() >= 7, "{files:?}");
    let failures: Vec<String> = std::thread::scope(|scope| {
        let runs: Vec<_> = files
            .iter()
            .map(|path| scope.spawn(move || end_to_end(path)))
            .collect();
        runs.into_iter()
            .zip(&files)
            .filter_map(|(run, path)| match run.join() {
                Ok(Ok(summary)) => {
                    eprintln!("{summary}");
                    None
                }
                Ok(Err(why)) => Some(format!("{}: {why}", path.display())),
                Err(_) => Some(format!("{}: panicked", path.display())),
            })
            .collect()
    });
    assert!(failures.is_empty(), "{failures:#?}");
}

fn end_to_end(path: &std::path::Path) -> Result<String, String> {
    let source = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mission = missionc::check_source(&source)
        .mission
        .ok_or("does not check")?;
    let plan = missionc::plan::compile(&mission).map_err(|e| format!("plan: {e}"))?;
    let json = missionc::emit::plan_json(&plan).map_err(|e| format!("emit: {e}"))?;
    let value: serde_json::Value = serde_json::from_str(&json).map_err(|e| e.to_string())?;
    crate::schema::validate(&value)?;
    // What a ground station would read: the plan back, verified against its mission.
    match missionc::emit::read_plan(&json, &mission) {
        Ok(read) if read == plan => {}
        Ok(_) => return Err("read back: another plan".into()),
        Err(e) => return Err(format!("read back: {e}")),
    }
    check_points(&mission, &plan)?;
    check_samples(&mission, &plan)?;
    let flight =
        fly(&mission, &plan, &WindField::new(&mission.wind)).map_err(|e| format!("sim: {e}"))?;
    let r = &flight.report;
    if !r.success || !r.is_finite() || r.tours.len() != plan.tours.len() {
        return Err(format!("sim: not a success: {r:?}"));
    }
    if r.tours.iter().any(|t| !t.back_at_base) {
        return Err("sim: a tour did not come back".into());
    }
    Ok(format!(
        "{}: {} tours, {:.1} s planned; flown: {}/{} points, error max {:.2} m, clearance {:?}",
        mission.name,
        plan.tours.len(),
        plan.total_flight_time_s(),
        r.points_inspected,
        r.points_total,
        r.max_position_error_m,
        r.min_clearance_m
    ))
}

/// Tours from the base, within the budget, every point once (waypoints: in order).
pub(crate) fn check_points(mission: &Mission, plan: &Plan) -> Result<(), String> {
    let points = plan.nodes.len() - 1;
    let mut seen = vec![0usize; plan.nodes.len()];
    for tour in &plan.tours {
        if tour.nodes.first() != Some(&0) {
            return Err(format!("a tour does not leave the base: {:?}", tour.nodes));
        }
        let interior = match mission.task {
            Task::Inspect(_) if tour.nodes.last() != Some(&0) => {
                return Err(format!("a tour does not come back: {:?}", tour.nodes))
            }
            Task::Inspect(_) => &tour.nodes[1..tour.nodes.len() - 1],
            _ => &tour.nodes[1..],
        };
        for &i in interior {
            seen[i] += 1;
        }
        // Flight time from the legs themselves: yaw, trajectory and the time on the arrival point
        // (its dwell, or the loiter of whole orbits that covers it).
        let flown: f64 = tour
            .legs
            .iter()
            .map(|l| l.flight_s() + plan.nodes[l.to].on_point_s())
            .sum();
        // Sums of ~100 s terms: rounding well under 1e-9 s.
        if (flown - tour.flight_time_s).abs() > 1e-6 {
            return Err(format!(
                "flight time {} vs legs {flown}",
                tour.flight_time_s
            ));
        }
        if let Some(budget) = mission.vehicle.tour_budget_s() {
            if flown > budget + 1e-6 {
                return Err(format!("a tour takes {flown} s, the budget is {budget} s"));
            }
        }
    }
    match mission.task {
        Task::Track(_) => {
            if !plan.tours.is_empty() || plan.reference.is_none() {
                return Err("a track mission has its reference and no tours".into());
            }
        }
        Task::Waypoints(_) => {
            let order: Vec<usize> = (0..=points).collect();
            if plan.tours.len() != 1 || plan.tours[0].nodes != order {
                return Err("a waypoint mission flies its points in order, once".into());
            }
        }
        Task::Inspect(_) => {
            if let Some(i) = (1..=points).find(|&i| seen[i] != 1) {
                return Err(format!(
                    "`{}` is visited {} times",
                    plan.nodes[i].name, seen[i]
                ));
            }
            if plan.nodes[1..].iter().any(|n| n.role != NodeRole::Inspect) {
                return Err("inspection nodes".into());
            }
        }
    }
    Ok(())
}

/// Every leg passes the independent checker on its own problem: limits to 1e-9, boundary
/// configurations to 1e-6, clearance (the planners' acceptance tolerance).
pub(crate) fn check_samples(mission: &Mission, plan: &Plan) -> Result<(), String> {
    let wind = WindField::new(&mission.wind);
    for tour in &plan.tours {
        for leg in &tour.legs {
            let point = plan.nodes[leg.from].config;
            let problem = plan.leg_problem(mission, &wind, leg);
            // The departure heading is the point's, or the one yawed to on the spot at the yaw
            // rate in `departure_yaw_s` (rounding of one product).
            let turn = wrap_angle(problem.from.heading_rad - point.heading_rad).abs();
            if (turn - leg.departure_yaw_s * yaw_rate_radps(mission)).abs() > 1e-9 {
                return Err(format!(
                    "leg {} -> {} turns {turn} rad in a yaw of {} s",
                    leg.from, leg.to, leg.departure_yaw_s
                ));
            }
            // A vehicle that stops at its points yaws from the arrival heading to the point's
            // (none at the base).
            let target = &plan.nodes[leg.to];
            let turn = if plan.stops() && target.role != NodeRole::Base {
                wrap_angle(target.config.heading_rad - problem.to.heading_rad).abs()
            } else {
                0.0
            };
            if (turn - leg.arrival_yaw_s * yaw_rate_radps(mission)).abs() > 1e-9 {
                return Err(format!(
                    "leg {} -> {} turns {turn} rad in an arrival yaw of {} s",
                    leg.from, leg.to, leg.arrival_yaw_s
                ));
            }
            verify(&leg.trajectory, &problem, &Tolerance::default())
                .map_err(|v| format!("leg {} -> {}: {v}", leg.from, leg.to))?;
        }
    }
    if let Some(reference) = &plan.reference {
        check_reference(mission, reference)?;
    }
    Ok(())
}

/// A track's reference: speed and path angle within the limits, clear of the obstacles.
fn check_reference(mission: &Mission, r: &Trajectory) -> Result<(), String> {
    let l = &mission.limits;
    for s in &r.samples {
        // Limits to the planners' 1e-9.
        let speed_ok = (l.speed_mps.min - 1e-9..=l.speed_mps.max + 1e-9).contains(&s.speed_mps);
        let gamma_ok = l.vertical.as_ref().is_none_or(|v| {
            (v.path_angle_rad.min - 1e-9..=v.path_angle_rad.max + 1e-9).contains(&s.path_angle_rad)
        });
        let clear = mission
            .obstacles
            .items
            .iter()
            .all(|o| o.shape.distance(&s.position_m) >= mission.obstacles.clearance_m - 1e-9);
        if !(speed_ok && gamma_ok && clear) {
            return Err(format!("reference sample at {} s: {s:?}", s.t_s));
        }
    }
    Ok(())
}
