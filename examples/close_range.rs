//! Close-range quality (issue 18, item 6): random pairs of configurations 0.5-5 turning radii
//! apart (the regime of points around one pier), calm and in a 1.5 m/s wind, planar and 3D,
//! each planned by the fast generator and by collocation from several starts: the product's
//! (warm-started from the fast leg, windings |k| <= 1), the straight-line guess, and windings
//! |k| <= 2. Prints the fast generator's time over the best start's (median, p90, max) and
//! how far the product's collocation is above the best start (max, count above 1 %).
//!
//! ```text
//! cargo run --release --example close_range -- [PAIRS] [SEED]
//! ```

use missionc::ir::{Configuration, Interval, Limits, Obstacles, VerticalLimits};
use missionc::plan::collocation::{self, Options};
use missionc::plan::{geometric, LegProblem};
use missionc::wind::WindField;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// SplitMix64 (Steele, Lea & Flood 2014).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A quadrotor's ordinary limits (those of `missions/viaduct-pier.mission`).
fn limits(planar: bool) -> Limits {
    Limits {
        speed_mps: Interval { min: 0.2, max: 4.0 },
        vertical: (!planar).then_some(VerticalLimits {
            path_angle_rad: Interval {
                min: -20f64.to_radians(),
                max: 20f64.to_radians(),
            },
            climb_rate_radps: Interval {
                min: -15f64.to_radians(),
                max: 15f64.to_radians(),
            },
        }),
        turn_rate_radps: Interval {
            min: -30f64.to_radians(),
            max: 30f64.to_radians(),
        },
        accel_mps2: Interval {
            min: -1.25,
            max: 1.25,
        },
        span: Default::default(),
    }
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[(((sorted.len() - 1) as f64) * q).round() as usize]
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench");
    let pairs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut rng = Rng(seed);
    let obstacles = Obstacles {
        clearance_m: 0.0,
        items: Vec::new(),
    };
    let (mut fast_ratio, mut product_ratio) = (Vec::new(), Vec::new());
    let mut failed = 0;
    for k in 0..pairs {
        let planar = k % 2 == 0;
        let l = limits(planar);
        let radius = l.speed_mps.max / l.turn_rate_radps.max;
        let d = rng.uniform(0.5, 5.0) * radius;
        let bearing = rng.uniform(0.0, TAU);
        let dz = if planar { 0.0 } else { rng.uniform(-3.0, 3.0) };
        let config = |rng: &mut Rng, p: Vector3<f64>| Configuration {
            position_m: p,
            path_angle_rad: 0.0,
            heading_rad: rng.uniform(0.0, TAU),
            speed_mps: rng.uniform(0.3, 3.0),
        };
        let from = config(&mut rng, Vector3::new(0.0, 0.0, 10.0));
        let to = config(
            &mut rng,
            Vector3::new(d * bearing.cos(), d * bearing.sin(), 10.0 + dz),
        );
        let w = if k % 4 >= 2 {
            let chi = rng.uniform(0.0, TAU);
            Vector3::new(1.5 * chi.cos(), 1.5 * chi.sin(), 0.0)
        } else {
            Vector3::zeros()
        };
        let wind = WindField::constant(w);
        let problem = LegProblem {
            from,
            to,
            limits: &l,
            wind: &wind,
            start_s: 0.0,
            obstacles: &obstacles,
        };
        let Ok(fast) = geometric::plan(&problem) else {
            failed += 1;
            continue;
        };
        let product = Options {
            intervals: 60,
            ..Options::default()
        };
        let wider = Options {
            windings: 2,
            ..product
        };
        let solve = |options: &Options, guess| {
            collocation::solve_refined(&problem, options, guess, 2)
                .ok()
                .map(|s| s.duration_s)
        };
        let starts = [
            solve(&product, Some(&fast)),
            solve(&product, None),
            solve(&wider, Some(&fast)),
        ];
        let Some(best) = starts.iter().flatten().copied().reduce(f64::min) else {
            failed += 1;
            continue;
        };
        fast_ratio.push(fast.duration_s() / best);
        if std::env::var("CLOSE_RANGE_LIST").is_ok() && !planar {
            let flat = limits(true);
            let mut to2 = to;
            to2.position_m.z = from.position_m.z;
            let p2 = LegProblem {
                to: to2,
                limits: &flat,
                ..problem
            };
            let s = fast
                .samples
                .iter()
                .map(|s| s.position_m.z)
                .fold(f64::NEG_INFINITY, f64::max);
            println!(
                "  planar fast {:?}, dz {:.2}, zmax {:.2}, samples {}",
                geometric::leg_time(&p2),
                to.position_m.z - from.position_m.z,
                s,
                fast.samples.len()
            );
        }
        if std::env::var("CLOSE_RANGE_LIST").is_ok() {
            println!("  from {:?}\n  to {:?}\n  wind {:?}", from, to, w);
            println!(
                "pair {k}: planar {planar} wind {:.1} d/R {:.2} fast {:.2} best {:.2} starts {:?}",
                w.norm(),
                d / radius,
                fast.duration_s(),
                best,
                starts
            );
        }
        // The product's collocation, or its fast leg when it fails (what the plan keeps).
        product_ratio.push(starts[0].unwrap_or(fast.duration_s()) / best);
    }
    fast_ratio.sort_by(f64::total_cmp);
    product_ratio.sort_by(f64::total_cmp);
    let n = fast_ratio.len();
    println!("{n} pairs at 0.5-5 turning radii (seed {seed}), {failed} without any solution");
    println!(
        "fast / best collocation: median {:.4}, p90 {:.4}, max {:.4}",
        percentile(&fast_ratio, 0.5),
        percentile(&fast_ratio, 0.9),
        fast_ratio[n - 1]
    );
    let above = product_ratio.iter().filter(|r| **r > 1.01).count();
    println!(
        "product collocation / best start: median {:.5}, max {:.5}, {above} of {n} above 1 %",
        percentile(&product_ratio, 0.5),
        product_ratio[n - 1]
    );
}
