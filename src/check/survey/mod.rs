//! Surveys: inspection points generated over an obstacle's surface (docs/language.md 4.7).
//!
//! A `survey` names an obstacle and how to cover it: rings of points around a cylinder
//! (`cylinder.rs`) or a grid on one face of a box (`face.rs`), at a standoff from the surface,
//! spaced so that neighbouring image centres on the surface are at most `spacing` apart
//! (given, or from the camera's field of view and overlap: [`spacing_from_camera`]). `read.rs`
//! reads the statement; `expand.rs`, once every item is read, turns each survey into ordinary
//! inspection points (`"name/k"`) with the mission's rules applied to them as a group. The
//! generated points are plain `ir::Node`s: the planner and the simulator do not know surveys.

mod cylinder;
mod expand;
mod face;
mod read;

pub use expand::{expand, Context, Expanded, SurveyCount};
pub use read::read;

use crate::ir::Aabb;
use crate::span::Span;
use nalgebra::Vector3;

/// The most points one survey may generate (the checker's 10,000-point benchmark is the scale
/// the later stages are measured at); a finer spacing is `out_of_domain`.
pub const MAX_POINTS: usize = 10_000;

/// A `survey` statement as read, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    pub name: String,
    /// The statement: every generated point's span.
    pub span: Span,
    /// The obstacle named by `of`, and where.
    pub target: (String, Span),
    pub face: Option<(Face, Span)>,
    pub standoff_m: (f64, Span),
    pub spacing: Spacing,
    /// `height z0 .. z1` (cylinders).
    pub height_m: Option<(f64, f64, Span)>,
    /// `in box ...` (box faces).
    pub region: Option<(Aabb, Span)>,
    pub speed_mps: Option<(f64, Span)>,
    pub dwell_s: f64,
}

/// How far apart neighbouring image centres are on the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spacing {
    /// `spacing s`.
    Given { spacing_m: f64, span: Span },
    /// `fov f overlap o`: the spacing of [`spacing_from_camera`] at the standoff.
    Camera {
        fov_rad: f64,
        overlap: f64,
        span: Span,
    },
}

impl Spacing {
    pub fn span(&self) -> Span {
        match self {
            Spacing::Given { span, .. } | Spacing::Camera { span, .. } => *span,
        }
    }
    /// The spacing on the surface, metres, for a camera at `standoff_m` from it.
    pub fn metres(&self, standoff_m: f64) -> f64 {
        match *self {
            Spacing::Given { spacing_m, .. } => spacing_m,
            Spacing::Camera {
                fov_rad, overlap, ..
            } => spacing_from_camera(standoff_m, fov_rad, overlap),
        }
    }
}

/// A face of an axis-aligned box, named by its outward normal (`top` is +z).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    Top,
    Bottom,
    East,
    West,
    North,
    South,
}

impl Face {
    pub fn from_word(word: &str) -> Option<Face> {
        Some(match word {
            "top" => Face::Top,
            "bottom" => Face::Bottom,
            "east" => Face::East,
            "west" => Face::West,
            "north" => Face::North,
            "south" => Face::South,
            _ => return None,
        })
    }
}

/// One generated point: where the camera is and the two headings a vehicle may hold there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub position_m: Vector3<f64>,
    /// Horizontal direction toward the surface (the cylinder's axis, or the face's inward
    /// normal; for a top or bottom face, along its longer side): a hovering vehicle looks there.
    pub facing_rad: f64,
    /// Along the ring (counter-clockwise) or the row: a vehicle that cannot hover flies through
    /// the point this way, the surface beside it.
    pub along_rad: f64,
}

/// The distance between image centres on a flat surface for a camera at distance `standoff_m`
/// looking square at it, with field of view `fov_rad` and fractional `overlap` of neighbouring
/// images. The footprint's width is `w = 2 d tan(fov / 2)`; neighbours share `overlap w`, so
/// their centres are `w (1 - overlap)` apart:
///
/// `spacing = 2 d tan(fov / 2) (1 - overlap)`.
pub fn spacing_from_camera(standoff_m: f64, fov_rad: f64, overlap: f64) -> f64 {
    2.0 * standoff_m * (fov_rad / 2.0).tan() * (1.0 - overlap)
}

/// The number of cells of width at most `spacing_m` that cover `length_m`: `ceil(L / s)`, at
/// least 1, as a float (it is compared with [`MAX_POINTS`] before anything is allocated). The
/// quotient is shrunk by a few ulps first so that an exact multiple (18 m / 3 m) is not given
/// one cell more by rounding.
fn cells(length_m: f64, spacing_m: f64) -> f64 {
    ((length_m / spacing_m) * (1.0 - 1e-12)).ceil().max(1.0)
}

/// The centres of `n` equal cells covering `[low, high]`: `low + (i + 1/2) (high - low) / n`.
fn centres(low: f64, high: f64, n: usize) -> impl Iterator<Item = f64> {
    let step = (high - low) / n as f64;
    (0..n).map(move |i| low + (i as f64 + 0.5) * step)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn spacing_from_camera_is_the_footprint_less_the_overlap() {
        // fov 90 deg: tan 45 deg = 1, footprint 2 d; 25 % overlap leaves 1.5 d.
        let s = spacing_from_camera(4.0, 90f64.to_radians(), 0.25);
        assert!((s - 6.0).abs() < TOL, "{s}");
        // fov 60 deg: footprint 2 d / sqrt(3); no overlap.
        let s = spacing_from_camera(3.0, 60f64.to_radians(), 0.0);
        assert!((s - 6.0 / 3f64.sqrt()).abs() < TOL, "{s}");
        // The Spacing enum gives the same figure at the standoff it is asked for.
        let camera = Spacing::Camera {
            fov_rad: 90f64.to_radians(),
            overlap: 0.5,
            span: Span::new(0, 0),
        };
        assert!((camera.metres(2.0) - 2.0).abs() < TOL);
    }

    #[test]
    fn cells_cover_the_length_and_exact_multiples_are_not_rounded_up() {
        assert!((cells(18.0, 3.0) - 6.0).abs() < TOL);
        assert!((cells(18.1, 3.0) - 7.0).abs() < TOL);
        assert!((cells(0.5, 3.0) - 1.0).abs() < TOL);
        let c: Vec<f64> = centres(0.0, 6.0, 3).collect();
        assert_eq!(c.len(), 3);
        for (got, want) in c.iter().zip([1.0, 3.0, 5.0]) {
            assert!((got - want).abs() < TOL);
        }
    }
}
