//! The reference of a `track` mission (thesis 4.4.1): segments flown at constant path angle and
//! speed, the heading constant on a line and swept at a constant rate on a turn, compiled into a
//! function of time.
//!
//! On a segment starting at `t0` from position `p0` with path angle gamma, speed V and heading
//! `chi(t) = chi0 + w (t - t0)`, the reference is the kinematic model (4.24) in still air:
//!
//! ```text
//! x = x0 + V cos(gamma) (sin chi - sin chi0) / w      (x0 + V cos(gamma) cos(chi0) (t - t0) if w = 0)
//! y = y0 - V cos(gamma) (cos chi - cos chi0) / w      (y0 + V cos(gamma) sin(chi0) (t - t0) if w = 0)
//! z = z0 + V sin(gamma) (t - t0)
//! ```
//!
//! (the spiral of `model::kinematic::closed_form` with V constant). Position is continuous
//! across segments; path angle, heading and speed step to the next segment's values, as the
//! thesis's references do (Figures 4.13, 4.15). Before 0 the reference is the initial
//! configuration at rest; after the last segment it continues that segment's straight line at
//! its final heading.

use crate::control::rclf::Reference;
use crate::ir::{Configuration, Track};
use nalgebra::{SVector, Vector3};

/// One compiled segment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start_s: f64,
    duration_s: f64,
    start_m: Vector3<f64>,
    path_angle_rad: f64,
    heading_start_rad: f64,
    /// Heading rate w, rad/s (0 on a line).
    turn_rate_radps: f64,
    speed_mps: f64,
}

impl Piece {
    fn heading(&self, dt: f64) -> f64 {
        self.heading_start_rad + self.turn_rate_radps * dt
    }

    fn position(&self, dt: f64) -> Vector3<f64> {
        let (sg, cg) = self.path_angle_rad.sin_cos();
        let horizontal = self.speed_mps * cg;
        let chi0 = self.heading_start_rad;
        let w = self.turn_rate_radps;
        // Below this rate the arc's chord formula loses digits (division by w): a 1e-9 rad/s
        // turn deviates from the line by V t^2 w / 2 < 1e-3 m over 1000 s.
        let (dx, dy) = if w.abs() < 1e-9 {
            (horizontal * chi0.cos() * dt, horizontal * chi0.sin() * dt)
        } else {
            let chi = chi0 + w * dt;
            (
                horizontal * (chi.sin() - chi0.sin()) / w,
                -horizontal * (chi.cos() - chi0.cos()) / w,
            )
        };
        self.start_m + Vector3::new(dx, dy, self.speed_mps * sg * dt)
    }
}

/// A track's reference as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackReference {
    initial: Configuration,
    pieces: Vec<Piece>,
}

impl TrackReference {
    pub fn new(track: &Track) -> Self {
        let mut pieces: Vec<Piece> = Vec::with_capacity(track.segments.len());
        let mut start_s = 0.0;
        let mut start_m = track.initial.position_m;
        for s in &track.segments {
            let piece = Piece {
                start_s,
                duration_s: s.duration_s,
                start_m,
                path_angle_rad: s.path_angle_rad,
                heading_start_rad: s.heading_start_rad,
                turn_rate_radps: (s.heading_end_rad - s.heading_start_rad) / s.duration_s,
                speed_mps: s.speed_mps,
            };
            start_m = piece.position(s.duration_s);
            start_s += s.duration_s;
            pieces.push(piece);
        }
        TrackReference {
            initial: track.initial,
            pieces,
        }
    }

    /// Total duration of the segments, s.
    pub fn duration_s(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.start_s + p.duration_s)
    }

    /// Times at which a segment starts (the first at 0), s.
    pub fn segment_starts_s(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces.iter().map(|p| p.start_s)
    }

    /// The reference at time `t`: state `[x, y, z, gamma, chi, V]`, rates
    /// `[gamma_dot, chi_dot, V_dot]` (feed-forward) and ground velocity.
    pub fn at(&self, t: f64) -> Reference {
        let index = self.pieces.partition_point(|p| p.start_s <= t);
        let Some(piece) = index.checked_sub(1).and_then(|i| self.pieces.get(i)) else {
            let c = &self.initial;
            let p = c.position_m;
            return Reference {
                state: SVector::<f64, 6>::new(
                    p.x,
                    p.y,
                    p.z,
                    c.path_angle_rad,
                    c.heading_rad,
                    c.speed_mps,
                ),
                rates: SVector::zeros(),
                ground_velocity_mps: Vector3::zeros(),
            };
        };
        let dt = t - piece.start_s;
        let last = index == self.pieces.len();
        // Past the end: the last segment's straight continuation at its final heading.
        let (p, chi, w) = if last && dt > piece.duration_s {
            let end = piece.position(piece.duration_s);
            let straight = Piece {
                start_m: end,
                heading_start_rad: piece.heading(piece.duration_s),
                turn_rate_radps: 0.0,
                ..*piece
            };
            let extra = dt - piece.duration_s;
            (straight.position(extra), straight.heading_start_rad, 0.0)
        } else {
            (piece.position(dt), piece.heading(dt), piece.turn_rate_radps)
        };
        let gamma = piece.path_angle_rad;
        let v = piece.speed_mps;
        let (sg, cg) = gamma.sin_cos();
        let (sc, cc) = chi.sin_cos();
        Reference {
            state: SVector::<f64, 6>::new(p.x, p.y, p.z, gamma, chi, v),
            rates: SVector::<f64, 3>::new(0.0, w, 0.0),
            ground_velocity_mps: Vector3::new(cc * cg, sc * cg, sg) * v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Task;

    fn curved() -> TrackReference {
        let outcome = crate::check_source(include_str!("../../missions/tracking-curved.mission"));
        let Some(Task::Track(track)) = outcome.mission.map(|m| m.task) else {
            panic!("tracking-curved.mission is a track mission")
        };
        TrackReference::new(&track)
    }

    #[test]
    fn a_full_climbing_turn_closes_horizontally() {
        // Phase 1 of the curved scenario: 360 deg at 7 m/s, gamma 10 deg, over 600 s. A closed
        // circle: back over the start, 7 sin(10 deg) 600 = 729.3 m higher; radius
        // V cos(gamma) / w = 7 cos(10 deg) 600 / (2 pi) = 658.3 m, centre at (0, R).
        let r = curved();
        let end = r.at(600.0 - 1e-9).state;
        // Rounding of sums of ~1e3 m terms over four segments: 1e-6 m.
        assert!(end[0].abs() < 1e-6 && end[1].abs() < 1e-6, "{end}");
        let climb = 7.0 * 10f64.to_radians().sin() * 600.0;
        assert!((end[2] - climb).abs() < 1e-6);
        let radius = 7.0 * 10f64.to_radians().cos() * 600.0 / std::f64::consts::TAU;
        for t in [37.0, 150.0, 299.0, 451.5] {
            let s = r.at(t).state;
            let d = (s[0].powi(2) + (s[1] - radius).powi(2)).sqrt();
            assert!((d - radius).abs() < 1e-6, "t = {t}: {d} vs {radius}");
        }
    }

    #[test]
    fn the_reference_velocity_is_the_derivative_of_its_position() {
        let r = curved();
        for t in [10.0, 160.0, 599.0, 700.0, 1250.0] {
            let h = 1e-3;
            let d = (r.at(t + h).state - r.at(t - h).state) / (2.0 * h);
            let v = r.at(t).ground_velocity_mps;
            // Central difference on a circle of radius ~660 m: error V w^2 h^2 / 6 ~ 1e-11;
            // rounding ~ eps 1e4 / h ~ 2e-9.
            assert!(
                (Vector3::new(d[0], d[1], d[2]) - v).norm() < 1e-8,
                "t = {t}"
            );
            assert!((d[4] - r.at(t).rates[1]).abs() < 1e-8);
        }
    }

    #[test]
    fn headings_step_rates_follow_segments_and_the_end_continues_straight() {
        let r = curved();
        let starts: Vec<f64> = r.segment_starts_s().collect();
        assert_eq!(starts, [0.0, 150.0, 300.0, 450.0, 600.0]);
        assert!((r.duration_s() - 1200.0).abs() < 1e-12);
        // Phase 2: level at 13 m/s, heading 360 deg (= 0 deg: the checker normalises a line's).
        let s = r.at(900.0);
        assert!((s.state[3]).abs() < 1e-15 && (s.state[5] - 13.0).abs() < 1e-15);
        assert!(crate::control::rclf::wrap_angle(s.state[4]).abs() < 1e-12);
        assert!((s.rates[1]).abs() < 1e-15);
        // Past the end: straight on.
        let (a, b) = (r.at(1200.0).state, r.at(1300.0).state);
        assert!(((b[0] - a[0]) - 1300.0).abs() < 1e-6 && (b[1] - a[1]).abs() < 1e-6);
        // Before the start: the initial configuration at rest.
        let before = r.at(-1.0);
        assert_eq!(before.ground_velocity_mps, Vector3::zeros());
        assert!((before.state[5] - 7.0).abs() < 1e-15);
    }
}
