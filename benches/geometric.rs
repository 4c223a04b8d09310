//! `cargo bench --bench geometric`: legs per second of the fast generator on random planar
//! pairs of the peer's S3 distribution (V in [0.01, 1] m/s, chi-dot in +-20 deg/s, V-dot in
//! +-0.12 m/s^2; start at the origin, target in [-10, 10]^2 m, speeds in [0.05, 1] m/s, headings
//! uniform), calm air, no obstacles. Target: at least 100,000 legs/s on one core for
//! `leg_time` (the travel-time matrix).
//!
//! Also the travel-time matrix of `missions/bridge-inspection.mission` as the routing asks it:
//! `leg_time` on all 272 ordered pairs of its 17 nodes (3D, 2 m/s wind, six obstacles, 64
//! pairs blocked), one after the other on one core (the matrix itself runs them on rayon).

use criterion::{criterion_group, Criterion, Throughput};
use missionc::ir::{Configuration, Interval, Limits, Obstacles};
use missionc::plan::geometric::{leg_time_with, plan, Options};
use missionc::plan::LegProblem;
use missionc::wind::WindField;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::hint::black_box;

/// xorshift64* (as `src/testing.rs`, which is test-only): uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn pairs(n: usize) -> Vec<(Configuration, Configuration)> {
    let mut rng = Rng(7);
    let c = |x: f64, y: f64, rng: &mut Rng| Configuration {
        position_m: Vector3::new(x, y, 0.0),
        path_angle_rad: 0.0,
        heading_rad: rng.range(-PI, PI).rem_euclid(2.0 * PI),
        speed_mps: rng.range(0.05, 1.0),
    };
    (0..n)
        .map(|_| {
            let from = c(0.0, 0.0, &mut rng);
            let (x, y) = (rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            (from, c(x, y, &mut rng))
        })
        .collect()
}

/// The peer's S3 limits, calm air, no obstacles.
fn calm_planar() -> (Limits, WindField, Obstacles) {
    let limits = Limits {
        speed_mps: Interval {
            min: 0.01,
            max: 1.0,
        },
        vertical: None,
        turn_rate_radps: Interval {
            min: -20f64.to_radians(),
            max: 20f64.to_radians(),
        },
        accel_mps2: Interval {
            min: -0.12,
            max: 0.12,
        },
        span: Default::default(),
    };
    let wind = WindField::constant(Vector3::zeros());
    let obstacles = Obstacles {
        clearance_m: 0.0,
        items: Vec::new(),
    };
    (limits, wind, obstacles)
}

fn bench_legs(c: &mut Criterion) {
    let (limits, wind, obstacles) = calm_planar();
    let legs = pairs(1000);
    let problem = |(from, to): &(Configuration, Configuration)| LegProblem {
        from: *from,
        to: *to,
        limits: &limits,
        wind: &wind,
        start_s: 0.0,
        obstacles: &obstacles,
    };
    let mut group = c.benchmark_group("geometric");
    group.throughput(Throughput::Elements(legs.len() as u64));
    let thesis = Options::default();
    let mut exhaustive = Options::default();
    exhaustive.search.all_turn_pairs = true;
    for (name, options) in [
        (
            "leg_time, Appendix A turns, 1000 random planar pairs",
            thesis,
        ),
        (
            "leg_time, all four turn pairs, 1000 random planar pairs",
            exhaustive,
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for pair in &legs {
                    let _ = black_box(leg_time_with(black_box(&problem(pair)), &options));
                }
            })
        });
    }
    group.bench_function(
        "plan (samples every 0.1 s), 1000 random planar pairs",
        |b| {
            b.iter(|| {
                for pair in &legs {
                    let _ = black_box(plan(black_box(&problem(pair))));
                }
            })
        },
    );
    group.finish();
}

fn bench_bridge_matrix(c: &mut Criterion) {
    let source = include_str!("../missions/bridge-inspection.mission");
    let Some(mission) = missionc::check_source(source).mission else {
        panic!("the bridge example must check");
    };
    let nodes = missionc::plan::matrix::mission_nodes(&mission);
    let wind = WindField::new(&mission.wind);
    let pairs: Vec<(Configuration, Configuration)> = nodes
        .iter()
        .enumerate()
        .flat_map(|(i, a)| {
            nodes
                .iter()
                .enumerate()
                .filter(move |(j, _)| *j != i)
                .map(move |(_, b)| (a.config, b.config))
        })
        .collect();
    let options = Options::default();
    let mut group = c.benchmark_group("geometric");
    group.throughput(Throughput::Elements(pairs.len() as u64));
    group.bench_function(
        "leg_time, bridge-inspection matrix (272 pairs, one core)",
        |b| {
            b.iter(|| {
                for (from, to) in &pairs {
                    let problem = LegProblem {
                        from: *from,
                        to: *to,
                        limits: &mission.limits,
                        wind: &wind,
                        start_s: 0.0,
                        obstacles: &mission.obstacles,
                    };
                    let _ = black_box(leg_time_with(black_box(&problem), &options));
                }
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench_legs, bench_bridge_matrix);

/// `GEOMETRIC_PASSES=n` runs `leg_time` n times over the 1000 pairs (Appendix A turns) and
/// exits without criterion: a fixed workload for instruction counts, immune to the machine's
/// load (`valgrind --tool=callgrind target/release/deps/geometric-* ` with the variable set;
/// legs = 1000 n).
fn main() {
    if let Some(passes) = std::env::var("GEOMETRIC_PASSES")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        let (limits, wind, obstacles) = calm_planar();
        let legs = pairs(1000);
        let options = Options::default();
        for _ in 0..passes {
            for (from, to) in &legs {
                let problem = LegProblem {
                    from: *from,
                    to: *to,
                    limits: &limits,
                    wind: &wind,
                    start_s: 0.0,
                    obstacles: &obstacles,
                };
                let _ = black_box(leg_time_with(black_box(&problem), &options));
            }
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
