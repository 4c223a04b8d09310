//! Tests of the quadrotor autopilot: the nested saturation (levels, Teel's condition, global
//! convergence), hover equilibrium, rotor limits on random states, the linearised closed loop,
//! and closed-loop flights with the simulator (recovery, line tracking in wind and a gust).

use super::*;
use crate::ir;
use crate::model::{Dynamics, Linearize, WindSample};
use crate::sim::{simulate, Method, Settings, Trace};
use crate::testing::Rng;
use crate::wind::WindField;
use nalgebra::{SMatrix, Vector2};

/// The vehicle of a real mission (checked through the front end).
fn mission_vehicle(source: &str) -> Quadrotor {
    let outcome = crate::check_source(source);
    let mission = outcome.mission.expect("the mission checks clean");
    match &mission.vehicle.kind {
        ir::VehicleKind::Quadrotor(q) => Quadrotor::from_ir(q),
        other => panic!("not a quadrotor: {other:?}"),
    }
}

/// quad-x4 of `missions/viaduct-pier.mission`: 1.6 kg, 0-30 N.
fn pier_quad() -> Quadrotor {
    mission_vehicle(include_str!("../../../missions/viaduct-pier.mission"))
}

/// quad-x8 of `missions/bridge-inspection.mission`: 2.4 kg, 0-50 N.
fn bridge_quad() -> Quadrotor {
    mission_vehicle(include_str!("../../../missions/bridge-inspection.mission"))
}

fn settings(end_s: f64) -> Settings {
    Settings {
        start_s: 0.0,
        end_s,
        // 100 Hz control, 4 RK4 steps per period: the fastest closed-loop pole is -8 rad/s,
        // so h |lambda| = 0.02, far inside RK4's stability region and accurate to ~1e-8.
        control_period_s: 0.01,
        output_period_s: 0.05,
        method: Method::Rk4 { step_s: 0.0025 },
    }
}

#[test]
fn the_nested_saturation_respects_its_levels_and_teel_condition() {
    // Teel's condition is enforced: M2 / M1 must exceed 2.
    assert!(NestedSaturation::new(1.0, 1.0, 2.0).is_none());
    assert!(NestedSaturation::new(1.0, 1.0, 1.5).is_none());
    assert!(NestedSaturation::new(0.0, 1.0, 3.0).is_none());
    assert!(NestedSaturation::new(1.0, f64::NAN, 3.0).is_none());
    let law = NestedSaturation::new(2.0, 3.0, 2.5).expect("valid");
    assert!(law.meets_teel_condition());
    // omega^2 and 2 omega of omega = 2: exact in binary.
    assert!((law.error_gain - 4.0).abs() < 1e-15 && (law.rate_gain - 4.0).abs() < 1e-15);
    let mut rng = Rng(0x5eed_0001);
    for _ in 0..10_000 {
        let scale = 10f64.powf(4.0 * rng.uniform());
        let (e, de) = (scale * rng.uniform(), scale * rng.uniform());
        let u = law.eval1(e, de);
        // |u| <= M2: clamping copies the level, exact.
        assert!(u.abs() <= law.outer_level, "{u} for ({e}, {de})");
        // In the linear region (both saturations inactive) it is the linear law -k_v e' - k_p e,
        // to rounding of three products (1e-12 on values of order 1).
        let inner = law.error_gain * e;
        if inner.abs() <= law.inner_level && (law.rate_gain * de + inner).abs() <= law.outer_level {
            assert!((u + law.rate_gain * de + inner).abs() < 1e-12);
        }
        // The 2-D law is radial: bounded in norm and aligned with the scalar law on an axis.
        let v = law.eval(&Vector2::new(e, 0.0), &Vector2::new(de, 0.0));
        assert!((v.x - u).abs() < 1e-12 && v.y.abs() < 1e-300, "{v} vs {u}");
        let w = law.eval(
            &Vector2::new(e, scale * rng.uniform()),
            &Vector2::new(de, scale * rng.uniform()),
        );
        assert!(w.norm() <= law.outer_level * (1.0 + 1e-15));
    }
    // Extreme and non-finite-producing inputs: finite and bounded.
    for (e, de) in [
        (f64::MAX, -f64::MAX),
        (-f64::MAX, f64::MAX),
        (1e300, 1e-300),
    ] {
        let u = law.eval1(e, de);
        assert!(u.is_finite() && u.abs() <= law.outer_level, "{u}");
    }
}

/// Flies `e'' = u(e, e')` (2-D, radial law) by RK4 for 60 s; returns the final `|(e, e')|`.
fn double_integrator(law: &NestedSaturation, e0: Vector2<f64>, de0: Vector2<f64>) -> f64 {
    let (h, t_end) = (1e-3, 60.0);
    let f = |s: &SMatrix<f64, 2, 2>| {
        let (e, de) = (s.column(0).into_owned(), s.column(1).into_owned());
        SMatrix::<f64, 2, 2>::from_columns(&[de, law.eval(&e, &de)])
    };
    let mut s = SMatrix::<f64, 2, 2>::from_columns(&[e0, de0]);
    for _ in 0..(t_end / h) as usize {
        let k1 = f(&s);
        let k2 = f(&(s + k1 * (h / 2.0)));
        let k3 = f(&(s + k2 * (h / 2.0)));
        let k4 = f(&(s + k3 * h));
        s += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    s.norm()
}

#[test]
fn the_nested_saturation_stabilises_the_double_integrator_from_far_away() {
    // Global stability (docs/control.md) from states where both saturations are active.
    // omega = 1, M2 = 5, M1 = 2: far away e' tends to -M1 / k_v = -1 m/s, so 30 m and a
    // 10 m/s cross speed (10^2 / (2 M2) = 10 m of braking) take about 35 s; the double pole's
    // (1 + t) e^-t then brings the last metre below 1e-8 in the remaining 25 s. 1e-4 leaves
    // room for RK4's error (h = 1e-3 on poles at -1: ~1e-13 per step).
    let law = NestedSaturation::new(1.0, 5.0, 2.5).expect("valid");
    for (e0, de0) in [
        (Vector2::new(30.0, 0.0), Vector2::new(0.0, 10.0)),
        (Vector2::new(-20.0, 15.0), Vector2::new(4.0, -3.0)),
        (Vector2::new(0.0, 0.0), Vector2::new(-12.0, 0.0)),
    ] {
        let end = double_integrator(&law, e0, de0);
        assert!(
            end < 1e-4,
            "from {e0:?}, {de0:?}: |state| = {end:e} after 60 s"
        );
    }
}

#[test]
fn every_loop_meets_teel_condition_and_the_collective_keeps_the_reserve() {
    for model in [pier_quad(), bridge_quad()] {
        let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
        for l in ap.loops() {
            assert!(l.meets_teel_condition(), "{l:?}");
        }
        let (lo, hi) = ap.collective_range_n();
        let (f_min, f_max) = (model.rotor_thrust_n.min, model.rotor_thrust_n.max);
        assert!(4.0 * f_min < lo && lo < model.hover_thrust_n() && model.hover_thrust_n() < hi);
        assert!(hi < 4.0 * f_max);
        eprintln!(
            "autopilot of {} kg: collective {lo:.2}..{hi:.2} N, levels (M2) horizontal {:.2} \
             m/s^2, vertical {:.2} m/s^2, roll {:.1}, pitch {:.1}, yaw {:.2} rad/s^2",
            model.mass_kg,
            ap.loops()[0].outer_level,
            ap.loops()[1].outer_level,
            ap.loops()[2].outer_level,
            ap.loops()[3].outer_level,
            ap.loops()[4].outer_level,
        );
    }
    // A vehicle that can barely hover has no vertical margin at full tilt: an error, no panic.
    let mut weak = pier_quad();
    weak.rotor_thrust_n.max = 0.26 * weak.hover_thrust_n();
    assert!(matches!(
        QuadrotorAutopilot::with_defaults(&weak),
        Err(AutopilotError::NoVerticalMargin { .. })
    ));
    weak.rotor_thrust_n.max = 0.2 * weak.hover_thrust_n();
    assert!(matches!(
        QuadrotorAutopilot::with_defaults(&weak),
        Err(AutopilotError::InvalidModel(_))
    ));
}

#[test]
fn hover_is_an_equilibrium() {
    for model in [pier_quad(), bridge_quad()] {
        let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
        for yaw in [0.0, 1.2, -2.9] {
            let p = Vector3::new(10.0, -4.0, 12.0);
            let x = Quadrotor::hover_state(p, yaw);
            let u = ap.control(&x, &QuadReference::hover(p, yaw));
            // Zero error: every loop gives exactly 0, f = g e3, T = m g; the mixer's inverse
            // divides by 4 exactly, so the thrusts equal m g / 4 up to one rounding.
            let hover = model.hover_rotor_thrusts();
            for i in 0..4 {
                assert!((u[i] - hover[i]).abs() < 1e-12, "rotor {i}: {u}");
            }
            let dx = model.derivative(&x, &u, &WindSample::calm());
            // Differences of O(g) terms: a few ulps of 10.
            assert!(dx.amax() < 1e-12, "{dx}");
        }
    }
}

/// A random state: positions to 200 m, velocities to 30 m/s, any angles, rates to 20 rad/s.
fn random_state(rng: &mut Rng) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    for i in 0..3 {
        x[i] = 200.0 * rng.uniform();
        x[3 + i] = 30.0 * rng.uniform();
        x[6 + i] = 4.0 * rng.uniform();
        x[9 + i] = 20.0 * rng.uniform();
    }
    x
}

#[test]
fn the_output_always_respects_the_rotor_thrust_range() {
    let mut rng = Rng(0x5eed_0002);
    for model in [pier_quad(), bridge_quad()] {
        let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
        let (f_min, f_max) = (model.rotor_thrust_n.min, model.rotor_thrust_n.max);
        let mut clipped_yaw = 0;
        for k in 0..5000 {
            let mut x = random_state(&mut rng);
            // Every 10th state: extreme magnitudes in random components.
            if k % 10 == 0 {
                for _ in 0..3 {
                    x[rng.below(12)] = f64::MAX * rng.uniform();
                }
            }
            let reference = QuadReference::from_kinematic(
                &SVector::<f64, 6>::new(
                    200.0 * rng.uniform(),
                    200.0 * rng.uniform(),
                    50.0 * rng.uniform(),
                    0.5 * rng.uniform(),
                    4.0 * rng.uniform(),
                    8.0 * rng.uniform(),
                ),
                &SVector::<f64, 3>::new(rng.uniform(), rng.uniform(), rng.uniform()),
                Some(Vector3::new(6.0 * rng.uniform(), 6.0 * rng.uniform(), 0.0)),
            );
            let c = ap.command(&x, &reference);
            let u = c.rotor_thrusts_n;
            for f in u.iter() {
                // The final clamp copies a bound: the range holds exactly.
                assert!(*f >= f_min && *f <= f_max, "{u} at {x}");
            }
            // Roll and pitch are never scaled down (the reserve holds them), yaw may be.
            let got = model.rotor_thrusts_to_torques(&u);
            let want = c.requested_wrench;
            let tol = 1e-12 * (1.0 + want.amax());
            assert!((got[0] - want[0]).abs() < tol, "collective {got} vs {want}");
            assert!((got[1] - want[1]).abs() < tol && (got[2] - want[2]).abs() < tol);
            if (got[3] - want[3]).abs() > tol {
                clipped_yaw += 1;
            }
        }
        eprintln!(
            "{} kg: yaw torque clipped in {clipped_yaw} of 5000 random states",
            model.mass_kg
        );
        // NaN anywhere in the state: still within the range.
        let mut x = random_state(&mut rng);
        x[7] = f64::NAN;
        let u = ap.control(&x, &QuadReference::hover(Vector3::zeros(), 0.0));
        assert!(u.iter().all(|f| *f >= f_min && *f <= f_max), "{u}");
    }
}

/// Roots of the monic quartic `s^4 + c[0] s^3 + ... + c[3]` (eigenvalues of its companion).
fn quartic_roots(c: [f64; 4]) -> Vec<nalgebra::Complex<f64>> {
    let companion = SMatrix::<f64, 4, 4>::from_fn(|i, j| {
        if i == 0 {
            -c[j]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    companion.complex_eigenvalues().iter().copied().collect()
}

#[test]
fn the_linearised_closed_loop_has_the_designed_poles() {
    // Closed-loop Jacobian at hover, A + B K, with K by central differences of the law (smooth
    // at zero error: every saturation is inactive there). Expected (docs/control.md):
    // - z: the double pole -omega_z; yaw: the double pole -omega_psi;
    // - each horizontal axis: the position loop 2 omega_h s + omega_h^2 acting through the
    //   attitude loop G = omega_a^2 / (s + omega_a)^2, with the drag compensation also passing
    //   through G while the drag c = d_h / m acts directly:
    //   s^2 (s + omega_a)^2 + c s ((s + omega_a)^2 - omega_a^2) + omega_a^2 (2 omega_h s +
    //   omega_h^2) = 0, twice (x and y).
    // Double roots split under perturbations as their square root: K's central difference
    // (h = 1e-6, relative error ~1e-10) moves them by ~1e-5; 1e-3 is the tolerance.
    for model in [pier_quad(), pier_quad().without_drag(), bridge_quad()] {
        let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
        let o = ap.options();
        let x0 = Quadrotor::hover_state(Vector3::new(1.0, 2.0, 3.0), 0.4);
        let r = QuadReference::hover(Vector3::new(1.0, 2.0, 3.0), 0.4);
        let (a, b) = model.jacobians(&x0, &model.hover_rotor_thrusts(), &WindSample::calm());
        let h = 1e-6;
        let k = SMatrix::<f64, 4, 12>::from_fn(|i, j| {
            let dx = SVector::<f64, 12>::ith(j, h);
            (ap.control(&(x0 + dx), &r)[i] - ap.control(&(x0 - dx), &r)[i]) / (2.0 * h)
        });
        let eig = (a + b * k).complex_eigenvalues();
        let (wa, wh, c) = (
            o.attitude_bandwidth_radps,
            o.horizontal_bandwidth_radps,
            model.rotor_drag_n_s_per_m / model.mass_kg,
        );
        let quartic = quartic_roots([
            2.0 * wa + c,
            wa * wa + 2.0 * wa * c,
            2.0 * wa * wa * wh,
            wa * wa * wh * wh,
        ]);
        let mut expected: Vec<nalgebra::Complex<f64>> =
            quartic.iter().chain(&quartic).copied().collect();
        for w in [o.vertical_bandwidth_radps, o.yaw_bandwidth_radps] {
            expected.extend([nalgebra::Complex::new(-w, 0.0); 2]);
        }
        let mut unmatched: Vec<_> = eig.iter().copied().collect();
        for want in &expected {
            let (i, d) = unmatched
                .iter()
                .map(|l| (l - want).norm())
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .expect("as many eigenvalues as expected poles");
            assert!(
                d < 1e-3,
                "expected pole {want} not found (nearest at {d}): {eig}"
            );
            unmatched.swap_remove(i);
        }
        let slowest = eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
        eprintln!(
            "{} kg, d_h {} N s/m: closed-loop poles as designed; horizontal {:.3?}, slowest \
             {slowest:.3} rad/s",
            model.mass_kg,
            model.rotor_drag_n_s_per_m,
            quartic.iter().map(|l| (l.re, l.im)).collect::<Vec<_>>()
        );
    }
}

/// Largest `|p - p_ref|` over the trace samples with `t` in `[from, to]`.
fn max_error(
    trace: &Trace<12, 4>,
    reference: impl Fn(f64) -> QuadReference,
    from: f64,
    to: f64,
) -> f64 {
    trace
        .t_s
        .iter()
        .zip(&trace.x)
        .filter(|(t, _)| (from..=to).contains(*t))
        .map(|(t, x)| (Vector3::new(x[0], x[1], x[2]) - reference(*t).position_m).norm())
        .fold(0.0, f64::max)
}

/// Largest tilt of the thrust axis (rad) over the trace.
fn max_tilt(trace: &Trace<12, 4>, from: f64) -> f64 {
    trace
        .t_s
        .iter()
        .zip(&trace.x)
        .filter(|(t, _)| **t >= from)
        .map(|(_, x)| (x[6].cos() * x[7].cos()).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max)
}

#[test]
fn from_a_displaced_tilted_state_it_returns_to_the_hover_point() {
    for model in [pier_quad(), bridge_quad()] {
        let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
        let target = Vector3::new(0.0, 0.0, 10.0);
        let reference = QuadReference::hover(target, 0.3);
        // 4 m off horizontally, 2 m low, moving away, rolled 25 and pitched -20 degrees,
        // spinning, nose 1.2 rad off.
        let mut x0 = Quadrotor::hover_state(Vector3::new(3.0, -2.5, 8.0), 1.5);
        x0.fixed_rows_mut::<3>(3)
            .copy_from(&Vector3::new(1.0, -0.5, -0.5));
        x0.fixed_rows_mut::<3>(6)
            .copy_from(&Vector3::new(0.44, -0.35, 1.5));
        x0.fixed_rows_mut::<3>(9)
            .copy_from(&Vector3::new(1.0, -0.8, 0.5));
        let s = settings(40.0);
        let mut trace = Trace::for_run(&s);
        simulate(
            &model,
            &x0,
            &s,
            |_, x| ap.control(x, &reference),
            |_, _| WindSample::calm(),
            &mut trace,
        )
        .expect("flies");
        let at = |t: f64| max_error(&trace, |_| reference, t, 40.0);
        let last = trace.x[trace.len() - 1];
        let lowest = trace.x.iter().map(|x| x[2]).fold(f64::INFINITY, f64::min);
        eprintln!(
            "{} kg recovery: position error after 10 s {:.3} m, 20 s {:.4} m, 30 s {:.2e} m; \
             lowest altitude {lowest:.2} m; final yaw error {:.1e} rad",
            model.mass_kg,
            at(10.0),
            at(20.0),
            at(30.0),
            wrap(last[8] - 0.3),
        );
        // Bound: ~5 m approached at up to M1 / k_v (~1 m/s), then the double pole at -0.8
        // rad/s, (1 + 0.8 t) e^(-0.8 t), brings 1 m to below 1 mm in 12 s: 1 cm after 30 s
        // leaves a factor 10 for the cascade's lag and the yaw transient.
        assert!(at(30.0) < 0.01, "error after 30 s: {} m", at(30.0));
        assert!(wrap(last[8] - 0.3).abs() < 1e-3, "yaw {}", last[8]);
        // It never falls more than a few metres while levelling (it starts 2 m low, sinking).
        assert!(lowest > 5.0, "lowest altitude {lowest} m");
    }
}

#[test]
fn it_tracks_a_kinematic_line_in_steady_wind_and_a_gust() {
    // The kinematic vehicle (thesis 4.24) on a straight climbing line at V = 3 m/s of air
    // speed, heading 35 degrees, path angle 3 degrees, in the known forecast wind (2, -1.5, 0)
    // m/s; the truth adds a 1-cosine gust of 3 m/s north over 30-38 s that the autopilot does
    // not know.
    let model = pier_quad();
    let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
    let w = Vector3::new(2.0, -1.5, 0.0);
    let (gamma, chi, v) = (3f64.to_radians(), 35f64.to_radians(), 3.0);
    let ground = Vector3::new(
        chi.cos() * gamma.cos(),
        chi.sin() * gamma.cos(),
        gamma.sin(),
    ) * v
        + w;
    let p0 = Vector3::new(0.0, 0.0, 10.0);
    let reference = |t: f64| {
        let p = p0 + ground * t;
        QuadReference::from_kinematic(
            &SVector::<f64, 6>::new(p.x, p.y, p.z, gamma, chi, v),
            &SVector::zeros(),
            Some(w),
        )
    };
    let field = WindField::new(&ir::Wind {
        steady: vec![ir::SteadyWind {
            velocity_mps: w,
            from_s: 0.0,
            span: Default::default(),
        }],
        gusts: vec![ir::Gust {
            name: "G".into(),
            peak_mps: Vector3::new(0.0, 3.0, 0.0),
            start_s: 30.0,
            duration_s: 8.0,
            span: Default::default(),
        }],
        venturi: vec![],
    });
    // Start on the reference, level, at hover thrust but already at the reference velocity:
    // the initial transient is the tilt into the wind.
    let mut x0 = Quadrotor::hover_state(p0, chi);
    x0.fixed_rows_mut::<3>(3).copy_from(&ground);
    let s = settings(60.0);
    let mut trace = Trace::for_run(&s);
    simulate(
        &model,
        &x0,
        &s,
        |t, x| ap.control(x, &reference(t)),
        |t, p| field.truth_sample(t, p),
        &mut trace,
    )
    .expect("flies");
    let transient = max_error(&trace, reference, 0.0, 15.0);
    let steady = max_error(&trace, reference, 15.0, 30.0);
    let gust = max_error(&trace, reference, 30.0, 60.0);
    let thrust_max = trace.u.iter().map(|u| u.max()).fold(0.0, f64::max);
    eprintln!(
        "line at 3 m/s in a 2.5 m/s wind: largest position error 0-15 s {transient:.3} m, \
         15-30 s {steady:.4} m, gust 30-60 s {gust:.3} m; largest tilt {:.1} deg; largest rotor \
         thrust {thrust_max:.2} N of {}",
        max_tilt(&trace, 0.0).to_degrees(),
        model.rotor_thrust_n.max
    );
    // Steady: the drag compensation cancels the known wind's drag exactly and the reference
    // has constant velocity, so only the initial tilt transient (0.12 m at most) is left; after
    // 15 s its slowest mode (-0.625 rad/s) has decayed by e^(-0.625 * 10) ~ 2e-3 (2e-4 m).
    // 1 cm; without the compensation the offset would be d_h |v_a| / (m omega_h^2) ~ 1.4 m.
    assert!(steady < 0.01, "steady error {steady} m");
    // Gust: the drag compensation uses the known wind, so the gust g is an unknown force
    // D g / m of at most d_h |g| / m = 0.3 * 3 = 0.9 m/s^2. From a force to the position
    // error the linearised cascade is (s + omega_a)^2 / (the quartic of the poles test), whose
    // impulse response is non-negative (checked numerically; like t e^(-omega_h t) without the
    // attitude lag), so its L1 norm is its DC gain 1 / omega_h^2 and |e| <= 0.9 / 0.64 =
    // 1.41 m; 1.5 m leaves room for the nonlinear terms (tilt, drag direction).
    assert!(gust < 1.5, "error in the gust {gust} m");
}

#[test]
fn fed_by_the_kinematic_rclf_law_it_follows_the_virtual_vehicle() {
    // The whole chain on `missions/viaduct-pier.mission` (its limits, its `control rclf`
    // weights, its wind with the 1-cosine downdraft G1 at 400-460 s): a straight reference
    // line, east at 2 m/s over the ground, 20 m south of the deck; the kinematic vehicle
    // (thesis 4.24), started 3 m off the line, is flown by the RCLF law (thesis 4.30) in the
    // forecast wind; its state and rates are the autopilot's reference.
    use crate::control::rclf::{
        kinematic_schedule, Envelope, ErrorFrame, KinematicRclf, MinNormStep, Reference,
        ScheduleMetric,
    };
    use crate::model::kinematic::{Kinematic, RateLimits};
    let mission = crate::check_source(include_str!("../../../missions/viaduct-pier.mission"))
        .mission
        .expect("checks clean");
    let model = pier_quad();
    let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
    let limits = RateLimits::from_limits(&mission.limits);
    let envelope = Envelope::from_limits(&mission.limits);
    let field = WindField::new(&mission.wind);
    let (t0, t1) = (370.0, 480.0);
    let w = field.steady_at(t0); // 0.5 m/s east, outside the Venturi box
    let ground = Vector3::new(2.0, 0.0, 0.0);
    let (v_air, p0) = ((ground - w).norm(), Vector3::new(0.0, -20.0, 9.0));
    let c = &mission.control;
    let schedule = kinematic_schedule(
        &[(0.0, 0.0, v_air)],
        &c.q_diag,
        c.r_scale,
        &limits,
        ScheduleMetric {
            path_angle_span_rad: envelope.path_angle_rad.1 - envelope.path_angle_rad.0,
            speed_span_mps: envelope.speed_mps.1 - envelope.speed_mps.0,
        },
    )
    .expect("stabilisable");
    let rclf = KinematicRclf {
        schedule,
        m_diag: SVector::<f64, 6>::from_column_slice(&c.m_diag),
        wind_bound_mps: 1.0,
        limits,
        envelope,
        frame: ErrorFrame::default(),
        step: MinNormStep::default(),
    };
    let line = |t: f64| {
        let p = p0 + ground * (t - t0);
        Reference {
            state: SVector::<f64, 6>::new(p.x, p.y, p.z, 0.0, 0.0, v_air),
            rates: SVector::zeros(),
            ground_velocity_mps: ground,
        }
    };
    let kinematic = Kinematic { limits };
    let calm_known = WindSample::steady(w);
    // The virtual vehicle, advanced by one RK4 step per control period (ZOH on its control).
    let mut xk = SVector::<f64, 6>::new(p0.x, p0.y + 3.0, p0.z - 1.0, 0.0, 0.3, v_air);
    let mut uk = SVector::<f64, 3>::zeros();
    let mut last_t = t0;
    let mut virtual_track: Vec<(f64, Vector3<f64>)> = Vec::new();
    let mut s = settings(t1);
    s.start_s = t0;
    let mut x0 = Quadrotor::hover_state(Vector3::new(xk[0], xk[1], xk[2]), 0.3);
    x0.fixed_rows_mut::<3>(3)
        .copy_from(&QuadReference::from_kinematic(&xk, &uk, Some(w)).velocity_mps);
    let mut trace = Trace::for_run(&s);
    simulate(
        &model,
        &x0,
        &s,
        |t, x| {
            let h = t - last_t;
            if h > 0.0 {
                let f = |x: &SVector<f64, 6>| kinematic.derivative(x, &uk, &calm_known);
                let k1 = f(&xk);
                let k2 = f(&(xk + k1 * (h / 2.0)));
                let k3 = f(&(xk + k2 * (h / 2.0)));
                let k4 = f(&(xk + k3 * h));
                xk += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
                last_t = t;
            }
            uk = rclf
                .control(&xk, &line(t), &w)
                .map_or(SVector::zeros(), |o| o.control);
            virtual_track.push((t, Vector3::new(xk[0], xk[1], xk[2])));
            ap.control(x, &QuadReference::from_kinematic(&xk, &uk, Some(w)))
        },
        |t, p| field.truth_sample(t, p),
        &mut trace,
    )
    .expect("flies");
    // Autopilot error: quad vs the virtual vehicle, at the control instants the trace shares.
    let quad_at = |t: f64| {
        let i = ((t - t0) / s.output_period_s).round() as usize;
        let x = trace.x[i.min(trace.len() - 1)];
        Vector3::new(x[0], x[1], x[2])
    };
    let follow = |from: f64, to: f64| {
        virtual_track
            .iter()
            .step_by(5)
            .filter(|(t, _)| (from..=to).contains(t))
            .map(|(t, p)| (quad_at(*t) - p).norm())
            .fold(0.0, f64::max)
    };
    let to_line = |from: f64, to: f64| {
        (0..trace.len())
            .filter(|&i| (from..=to).contains(&trace.t_s[i]))
            .map(|i| {
                let x = trace.x[i];
                let r = line(trace.t_s[i]).state;
                (Vector3::new(x[0] - r[0], x[1] - r[1], x[2] - r[2])).norm()
            })
            .fold(0.0, f64::max)
    };
    let (follow_calm, follow_gust) = (follow(t0, 400.0), follow(400.0, t1));
    eprintln!(
        "RCLF-fed autopilot on viaduct-pier: quad to virtual vehicle {follow_calm:.3} m before \
         the gust, {follow_gust:.3} m with it; quad to the line {:.2} m (370-400 s), {:.3} m \
         (400-480 s)",
        to_line(t0, 400.0),
        to_line(400.0, t1)
    );
    // Before the gust the wind is the forecast: the reference is dynamically consistent (its
    // acceleration is fed forward) and the drag is compensated, so the autopilot only lags the
    // virtual vehicle's manoeuvres (turn-rate steps of the RCLF law): 0.3 m. In the gust
    // (2 m/s down, unknown) the disturbance is d_v |g| / m = 0.1 * 2 = 0.2 m/s^2 through the
    // vertical loop, 1 / omega_z^2 = 1 s^2: at most 0.2 m more; 0.5 m in all.
    assert!(follow_calm < 0.3, "{follow_calm} m");
    assert!(follow_gust < 0.5, "{follow_gust} m");
}

#[test]
fn the_kinematic_reference_has_consistent_velocity_and_acceleration() {
    use crate::control::rclf::Reference;
    // A climbing, turning, accelerating kinematic state: a_r must be d/dt of V_air along the
    // rates. Central difference with h = 1e-5 on O(1) smooth functions: truncation ~h^2, and
    // rounding ~1e-16 / h = 1e-11; 1e-8 bounds both.
    let state = SVector::<f64, 6>::new(1.0, 2.0, 3.0, 0.2, -2.5, 3.5);
    let rates = SVector::<f64, 3>::new(0.1, -0.3, 0.5);
    let wind = Vector3::new(1.0, -0.5, 0.2);
    let r = QuadReference::from_kinematic(&state, &rates, Some(wind));
    let h = 1e-5;
    let at = |s: f64| {
        let mut x = state;
        for k in 0..3 {
            x[3 + k] += s * rates[k];
        }
        QuadReference::from_kinematic(&x, &rates, Some(wind)).velocity_mps
    };
    let derivative = (at(h) - at(-h)) / (2.0 * h);
    assert!(
        (derivative - r.acceleration_mps2).amax() < 1e-8,
        "{derivative} vs {r:?}"
    );
    // Ground velocity V (cos chi cos gamma, sin chi cos gamma, sin gamma) + w, yaw chi.
    let (g, c, v) = (0.2f64, -2.5f64, 3.5);
    let expected = Vector3::new(c.cos() * g.cos(), c.sin() * g.cos(), g.sin()) * v + wind;
    assert!((r.velocity_mps - expected).amax() < 1e-15);
    assert!((r.yaw_rad - c).abs() < 1e-15 && (r.known_wind_mps - wind).amax() < 1e-15);
    // From the RCLF reference: its ground velocity as given, the same acceleration.
    let rclf = Reference {
        state,
        rates,
        ground_velocity_mps: expected,
    };
    let q = QuadReference::from_rclf(&rclf, Some(wind));
    assert!((q.velocity_mps - expected).amax() < 1e-15);
    assert!((q.acceleration_mps2 - r.acceleration_mps2).amax() < 1e-15);
    assert!((q.with_yaw(0.7).yaw_rad - 0.7).abs() < 1e-15);
}

/// The yaw cascade (`yaw_cascade`): a 179 degree yaw from hover turns at up to the rate
/// command's bound `M2 / k_e` and never faster (the rate loop closes on it), and settles
/// within 2 degrees without overshooting more than that, within the time of the turn at that
/// rate plus 3 s (five time constants of the linear loop's double pole at 2 rad/s).
#[test]
fn a_large_yaw_turns_at_the_cascade_rate_and_settles_without_overshoot() {
    let model = pier_quad();
    let ap = QuadrotorAutopilot::with_defaults(&model).expect("builds");
    let yaw = ap.loops()[4];
    let k_e = yaw.error_gain / yaw.rate_gain;
    let rate_max = yaw.outer_level / k_e;
    let p = Vector3::new(0.0, 0.0, 10.0);
    let target = 179f64.to_radians();
    let mut x = Quadrotor::hover_state(p, 0.0);
    let reference = QuadReference::hover(p, target);
    let h = 0.005;
    let (mut fastest, mut overshoot, mut settled_at) = (0.0f64, 0.0f64, None);
    for k in 0..4000 {
        let u = ap.control(&x, &reference);
        let f = |y: &SVector<f64, 12>| model.derivative(y, &u, &WindSample::calm());
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        fastest = fastest.max(x[11].abs());
        overshoot = overshoot.max(x[8] - target);
        let t = (k + 1) as f64 * h;
        match settled_at {
            None if (x[8] - target).abs() < 2f64.to_radians() => settled_at = Some(t),
            Some(_) if (x[8] - target).abs() >= 2f64.to_radians() => settled_at = None,
            _ => {}
        }
    }
    // Beyond the linear zone `M2 / k_e^2` the rate command is at its bound and the rate loop
    // (first order at k_v = 4 /s) closes on it: within 10 %, and never above it (0.1 %: RK4).
    assert!(fastest > 0.9 * rate_max, "{fastest} vs {rate_max}");
    assert!(fastest < 1.001 * rate_max, "{fastest} vs {rate_max}");
    assert!(overshoot < 2f64.to_radians(), "overshoot {overshoot}");
    let settled = settled_at.expect("settles");
    assert!(settled < target / rate_max + 3.0, "settled at {settled} s");
}
