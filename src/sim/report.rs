//! What a simulated flight reports (`missionc sim`, `docs/simulation.md`), and what it records
//! for the plots.

use super::flight::supervisor::UpdateKind;
use nalgebra::Vector3;
use serde::Serialize;

/// How an inspection point or waypoint ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PointOutcome {
    /// Came within the position tolerance (and, for an inspection, flew its dwell).
    Reached,
    /// Passed the point's gate, blown past it: handed to the next point (thesis 3.3.3).
    Overshot,
    /// Not reached within three times the leg's planned time plus
    /// [`super::flight::GIVE_UP_AFTER_S`], or (a quadrotor) blown off it while hovering.
    Missed,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointReport {
    pub name: String,
    /// A way-configuration (fly-by) rather than an inspection point.
    pub waypoint: bool,
    pub outcome: PointOutcome,
    /// Mission time of the outcome, s.
    pub at_s: f64,
    /// Distance to the point then, m.
    pub distance_m: f64,
    /// Farthest distance from the point while dwelling, m (`None` without a dwell).
    pub dwell_farthest_m: Option<f64>,
    /// Largest heading error while hovering on the point, rad (`None` without a hover).
    pub dwell_heading_error_rad: Option<f64>,
}

impl PointReport {
    /// Whether the point counts as done: an inspection point reached (its dwell flown), a
    /// waypoint reached or overshot (a fly-by point passed by the wind is handed to the next
    /// one, thesis 3.3.3; the report says so).
    pub fn counts(&self) -> bool {
        match self.outcome {
            PointOutcome::Reached => true,
            PointOutcome::Overshot => self.waypoint,
            PointOutcome::Missed => false,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TourReport {
    pub planned_s: f64,
    pub flown_s: f64,
    /// Endurance minus flown time; `None` without an endurance.
    pub endurance_margin_s: Option<f64>,
    pub start_s: f64,
    /// Whether an inspection tour ended back at its base (always true for waypoints).
    pub back_at_base: bool,
    pub points: Vec<PointReport>,
    pub periodic_updates: usize,
    pub anticipated_updates: usize,
    /// Spatial updates whose re-plan found no leg (the previous reference was kept).
    pub failed_updates: usize,
    /// Times the vehicle, off its reference with no safe one from there, held clear of the
    /// obstacles and planned again: a hovering vehicle stopped where it was (and planned from
    /// the hover), another flew one orbit of a circle that keeps the clearance.
    pub safety_stops: usize,
    pub max_position_error_m: f64,
}

/// The whole flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub mission: String,
    /// Every point reached, no collision, every tour within endurance (and back at the base).
    pub success: bool,
    pub points_inspected: usize,
    pub points_total: usize,
    /// The mission's points that no tour flew to.
    pub unvisited: Vec<String>,
    pub max_position_error_m: f64,
    pub rms_position_error_m: f64,
    pub periodic_updates: usize,
    pub anticipated_updates: usize,
    /// Smallest distance to an obstacle's surface over the flight; `None` without obstacles.
    pub min_clearance_m: Option<f64>,
    /// Sign changes per second of each commanded rate (path-angle rate, turn rate,
    /// acceleration; the airship's actuator rates measured against the same limits) while
    /// flying a reference: the chatter figure (`docs/simulation.md`).
    pub chatter_per_s: [f64; 3],
    pub collision: bool,
    pub tours: Vec<TourReport>,
    /// Flown time of a track mission's reference, s (`None` for tours).
    pub track_s: Option<f64>,
}

/// One recorded instant (every [`super::flight::RECORD_PERIOD_S`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSample {
    pub t_s: f64,
    /// Index of the tour (0 for a track).
    pub tour: usize,
    pub position_m: Vector3<f64>,
    pub reference_m: Vector3<f64>,
    /// Flown (gamma, chi, V) through the measured wind and the reference's.
    pub flown: [f64; 3],
    pub reference: [f64; 3],
    /// The kinematic rates commanded (airship: actuator rates).
    pub control: [f64; 3],
    pub error_m: f64,
    /// Whether the vehicle was dwelling (hover or loiter).
    pub dwelling: bool,
}

/// A reference replaced at an update: how far the new one starts from the old one at that
/// instant (the discontinuities of the thesis's Figures 3.17-3.20).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replan {
    pub t_s: f64,
    pub kind: UpdateKind,
    pub position_jump_m: f64,
    pub path_angle_jump_rad: f64,
    pub heading_jump_rad: f64,
    pub speed_jump_mps: f64,
}

/// The record of a flight: samples, the update instants, and the updates that replaced the
/// reference.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Record {
    pub samples: Vec<RecordSample>,
    pub updates: Vec<(f64, UpdateKind)>,
    pub replans: Vec<Replan>,
}

impl Report {
    /// Whether every number of the report is finite (the JSON writer's precondition).
    pub fn is_finite(&self) -> bool {
        let mut numbers = vec![
            self.max_position_error_m,
            self.rms_position_error_m,
            self.min_clearance_m.unwrap_or(0.0),
            self.track_s.unwrap_or(0.0),
        ];
        numbers.extend(self.chatter_per_s);
        for t in &self.tours {
            numbers.extend([
                t.planned_s,
                t.flown_s,
                t.start_s,
                t.max_position_error_m,
                t.endurance_margin_s.unwrap_or(0.0),
            ]);
            numbers.extend(t.points.iter().flat_map(|p| {
                [
                    p.at_s,
                    p.distance_m,
                    p.dwell_farthest_m.unwrap_or(0.0),
                    p.dwell_heading_error_rad.unwrap_or(0.0),
                ]
            }));
        }
        numbers.iter().all(|x| x.is_finite())
    }
}
