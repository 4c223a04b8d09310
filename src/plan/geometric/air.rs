//! The air-relative leg: the planar construction (Algorithm 3.1, `close`) to a target
//! position, then the path angle along it (`vertical`), with full circles at its fastest point
//! when the climb needs a longer path. The wind layer (`wind`) calls it with virtual targets.

use super::envelope::Envelope;
use super::timeline::Leg;
use super::{close, path, vertical, GeometricError, Options};
use crate::ir::Configuration;
use crate::plan::LegProblem;

/// The leg in the air-relative frame from `from` to a target position `to_m` (the virtual
/// target) with `to`'s heading, speed and path angle: the planar construction, then the path
/// angle along it (3D), with full circles inserted at the fastest point when the climb needs a
/// longer path (at least `min_circles` of them).
pub(crate) fn air_leg(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    to_m: &nalgebra::Vector3<f64>,
    options: &Options,
    min_circles: u32,
) -> Result<(Leg, u32), GeometricError> {
    let base = air_base(problem, env, from, to, to_m, options)?;
    air_leg_from(problem, env, from, &base, min_circles)
}

/// The part of [`air_leg`] that does not depend on `min_circles`: the planar construction and
/// the climb's own design on it. The wind iteration evaluates the same virtual targets again
/// when it retries with more circles (`wind::solve_from`) and keeps these to reuse them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AirBase {
    /// The planar path, before any circle, and its length.
    path: path::Path2,
    total_m: f64,
    /// 3D: the climb (`None` on planar missions).
    climb: Option<Climb>,
}

/// The climb of an [`AirBase`]: the fastest piece boundary, the length of a circle there, the
/// end path angles, the altitude change, the least number of circles it needs and its profile.
#[derive(Debug, Clone, Copy)]
struct Climb {
    at: usize,
    /// The path's fastest airspeed, m/s: the ramps' slope is the climb-rate limit over it.
    peak_mps: f64,
    loop_m: f64,
    gamma0_rad: f64,
    gammaf_rad: f64,
    dz_m: f64,
    circles: u32,
    profile: vertical::Profile,
}

impl AirBase {
    /// The least number of circles of the leg (0 on planar missions).
    pub(crate) fn circles(&self) -> u32 {
        self.climb.map_or(0, |c| c.circles)
    }
}

/// [`AirBase`] of the leg from `from` to `to_m` (see [`air_leg`]).
pub(crate) fn air_base(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    to_m: &nalgebra::Vector3<f64>,
    options: &Options,
) -> Result<AirBase, GeometricError> {
    let clamp = |v: f64| v.clamp(env.speed_min_mps, env.speed_max_mps);
    let q0 = [
        from.position_m.x,
        from.position_m.y,
        from.heading_rad,
        clamp(from.speed_mps),
    ];
    let qf = [to_m.x, to_m.y, to.heading_rad, clamp(to.speed_mps)];
    let path = close::leg(env, &q0, &qf, &options.search).ok_or(GeometricError::NoConstruction)?;
    let length = |p: &path::Path2| {
        let mut v = p.start[3];
        p.pieces().iter().fold(0.0, |s, piece| {
            let l = piece.length_m(v);
            v += piece.accel_mps2 * piece.duration_s;
            s + l
        })
    };
    let total_m = length(&path);
    let climb = match &problem.limits.vertical {
        None => None,
        Some(v) => {
            // The fastest piece boundary: where a circle is longest for its (fixed) duration.
            let (mut at, mut fastest, mut speed) = (0, q0[3], q0[3]);
            for (i, piece) in path.pieces().iter().enumerate() {
                speed += piece.accel_mps2 * piece.duration_s;
                if speed > fastest {
                    (at, fastest) = (i + 1, speed);
                }
            }
            let loop_m = std::f64::consts::TAU * fastest / env.turn_left_radps;
            let dz_m = to_m.z - from.position_m.z;
            // The ramps' slope per metre keeps gamma_dot within its limit at the path's fastest
            // speed (`vertical`), and so everywhere on it, circles included (flown there).
            let (circles, profile) = vertical::design_with_loops(
                v,
                fastest,
                from.path_angle_rad,
                to.path_angle_rad,
                dz_m,
                total_m,
                loop_m,
            )?;
            Some(Climb {
                at,
                peak_mps: fastest,
                loop_m,
                gamma0_rad: from.path_angle_rad,
                gammaf_rad: to.path_angle_rad,
                dz_m,
                circles,
                profile,
            })
        }
    };
    Ok(AirBase {
        path,
        total_m,
        climb,
    })
}

/// [`air_leg`] from its [`AirBase`].
pub(crate) fn air_leg_from(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    base: &AirBase,
    min_circles: u32,
) -> Result<(Leg, u32), GeometricError> {
    debug_assert_eq!(base.climb.is_some(), problem.limits.vertical.is_some());
    let mut path = base.path;
    let (circles, profile) = match (&problem.limits.vertical, &base.climb) {
        (Some(v), Some(c)) => {
            let (circles, profile) = if c.circles < min_circles {
                let longer = base.total_m + f64::from(min_circles) * c.loop_m;
                let p = vertical::design(v, c.peak_mps, c.gamma0_rad, c.gammaf_rad, c.dz_m, longer)
                    .ok_or(GeometricError::AltitudeUnreachable { dz_m: c.dz_m })?;
                (min_circles, p)
            } else {
                (c.circles, c.profile)
            };
            if circles > 0 {
                let turn = std::f64::consts::TAU * f64::from(circles) / env.turn_left_radps;
                if !path.insert(c.at, path::Piece::new(turn, env.turn_left_radps, 0.0)) {
                    return Err(GeometricError::NoConstruction);
                }
            }
            (circles, profile)
        }
        _ => (0, vertical::Profile::flat(base.total_m)),
    };
    Ok((
        Leg::new(path, profile, from.position_m.z, nalgebra::Vector3::zeros()),
        circles,
    ))
}
