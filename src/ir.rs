//! The checked mission: the typed intermediate representation every later stage consumes.
//!
//! **Invariant:** every quantity here is SI (metres, seconds, kilograms, newtons, radians), every
//! name is resolved, every rule of `check` holds (ranges non-empty, configurations within the
//! limits, wind below the vehicle's speed, ...). Nothing after `check` sees a unit or re-validates.
//! Spans are kept so that later stages can point their diagnostics back at the source.

pub mod digest;

use crate::span::Span;
use nalgebra::{Vector2, Vector3};

/// Headings are angles: any value is normalised to `[0, 2 pi)`.
pub fn normalise_heading(heading_rad: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let h = heading_rad.rem_euclid(tau);
    // rem_euclid can round up to exactly 2 pi for tiny negative inputs.
    if h >= tau {
        0.0
    } else {
        h
    }
}

/// A closed interval `[min, max]` with `min < max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub min: f64,
    pub max: f64,
}

impl Interval {
    pub fn contains(&self, x: f64) -> bool {
        // Bounds and values go through the same unit conversion; the slack only absorbs the
        // rounding of that conversion.
        let slack = 1e-9 * (1.0 + self.min.abs().max(self.max.abs()));
        x >= self.min - slack && x <= self.max + slack
    }
    /// The larger of the two bounds' magnitudes.
    pub fn max_abs(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }
}

/// An axis-aligned box in the local east-north-up frame, `min < max` on every axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min_m: Vector3<f64>,
    pub max_m: Vector3<f64>,
}

impl Aabb {
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min_m[i] && p[i] <= self.max_m[i])
    }
    /// Euclidean distance from `p` to the box (0 inside).
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let d = Vector3::from_fn(|i, _| (self.min_m[i] - p[i]).max(0.0).max(p[i] - self.max_m[i]));
        d.norm()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    pub name: String,
    pub span: Span,
    pub origin: Option<Origin>,
    pub vehicle: Vehicle,
    pub limits: Limits,
    pub wind: Wind,
    pub obstacles: Obstacles,
    pub base: Node,
    pub task: Task,
    pub supervision: Supervision,
    pub planner: Planner,
    pub control: Control,
}

/// Geodetic anchor (WGS-84) of the local east-north-up frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origin {
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub alt_m: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub name: String,
    pub kind: VehicleKind,
    /// Maximum flight time of one tour; `None` only for a `point_mass` without `endurance`.
    pub endurance_s: Option<f64>,
    /// Ground time between two tours (battery swap), default 0.
    pub turnaround_s: f64,
    /// Flight time every tour keeps in reserve (below the endurance), default 0: the planner
    /// fits tours within `endurance_s - reserve_s`, leaving room for the re-planning in flight.
    pub reserve_s: f64,
    pub span: Span,
}

impl Vehicle {
    /// The flight time a tour may take: the endurance less the reserve (`None`: unlimited).
    pub fn tour_budget_s(&self) -> Option<f64> {
        self.endurance_s.map(|e| e - self.reserve_s)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum VehicleKind {
    /// The kinematic point-mass model alone (thesis 4.24).
    PointMass,
    Quadrotor(Quadrotor),
    Airship(Airship),
}

impl VehicleKind {
    /// Length of the tracking-error state the RCLF controller works on.
    pub fn control_state_len(&self) -> usize {
        match self {
            VehicleKind::PointMass | VehicleKind::Quadrotor(_) => 6,
            VehicleKind::Airship(_) => 9,
        }
    }
    pub fn keyword(&self) -> &'static str {
        match self {
            VehicleKind::PointMass => "point_mass",
            VehicleKind::Quadrotor(_) => "quadrotor",
            VehicleKind::Airship(_) => "airship",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Quadrotor {
    pub mass_kg: f64,
    /// Principal moments of inertia about body x, y, z.
    pub inertia_kg_m2: Vector3<f64>,
    /// Distance from the centre to each rotor.
    pub arm_m: f64,
    /// Total collective thrust.
    pub thrust_n: Interval,
}

/// Thesis Tables 4.5/4.6.
#[derive(Debug, Clone, PartialEq)]
pub struct Airship {
    pub volume_m3: f64,
    pub mass_kg: f64,
    /// k_x, k_y, k_z: added masses are these times rho * volume.
    pub added_mass_coefficients: Vector3<f64>,
    pub lift_coefficient: f64,
    pub drag_coefficient: f64,
    pub thrust_n: Interval,
    pub thrust_rate_n_per_s: Interval,
    pub bank_rad: Interval,
    pub bank_rate_radps: Interval,
    pub attack_rad: Interval,
    pub attack_rate_radps: Interval,
}

/// State and control limits of the kinematic model (thesis Table 4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Airspeed V, `min > 0` (strong accessibility).
    pub speed_mps: Interval,
    /// `None` for a planar (fixed-altitude) mission.
    pub vertical: Option<VerticalLimits>,
    /// Heading rate chi-dot.
    pub turn_rate_radps: Interval,
    /// Airspeed rate V-dot.
    pub accel_mps2: Interval,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalLimits {
    /// Path angle gamma, inside (-pi/2, pi/2).
    pub path_angle_rad: Interval,
    /// Path-angle rate gamma-dot.
    pub climb_rate_radps: Interval,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Wind {
    /// Piecewise-constant forecast, sorted by strictly increasing `from_s`; calm before the first.
    pub steady: Vec<SteadyWind>,
    pub gusts: Vec<Gust>,
    pub venturi: Vec<Venturi>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SteadyWind {
    pub velocity_mps: Vector3<f64>,
    pub from_s: f64,
    pub span: Span,
}

/// A 1-cosine gust unknown to the planner: `peak * (1 - cos(2 pi (t - start) / duration)) / 2`
/// over `[start_s, start_s + duration_s]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Gust {
    pub name: String,
    pub peak_mps: Vector3<f64>,
    pub start_s: f64,
    pub duration_s: f64,
    pub span: Span,
}

/// A region where the wind is multiplied by `factor` (Venturi effect under a deck).
#[derive(Debug, Clone, PartialEq)]
pub struct Venturi {
    pub name: String,
    pub factor: f64,
    pub region: Aabb,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacles {
    /// Minimum distance the vehicle keeps from every obstacle.
    pub clearance_m: f64,
    pub items: Vec<Obstacle>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: Shape,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Box(Aabb),
    /// A vertical cylinder.
    Cylinder {
        center_m: Vector2<f64>,
        radius_m: f64,
        z_min_m: f64,
        z_max_m: f64,
    },
}

impl Shape {
    /// Euclidean distance from `p` to the solid (0 inside).
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        match self {
            Shape::Box(b) => b.distance(p),
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => {
                let radial = ((p.xy() - center_m).norm() - radius_m).max(0.0);
                let vertical = (z_min_m - p.z).max(0.0).max(p.z - z_max_m);
                radial.hypot(vertical)
            }
        }
    }
}

/// A configuration of the kinematic model: position, path angle, heading, airspeed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    pub position_m: Vector3<f64>,
    pub path_angle_rad: f64,
    /// Heading chi from +x (east) toward +y (north), normalised to `[0, 2 pi)`.
    pub heading_rad: f64,
    pub speed_mps: f64,
}

/// Where the values of a configuration were written, for diagnostics that point at one of them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConfigSpans {
    pub position: Span,
    /// `None` when the path angle was left to its default.
    pub path_angle: Option<Span>,
    pub speed: Span,
}

/// A named configuration the mission visits: the base, an inspection point or a waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub name: String,
    pub config: Configuration,
    /// Time spent at the node (inspection dwell); 0 for the base and waypoints.
    pub dwell_s: f64,
    pub span: Span,
    pub spans: ConfigSpans,
}

/// What the mission asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Task {
    /// Visit every point once, in tours from and to the base chosen by the router.
    Inspect(Vec<Node>),
    /// Fly from the base through these in order.
    Waypoints(Vec<Node>),
    /// Track a given reference (thesis 4.4.1), no planning.
    Track(Track),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub initial: Configuration,
    /// The `initial` statement.
    pub initial_span: Span,
    pub initial_spans: ConfigSpans,
    pub segments: Vec<TrackSegment>,
}

/// A reference segment flown at constant path angle and speed; the heading is constant on a
/// line and swept linearly from `heading_start_rad` to `heading_end_rad` on a turn (not
/// normalised: `0 deg .. 360 deg` is one full circle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSegment {
    pub kind: SegmentKind,
    pub path_angle_rad: f64,
    pub heading_start_rad: f64,
    pub heading_end_rad: f64,
    pub speed_mps: f64,
    pub duration_s: f64,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    Line,
    Turn,
}

/// The supervision level of thesis 3.3.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supervision {
    /// Periodic re-planning period.
    pub period_s: f64,
    /// Spatial criterion threshold delta_min on e_s = |X_r - X|.
    pub position_tolerance_m: f64,
    /// Temporal criterion threshold eps_min on e_ct = |T_k - T_c - h|.
    pub arrival_tolerance_s: f64,
    /// Inspection accuracy: a hovering vehicle has acquired a point when it is this close
    /// (and nearly still); separate from the re-planning criterion `position_tolerance_m`.
    pub point_tolerance_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryMethod {
    /// Direct collocation (thesis chapter 3 conclusion).
    Optimal,
    /// The geometric generator (thesis Algorithm 3.1).
    Fast,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    pub trajectory: TrajectoryMethod,
    /// Collocation intervals N.
    pub intervals: u32,
    /// Time budget of the routing metaheuristic.
    pub routing_time_s: f64,
    pub seed: u64,
}

/// The robust control Lyapunov function controller (thesis 4.4/4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// Diagonal of the state weight Q (length: `VehicleKind::control_state_len`).
    pub q_diag: Vec<f64>,
    /// R = r_scale * diag(1 / u_max^2), u_max from the limits (thesis 4.32).
    pub r_scale: f64,
    /// Diagonal of M in phi_v = e'Me (thesis 4.33), same length as `q_diag`.
    pub m_diag: Vec<f64>,
    /// Gain-schedule points (gamma, chi, V); empty means "choose along the trajectory".
    pub operating_points: Vec<OperatingPoint>,
    /// The thesis's law as written, or the product's (smooth, with a wind estimate).
    pub law: ControlLaw,
}

/// Which tracking law flies the mission (`control rclf { law ... }`, docs/control.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControlLaw {
    /// The thesis's min-norm law (4.23, 4.30) told the forecast wind: the reproduction mode.
    Thesis,
    /// The same law made continuous (no chatter between bounds) and told a wind estimate from
    /// the measured air and ground velocities instead of the forecast.
    #[default]
    Product,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    pub path_angle_rad: f64,
    pub heading_rad: f64,
    pub speed_mps: f64,
    pub span: Span,
}

// Exact comparisons here are of values copied or zero by construction, not computed.
#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    // Closed forms on exactly representable inputs: exact up to one rounding of sqrt.
    const TOL: f64 = 1e-12;

    #[test]
    fn box_distance_is_euclidean_outside_and_zero_inside() {
        let b = Aabb {
            min_m: Vector3::new(0.0, 0.0, 0.0),
            max_m: Vector3::new(2.0, 2.0, 2.0),
        };
        assert_eq!(b.distance(&Vector3::new(1.0, 1.0, 1.0)), 0.0);
        assert!((b.distance(&Vector3::new(5.0, 1.0, 1.0)) - 3.0).abs() < TOL);
        // Corner region: distance to the corner (2, 2, 2).
        assert!((b.distance(&Vector3::new(5.0, 6.0, 2.0)) - 5.0).abs() < TOL);
    }

    #[test]
    fn cylinder_distance_combines_radial_and_vertical_gaps() {
        let c = Shape::Cylinder {
            center_m: Vector2::new(100.0, 0.0),
            radius_m: 3.0,
            z_min_m: 0.0,
            z_max_m: 18.0,
        };
        assert_eq!(c.distance(&Vector3::new(101.0, 0.0, 5.0)), 0.0);
        assert!((c.distance(&Vector3::new(106.0, 0.0, 9.0)) - 3.0).abs() < TOL);
        // 4 m out radially and 3 m above the top: a 3-4-5 triangle.
        assert!((c.distance(&Vector3::new(100.0, 7.0, 21.0)) - 5.0).abs() < TOL);
    }

    #[test]
    fn intervals_absorb_conversion_rounding_only() {
        let i = Interval { min: 0.2, max: 4.0 };
        assert!(i.contains(0.2) && i.contains(4.0) && i.contains(4.0 + 1e-12));
        assert!(!i.contains(4.001) && !i.contains(0.1999));
    }
}
