//! A planar path as a short, fixed-capacity list of pieces flown with constant controls, and
//! its exact propagation by the closed forms of the planar model (thesis 3.78 and B.2).
//!
//! Symbols: planar state `q = [x, y, chi, V]` (m, m, rad, m/s) in the air-relative frame; a
//! piece holds `chi_dot = w` (rad/s) and `V_dot = a` (m/s^2) for `duration_s`.

use crate::model::kinematic::closed_form;

/// Planar state `[x, y, chi, V]`.
pub type State2 = [f64; 4];

/// Enough for two joined legs of nine pieces (spiral 3 + straight 3 + spiral 3) and a loop.
pub const MAX_PIECES: usize = 20;

/// One stretch of constant controls.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Piece {
    pub duration_s: f64,
    /// chi-dot, rad/s; exactly 0 on a straight.
    pub turn_rate_radps: f64,
    /// V-dot, m/s^2.
    pub accel_mps2: f64,
}

impl Piece {
    pub fn new(duration_s: f64, turn_rate_radps: f64, accel_mps2: f64) -> Self {
        Piece {
            duration_s,
            turn_rate_radps,
            accel_mps2,
        }
    }

    /// Horizontal (air-relative) distance flown in the piece from speed `v0_mps`, m.
    pub fn length_m(&self, v0_mps: f64) -> f64 {
        let t = self.duration_s;
        v0_mps * t + 0.5 * self.accel_mps2 * t * t
    }
}

/// The state after `t` seconds of `piece` from `q` (t may be negative: backward propagation).
pub fn propagate(q: &State2, piece: &Piece, t: f64) -> State2 {
    if piece.turn_rate_radps == 0.0 {
        closed_form::straight(*q, piece.accel_mps2, (0.0, 0.0), t)
    } else {
        closed_form::spiral(*q, piece.turn_rate_radps, piece.accel_mps2, (0.0, 0.0), t)
    }
}

/// A planar path from `start`: at most [`MAX_PIECES`] pieces, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Path2 {
    pub start: State2,
    pieces: [Piece; MAX_PIECES],
    len: usize,
}

impl Path2 {
    pub fn new(start: State2) -> Self {
        Path2 {
            start,
            pieces: [Piece::default(); MAX_PIECES],
            len: 0,
        }
    }

    /// Appends a piece; pieces of zero (or negative, from rounding) duration are dropped.
    /// `false` when the path is full.
    pub fn push(&mut self, piece: Piece) -> bool {
        if piece.duration_s.is_nan() || piece.duration_s <= 0.0 {
            return true;
        }
        match self.pieces.get_mut(self.len) {
            Some(slot) => {
                *slot = piece;
                self.len += 1;
                true
            }
            None => false,
        }
    }

    /// Appends every piece of `other` (whose start must be this path's end).
    pub fn extend(&mut self, other: &Path2) -> bool {
        other.pieces().iter().all(|p| self.push(*p))
    }

    /// Inserts a piece before index `at` (at most `len`).
    pub fn insert(&mut self, at: usize, piece: Piece) -> bool {
        if self.len >= MAX_PIECES
            || at > self.len
            || piece.duration_s.is_nan()
            || piece.duration_s <= 0.0
        {
            return piece.duration_s <= 0.0;
        }
        self.pieces.copy_within(at..self.len, at + 1);
        self.pieces[at] = piece;
        self.len += 1;
        true
    }

    pub fn pieces(&self) -> &[Piece] {
        &self.pieces[..self.len]
    }

    pub fn duration_s(&self) -> f64 {
        self.pieces().iter().map(|p| p.duration_s).sum()
    }

    /// The state at the end of the path.
    pub fn end(&self) -> State2 {
        self.pieces()
            .iter()
            .fold(self.start, |q, p| propagate(&q, p, p.duration_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_circle_at_constant_speed_closes() {
        let w = 0.3;
        let q = [1.0, 2.0, 0.4, 2.0];
        let mut p = Path2::new(q);
        assert!(p.push(Piece::new(std::f64::consts::TAU / w, w, 0.0)));
        let e = p.end();
        // Closed form evaluated at chi0 + 2 pi: rounding of sin/cos near 2 pi times V / w ~ 7,
        // about 1e-15 * 7 per term.
        assert!((e[0] - q[0]).abs() < 1e-12 && (e[1] - q[1]).abs() < 1e-12);
        assert!((e[2] - q[2] - std::f64::consts::TAU).abs() < 1e-12);
    }

    #[test]
    fn backward_propagation_inverts_forward() {
        let piece = Piece::new(3.0, -0.2, 0.1);
        let q = [0.0, 0.0, 1.0, 0.5];
        let f = propagate(&q, &piece, 3.0);
        let b = propagate(&f, &piece, -3.0);
        // Both are the same closed form; rounding of terms of size V / w^2 * a ~ 5: 1e-13.
        for i in 0..4 {
            assert!((b[i] - q[i]).abs() < 1e-12, "{b:?}");
        }
    }

    #[test]
    fn zero_pieces_are_dropped_and_capacity_is_bounded() {
        let mut p = Path2::new([0.0; 4]);
        assert!(p.push(Piece::new(0.0, 0.1, 0.0)));
        assert_eq!(p.pieces().len(), 0);
        for _ in 0..MAX_PIECES {
            assert!(p.push(Piece::new(1.0, 0.0, 0.0)));
        }
        assert!(!p.push(Piece::new(1.0, 0.0, 0.0)));
    }
}
