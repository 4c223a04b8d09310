//! Flies generated missions (`missionc::corpus`) as `missionc sim` would and prints what
//! happened (issue 19's figures): how many of the missions that plan fly to success, by
//! vehicle; why the others failed; the least clearance flown against the mission's; the
//! quadrotors' distance to their points while dwelling; and, with `--monte-carlo K`, the
//! success rate of K runs in random gusts per mission. `bench/flights.sh` runs it.
//!
//! ```text
//! cargo run --release --example flights -- [--count N] [--seed S] [--monte-carlo K] [--law thesis|product] [--vehicle quadrotor|point_mass|airship] [--quiet]
//! ```

mod common;

use common::{median_p95_max, percentile, seeds_row};
use missionc::corpus::generate;
use missionc::ir::{ControlLaw, VehicleKind};
use missionc::sim::flight::{fly, Flight};
use missionc::sim::monte_carlo::monte_carlo;
use missionc::sim::report::PointOutcome;
use missionc::wind::WindField;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    count: u64,
    seed: u64,
    monte_carlo: usize,
    quiet: bool,
    /// `--law thesis`: every mission flown by the thesis's law (the product's by default).
    thesis: bool,
    /// `--vehicle NAME`: only the missions of that generated vehicle (`quadrotor`,
    /// `point_mass`, `airship`).
    vehicle: Option<String>,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        count: 100,
        seed: 1,
        monte_carlo: 0,
        quiet: false,
        thesis: false,
        vehicle: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--count" => a.count = value()?.parse().map_err(|e| format!("--count: {e}"))?,
            "--seed" => a.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--monte-carlo" => {
                a.monte_carlo = value()?
                    .parse()
                    .map_err(|e| format!("--monte-carlo: {e}"))?
            }
            "--quiet" => a.quiet = true,
            "--law" => match value()?.as_str() {
                "thesis" => a.thesis = true,
                "product" => a.thesis = false,
                other => return Err(format!("--law: `thesis` or `product`, not {other}")),
            },
            "--vehicle" => a.vehicle = Some(value()?),
            "--bench" => {}
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

/// One planned mission, flown.
struct Flown {
    seed: u64,
    kind: String,
    vehicle: &'static str,
    clearance_m: f64,
    quadrotor: bool,
    /// `Err`: the flight could not be flown (its diagnostic).
    flight: Result<Flight, String>,
    flight_wall_s: f64,
    /// Monte Carlo: (runs, successes, runs closer than half the clearance).
    monte_carlo: Option<(usize, usize, usize)>,
}

/// Plans and flies seed `seed`; `None` when it does not check clean or plan.
fn fly_seed(seed: u64, runs: usize, thesis: bool, only: Option<&str>) -> Option<Flown> {
    let g = generate(seed);
    if only.is_some_and(|v| v != g.vehicle.name()) {
        return None;
    }
    let outcome = missionc::check_source(&g.source);
    let errors = outcome.has_errors();
    let mut mission = outcome.mission.filter(|_| !errors)?;
    if thesis {
        mission.control.law = ControlLaw::Thesis;
    }
    let plan = missionc::plan::compile(&mission).ok()?;
    let kind = format!("{} / {}", g.structure.name(), g.vehicle.name());
    let clock = Instant::now();
    let flight = fly(&mission, &plan, &WindField::new(&mission.wind)).map_err(|e| e.to_string());
    let flight_wall_s = clock.elapsed().as_secs_f64();
    let clearance_m = mission.obstacles.clearance_m;
    let monte_carlo = (runs > 0).then(|| match monte_carlo(&mission, &plan, runs, seed) {
        Ok(r) => {
            let close = r
                .outcomes
                .iter()
                .filter(|o| {
                    !mission.obstacles.items.is_empty()
                        && o.min_clearance_m.is_some_and(|c| c < 0.5 * clearance_m)
                })
                .count();
            (r.runs, r.successes, close)
        }
        Err(_) => (runs, 0, 0),
    });
    Some(Flown {
        seed,
        kind,
        vehicle: g.vehicle.name(),
        clearance_m,
        quadrotor: matches!(mission.vehicle.kind, VehicleKind::Quadrotor(_)),
        flight,
        flight_wall_s,
        monte_carlo,
    })
}

/// Why a flight failed, in words (the first reason that applies).
fn failure(f: &Flight) -> String {
    let r = &f.report;
    if r.collision {
        return "collision".into();
    }
    let points = r.tours.iter().flat_map(|t| &t.points);
    if points.clone().any(|p| p.outcome == PointOutcome::Missed) {
        return "point missed".into();
    }
    if points.clone().any(|p| !p.counts()) {
        return "point overshot".into();
    }
    if !r.unvisited.is_empty() {
        return "point not flown to".into();
    }
    if r.tours.iter().any(|t| !t.back_at_base) {
        return "not back at the base".into();
    }
    if r.tours
        .iter()
        .any(|t| t.endurance_margin_s.is_some_and(|m| m < 0.0))
    {
        return "endurance exceeded".into();
    }
    "other".into()
}

fn main() -> ExitCode {
    let a = match args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("flights: {e}");
            return ExitCode::from(2);
        }
    };
    let flown: Vec<Flown> = (a.seed..a.seed + a.count)
        .into_par_iter()
        .filter_map(|seed| fly_seed(seed, a.monte_carlo, a.thesis, a.vehicle.as_deref()))
        .collect();
    // By kind: (flown, succeeded).
    let mut by_kind: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut reasons: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let (mut succeeded, mut intrusions, mut half) = (0usize, 0usize, 0usize);
    let mut dwell_m: Vec<f64> = Vec::new();
    let mut dwell_deg: Vec<f64> = Vec::new();
    let mut walls: Vec<f64> = Vec::new();
    // The slowest flight: (wall time, seed).
    let mut slowest: Option<(f64, u64)> = None;
    // Chatter of each rate, per flight (sign changes per second), by vehicle.
    let mut chatter: BTreeMap<&str, [Vec<f64>; 3]> = BTreeMap::new();
    let (mut mc_runs, mut mc_successes, mut mc_close) = (0usize, 0usize, 0usize);
    // Monte Carlo by vehicle: (runs, successes).
    let mut mc_by_vehicle: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for f in &flown {
        let entry = by_kind.entry(f.kind.clone()).or_default();
        entry.0 += 1;
        walls.push(f.flight_wall_s);
        if slowest.is_none_or(|(w, _)| f.flight_wall_s > w) {
            slowest = Some((f.flight_wall_s, f.seed));
        }
        if let Some((runs, ok, close)) = f.monte_carlo {
            mc_runs += runs;
            mc_successes += ok;
            mc_close += close;
            let by = mc_by_vehicle.entry(f.vehicle).or_default();
            by.0 += runs;
            by.1 += ok;
        }
        let flight = match &f.flight {
            Ok(flight) => flight,
            Err(e) => {
                reasons
                    .entry(format!("not flown: {e}"))
                    .or_default()
                    .push(f.seed);
                continue;
            }
        };
        let r = &flight.report;
        let rates = chatter.entry(f.vehicle).or_default();
        for (k, c) in r.chatter_per_s.iter().enumerate() {
            rates[k].push(*c);
        }
        if let Some(c) = r.min_clearance_m {
            // Up to the 1 mm of the clearance's rounding.
            if c < f.clearance_m - 1e-3 {
                intrusions += 1;
                if !a.quiet {
                    println!(
                        "seed {} ({}): least clearance {c:.2} m of {} m",
                        f.seed, f.kind, f.clearance_m
                    );
                }
            }
            if c < 0.5 * f.clearance_m {
                half += 1;
            }
        }
        if f.quadrotor {
            dwell_m.extend(
                r.tours
                    .iter()
                    .flat_map(|t| &t.points)
                    .filter(|p| p.outcome == PointOutcome::Reached)
                    .filter_map(|p| p.dwell_farthest_m),
            );
            dwell_deg.extend(
                r.tours
                    .iter()
                    .flat_map(|t| &t.points)
                    .filter(|p| p.outcome == PointOutcome::Reached)
                    .filter_map(|p| p.dwell_heading_error_rad)
                    .map(f64::to_degrees),
            );
        }
        if r.success {
            succeeded += 1;
            entry.1 += 1;
        } else {
            let why = failure(flight);
            if !a.quiet {
                println!("seed {} ({}): {why}", f.seed, f.kind);
            }
            reasons.entry(why).or_default().push(f.seed);
        }
    }
    let n = flown.len();
    println!();
    println!("seeds {}..{}", a.seed, a.seed + a.count - 1);
    println!("| | missions |");
    println!("|---|---|");
    println!("| planned and flown | {n} |");
    println!(
        "| succeeded | {succeeded} ({:.1} %) |",
        100.0 * succeeded as f64 / n.max(1) as f64
    );
    for (why, seeds) in &reasons {
        println!("{}", seeds_row(&format!("failed: {why}"), seeds, 10));
    }
    println!("| flown inside the clearance | {intrusions} |");
    println!("| closer than half the clearance | {half} |");
    println!();
    println!("| structure / vehicle | flown | succeeded |");
    println!("|---|---|---|");
    for (kind, (k, ok)) in &by_kind {
        println!("| {kind} | {k} | {ok} |");
    }
    println!();
    // No quadrotor point (no quadrotor flown, e.g. `--vehicle airship`): no dwell figures.
    if !dwell_m.is_empty() {
        println!(
            "quadrotor dwell, farthest from the point (m): {} over {} points",
            median_p95_max(&mut dwell_m, 2),
            dwell_m.len()
        );
        println!(
            "quadrotor dwell, largest heading error (deg): {}",
            median_p95_max(&mut dwell_deg, 1)
        );
    }
    println!("chatter: sign changes per second of flight of each commanded rate (the airship's: its actuators' thrust, bank and attack rates)");
    for (vehicle, rates) in &mut chatter {
        for (k, name) in ["path-angle rate", "turn rate", "acceleration"]
            .iter()
            .enumerate()
        {
            println!("  {vehicle}, {name}: {}", median_p95_max(&mut rates[k], 2));
        }
    }
    if a.monte_carlo > 0 {
        println!(
            "monte carlo: {mc_successes} of {mc_runs} runs succeeded ({:.1} %), {mc_close} closer than half the clearance",
            100.0 * mc_successes as f64 / mc_runs.max(1) as f64
        );
        for (vehicle, (runs, ok)) in &mc_by_vehicle {
            println!(
                "  {vehicle}: {ok} of {runs} ({:.1} %)",
                100.0 * *ok as f64 / (*runs).max(1) as f64
            );
        }
    }
    walls.sort_by(f64::total_cmp);
    println!(
        "flight wall time (s, in parallel with others): median {:.3}, max {:.3}{}",
        percentile(&walls, 0.5),
        walls.last().copied().unwrap_or(f64::NAN),
        slowest.map_or(String::new(), |(_, seed)| format!(" (seed {seed})"))
    );
    ExitCode::SUCCESS
}
