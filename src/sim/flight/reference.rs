//! A planned trajectory as the tracking law's reference: its state, rates and ground velocity at
//! any mission time.

use crate::control::rclf::Reference;
use crate::plan::Trajectory;
use crate::wind::WindField;
use nalgebra::{SVector, Vector3};

/// The wind a trajectory was planned in: the forecast from the leg's planned start times the
/// leg's Venturi factor (the plan's legs, `LegProblem::wind_at`) or the wind measured at an
/// update, held constant (re-plans, thesis 3.3.3.1).
#[derive(Debug, Clone, PartialEq)]
pub enum PlanningWind {
    /// The mission's forecast segments times `venturi_factor`, the trajectory's `t = 0` being
    /// mission time `start_s`.
    Forecast {
        field: WindField,
        start_s: f64,
        venturi_factor: f64,
    },
    Constant(Vector3<f64>),
}

impl PlanningWind {
    /// The wind a plan's leg (`trajectory`, starting at mission time `start_s`) was planned in:
    /// the forecast `field` times the leg's Venturi factor between its ends (the trajectory's
    /// first and last samples: the leg problem's ends, `LegProblem::wind_at`).
    pub fn of_leg(field: &WindField, start_s: f64, trajectory: &Trajectory) -> Self {
        let samples = &trajectory.samples;
        let venturi_factor = match (samples.first(), samples.last()) {
            (Some(a), Some(b)) => field.mean_venturi_factor(&a.position_m, &b.position_m),
            _ => 1.0,
        };
        PlanningWind::Forecast {
            field: field.clone(),
            start_s,
            venturi_factor,
        }
    }

    fn at(&self, tau: f64) -> Vector3<f64> {
        match self {
            PlanningWind::Forecast {
                field,
                start_s,
                venturi_factor,
            } => field.steady_at(start_s + tau) * *venturi_factor,
            PlanningWind::Constant(w) => *w,
        }
    }
}

/// A trajectory placed in mission time: its `t = 0` is `origin_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathReference {
    pub trajectory: Trajectory,
    pub origin_s: f64,
    pub wind: PlanningWind,
}

pub use crate::model::kinematic::air_velocity;

fn ground_velocity(state: &SVector<f64, 6>, wind: Vector3<f64>) -> Vector3<f64> {
    air_velocity(state[3], state[4], state[5]) + wind
}

impl PathReference {
    /// Mission time at which the trajectory ends.
    pub fn end_s(&self) -> f64 {
        self.origin_s + self.trajectory.duration_s()
    }

    /// The reference at mission time `t`. Between samples: the path angle, heading and speed
    /// linearly, the position by the cubic Hermite interpolant of the two samples' positions and
    /// ground velocities (exact to O(h^4) on the planners' arcs and lines), the rates the earlier
    /// sample's control (it holds until the next sample). Before the start: the first sample;
    /// after the end: straight on at the final configuration, rates zero.
    pub fn at(&self, t: f64) -> Reference {
        let samples = &self.trajectory.samples;
        let tau = (t - self.origin_s).max(0.0);
        let last = samples[samples.len() - 1];
        if tau >= last.t_s || samples.len() == 1 {
            let s = last.state();
            let v = ground_velocity(&s, self.wind.at(last.t_s));
            let p = last.position_m + v * (tau - last.t_s).max(0.0);
            let mut state = s;
            state.fixed_rows_mut::<3>(0).copy_from(&p);
            return Reference {
                state,
                rates: SVector::zeros(),
                ground_velocity_mps: v,
            };
        }
        let i = samples
            .partition_point(|s| s.t_s <= tau)
            .saturating_sub(1)
            .min(samples.len() - 2);
        let (a, b) = (&samples[i], &samples[i + 1]);
        let h = b.t_s - a.t_s;
        let s = ((tau - a.t_s) / h).clamp(0.0, 1.0);
        let (xa, xb) = (a.state(), b.state());
        let va = ground_velocity(&xa, self.wind.at(a.t_s));
        let vb = ground_velocity(&xb, self.wind.at(b.t_s));
        // Cubic Hermite basis on [0, 1] and its derivative.
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        );
        let p = a.position_m * h00 + va * (h10 * h) + b.position_m * h01 + vb * (h11 * h);
        let (d00, d10, d01, d11) = (
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        );
        let v = (a.position_m * d00 + b.position_m * d01) / h + va * d10 + vb * d11;
        let mut state = xa + (xb - xa) * s;
        state.fixed_rows_mut::<3>(0).copy_from(&p);
        Reference {
            state,
            rates: SVector::<f64, 3>::new(a.control.x, a.control.y, a.control.z),
            ground_velocity_mps: v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Sample;

    fn sample(t: f64, p: Vector3<f64>, chi: f64, chi_dot: f64) -> Sample {
        Sample {
            t_s: t,
            position_m: p,
            path_angle_rad: 0.0,
            heading_rad: chi,
            speed_mps: 2.0,
            control: Vector3::new(0.0, chi_dot, 0.0),
        }
    }

    #[test]
    fn a_circle_is_interpolated_to_fourth_order_and_a_line_extrapolated() {
        // A circle of radius 2 / 0.1 = 20 m flown at 2 m/s, sampled every 1 s (5.7 deg).
        let (v, w) = (2.0, 0.1);
        let r = v / w;
        let on_circle = |t: f64| Vector3::new(r * (w * t).sin(), r * (1.0 - (w * t).cos()), 0.0);
        let samples = (0..=20)
            .map(|k| sample(k as f64, on_circle(k as f64), w * k as f64, w))
            .collect();
        let reference = PathReference {
            trajectory: Trajectory { samples },
            origin_s: 100.0,
            wind: PlanningWind::Constant(Vector3::zeros()),
        };
        for k in 0..200 {
            let t = k as f64 * 0.1 + 0.05;
            let got = reference.at(100.0 + t);
            let p = Vector3::new(got.state[0], got.state[1], got.state[2]);
            // Hermite error bound h^4 / 384 max|p''''| = 1 * r w^4 / 384 = 5e-6 m.
            assert!((p - on_circle(t)).norm() < 6e-6, "t {t}");
            assert!((got.ground_velocity_mps.norm() - v).abs() < 1e-3);
        }
        // After the end: straight on along the final heading (2 rad) with the final speed.
        let end = reference.at(100.0 + 25.0);
        let expected = on_circle(20.0) + air_velocity(0.0, 2.0, v) * 5.0;
        assert!((Vector3::new(end.state[0], end.state[1], end.state[2]) - expected).norm() < 1e-9);
        assert_eq!(end.rates, SVector::<f64, 3>::zeros());
    }
}
