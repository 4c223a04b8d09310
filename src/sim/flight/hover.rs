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

/// Stops the vehicle where it is: holds `position_m` (moved out of the obstacles' clearance by
/// [`clear_of`]) at its current yaw from `*t` until it is slower than [`ACQUIRED_SPEED_MPS`], for
/// at most [`STOP_WITHIN_S`]; `*t` is advanced.
pub(super) fn stop(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    position_m: Vector3<f64>,
) -> Result<(), FlightError> {
    let until = *t + STOP_WITHIN_S;
    let yaw_rad = v.yaw_rad();
    let position_m = clear_of(&ctx.mission.obstacles, position_m);
    while *t < until && ctx.measure(v, *t).ground_velocity_mps.norm() > ACQUIRED_SPEED_MPS {
        hold_step(ctx, v, tour, t, position_m, yaw_rad)?;
    }
    Ok(())
}

/// `p` moved straight away from the obstacles it is nearer than the clearance plus the planners'
/// tracking margin (`plan::TRACKING_MARGIN_M`) out to that distance: where a stop holds. A
/// vehicle stopped at its own position near a wall brakes into it (from 4 m/s the hold's loops
/// overshoot about a metre); held away from the wall, it brakes clear of it. The direction is the
/// distance's gradient by central differences (1 cm; the distance is 1-Lipschitz and smooth
/// outside the solid's edges); a few passes settle a point between two obstacles, and a point
/// inside a solid (no gradient) is left where it is.
pub(super) fn clear_of(obstacles: &crate::ir::Obstacles, mut p: Vector3<f64>) -> Vector3<f64> {
    let need = obstacles.clearance_m + crate::plan::TRACKING_MARGIN_M;
    for _ in 0..4 {
        let Some((d, shape)) = obstacles
            .items
            .iter()
            .map(|o| (o.shape.distance(&p), &o.shape))
            .min_by(|a, b| a.0.total_cmp(&b.0))
        else {
            return p;
        };
        if d >= need {
            return p;
        }
        let h = 0.01;
        let grad = Vector3::from_fn(|i, _| {
            let e = Vector3::from_fn(|j, _| if i == j { h } else { 0.0 });
            shape.distance(&(p + e)) - shape.distance(&(p - e))
        });
        if grad.norm() < 1e-9 {
            return p;
        }
        p += grad.normalize() * (need - d);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::clear_of;
    use crate::ir::{Obstacle, Obstacles, Shape};
    use nalgebra::Vector3;

    fn wall_and_deck() -> Obstacles {
        Obstacles {
            clearance_m: 2.0,
            items: vec![
                Obstacle {
                    name: "wall".into(),
                    shape: Shape::Box(crate::ir::Aabb {
                        min_m: Vector3::new(0.0, -50.0, 0.0),
                        max_m: Vector3::new(1.0, 50.0, 30.0),
                    }),
                    span: Default::default(),
                },
                Obstacle {
                    name: "deck".into(),
                    shape: Shape::Box(crate::ir::Aabb {
                        min_m: Vector3::new(-50.0, -50.0, 20.0),
                        max_m: Vector3::new(50.0, 50.0, 21.0),
                    }),
                    span: Default::default(),
                },
            ],
        }
    }

    #[test]
    fn a_stop_near_a_wall_holds_clear_of_it_and_a_clear_one_where_it_is() {
        let o = wall_and_deck();
        let need = o.clearance_m + crate::plan::TRACKING_MARGIN_M;
        let least = |p: &Vector3<f64>| {
            o.items
                .iter()
                .map(|i| i.shape.distance(p))
                .fold(f64::INFINITY, f64::min)
        };
        // 0.5 m off the wall's face (x = 1): moved along +x only, to the needed distance
        // (the gradient by differences is exact on a face: 1e-9).
        let p = clear_of(&o, Vector3::new(1.5, 3.0, 10.0));
        assert!(
            (p - Vector3::new(1.0 + need, 3.0, 10.0)).norm() < 1e-9,
            "{p}"
        );
        // In the corner under the deck and by the wall: clear of both after the passes.
        let q = clear_of(&o, Vector3::new(1.5, 3.0, 19.0));
        assert!(least(&q) >= need - 1e-6, "{q}: {}", least(&q));
        // Clear already: unchanged.
        let r = Vector3::new(10.0, 0.0, 5.0);
        assert_eq!(clear_of(&o, r), r);
    }
}
