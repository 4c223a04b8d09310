//! Turns: the direction of turn (thesis Appendix A) and the initial and final spirals of
//! Algorithm 3.1 (thesis 3.78), each an arc flown at the largest turn rate while the speed
//! ramps at the largest rate toward a bound, then a circle arc once the bound is reached.
//!
//! Symbols: `w` turn rate (rad/s, positive = left), `a` acceleration (m/s^2), `Vb` the speed
//! bound the spiral ramps to (V_max for the thesis's "acc" variants, V_min for "dec").

use super::envelope::Envelope;
use super::path::{propagate, Piece, State2};

/// Thesis Appendix A: +1 (left) or -1 (right), the side of the vehicle's heading line on which
/// `target` lies. The target is projected on the x_N axis of the frame R_N (y_N along the
/// heading, x_N to the right), a rotation by theta = 3 pi / 2 + chi (A.6):
/// `x_N = cos(theta) dx + sin(theta) dy = sin(chi) dx - cos(chi) dy`; positive means right.
pub fn direction_of_turn(from: &State2, target_xy: (f64, f64)) -> f64 {
    direction_of_turn_sc(from, from[2].sin_cos(), target_xy)
}

/// [`direction_of_turn`] given the (sin, cos) of `from`'s heading.
pub fn direction_of_turn_sc(from: &State2, (s, c): (f64, f64), target_xy: (f64, f64)) -> f64 {
    let x_n = s * (target_xy.0 - from[0]) - c * (target_xy.1 - from[1]);
    if x_n > 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The speed bound a spiral ramps toward.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ramp {
    /// Toward V_max (the thesis's S_i^acc, and S_f^dec which decelerates from V_max).
    Fast,
    /// Toward V_min (S_i^dec, and S_f^acc which accelerates from V_min).
    Slow,
    /// No ramp: a circle arc at the anchor's speed (beyond the thesis: the Dubins circle, which
    /// turns tighter than the V_max ramp without the detour through V_min).
    Hold,
    /// Two ramps: toward V_min, then back toward V_max (beyond the thesis: a turn tightened in
    /// its middle; flown forward, a final spiral brakes from V_max to V_min and speeds up to
    /// V_f, the minimum-time shape of a close-range final turn, issue 18).
    Dip,
}

/// A spiral: at most three pieces (the ramp, a second ramp for [`Ramp::Dip`], then the circle
/// at the bound), anchored at one end.
#[derive(Debug, Clone, Copy)]
pub struct Spiral {
    /// The fixed end: the start configuration (initial spiral) or the final one (final spiral).
    anchor: State2,
    turn_rate_radps: f64,
    accel_mps2: f64,
    ramp_s: f64,
    /// The state where the first ramp meets the second one (or the circle).
    knee: State2,
    /// The second ramp (zero long but for [`Ramp::Dip`]) and where it meets the circle.
    accel2_mps2: f64,
    ramp2_s: f64,
    knee2: State2,
    /// +1 for an initial spiral (flown forward from the anchor), -1 for a final one.
    sense: f64,
    /// (sin, cos) of the anchor's and the knees' headings.
    anchor_sc: (f64, f64),
    knee_sc: (f64, f64),
    knee2_sc: (f64, f64),
    /// 1 / turn rate, s/rad.
    inv_w: f64,
}

impl Spiral {
    /// The initial spiral S_i from `q0`, turning at `turn_rate_radps`, ramping toward `ramp`.
    pub fn initial(env: &Envelope, q0: &State2, turn_rate_radps: f64, ramp: Ramp) -> Self {
        Self::with_anchor_sc(env, q0, q0[2].sin_cos(), turn_rate_radps, ramp, 1.0)
    }

    /// The final spiral S_f into `qf`: flown forward it starts at the bound and ramps to V_f.
    pub fn terminal(env: &Envelope, qf: &State2, turn_rate_radps: f64, ramp: Ramp) -> Self {
        Self::with_anchor_sc(env, qf, qf[2].sin_cos(), turn_rate_radps, ramp, -1.0)
    }

    /// [`Self::initial`] (`sense` +1) or [`Self::terminal`] (-1) given the (sin, cos) of the
    /// anchor's heading: the search builds several spirals at one anchor.
    pub fn with_anchor_sc(
        env: &Envelope,
        anchor: &State2,
        anchor_sc: (f64, f64),
        w: f64,
        ramp: Ramp,
        sense: f64,
    ) -> Self {
        let (bound, bound2) = match ramp {
            Ramp::Fast => (env.speed_max_mps, None),
            Ramp::Slow => (env.speed_min_mps, None),
            Ramp::Hold => (anchor[3], None),
            Ramp::Dip => (env.speed_min_mps, Some(env.speed_max_mps)),
        };
        // Forward in time the initial spiral goes anchor speed -> bound; the final one
        // bound -> anchor speed. `a` is the forward acceleration either way.
        let ramp_to = |from: f64, to: f64| {
            let dv = sense * (to - from);
            let accel = if dv > 0.0 {
                env.accel_up_mps2
            } else if dv < 0.0 {
                env.accel_down_mps2
            } else {
                0.0
            };
            (accel, if accel == 0.0 { 0.0 } else { dv / accel })
        };
        let (accel, ramp_s) = ramp_to(anchor[3], bound);
        let (accel2, ramp2_s) = bound2.map_or((0.0, 0.0), |b| ramp_to(bound, b));
        let mut spiral = Spiral {
            anchor: *anchor,
            turn_rate_radps: w,
            accel_mps2: accel,
            ramp_s,
            knee: *anchor,
            accel2_mps2: accel2,
            ramp2_s,
            knee2: *anchor,
            sense,
            anchor_sc,
            knee_sc: anchor_sc,
            knee2_sc: anchor_sc,
            inv_w: 1.0 / w,
        };
        // The knees by the closed form (one sin_cos each, for its heading).
        let knee_at = |spiral: &Spiral, t: f64| {
            let chi = anchor[2] + w * sense * t;
            let sc = chi.sin_cos();
            let (x, y, v) = spiral.free_end_fast(t, sc.0, sc.1);
            ([x, y, chi, v], sc)
        };
        if ramp_s > 0.0 {
            (spiral.knee, spiral.knee_sc) = knee_at(&spiral, ramp_s);
        }
        (spiral.knee2, spiral.knee2_sc) = (spiral.knee, spiral.knee_sc);
        if ramp2_s > 0.0 {
            (spiral.knee2, spiral.knee2_sc) = knee_at(&spiral, ramp_s + ramp2_s);
        }
        spiral
    }

    pub fn turn_rate_radps(&self) -> f64 {
        self.turn_rate_radps
    }

    /// The fixed end.
    pub fn anchor(&self) -> &State2 {
        &self.anchor
    }

    /// The free end after a spiral of `t` seconds: the end of an initial spiral, the start of a
    /// final one.
    pub fn free_end(&self, t: f64) -> State2 {
        let (from, a, tau) = self.segment(t);
        let p = Piece::new(tau, self.turn_rate_radps, a);
        propagate(from, &p, self.sense * tau)
    }

    /// The piece of the spiral `t` seconds from the anchor falls on: its start state, its
    /// acceleration, and the time into it.
    fn segment(&self, t: f64) -> (&State2, f64, f64) {
        if t <= self.ramp_s {
            (&self.anchor, self.accel_mps2, t)
        } else if t <= self.ramp_s + self.ramp2_s {
            (&self.knee, self.accel2_mps2, t - self.ramp_s)
        } else {
            (&self.knee2, 0.0, t - self.ramp_s - self.ramp2_s)
        }
    }

    /// Position and speed of [`Self::free_end`] given the sine and cosine of its heading
    /// (known to the caller: the heading of the common tangent), without trigonometry. The
    /// closed form of [`crate::model::kinematic::closed_form::spiral`] (thesis 3.78a-d) from
    /// the anchor or the knee, time `sense * t`.
    pub fn free_end_fast(&self, t: f64, sin_chi: f64, cos_chi: f64) -> (f64, f64, f64) {
        let (from, sc0, a, tau) = if t <= self.ramp_s {
            (
                &self.anchor,
                self.anchor_sc,
                self.accel_mps2,
                self.sense * t,
            )
        } else if t <= self.ramp_s + self.ramp2_s {
            (
                &self.knee,
                self.knee_sc,
                self.accel2_mps2,
                self.sense * (t - self.ramp_s),
            )
        } else {
            (
                &self.knee2,
                self.knee2_sc,
                0.0,
                self.sense * (t - self.ramp_s - self.ramp2_s),
            )
        };
        // 1 / w and a / w^2 precomputed: no division here.
        let (inv_w, a_w2) = (self.inv_w, a * self.inv_w * self.inv_w);
        let (v0, (s0, c0)) = (from[3], sc0);
        let v = v0 + a * tau;
        let x = from[0] + (v * sin_chi - v0 * s0) * inv_w + (cos_chi - c0) * a_w2;
        let y = from[1] - (v * cos_chi - v0 * c0) * inv_w + (sin_chi - s0) * a_w2;
        (x, y, v)
    }

    /// The spiral of `t` seconds as pieces in flight order (zero-long pieces included).
    pub fn pieces(&self, t: f64) -> [Piece; 3] {
        let w = self.turn_rate_radps;
        let ramp = Piece::new(t.min(self.ramp_s), w, self.accel_mps2);
        let second = Piece::new(
            (t - self.ramp_s).clamp(0.0, self.ramp2_s),
            w,
            self.accel2_mps2,
        );
        let circle = Piece::new((t - self.ramp_s - self.ramp2_s).max(0.0), w, 0.0);
        if self.sense > 0.0 {
            [ramp, second, circle]
        } else {
            [circle, second, ramp]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::path::Path2;
    use super::*;

    fn env() -> Envelope {
        Envelope {
            speed_min_mps: 0.01,
            speed_max_mps: 1.0,
            accel_up_mps2: 0.12,
            accel_down_mps2: -0.12,
            turn_left_radps: 10f64.to_radians(),
            turn_right_radps: -10f64.to_radians(),
        }
    }

    #[test]
    fn thesis_example_3_1_turns_left_then_right() {
        // Thesis Example 3.1, Step 1: S_i turns left, S_f turns right.
        let q0 = [0.0, 0.0, 0.0, 0.1];
        let qf = [5.0, 5.0, 0.0, 0.02];
        assert!(direction_of_turn(&q0, (qf[0], qf[1])) > 0.0);
        assert!(direction_of_turn(&qf, (q0[0], q0[1])) < 0.0);
    }

    #[test]
    fn final_spiral_flown_forward_ends_at_its_anchor() {
        let e = env();
        let qf = [5.0, 5.0, 0.3, 0.02];
        for ramp in [Ramp::Fast, Ramp::Slow, Ramp::Dip] {
            for t in [2.0, 30.0, 60.0, 120.0] {
                let s = Spiral::terminal(&e, &qf, e.turn_right_radps, ramp);
                let mut p = Path2::new(s.free_end(t));
                for piece in s.pieces(t) {
                    assert!(p.push(piece));
                }
                let end = p.end();
                // Two closed-form pieces back and forth, terms ~ V / w^2 * a ~ 4: 1e-12.
                for i in 0..4 {
                    assert!((end[i] - qf[i]).abs() < 1e-11, "{ramp:?} {t}: {end:?}");
                }
            }
        }
    }

    #[test]
    fn fast_free_end_matches_the_closed_form() {
        let e = env();
        let qf = [5.0, 5.0, 0.3, 0.02];
        for ramp in [Ramp::Fast, Ramp::Dip] {
            let s = Spiral::terminal(&e, &qf, e.turn_right_radps, ramp);
            for t in [0.5, 3.0, 40.0, 100.0] {
                let q = s.free_end(t);
                let (sn, cs) = q[2].sin_cos();
                let (x, y, v) = s.free_end_fast(t, sn, cs);
                // The same formula with the same inputs, up to the order of operations: 1e-13.
                assert!((x - q[0]).abs() < 1e-12 && (y - q[1]).abs() < 1e-12);
                assert!((v - q[3]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn initial_spiral_saturates_at_the_bound() {
        let e = env();
        let s = Spiral::initial(&e, &[0.0, 0.0, 0.0, 0.1], e.turn_left_radps, Ramp::Fast);
        // 0.1 -> 1 m/s at 0.12 m/s^2 takes 7.5 s; after that the speed stays at 1 m/s.
        assert!((s.free_end(7.5)[3] - 1.0).abs() < 1e-12);
        assert!((s.free_end(20.0)[3] - 1.0).abs() < 1e-12);
        assert!((s.free_end(20.0)[2] - 20.0 * e.turn_left_radps).abs() < 1e-12);
    }
}
