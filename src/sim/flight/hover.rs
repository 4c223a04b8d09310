//! A hovering vehicle on a point: its inspection hover (dwell), and its yaw on the spot before a
//! leg (`plan::hover`), when it holds the point while its yaw turns at a constant rate from the
//! point's heading to the leg's departure heading.

use super::vehicle::{Command, Vehicle};
use super::{measured_state, Context, FlightError, Instant};
use crate::control::rclf::{wrap_angle, Reference};
use nalgebra::{SVector, Vector3};

/// Holds `position_m` from `*t` for `duration_s` while the yaw turns the short way from
/// `from_rad` to `to_rad` (equal: a hover at one heading); `*t` is advanced to the end. Counts
/// as dwell in the record (no tracking error: the vehicle is not on a trajectory). Returns the
/// farthest the vehicle strayed from `position_m`, m.
pub(super) fn hold(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
    (from_rad, to_rad): (f64, f64),
    duration_s: f64,
) -> Result<f64, FlightError> {
    let dt = v.control_period_s();
    let mut farthest = 0.0f64;
    let start = *t;
    let until = start + duration_s;
    let turn = wrap_angle(to_rad - from_rad);
    while *t < until - 1e-9 {
        let measured = ctx.measure(v, *t);
        farthest = farthest.max((measured.position_m - position_m).norm());
        let progress = ((*t - start) / duration_s).clamp(0.0, 1.0);
        let yaw_rad = from_rad + turn * progress;
        let mut state = measured_state(&measured);
        state.fixed_rows_mut::<3>(0).copy_from(&position_m);
        let hold = Reference {
            state,
            rates: SVector::zeros(),
            ground_velocity_mps: Vector3::zeros(),
        };
        let control = v.last_control();
        ctx.observe(Instant {
            t: *t,
            tour,
            measured,
            reference: Some(&hold),
            control: [control[0], control[1], control[2]],
            dwelling: true,
        })?;
        let known = ctx.forecast.forecast(*t, &measured.position_m);
        v.step(
            *t,
            dt,
            &Command::Hold {
                position_m,
                yaw_rad,
            },
            known,
            ctx.truth,
        );
        *t += dt;
    }
    Ok(farthest)
}
