//! Tests of the airship law: its algebra (L decreases at least at phi_v for every admissible
//! wind, limits always respected, psi1 = 0 handled) on the thesis airship.

use super::*;
use crate::model::airship::{table_4_6, AeroParams, SPEED};
use crate::testing::{sign_changes, Rng};
use std::f64::consts::PI;

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

/// The thesis set-up of 4.5.1: Table 4.6 airship heavy for 10 m/s, P at (5 deg, 45 deg,
/// 10 m/s) with Q (4.61), R (4.62); M of (4.33) with 1e-3 on the actuator states.
fn law(frame: ErrorFrame) -> (AirshipRclf, State) {
    let ir = table_4_6();
    let model = Airship::with_aero(&ir, AeroParams::heavy_for_cruise(&ir, 10.0));
    let calm = WindSample::calm();
    let x = model
        .trim_state(&Vector3::zeros(), deg(5.0), deg(45.0), 10.0, &calm)
        .expect("trims");
    let (a, b) = crate::model::Linearize::jacobians(&model, &x, &Control::zeros(), &calm);
    let q = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[
        1e3, 1e3, 1e4, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0,
    ]));
    let umax = [50.0, deg(5.0), deg(2.0)];
    let r = nalgebra::DMatrix::from_fn(3, 3, |i, j| {
        if i == j {
            1e4 / (umax[i] * umax[i])
        } else {
            0.0
        }
    });
    let sol = crate::control::riccati::solve_care(
        &nalgebra::DMatrix::from_column_slice(9, 9, a.as_slice()),
        &nalgebra::DMatrix::from_column_slice(9, 3, b.as_slice()),
        &q,
        &r,
    )
    .expect("stabilising");
    let p = SMatrix::<f64, 9, 9>::from_column_slice(sol.p.as_slice());
    let law = AirshipRclf {
        layer_cap: layer_cap(&p, &model),
        model,
        p,
        operating_heading_rad: deg(45.0),
        m_diag: SVector::<f64, 9>::from_column_slice(&[
            0.1, 0.1, 0.1, 0.001, 1e5, 1e6, 1e-3, 1e-3, 1e-3,
        ]),
        wind_bound: 1.0,
        frame,
        step: MinNormStep::Thesis,
    };
    (law, x)
}

/// A straight reference through `x0` at its trim, at time `t`.
fn reference(x0: &State, t: f64) -> AirshipReference {
    let (g, c, v) = (x0[3], x0[CHI], x0[SPEED]);
    let vel = Vector3::new(c.cos() * g.cos(), c.sin() * g.cos(), g.sin()) * v;
    let mut state = *x0;
    state[0] += vel.x * t;
    state[1] += vel.y * t;
    state[2] += vel.z * t;
    let mut rate = State::zeros();
    rate[0] = vel.x;
    rate[1] = vel.y;
    rate[2] = vel.z;
    AirshipReference { state, rate }
}

/// `L' <= -phi_v` at `x` (the law told `known`) flown with the law's output `out` in the true
/// wind `wind`, L' by a central difference of the law's own L along the motion (state and the
/// line reference through `x0`, at `t`).
fn assert_decrease(
    law: &AirshipRclf,
    x0: &State,
    t: f64,
    x: &State,
    known: &WindSample,
    wind: &WindSample,
    out: &AirshipLawOutput,
) {
    let dx = law.model.derivative(x, &out.control, wind);
    let l = |h: f64| {
        law.control(&(x + dx * h), &reference(x0, t + h), known)
            .lyapunov
    };
    let h = 1e-5;
    let l_dot = (l(h) - l(-h)) / (2.0 * h);
    // Difference error ~ |L'''| h^2 / 6: L''' ~ 1e4 here, so ~1e-6.
    assert!(
        l_dot <= -out.phi_v + 1e-5 * (1.0 + out.phi_v),
        "{:?}: L' = {l_dot}, -phi_v = {}",
        law.frame,
        -out.phi_v
    );
}

#[test]
fn unsaturated_the_law_makes_l_decrease_at_least_at_rate_phi_v() {
    // L' measured by a central difference of the law's own L along the motion (state and
    // reference), for winds whose unknown part [W; W'] is within the bound.
    for frame in [ErrorFrame::Fixed, ErrorFrame::Heading] {
        let (mut law, x0) = law(frame);
        // The wind term of psi0 grows like |e| as psi1 does, so any bound needs a finite
        // control however small the error; a small bound keeps this case unsaturated.
        law.wind_bound = 0.01;
        let t = 20.0;
        let r = reference(&x0, t);
        let mut x = r.state;
        x[0] += 0.002;
        x[2] -= 0.001;
        x[CHI] += 1e-6;
        let known = WindSample::steady(Vector3::new(0.003, -0.002, 0.0));
        let out = law.control(&x, &r, &known);
        assert!(out.psi0 > 0.0, "a case where the law acts");
        // The premise: the law's output is not clamped (strictly inside the rate limits).
        let lim = law.model.limits();
        assert!(out.control[0].abs() < lim.thrust_rate_n_per_s.max);
        assert!(out.control[1].abs() < lim.bank_rate_radps.max);
        assert!(
            out.control[2].abs() < lim.attack_rate_radps.max,
            "{}",
            out.control
        );
        let cases: [(Vector3<f64>, Vector3<f64>); 3] = [
            (Vector3::zeros(), Vector3::zeros()),
            (Vector3::new(0.006, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.005)),
            (
                Vector3::new(0.0, -0.005, 0.003),
                Vector3::new(0.004, 0.003, 0.0),
            ),
        ];
        for (w, wr) in cases {
            assert!((w.norm_squared() + wr.norm_squared()).sqrt() <= law.wind_bound);
            let wind = WindSample {
                velocity_mps: known.velocity_mps + w,
                rate_mps2: known.rate_mps2 + wr,
            };
            assert_decrease(&law, &x0, t, &x, &known, &wind, &out);
        }
    }
}

#[test]
fn the_output_always_respects_the_rate_limits_and_psi1_zero_is_safe() {
    let (law, x0) = law(ErrorFrame::default());
    let l = *law.model.limits();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..2000 {
        let mut x = x0;
        for (i, scale) in [50.0, 50.0, 20.0, 0.3, 3.0, 5.0, 2000.0, 0.3, 0.3]
            .iter()
            .enumerate()
        {
            x[i] += 0.5 * scale * rng.uniform();
        }
        x[SPEED] = x[SPEED].max(0.5);
        let out = law.control(&x, &reference(&x0, 10.0), &WindSample::calm());
        let u = out.control;
        assert!(u.iter().all(|v| v.is_finite()));
        assert!(l.thrust_rate_n_per_s.contains(u[0]), "{u}");
        assert!(l.bank_rate_radps.contains(u[1]), "{u}");
        assert!(l.attack_rate_radps.contains(u[2]), "{u}");
    }
    // P with vanishing actuator rows: psi1 = 0, no division.
    let mut zero = law.clone();
    zero.p = SMatrix::zeros();
    zero.p[(0, 0)] = 1.0;
    let mut x = x0;
    x[0] += 5.0;
    let out = zero.control(&x, &reference(&x0, 0.0), &WindSample::calm());
    assert!(out.psi0 > 0.0);
    assert_eq!(out.control, Control::zeros());
}

/// The smooth step where its min-norm term is the smaller (outside the layer: psi0 small
/// against psi1) and unclamped: it meets the same decrease `L' <= -phi_v` as the thesis's
/// step, with L' by a central difference, over random small errors.
#[test]
fn outside_its_layer_the_smooth_step_meets_the_thesis_decrease() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for frame in [ErrorFrame::Fixed, ErrorFrame::Heading] {
        let (mut law, x0) = law(frame);
        law.step = MinNormStep::Smooth;
        law.wind_bound = 0.01;
        let lim = *law.model.limits();
        let d = rate_scale(&law.model);
        let known = WindSample::steady(Vector3::new(0.003, -0.002, 0.0));
        let t = 20.0;
        let r = reference(&x0, t);
        let mut checked = 0;
        for _ in 0..400 {
            let mut x = r.state;
            for (i, scale) in [0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-3, 1.0, 1e-4, 1e-4]
                .iter()
                .enumerate()
            {
                x[i] += scale * rng.uniform();
            }
            let out = law.control(&x, &r, &known);
            let mut e = x - r.state;
            e[CHI] = wrap_angle(e[CHI]);
            let delta = law.frame.rotation(x[CHI], law.operating_heading_rad);
            let hf = heading_frame(&law.p, &e, delta);
            let g = hf.gradient;
            let dl_ddelta = match frame {
                ErrorFrame::Fixed => 0.0,
                ErrorFrame::Heading => hf.dl_ddelta,
            };
            let psi1 = Vector3::new(g[THRUST], g[BANK], g[ATTACK]);
            let den = psi1.dot(&psi1.component_mul(&d).component_mul(&d));
            let u = out.control;
            let inside = lim.thrust_rate_n_per_s.max - u[0].abs() > 0.0
                && lim.bank_rate_radps.max - u[1].abs() > 0.0
                && lim.attack_rate_radps.max - u[2].abs() > 0.0;
            if !(out.psi0 > 0.0 && out.psi0 / den < law.layer_cap && inside) {
                continue;
            }
            checked += 1;
            // The worst admissible wind: its unknown part along [g1; Bw' g2] at the bound.
            let g1 = Vector3::new(g[0], g[1], g[2]);
            let bw_g2 =
                law.model.wind_input(&x).transpose() * Vector3::new(g[3], g[4] + dl_ddelta, g[5]);
            let n = (g1.norm_squared() + bw_g2.norm_squared()).sqrt();
            let wind = WindSample {
                velocity_mps: known.velocity_mps + g1 * (law.wind_bound / n),
                rate_mps2: known.rate_mps2 + bw_g2 * (law.wind_bound / n),
            };
            assert_decrease(&law, &x0, t, &x, &known, &wind, &out);
        }
        assert!(
            checked >= 10,
            "{frame:?}: only {checked} cases outside the layer"
        );
    }
}

/// The sampled closed loop (20 Hz, zero-order hold, RK4 at the control period) on a straight
/// reference, from 5 m off it: the thesis's cut step flips the bank and attack rates between
/// their bounds at the control period; the smooth step does not, and both come back to the
/// reference.
#[test]
fn the_smooth_step_does_not_chatter_in_the_sampled_loop() {
    let (thesis, x0) = law(ErrorFrame::default());
    let smooth = AirshipRclf {
        step: MinNormStep::Smooth,
        ..thesis.clone()
    };
    let calm = WindSample::calm();
    let fly = |l: &AirshipRclf| {
        let h = 0.05;
        let mut x = x0;
        x[1] += 5.0;
        let (mut bank, mut attack) = (Vec::new(), Vec::new());
        let steps = 2400;
        for k in 0..steps {
            let t = k as f64 * h;
            let u = l.control(&x, &reference(&x0, t), &calm).control;
            bank.push(u[1]);
            attack.push(u[2]);
            let f = |_: f64, y: &State| l.model.derivative(y, &u, &calm);
            x = crate::sim::integrate::rk4_step(&f, t, &x, h);
        }
        let end = reference(&x0, steps as f64 * h).state;
        let error = (x.fixed_rows::<3>(0) - end.fixed_rows::<3>(0)).norm();
        // The chatter figure's threshold: a tenth of each bound.
        let lim = l.model.limits();
        let changes = sign_changes(&bank, 0.1 * lim.bank_rate_radps.max)
            + sign_changes(&attack, 0.1 * lim.attack_rate_radps.max);
        (changes, error)
    };
    let (thesis_changes, thesis_error) = fly(&thesis);
    let (smooth_changes, smooth_error) = fly(&smooth);
    assert!(
        thesis_changes > 100,
        "thesis: {thesis_changes} sign changes"
    );
    assert!(
        smooth_changes <= 12,
        "smooth: {smooth_changes} sign changes"
    );
    assert!(
        thesis_error < 1.0 && smooth_error < 1.0,
        "{thesis_error} {smooth_error}"
    );
}
