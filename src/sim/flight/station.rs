//! Station keeping: how a vehicle that cannot hover dwells at an inspection point when the wind
//! there is within its airspeed range (issue 19, item 4).
//!
//! The kinematic model (thesis 4.24) cannot stop, but its ground velocity `V a(gamma, chi) + w`
//! is zero when it flies level into the wind at the wind's speed: `chi = atan2(-w_y, -w_x)`,
//! `V = |w|`. When `V_min <= |w| <= V_max` that is a configuration it can hold, with no turn and
//! no acceleration: it holds station at the point, as a kite or a slow aircraft pointed into a
//! headwind does, and as the quadrotor's stop configuration does (`plan::hover::hover_config`).
//! A ground-fixed loiter in the same wind is a circle of 13-53 m radius on the corpus's point
//! masses (its airspeed must beat the wind by 30 %), and near a deck or a pier a vehicle 4-7 m
//! off such a circle is inside the structure (seeds 2420094, 2480035, 2480095, 2490028,
//! 2490032).
//!
//! The band is narrowed by [`STATION_MARGIN`] on both sides, so the law keeps authority over the
//! airspeed both ways for gusts. The reference follows the law's wind estimate at each control
//! period (its heading into the estimated wind, its airspeed the estimated wind's speed), the way
//! the quadrotor's position hold rejects a wind it measures. The airship keeps its loiter: its
//! law's trim is computed for flight, and its loiters fly (16 of 16 airship surveys on the last
//! fresh batch).

use super::vehicle::{Command, Vehicle};
use super::{Context, FlightError, Instant};
use crate::control::rclf::Reference;
use crate::ir::{normalise_heading, Configuration, Limits};
use nalgebra::{SVector, Vector3};

/// Of the airspeed range, the share kept free at each end for gusts: station is held when
/// `V_min (1 + m) <= |w| <= V_max (1 - m)`.
pub const STATION_MARGIN: f64 = 0.15;

/// Whether the vehicle can hold station in the horizontal wind `w` (module doc).
pub fn holds(limits: &Limits, w: &Vector3<f64>) -> bool {
    let speed = w.xy().norm();
    let s = &limits.speed_mps;
    speed >= s.min * (1.0 + STATION_MARGIN) && speed <= s.max * (1.0 - STATION_MARGIN)
}

/// The configuration that holds station at `point` in the wind `w`: level, into the horizontal
/// wind at its speed (kept within the limits). It is what the legs to a point where the vehicle
/// will hold station are re-planned to, so that it arrives into the wind, slowing to a stop
/// over the ground, not across the wind at the point's speed with a turn still to make. Within
/// the band it is `plan::hover::hover_config`'s stop; outside it (a gust) that one frees the
/// heading at `V_min`, where this one stays into the wind at a clamped speed, so the hold's
/// reference does not jump.
pub fn config(limits: &Limits, point: &Vector3<f64>, w: &Vector3<f64>) -> Configuration {
    Configuration {
        position_m: *point,
        path_angle_rad: 0.0,
        heading_rad: normalise_heading((-w.y).atan2(-w.x)),
        speed_mps: w
            .xy()
            .norm()
            .clamp(limits.speed_mps.min, limits.speed_mps.max),
    }
}

/// The configuration a leg to a point where the vehicle will hold station is re-planned to, in
/// the wind `w` ([`config`]); `None` when station cannot be held in it ([`holds`]).
pub fn goal(limits: &Limits, point: &Vector3<f64>, w: &Vector3<f64>) -> Option<Configuration> {
    holds(limits, w).then(|| config(limits, point, w))
}

/// The reference that holds station at `point` in the estimated wind `w` ([`config`]), still
/// over the ground.
pub fn reference(limits: &Limits, point: &Vector3<f64>, w: &Vector3<f64>) -> Reference {
    let c = config(limits, point, w);
    let p = c.position_m;
    Reference {
        state: SVector::<f64, 6>::new(p.x, p.y, p.z, 0.0, c.heading_rad, c.speed_mps),
        rates: SVector::zeros(),
        ground_velocity_mps: Vector3::zeros(),
    }
}

/// Holds station at `point` for `duration_s` from `*t` (advanced), the reference following the
/// law's wind estimate (from `w`, the wind measured on arrival, until the law has one): the
/// farthest the vehicle was from the point, m.
pub(super) fn hold(
    ctx: &mut Context,
    v: &mut Vehicle,
    tour: usize,
    t: &mut f64,
    point: Vector3<f64>,
    duration_s: f64,
    w: Vector3<f64>,
) -> Result<f64, FlightError> {
    let dt = v.control_period_s();
    let limits = &ctx.mission.limits;
    let end = *t + duration_s;
    let mut farthest = 0.0f64;
    while *t < end - 1e-9 {
        let measured = ctx.measure(v, *t);
        farthest = farthest.max((measured.position_m - point).norm());
        let r = reference(limits, &point, &ctx.estimate.unwrap_or(w));
        let control = v.last_control();
        ctx.observe(Instant {
            t: *t,
            tour,
            measured,
            reference: Some(&r),
            control: [control[0], control[1], control[2]],
            dwelling: true,
        })?;
        let known = ctx.known(*t, &measured.position_m, dt);
        v.step(*t, dt, &Command::Track(r), known, ctx.truth);
        *t += dt;
    }
    Ok(farthest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematic::air_velocity;

    fn limits() -> Limits {
        crate::check_source(include_str!("../../../missions/example-3-1.mission"))
            .mission
            .expect("the example checks")
            .limits
    }

    #[test]
    fn the_band_leaves_a_margin_at_both_ends_of_the_airspeed_range() {
        let l = limits();
        let (lo, hi) = (l.speed_mps.min, l.speed_mps.max);
        let along = |s: f64| Vector3::new(s * 0.6, -s * 0.8, 0.3);
        assert!(holds(&l, &along(0.5 * (lo + hi))));
        assert!(holds(&l, &along(lo * (1.0 + STATION_MARGIN) + 1e-9)));
        assert!(!holds(&l, &along(lo * (1.0 + STATION_MARGIN) - 1e-6)));
        assert!(holds(&l, &along(hi * (1.0 - STATION_MARGIN) - 1e-9)));
        assert!(!holds(&l, &along(hi * (1.0 - STATION_MARGIN) + 1e-6)));
    }

    /// The reference is an equilibrium of the kinematic model (4.24): its air velocity cancels
    /// the horizontal wind, so the ground velocity is zero (to rounding).
    #[test]
    fn the_reference_is_still_over_the_ground() {
        let l = limits();
        let w = Vector3::new(-0.36, 0.27, 0.4);
        assert!(holds(&l, &w));
        let r = reference(&l, &Vector3::new(3.0, 4.0, 5.0), &w);
        let s = r.state;
        let ground = air_velocity(s[3], s[4], s[5]) + Vector3::new(w.x, w.y, 0.0);
        assert!(ground.norm() < 1e-12, "{ground:?}");
        assert_eq!((s[0], s[1], s[2]), (3.0, 4.0, 5.0));
        assert_eq!(r.ground_velocity_mps, Vector3::zeros());
    }
}
