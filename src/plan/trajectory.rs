//! The trajectory every planner returns and the problem a planner is given.
//!
//! A trajectory is a list of samples of the kinematic model (thesis 4.24): state
//! `[x, y, z, gamma, chi, V]` and control `[gamma_dot, chi_dot, V_dot]` at increasing times,
//! starting at `t_s = 0` (times are relative to the leg's start). Between samples the control is
//! what the planner says it is (piecewise constant or linear); the samples themselves are what is
//! emitted, flown and checked.

use crate::ir::{Configuration, Limits, Obstacles};
use crate::wind::WindField;
use nalgebra::{SVector, Vector3};

/// One time-stamped sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time since the start of the leg, s.
    pub t_s: f64,
    pub position_m: Vector3<f64>,
    pub path_angle_rad: f64,
    /// Heading, rad; continuous along a trajectory (not wrapped), so turns are visible.
    pub heading_rad: f64,
    /// Airspeed, m/s.
    pub speed_mps: f64,
    /// `[gamma_dot (rad/s), chi_dot (rad/s), V_dot (m/s^2)]` applied from this sample on.
    pub control: Vector3<f64>,
}

impl Sample {
    /// The state vector of the kinematic model.
    pub fn state(&self) -> SVector<f64, 6> {
        let p = &self.position_m;
        SVector::<f64, 6>::new(
            p.x,
            p.y,
            p.z,
            self.path_angle_rad,
            self.heading_rad,
            self.speed_mps,
        )
    }

    pub fn configuration(&self) -> Configuration {
        Configuration {
            position_m: self.position_m,
            path_angle_rad: self.path_angle_rad,
            heading_rad: crate::ir::normalise_heading(self.heading_rad),
            speed_mps: self.speed_mps,
        }
    }
}

/// A time-parameterised reference: at least two samples, strictly increasing times from 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
}

impl Trajectory {
    /// Time of the last sample, s.
    pub fn duration_s(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t_s)
    }
}

/// A minimum-time leg: fly from one configuration to another under the limits, in the forecast
/// wind, keeping the clearance from every obstacle.
#[derive(Debug, Clone, Copy)]
pub struct LegProblem<'a> {
    pub from: Configuration,
    pub to: Configuration,
    pub limits: &'a Limits,
    /// The wind the leg is planned with (the planner uses [`WindField::forecast`]).
    pub wind: &'a WindField,
    /// Mission time at which the leg starts, s (the forecast is piecewise constant in time).
    pub start_s: f64,
    pub obstacles: &'a Obstacles,
}

/// The margin a planned leg keeps beyond the obstacles' clearance where its ends leave room, m
/// (ours, issue 19; the thesis plans at the clearance itself): room for the tracking error, so
/// that the flown path stays out of the clearance as well as the reference. Its size is the
/// quadrotors' measured lag in turns near obstacles: the flights on generated missions entered
/// the clearance by 0.1-1.3 m before it (docs/planning.md, "Tracking margin").
pub const TRACKING_MARGIN_M: f64 = 1.0;

impl LegProblem<'_> {
    /// The forecast the planners fly the leg in at mission time `t`: the forecast segment
    /// active then, times the mean Venturi factor along the straight line between the leg's
    /// ends ([`WindField::mean_venturi_factor`]). Ours: the thesis has no Venturi regions, and
    /// both planners hold the wind constant in space; a leg under a deck planned in the wind
    /// outside it asks more airspeed of the vehicle than it has (docs/planning.md, "Venturi
    /// regions").
    pub fn wind_at(&self, t: f64) -> Vector3<f64> {
        self.wind
            .leg_wind(t, &self.from.position_m, &self.to.position_m)
    }

    /// A planar leg: the mission has no vertical limits, so z and gamma stay fixed.
    pub fn is_planar(&self) -> bool {
        self.limits.vertical.is_none()
    }

    /// The margin beyond the clearance the planners keep on this leg: [`TRACKING_MARGIN_M`],
    /// at most half the room its ends have (the least distance of `from` or `to` to an obstacle
    /// less the clearance), so that both ends stay outside the grown clearance; 0 without
    /// obstacles. A planner that finds no leg with it may plan at the clearance itself.
    pub fn tracking_margin_m(&self) -> f64 {
        let c = self.obstacles.clearance_m;
        let room = |p: &Vector3<f64>| {
            self.obstacles
                .items
                .iter()
                .map(|o| o.shape.distance(p) - c)
                .fold(f64::INFINITY, f64::min)
        };
        let room = room(&self.from.position_m).min(room(&self.to.position_m));
        if room.is_finite() {
            TRACKING_MARGIN_M.min(0.5 * room).max(0.0)
        } else {
            0.0
        }
    }
}

/// Why a trajectory does not solve its problem: the first thing found wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    TooShort,
    TimesNotIncreasing {
        index: usize,
    },
    NotFinite {
        index: usize,
    },
    /// A state or control outside its limit by more than the tolerance.
    Limit {
        index: usize,
        what: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    /// The first or last sample is not the problem's configuration.
    Boundary {
        end: &'static str,
        what: &'static str,
        error: f64,
    },
    /// A sample closer to an obstacle than the clearance (minus the tolerance).
    Clearance {
        index: usize,
        obstacle: String,
        distance_m: f64,
    },
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::TooShort => write!(f, "fewer than two samples"),
            Violation::TimesNotIncreasing { index } => {
                write!(f, "sample {index}: time does not increase")
            }
            Violation::NotFinite { index } => write!(f, "sample {index}: non-finite value"),
            Violation::Limit {
                index,
                what,
                value,
                min,
                max,
            } => {
                write!(f, "sample {index}: {what} = {value} outside [{min}, {max}]")
            }
            Violation::Boundary { end, what, error } => {
                write!(f, "{end} sample: {what} off by {error}")
            }
            Violation::Clearance {
                index,
                obstacle,
                distance_m,
            } => write!(
                f,
                "sample {index}: {distance_m} m from obstacle `{obstacle}`, inside the clearance"
            ),
        }
    }
}

/// Tolerances of [`verify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// On every limit (absolute, in the limit's SI unit).
    pub limit: f64,
    /// On the boundary position (m), angles (rad) and speed (m/s).
    pub boundary: f64,
    /// On the clearance, m.
    pub clearance_m: f64,
}

impl Default for Tolerance {
    /// The acceptance tolerance of the planners: limits to 1e-9, boundaries to 1e-6, clearance
    /// to 1e-9 m.
    fn default() -> Self {
        Tolerance {
            limit: 1e-9,
            boundary: 1e-6,
            clearance_m: 1e-9,
        }
    }
}

/// The independent checker: every sample within every limit, the first and last samples at the
/// problem's configurations (headings modulo 2 pi), every sample at least the clearance away
/// from every obstacle. Samples only: what happens between them is the planner's to guarantee.
pub fn verify(traj: &Trajectory, problem: &LegProblem, tol: &Tolerance) -> Result<(), Violation> {
    let samples = &traj.samples;
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
        return Err(Violation::TooShort);
    };
    if samples.len() < 2 {
        return Err(Violation::TooShort);
    }
    let l = problem.limits;
    let planar = problem.is_planar();
    for (index, s) in samples.iter().enumerate() {
        let values = [
            s.t_s,
            s.position_m.x,
            s.position_m.y,
            s.position_m.z,
            s.path_angle_rad,
            s.heading_rad,
            s.speed_mps,
            s.control.x,
            s.control.y,
            s.control.z,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Violation::NotFinite { index });
        }
        if index > 0 && s.t_s <= samples[index - 1].t_s {
            return Err(Violation::TimesNotIncreasing { index });
        }
        let within = |what, value: f64, min: f64, max: f64| {
            if value < min - tol.limit || value > max + tol.limit {
                Err(Violation::Limit {
                    index,
                    what,
                    value,
                    min,
                    max,
                })
            } else {
                Ok(())
            }
        };
        within("speed", s.speed_mps, l.speed_mps.min, l.speed_mps.max)?;
        within(
            "turn rate",
            s.control.y,
            l.turn_rate_radps.min,
            l.turn_rate_radps.max,
        )?;
        within(
            "acceleration",
            s.control.z,
            l.accel_mps2.min,
            l.accel_mps2.max,
        )?;
        match (&l.vertical, planar) {
            (Some(v), _) => {
                within(
                    "path angle",
                    s.path_angle_rad,
                    v.path_angle_rad.min,
                    v.path_angle_rad.max,
                )?;
                within(
                    "climb rate",
                    s.control.x,
                    v.climb_rate_radps.min,
                    v.climb_rate_radps.max,
                )?;
            }
            (None, _) => {
                within("path angle", s.path_angle_rad, 0.0, 0.0)?;
                within("climb rate", s.control.x, 0.0, 0.0)?;
            }
        }
        for o in &problem.obstacles.items {
            let d = o.shape.distance(&s.position_m);
            if d < problem.obstacles.clearance_m - tol.clearance_m {
                return Err(Violation::Clearance {
                    index,
                    obstacle: o.name.clone(),
                    distance_m: d,
                });
            }
        }
    }
    boundary("first", first, &problem.from, tol.boundary)?;
    boundary("last", last, &problem.to, tol.boundary)?;
    Ok(())
}

fn boundary(end: &'static str, s: &Sample, c: &Configuration, tol: f64) -> Result<(), Violation> {
    let wrap = |a: f64| crate::control::rclf::wrap_angle(a).abs();
    let checks = [
        ("position", (s.position_m - c.position_m).norm()),
        ("path angle", (s.path_angle_rad - c.path_angle_rad).abs()),
        ("heading", wrap(s.heading_rad - c.heading_rad)),
        ("speed", (s.speed_mps - c.speed_mps).abs()),
    ];
    for (what, error) in checks {
        if error > tol {
            return Err(Violation::Boundary { end, what, error });
        }
    }
    Ok(())
}
