//! Plans generated missions (`missionc::corpus`) and prints what happened: how many checked
//! clean and planned, the failures by diagnostic code, the plan times (median, p95, max; of
//! all and of the planned ones; the five slowest), and every leg checked by
//! `plan::trajectory::verify`. `bench/corpus.sh` runs it on 500 missions.
//!
//! ```text
//! cargo run --release --example corpus -- [--count N] [--seed S] [--write DIR [--all]] [--quiet]
//! ```
//!
//! `--seed S` is the first seed (missions S, S+1, ...); `--write DIR` writes every mission
//! that failed to `DIR/corpus-SEED.mission`, so that `missionc plan` reproduces it (`--all`:
//! every mission).

mod common;

use common::{median_p95_max, seeds_row};
use missionc::corpus::{generate, Generated};
use missionc::ir::{Mission, Task};
use missionc::plan::suggest::Fix;
use missionc::plan::trajectory::{verify, Tolerance};
use missionc::plan::{Plan, PlanError};
use missionc::wind::WindField;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    count: u64,
    seed: u64,
    write: Option<PathBuf>,
    /// Write every mission, not only the failures.
    all: bool,
    quiet: bool,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        count: 100,
        seed: 1,
        write: None,
        all: false,
        quiet: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--count" => a.count = value()?.parse().map_err(|e| format!("--count: {e}"))?,
            "--seed" => a.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--write" => a.write = Some(PathBuf::from(value()?)),
            "--quiet" => a.quiet = true,
            "--all" => a.all = true,
            // `cargo bench` passes `--bench`.
            "--bench" => {}
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

/// What happened to one mission.
enum Outcome {
    /// Refused by `check`, with its error codes.
    Refused(Vec<String>),
    Planned {
        seconds: f64,
    },
    /// `plan` failed (code, message) after `seconds`.
    Failed {
        code: String,
        message: String,
        seconds: f64,
    },
    /// `plan` refused the mission with a diagnostic whose suggested changes, applied, make
    /// it plan (every leg verified).
    Fixed {
        code: String,
        message: String,
        seconds: f64,
    },
    /// A leg of the plan failed `verify`.
    Invalid {
        message: String,
        seconds: f64,
    },
}

fn run(g: &Generated) -> Outcome {
    let outcome = missionc::check_source(&g.source);
    let errors = outcome.has_errors();
    let Some(mission) = outcome.mission.filter(|_| !errors) else {
        let codes = outcome
            .problems
            .iter()
            .filter(|p| p.is_error())
            .map(|p| p.code_string())
            .collect();
        return Outcome::Refused(codes);
    };
    let start = Instant::now();
    let plan = missionc::plan::compile(&mission);
    let seconds = start.elapsed().as_secs_f64();
    let plan = match plan {
        Ok(plan) => plan,
        Err(e) => {
            let code = miette::Diagnostic::code(&e).map_or("plan".to_string(), |c| c.to_string());
            let message = e.to_string();
            let fixed = match &e {
                PlanError::Isolated(isolated) => {
                    !isolated.fixes.is_empty() && fixed_plans(&mission, &isolated.fixes)
                }
                // More endurance, as the help says.
                _ => e.suggested_endurance_s().is_some_and(|endurance_s| {
                    let mut m = mission.clone();
                    m.vehicle.endurance_s = Some(endurance_s);
                    plans(&m)
                }),
            };
            if fixed {
                return Outcome::Fixed {
                    code,
                    message,
                    seconds,
                };
            }
            return Outcome::Failed {
                code,
                message,
                seconds,
            };
        }
    };
    match verified(&mission, &plan) {
        Ok(()) => Outcome::Planned { seconds },
        Err(message) => Outcome::Invalid { message, seconds },
    }
}

/// Whether the mission with `fixes` applied plans, every leg verified.
fn fixed_plans(mission: &Mission, fixes: &[Fix]) -> bool {
    let mut m = mission.clone();
    if let Task::Inspect(points) = &mut m.task {
        for fix in fixes {
            if let Some(p) = points.iter_mut().find(|p| p.name == fix.point) {
                fix.apply(p);
            }
        }
    }
    plans(&m)
}

/// Whether `mission` plans, every leg verified.
fn plans(mission: &Mission) -> bool {
    missionc::plan::compile(mission).is_ok_and(|plan| verified(mission, &plan).is_ok())
}

/// Every leg of the plan passes `verify`.
fn verified(mission: &Mission, plan: &Plan) -> Result<(), String> {
    let wind = WindField::new(&mission.wind);
    for tour in &plan.tours {
        for leg in &tour.legs {
            let problem = plan.leg_problem(mission, &wind, leg);
            if let Err(v) = verify(&leg.trajectory, &problem, &Tolerance::default()) {
                return Err(format!(
                    "leg `{}` -> `{}`: {v}",
                    plan.nodes[leg.from].name, plan.nodes[leg.to].name
                ));
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let a = match args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("corpus: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(dir) = &a.write {
        if let Err(e) = std::fs::create_dir_all(dir) {
            eprintln!("corpus: cannot create {}: {e}", dir.display());
            return ExitCode::from(2);
        }
    }
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    let mut failures: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut by_kind: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
    let mut fixed: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    // (plan seconds, seed, kind) of every mission that reached `plan`.
    let mut times: Vec<(f64, u64, String)> = Vec::new();
    // Plan seconds of the missions that planned.
    let mut planned_s: Vec<f64> = Vec::new();
    let (mut clean, mut planned, mut proven) = (0usize, 0usize, 0usize);
    for seed in a.seed..a.seed + a.count {
        let g = generate(seed);
        let kind = format!("{} / {}", g.structure.name(), g.vehicle.name());
        if let (Some(dir), true) = (&a.write, a.all) {
            let path = dir.join(format!("corpus-{seed}.mission"));
            if let Err(e) = std::fs::write(&path, &g.source) {
                eprintln!("corpus: cannot write {}: {e}", path.display());
            }
        }
        let outcome = run(&g);
        let failed = |message: &str| {
            if !a.quiet {
                println!("seed {seed} ({kind}, {} points): {message}", g.points);
            }
            if let Some(dir) = &a.write {
                let path = dir.join(format!("corpus-{seed}.mission"));
                if let Err(e) = std::fs::write(&path, &g.source) {
                    eprintln!("corpus: cannot write {}: {e}", path.display());
                }
            }
        };
        match outcome {
            Outcome::Refused(codes) => {
                for c in codes {
                    *refused.entry(c).or_default() += 1;
                }
                continue;
            }
            Outcome::Planned { seconds } => {
                planned += 1;
                planned_s.push(seconds);
                times.push((seconds, seed, kind.clone()));
                by_kind.entry(kind).or_default().0 += 1;
            }
            Outcome::Failed {
                code,
                message,
                seconds,
            } => {
                failed(&format!("{code}: {message} ({seconds:.2} s)"));
                failures.entry(code).or_default().push(seed);
                times.push((seconds, seed, kind.clone()));
                by_kind.entry(kind).or_default().1 += 1;
            }
            Outcome::Fixed {
                code,
                message,
                seconds,
            } => {
                if !a.quiet {
                    println!("seed {seed} ({kind}): refused, and its fix plans: {code}: {message}");
                }
                // The reason: proven by the fail-fast test (`plan::geometric::trapped`), or
                // found by the bounded search of every layer.
                if message.contains("every trajectory") {
                    proven += 1;
                }
                fixed.entry(code).or_default().push(seed);
                times.push((seconds, seed, kind.clone()));
                by_kind.entry(kind).or_default().2 += 1;
            }
            Outcome::Invalid { message, seconds } => {
                failed(&format!("verify: {message}"));
                failures.entry("verify".into()).or_default().push(seed);
                times.push((seconds, seed, kind.clone()));
                by_kind.entry(kind).or_default().1 += 1;
            }
        }
        clean += 1;
    }
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut seconds: Vec<f64> = times.iter().map(|t| t.0).collect();
    println!();
    println!("seeds {}..{}", a.seed, a.seed + a.count - 1);
    println!("| | missions |");
    println!("|---|---|");
    println!("| generated | {} |", a.count);
    println!("| checked clean | {clean} |");
    for (code, n) in &refused {
        println!("| refused by check: {code} | {n} |");
    }
    println!(
        "| planned (every leg verified) | {planned} ({:.1} % of the clean) |",
        100.0 * planned as f64 / clean.max(1) as f64
    );
    for (code, seeds) in &fixed {
        let label = format!("refused by plan with a fix that plans: {code}");
        println!("{}", seeds_row(&label, seeds, 12));
    }
    if !fixed.is_empty() {
        let all: usize = fixed.values().map(Vec::len).sum();
        println!("| of which the first point's reason is proven (`trapped`) | {proven} of {all} |");
    }
    for (code, seeds) in &failures {
        println!("{}", seeds_row(&format!("failed: {code}"), seeds, 12));
    }
    println!();
    println!("| structure / vehicle | planned | refused with a working fix | failed |");
    println!("|---|---|---|---|");
    for (kind, (ok, bad, fix)) in &by_kind {
        println!("| {kind} | {ok} | {fix} | {bad} |");
    }
    println!();
    println!(
        "plan time (s): {} over {} plans",
        median_p95_max(&mut seconds, 3),
        seconds.len()
    );
    println!(
        "of which planned: {} over {} plans",
        median_p95_max(&mut planned_s, 3),
        planned_s.len()
    );
    let slowest: Vec<String> = times
        .iter()
        .rev()
        .take(5)
        .map(|(s, seed, kind)| format!("{seed} ({kind}) {s:.2} s"))
        .collect();
    println!("slowest: {}", slowest.join(", "));
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
