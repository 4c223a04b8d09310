//! A hovering vehicle on a point: its acquisition of an inspection point (from the re-planning
//! tolerance to the inspection accuracy), its inspection hover (dwell), and its yaw on the spot
//! before a leg (`plan::hover`), when it holds the point while its yaw turns at a constant rate
//! from the point's heading to the leg's departure heading.

use super::vehicle::{Command, Measured, Vehicle};
use super::{measured_state, Context, FlightError, Instant};
use crate::control::rclf::{wrap_angle, Reference};
use nalgebra::{SVector, Vector3};

/// A point is acquired when the vehicle is within the point tolerance and its ground speed is
/// below this, m/s (a camera holding still, not one crossing the point).
pub const ACQUIRED_SPEED_MPS: f64 = 0.3;

/// ... and its heading within this of the point's, rad (a camera facing the surface).
pub const ACQUIRED_HEADING_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// A point not acquired within this long after entering the re-planning tolerance is missed,
/// s (the hold's slowest pole, 0.8 rad/s, settles a 1.5 m offset within about 10 s).
pub const ACQUIRE_WITHIN_S: f64 = 30.0;

/// What a hold measured: the farthest the vehicle strayed from the point, m, and its largest
/// heading error from the commanded yaw, rad.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Held {
    pub farthest_m: f64,
    pub heading_error_rad: f64,
}

/// One control period holding `position_m` at `yaw_rad` from `*t` (advanced by the period):
/// the measurement it started from.
fn hold_step(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
    yaw_rad: f64,
) -> Result<Measured, FlightError> {
    let dt = v.control_period_s();
    let measured = ctx.measure(v, *t);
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
    let known = ctx.known(*t, &measured.position_m, dt);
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
    Ok(measured)
}

/// Holds `position_m` from `*t` for `duration_s` while the yaw turns the short way from
/// `from_rad` to `to_rad` (equal: a hover at one heading); `*t` is advanced to the end. Counts
/// as dwell in the record (no tracking error: the vehicle is not on a trajectory).
pub(super) fn hold(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
    (from_rad, to_rad): (f64, f64),
    duration_s: f64,
) -> Result<Held, FlightError> {
    let mut held = Held::default();
    let start = *t;
    let until = start + duration_s;
    let turn = wrap_angle(to_rad - from_rad);
    while *t < until - 1e-9 {
        let progress = ((*t - start) / duration_s).clamp(0.0, 1.0);
        let yaw_rad = from_rad + turn * progress;
        let yaw_now = v.yaw_rad();
        let measured = hold_step(ctx, v, tour, t, position_m, yaw_rad)?;
        held.farthest_m = held
            .farthest_m
            .max((measured.position_m - position_m).norm());
        held.heading_error_rad = held
            .heading_error_rad
            .max(wrap_angle(yaw_now - yaw_rad).abs());
    }
    Ok(held)
}

/// Acquires the point `position_m` (heading `yaw_rad`): holds it from `*t` until the vehicle
/// is within `tolerance_m` of it, slower than [`ACQUIRED_SPEED_MPS`] and facing `yaw_rad`
/// within [`ACQUIRED_HEADING_RAD`], for at most
/// [`ACQUIRE_WITHIN_S`]; `*t` is advanced. Whether it was acquired.
pub(super) fn acquire(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
    yaw_rad: f64,
    tolerance_m: f64,
) -> Result<bool, FlightError> {
    let until = *t + ACQUIRE_WITHIN_S;
    loop {
        let m = ctx.measure(v, *t);
        if (m.position_m - position_m).norm() <= tolerance_m
            && m.ground_velocity_mps.norm() <= ACQUIRED_SPEED_MPS
            && wrap_angle(v.yaw_rad() - yaw_rad).abs() <= ACQUIRED_HEADING_RAD
        {
            return Ok(true);
        }
        if *t >= until {
            return Ok(false);
        }
        hold_step(ctx, v, tour, t, position_m, yaw_rad)?;
    }
}

/// A stop holding still lasts at most this long, s (from 8 m/s the hold's loops brake within a
/// few seconds).
pub const STOP_WITHIN_S: f64 = 10.0;

/// Stops the vehicle where it is: holds `position_m` at its current yaw from `*t` until it is
/// slower than [`ACQUIRED_SPEED_MPS`], for at most [`STOP_WITHIN_S`]; `*t` is advanced.
pub(super) fn stop(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
) -> Result<(), FlightError> {
    let until = *t + STOP_WITHIN_S;
    let yaw_rad = v.yaw_rad();
    while *t < until && ctx.measure(v, *t).ground_velocity_mps.norm() > ACQUIRED_SPEED_MPS {
        hold_step(ctx, v, tour, t, position_m, yaw_rad)?;
    }
    Ok(())
}
