//! The wind field: the piecewise-constant forecast, 1-cosine gusts and Venturi regions.
//!
//! `W(t, p) = (W_steady(t) + sum of gusts(t)) * F(p)`, where
//! - `W_steady(t)` is the forecast segment active at t (calm before the first one);
//! - a gust of peak vector `g` over `[t0, t0 + d]` adds `g (1 - cos(2 pi (t - t0) / d)) / 2`
//!   (zero outside its window, `g` at mid-window);
//! - `F(p)` is the product over Venturi regions of `1 + (factor - 1) s(p)`, with `s` = 1 inside
//!   the box, 0 outside, blended smoothly (C1) over a band of [`TRANSITION_M`] centred on the
//!   box's surface, so that the field is continuous in space.
//!
//! The planner may use the forecast ([`WindField::forecast`]: no gusts); the simulator flies in
//! the truth ([`WindField::truth`]: with gusts). Both include the Venturi factor.

use crate::ir::{self, Aabb};
use crate::model::WindSample;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Width of the band over which a Venturi factor blends from 1 to its value, metres: half
/// outside the box, half inside. (A choice: wide enough to keep the field smooth for the
/// integrators, narrow against the 10-20 m dimensions of a deck.)
pub const TRANSITION_M: f64 = 2.0;

/// Length of a piece of [`WindField::mean_venturi_factor`]'s midpoint rule, m.
pub const MEAN_FACTOR_STEP_M: f64 = 1.0;

/// At most this many pieces (a survey leg of kilometres: pieces of tens of metres, far from
/// the regions of a deck that matter).
pub const MEAN_FACTOR_PIECES: usize = 256;

/// The wind of a mission, ready to be sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct WindField {
    /// `(from_s, velocity)` sorted by strictly increasing time (guaranteed by `check`).
    steady: Vec<(f64, Vector3<f64>)>,
    gusts: Vec<GustShape>,
    venturi: Vec<(f64, Aabb)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct GustShape {
    peak_mps: Vector3<f64>,
    start_s: f64,
    duration_s: f64,
}

impl GustShape {
    /// The gust velocity and its time derivative at `t`.
    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let tau = t - self.start_s;
        if !(0.0..=self.duration_s).contains(&tau) {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let omega = 2.0 * PI / self.duration_s;
        let (s, c) = (omega * tau).sin_cos();
        (
            self.peak_mps * (0.5 * (1.0 - c)),
            self.peak_mps * (0.5 * omega * s),
        )
    }
}

/// Signed distance from `p` to the surface of `b`: negative inside, positive outside.
fn signed_distance(b: &Aabb, p: &Vector3<f64>) -> f64 {
    let outside = b.distance(p);
    if outside > 0.0 {
        return outside;
    }
    let depth = (0..3)
        .map(|i| (p[i] - b.min_m[i]).min(b.max_m[i] - p[i]))
        .fold(f64::INFINITY, f64::min);
    -depth
}

/// 1 deep inside, 0 far outside, the C1 smoothstep `3x^2 - 2x^3` across the band.
fn inside_weight(signed_distance_m: f64) -> f64 {
    let x = (0.5 - signed_distance_m / TRANSITION_M).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

impl WindField {
    pub fn new(wind: &ir::Wind) -> Self {
        WindField {
            steady: wind
                .steady
                .iter()
                .map(|s| (s.from_s, s.velocity_mps))
                .collect(),
            gusts: wind
                .gusts
                .iter()
                .map(|g| GustShape {
                    peak_mps: g.peak_mps,
                    start_s: g.start_s,
                    duration_s: g.duration_s,
                })
                .collect(),
            venturi: wind.venturi.iter().map(|v| (v.factor, v.region)).collect(),
        }
    }

    /// A field with one constant wind everywhere.
    pub fn constant(velocity_mps: Vector3<f64>) -> Self {
        WindField {
            steady: vec![(0.0, velocity_mps)],
            gusts: Vec::new(),
            venturi: Vec::new(),
        }
    }

    /// The forecast segment active at `t` (calm before the first).
    pub fn steady_at(&self, t: f64) -> Vector3<f64> {
        let i = self.steady.partition_point(|(from, _)| *from <= t);
        if i == 0 {
            Vector3::zeros()
        } else {
            self.steady[i - 1].1
        }
    }

    /// The times at which the forecast changes (segment starts after 0).
    pub fn switching_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.steady.iter().map(|(t, _)| *t).filter(|t| *t > 0.0)
    }

    /// The Venturi multiplier at `p` (1 away from every region).
    pub fn venturi_factor(&self, p: &Vector3<f64>) -> f64 {
        self.venturi
            .iter()
            .map(|(factor, region)| {
                1.0 + (factor - 1.0) * inside_weight(signed_distance(region, p))
            })
            .product()
    }

    /// The mean Venturi multiplier along the segment from `a` to `b` (1 without regions): the
    /// factor the planners scale a leg's forecast by (`LegProblem::wind_at`). The midpoint rule
    /// on pieces of at most [`MEAN_FACTOR_STEP_M`] (at most [`MEAN_FACTOR_PIECES`] of them):
    /// the blend is C1 over [`TRANSITION_M`], so a piece of half of it loses nothing visible.
    pub fn mean_venturi_factor(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        if self.venturi.is_empty() {
            return 1.0;
        }
        let pieces = ((b - a).norm() / MEAN_FACTOR_STEP_M)
            .ceil()
            .clamp(1.0, MEAN_FACTOR_PIECES as f64) as usize;
        let sum: f64 = (0..pieces)
            .map(|k| self.venturi_factor(&(a + (b - a) * ((k as f64 + 0.5) / pieces as f64))))
            .sum();
        sum / pieces as f64
    }

    /// The forecast segment active at `t` times the mean Venturi factor from `a` to `b`: the
    /// wind the planners fly a leg between those points in (`LegProblem::wind_at`).
    pub fn leg_wind(&self, t: f64, a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
        self.steady_at(t) * self.mean_venturi_factor(a, b)
    }

    /// What the planner may know: the forecast, with Venturi regions, without gusts.
    pub fn forecast(&self, t: f64, p: &Vector3<f64>) -> Vector3<f64> {
        self.steady_at(t) * self.venturi_factor(p)
    }

    /// What the vehicle flies in: forecast plus gusts, with Venturi regions.
    pub fn truth(&self, t: f64, p: &Vector3<f64>) -> Vector3<f64> {
        self.truth_sample(t, p).velocity_mps
    }

    /// The forecast as a model input (its time rate is zero between switching times).
    pub fn forecast_sample(&self, t: f64, p: &Vector3<f64>) -> WindSample {
        WindSample::steady(self.forecast(t, p))
    }

    /// The truth as a model input: velocity and its time rate at a fixed point (the gusts' rate;
    /// the forecast's steps have zero rate almost everywhere).
    pub fn truth_sample(&self, t: f64, p: &Vector3<f64>) -> WindSample {
        let (mut velocity, mut rate) = (self.steady_at(t), Vector3::zeros());
        for g in &self.gusts {
            let (v, r) = g.at(t);
            velocity += v;
            rate += r;
        }
        let factor = self.venturi_factor(p);
        WindSample {
            velocity_mps: velocity * factor,
            rate_mps2: rate * factor,
        }
    }
}

// Exact comparisons here are of values copied through unchanged (segment lookups, factor 1).
#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::ir::{Gust, SteadyWind, Venturi, Wind};
    use crate::span::Span;

    fn field() -> WindField {
        let steady = |x: f64, from_s: f64| SteadyWind {
            velocity_mps: Vector3::new(x, 0.0, 0.0),
            from_s,
            span: Span::default(),
        };
        WindField::new(&Wind {
            steady: vec![steady(0.3, 0.0), steady(1.5, 10.0), steady(0.5, 25.0)],
            gusts: vec![Gust {
                name: "G".into(),
                peak_mps: Vector3::new(0.0, 0.0, -2.0),
                start_s: 400.0,
                duration_s: 60.0,
                span: Span::default(),
            }],
            venturi: vec![Venturi {
                name: "V".into(),
                factor: 1.4,
                region: Aabb {
                    min_m: Vector3::new(0.0, -12.0, 0.0),
                    max_m: Vector3::new(300.0, 12.0, 18.0),
                },
                span: Span::default(),
            }],
        })
    }

    const FAR: Vector3<f64> = Vector3::new(-100.0, -100.0, 50.0);

    /// The mean factor along a segment: 1 outside, the factor inside, and on a segment
    /// symmetric about the region's face the mean of both: the blend is odd about the face
    /// (`s(d) + s(-d) = 1`), and the midpoint rule's pieces pair up symmetrically, so the
    /// value is exact to rounding.
    #[test]
    fn mean_venturi_factor_is_the_factor_averaged_along_the_segment() {
        let f = field();
        let at = |x: f64| Vector3::new(x, 0.0, 9.0);
        assert_eq!(
            f.mean_venturi_factor(&FAR, &(FAR + Vector3::new(50.0, 0.0, 0.0))),
            1.0
        );
        assert!((f.mean_venturi_factor(&at(100.0), &at(200.0)) - 1.4).abs() < 1e-12);
        // Across the face x = 0: 10 m outside, 10 m inside.
        assert!((f.mean_venturi_factor(&at(-10.0), &at(10.0)) - 1.2).abs() < 1e-12);
        // A quarter inside (far from the band's ends): 1 + 0.4 / 4, to the band's asymmetry
        // (none: the band is centred on the face).
        assert!((f.mean_venturi_factor(&at(-30.0), &at(10.0)) - 1.1).abs() < 1e-12);
        // Without regions, 1 however long the segment.
        let calm = WindField::constant(Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(calm.mean_venturi_factor(&at(0.0), &at(1e5)), 1.0);
    }

    #[test]
    fn forecast_segments_switch_at_their_start_times() {
        let f = field();
        assert_eq!(f.forecast(0.0, &FAR).x, 0.3);
        assert_eq!(f.forecast(9.999, &FAR).x, 0.3);
        assert_eq!(f.forecast(10.0, &FAR).x, 1.5);
        assert_eq!(f.forecast(24.9, &FAR).x, 1.5);
        assert_eq!(f.forecast(25.0, &FAR).x, 0.5);
        assert_eq!(f.forecast(1e6, &FAR).x, 0.5);
        assert_eq!(f.switching_times().collect::<Vec<_>>(), vec![10.0, 25.0]);
        // Calm before a first segment that starts late.
        let late = WindField {
            steady: vec![(5.0, Vector3::new(1.0, 0.0, 0.0))],
            gusts: vec![],
            venturi: vec![],
        };
        assert_eq!(late.steady_at(4.0), Vector3::zeros());
    }

    #[test]
    fn gusts_peak_at_mid_window_and_vanish_outside_it() {
        let f = field();
        // The forecast never sees the gust.
        assert_eq!(f.forecast(430.0, &FAR).z, 0.0);
        // Peak: exactly the gust vector at t0 + d/2 (cos(pi) = -1 exactly).
        assert!((f.truth(430.0, &FAR).z + 2.0).abs() < 1e-15);
        assert_eq!(f.truth(399.999, &FAR).z, 0.0);
        assert_eq!(f.truth(460.001, &FAR).z, 0.0);
        // Continuous at both ends (1 - cos is 0 there), half the peak at a quarter.
        assert!(f.truth(400.0, &FAR).z.abs() < 1e-15);
        assert!(f.truth(460.0, &FAR).z.abs() < 1e-12);
        assert!((f.truth(415.0, &FAR).z + 1.0).abs() < 1e-12);
    }

    #[test]
    fn gust_rate_is_the_time_derivative_of_its_velocity() {
        let f = field();
        for t in [401.0, 415.0, 430.0, 452.5] {
            let h = 1e-5;
            let numeric = (f.truth(t + h, &FAR) - f.truth(t - h, &FAR)) / (2.0 * h);
            let rate = f.truth_sample(t, &FAR).rate_mps2;
            // Central difference of a smooth cosine: error ~h^2 * peak * omega^3 ~ 1e-14.
            assert!((numeric - rate).norm() < 1e-8, "{numeric} vs {rate} at {t}");
        }
    }

    #[test]
    fn venturi_factor_inside_outside_and_continuous_across_the_surface() {
        let f = field();
        let inside = Vector3::new(150.0, 0.0, 9.0);
        assert!((f.venturi_factor(&inside) - 1.4).abs() < 1e-15);
        assert!((f.forecast(12.0, &inside).x - 1.5 * 1.4).abs() < 1e-12);
        assert_eq!(f.venturi_factor(&FAR), 1.0);
        assert_eq!(f.venturi_factor(&Vector3::new(150.0, 13.0, 9.0)), 1.0);
        // On the surface the blend is half way.
        let surface = Vector3::new(150.0, 12.0, 9.0);
        assert!((f.venturi_factor(&surface) - 1.2).abs() < 1e-12);
        // Continuity: crossing the face y = 12 in steps of 1 mm never jumps by more than the
        // smoothstep's maximum slope (1.5 / TRANSITION_M) * 0.4 * 1 mm.
        let mut prev = f.venturi_factor(&Vector3::new(150.0, 10.0, 9.0));
        for i in 1..=4000 {
            let p = Vector3::new(150.0, 10.0 + i as f64 * 1e-3, 9.0);
            let v = f.venturi_factor(&p);
            assert!((v - prev).abs() <= 1.5 / TRANSITION_M * 0.4 * 1e-3 + 1e-15);
            prev = v;
        }
    }
}
