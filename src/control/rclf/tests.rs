//! Tests of the RCLF law: its algebra (no division by zero, limits, Lyapunov decrease), the
//! gain schedule, and the thesis's line-form scenario flown in closed loop.
// Exact comparisons below are of values copied through unchanged (a clamp bound, a zero).
#![allow(clippy::float_cmp)]

use super::*;
use crate::model::kinematic::Kinematic;
use crate::model::{Dynamics, WindSample};
use crate::testing::sign_changes;

fn table_4_1() -> RateLimits {
    RateLimits {
        climb_rate_radps: (-10f64.to_radians(), 10f64.to_radians()),
        turn_rate_radps: (-20f64.to_radians(), 20f64.to_radians()),
        accel_mps2: (-1.25, 1.25),
    }
}

/// Table 4.1's state limits: path angle -45..45 deg, speed 0.1..20 m/s.
const TABLE_4_1_ENVELOPE: Envelope = Envelope {
    path_angle_rad: (-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4),
    speed_mps: (0.1, 20.0),
};

const METRIC: ScheduleMetric = ScheduleMetric {
    path_angle_span_rad: std::f64::consts::FRAC_PI_2,
    speed_span_mps: 19.9,
};

fn law(points: &[(f64, f64, f64)], q33: f64) -> KinematicRclf {
    let schedule = kinematic_schedule(
        points,
        &[100.0, 100.0, q33, 10.0, 10.0, 10.0],
        1e4,
        &table_4_1(),
        METRIC,
    )
    .expect("the thesis operating points are stabilisable");
    KinematicRclf {
        schedule,
        m_diag: SVector::<f64, 6>::new(0.1, 0.1, 0.1, 0.001, 1e5, 1e6),
        wind_bound_mps: 1.5,
        limits: table_4_1(),
        envelope: TABLE_4_1_ENVELOPE,
        frame: ErrorFrame::default(),
        step: MinNormStep::Thesis,
    }
}

fn line_reference(t: f64, gamma: f64, chi: f64, v: f64) -> Reference {
    let dir = Vector3::new(
        chi.cos() * gamma.cos(),
        chi.sin() * gamma.cos(),
        gamma.sin(),
    );
    let p = dir * (v * t);
    Reference {
        state: SVector::<f64, 6>::new(p.x, p.y, p.z, gamma, chi, v),
        rates: SVector::zeros(),
        ground_velocity_mps: dir * v,
    }
}

#[test]
fn angles_wrap_to_the_half_open_interval() {
    assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-15);
    assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
    assert!((wrap_angle(2.0 * PI - 0.1) + 0.1).abs() < 1e-15);
    assert_eq!(wrap_angle(0.5), 0.5);
}

#[test]
fn the_schedule_picks_the_nearest_point_with_heading_wrapped() {
    let deg = |d: f64| d.to_radians();
    let law = law(
        &[(deg(10.0), deg(90.0), 13.0), (deg(10.0), deg(355.0), 13.0)],
        1e4,
    );
    let s = &law.schedule;
    assert_eq!(s.active(deg(10.0), deg(80.0), 13.0), Some(0));
    // 5 deg is 10 deg from 355 deg across north-east: the second point.
    assert_eq!(s.active(deg(10.0), deg(5.0), 13.0), Some(1));
    let empty = GainSchedule {
        points: vec![],
        metric: METRIC,
    };
    assert_eq!(empty.active(0.0, 0.0, 1.0), None);
}

#[test]
fn automatic_operating_points_spread_along_the_reference() {
    // A full climbing turn at constant speed: headings 0 .. 360 deg.
    let samples: Vec<(f64, f64, f64)> = (0..=360)
        .map(|d| (0.17, (d as f64).to_radians(), 7.0))
        .collect();
    let points = choose_operating_points(&samples, &METRIC, 4, 0.05);
    assert_eq!(points.len(), 4);
    // Farthest-point sampling on a circle of headings: 0, 180, then 90 and 270 deg (in
    // either order), each pair at least 90 deg apart.
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            assert!(
                wrap_angle(a.1 - b.1).abs() >= 89f64.to_radians(),
                "{a:?} {b:?}"
            );
        }
    }
    // A constant reference needs one point.
    assert_eq!(
        choose_operating_points(&[(0.1, 1.0, 5.0); 10], &METRIC, 4, 0.05).len(),
        1
    );
}

#[test]
fn psi1_zero_is_handled_without_division() {
    // A P whose control rows vanish: psi1 = 0 while psi0 > 0 (a position error).
    let mut p = Gain6::zeros();
    p[(0, 0)] = 1.0;
    let law = KinematicRclf {
        schedule: GainSchedule {
            points: vec![ScheduledGain {
                path_angle_rad: 0.0,
                heading_rad: 0.0,
                speed_mps: 10.0,
                p,
            }],
            metric: METRIC,
        },
        m_diag: SVector::repeat(1.0),
        wind_bound_mps: 1.0,
        envelope: TABLE_4_1_ENVELOPE,
        frame: ErrorFrame::default(),
        step: MinNormStep::Thesis,
        limits: table_4_1(),
    };
    let reference = line_reference(10.0, 0.0, 0.0, 10.0);
    let mut x = reference.state;
    x[0] += 5.0;
    let out = law
        .control(&x, &reference, &Vector3::zeros())
        .expect("one point");
    assert!(out.psi0 > 0.0);
    assert_eq!(out.control, SVector::<f64, 3>::zeros());
}

#[test]
fn the_output_always_respects_the_limits() {
    let law = law(&[(15f64.to_radians(), 60f64.to_radians(), 13.0)], 1e3);
    let mut rng = crate::testing::Rng(0x2545_f491_4f6c_dd1d);
    // Uniform in [-0.5, 0.5).
    let mut next = || 0.5 * rng.uniform();
    let l = table_4_1();
    for _ in 0..2000 {
        let reference = line_reference(100.0 * (next() + 0.5), 0.26, 1.05, 13.0);
        let mut x = reference.state;
        for i in 0..3 {
            x[i] += 400.0 * next();
        }
        x[3] += next();
        x[4] += 6.0 * next();
        x[5] = (x[5] + 20.0 * next()).max(0.1);
        let u = law
            .control(&x, &reference, &Vector3::zeros())
            .expect("one point")
            .control;
        assert!(u.iter().all(|v| v.is_finite()));
        assert!(u[0] >= l.climb_rate_radps.0 && u[0] <= l.climb_rate_radps.1);
        assert!(u[1] >= l.turn_rate_radps.0 && u[1] <= l.turn_rate_radps.1);
        assert!(u[2] >= l.accel_mps2.0 && u[2] <= l.accel_mps2.1);
    }
}

#[test]
fn unsaturated_the_law_makes_l_decrease_at_least_at_rate_phi_v() {
    // Near the reference the control stays within the limits, and the min-norm law gives
    // L' <= -phi_v for any wind within w_max of the known one (thesis 4.8), in either frame; in
    // the heading frame at the evaluation's rotation delta, held (ErrorFrame::Heading).
    // L' is measured independently of the law's algebra: a central difference of L along the
    // closed-loop motion of the state and of the reference.
    let op = (15f64.to_radians(), 60f64.to_radians(), 13.0);
    // The reference on the operating point, then 30 deg off it with a diagonal position error:
    // there P's different along- and cross-track weights make L depend on delta
    // (dL/d(delta) ~ (P11 - P22) e~x e~y), and a law that turned to lower L through delta too
    // would miss the bound at held delta.
    let cases = [
        (op.1, [0.3, 0.0, -0.2]),
        (op.1 + 30f64.to_radians(), [0.2, 0.25, -0.1]),
    ];
    for frame in [ErrorFrame::Fixed, ErrorFrame::Heading] {
        let mut law = law(&[op], 1e3);
        law.frame = frame;
        // The fixed frame's P is the operating point's: only the first case is near it.
        let cases = if frame == ErrorFrame::Fixed {
            &cases[..1]
        } else {
            &cases[..]
        };
        for &(chi, dp) in cases {
            let gamma = op.0;
            let t = 50.0;
            let reference = line_reference(t, gamma, chi, 13.0);
            let model = Kinematic {
                limits: table_4_1(),
            };
            let point = &law.schedule.points[0];
            for known in [Vector3::zeros(), Vector3::new(0.5, -0.3, 0.1)] {
                // Off the reference by dp and 0.001 rad of heading, at the air-relative
                // reference's path angle and speed (an error there, weighted by M, would
                // saturate the law).
                let mut x = reference.state - tracking_error(&reference.state, &reference, &known);
                for k in 0..3 {
                    x[k] += dp[k];
                }
                x[4] += 0.001;
                let delta = law.frame.rotation(x[4], point.heading_rad);
                // The worst admissible wind, along grad_p L: there the bound is an equality.
                let g = heading_frame(&point.p, &tracking_error(&x, &reference, &known), delta)
                    .gradient;
                let worst = Vector3::new(g[0], g[1], g[2]).normalize() * law.wind_bound_mps;
                let out = law.control(&x, &reference, &known).expect("one point");
                let lim = &law.limits;
                assert!(
                    out.control[0].abs() < lim.climb_rate_radps.1
                        && out.control[1].abs() < lim.turn_rate_radps.1
                        && out.control[2].abs() < lim.accel_mps2.1,
                    "{frame:?}, chi {chi}, known {known}: saturated at {:?}",
                    out.control.as_slice()
                );
                for w in [
                    Vector3::zeros(),
                    Vector3::new(1.5, 0.0, 0.0),
                    Vector3::new(0.0, -0.9, 1.2),
                    worst,
                ] {
                    let wind = WindSample::steady(known + w);
                    let dx = model.derivative(&x, &out.control, &wind);
                    let l = |h: f64| {
                        let r = line_reference(t + h, gamma, chi, 13.0);
                        let e = tracking_error(&(x + dx * h), &r, &known);
                        heading_frame(&point.p, &e, delta).lyapunov
                    };
                    let h = 1e-4;
                    let l_dot = (l(h) - l(-h)) / (2.0 * h);
                    // The difference's error is ~ |L'''| h^2 / 6 with L''' ~ 1e3 here: ~1e-6.
                    assert!(
                        l_dot <= -out.phi_v + 1e-5 * (1.0 + out.phi_v),
                        "{frame:?}, chi {chi}, known {known}, w {w}: L' = {l_dot}, -phi_v = {}",
                        -out.phi_v
                    );
                    assert!(out.phi_v > 0.0);
                }
            }
        }
    }
}

#[test]
fn a_planar_schedule_solves_the_planar_riccati_equation() {
    // No climb rate: P is the planar model's (B.1) Riccati solution on (x, y, chi, V),
    // embedded with zero z and gamma rows; its CARE residual is at rounding level.
    let limits = RateLimits {
        climb_rate_radps: (0.0, 0.0),
        ..table_4_1()
    };
    let q = [100.0, 100.0, 1e4, 10.0, 10.0, 10.0];
    let s = kinematic_schedule(&[(0.0, 1.0, 5.0)], &q, 1e4, &limits, METRIC).expect("planar");
    let p = &s.points[0].p;
    for k in [2, 3] {
        assert!(p.row(k).iter().all(|v| *v == 0.0) && p.column(k).iter().all(|v| *v == 0.0));
    }
    let kept = [0, 1, 4, 5];
    let p4 = nalgebra::Matrix4::from_fn(|i, j| p[(kept[i], kept[j])]);
    let (chi, v) = (1.0f64, 5.0);
    let mut a = nalgebra::Matrix4::zeros();
    a[(0, 2)] = -v * chi.sin();
    a[(0, 3)] = chi.cos();
    a[(1, 2)] = v * chi.cos();
    a[(1, 3)] = chi.sin();
    let mut b = nalgebra::Matrix4x2::zeros();
    b[(2, 0)] = 1.0;
    b[(3, 1)] = 1.0;
    let (tr, ac) = (20f64.to_radians(), 1.25);
    let r_inv = nalgebra::Matrix2::new(tr * tr / 1e4, 0.0, 0.0, ac * ac / 1e4);
    let qm = nalgebra::Matrix4::from_diagonal(&nalgebra::Vector4::new(100.0, 100.0, 10.0, 10.0));
    let res = a.transpose() * p4 + p4 * a - p4 * b * r_inv * b.transpose() * p4 + qm;
    // Relative to the size of the terms that cancel (|A'P| ~ 1e4): rounding ~1e-12.
    assert!(
        res.abs().max() < 1e-9 * (a.transpose() * p4).abs().max(),
        "{res}"
    );
}

/// The smooth step (`MinNormStep::Smooth`) against the thesis's: near the reference, where
/// `psi1` is small and its direction changes from one control period to the next, the thesis's
/// step flips a rate between its bounds for an error change of a millimetre; the smooth step's
/// change is of the same order as the error's (continuity). Where the min-norm step asks for
/// little it is the linear step of its sliding layer, and it never asks for more than the
/// bounds in the scaled norm.
#[test]
fn the_smooth_step_is_continuous_and_bounded_and_linear_in_its_layer() {
    let thesis = law(&[(0.0, 0.0, 10.0)], 1e4);
    let smooth = KinematicRclf {
        step: MinNormStep::Smooth,
        ..thesis.clone()
    };
    let r = line_reference(0.0, 0.0, 0.0, 10.0);
    let calm = Vector3::zeros();
    let at = |l: &KinematicRclf, dy: f64| {
        let x = SVector::<f64, 6>::new(0.0, dy, 0.0, 0.0, 0.0, 10.0);
        l.control(&x, &r, &calm).expect("one point").control
    };
    // A millimetre either side of the track: the thesis's turn rate jumps by
    // 2 w_max |g_p| / |g_u| (0.25 rad/s, 72 % of its bound) whatever the error's size.
    let (a, b) = (at(&thesis, 1e-3), at(&thesis, -1e-3));
    assert!(
        (a[1] - b[1]).abs() > 0.5 * table_4_1().turn_rate_radps.1,
        "{a:?} {b:?}"
    );
    // The smooth step's correction vanishes with the error (2e-5 rad/s here): continuous.
    let (a, b) = (at(&smooth, 1e-3), at(&smooth, -1e-3));
    assert!(
        (a[1] - b[1]).abs() < 0.01 * table_4_1().turn_rate_radps.1,
        "{a:?} {b:?}"
    );
    // Scaled by the bounds, the smooth step's correction is at most 1 (before the clamp), on a
    // sweep of cross-track errors from a millimetre to 100 m.
    let u_max = [10f64.to_radians(), 20f64.to_radians(), 1.25];
    for k in 0..50 {
        let dy = 1e-3 * 10f64.powf(k as f64 / 10.0);
        let u = at(&smooth, dy);
        let scaled: f64 = (0..3)
            .map(|i| (u[i] / u_max[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(scaled <= 1.0 + 1e-9, "dy {dy}: {u:?}");
    }
    // A small speed error, no wind bound (so psi0 = phi_v = M66 dv^2, M66 = 1e6). The
    // min-norm step asks V' = -psi0 / psi1 = -M66 dv / P66: a decay of the speed error at
    // M66 / P66 ~ 300 /s. The smooth step is inside its sliding layer there (|g^| = u_max P66 dv
    // is far below delta for these errors), where it is the linear step of the layer,
    // `V' = -u_max^2 P66 dv / delta`: the same sign, a decay at most 1 / SLIDING_LAYER_S.
    let (thesis, smooth) = (
        KinematicRclf {
            wind_bound_mps: 0.0,
            ..thesis
        },
        KinematicRclf {
            wind_bound_mps: 0.0,
            ..smooth
        },
    );
    let p = smooth.schedule.points[0].p;
    let delta = sliding_layer(&p, &Vector3::from(u_max));
    for dv in [1e-2, 1e-3, 1e-4] {
        let x = SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, 10.0 + dv);
        let m = thesis.control(&x, &r, &calm).unwrap().control;
        let s = smooth.control(&x, &r, &calm).unwrap().control;
        // The error as the state holds it (10 + dv rounds dv to ~1e-15 absolute).
        let dv = x[5] - 10.0;
        let g = u_max[2] * p[(5, 5)] * dv;
        assert!(g < delta, "dv {dv}: |g^| {g} delta {delta}");
        let layer = -u_max[2] * u_max[2] * p[(5, 5)] * dv / delta;
        // Rounding of the few operations in each (1e-12 relative).
        assert!((s[2] - layer).abs() <= 1e-12 * layer.abs(), "{s:?} {layer}");
        assert!(s[2] * m[2] > 0.0 && s[2].abs() < m[2].abs(), "{m:?} {s:?}");
        // Its decay rate, -V' / dv, at most 1 / SLIDING_LAYER_S.
        assert!(-s[2] / dv <= 1.0 / SLIDING_LAYER_S + 1e-9, "{s:?}");
    }
}

/// The sampled closed loop on a line, from 2 m off the track: the thesis's step chatters (its
/// turn rate flips between its bounds at the control period once the vehicle slides along
/// `psi1 = 0`), the smooth step's sliding layer does not (`SLIDING_LAYER_S`): its commands
/// change sign a few times while the error closes, then hold. Both reach the track. Flown at
/// the 0.05 s period of the simulated point mass, in calm air, forward Euler at the period
/// (the zero-order hold of the law; the error it adds is of the order of the period).
#[test]
fn the_smooth_step_does_not_chatter_in_the_sampled_loop() {
    let thesis = law(&[(0.0, 0.0, 10.0)], 1e4);
    let smooth = KinematicRclf {
        step: MinNormStep::Smooth,
        ..thesis.clone()
    };
    let model = Kinematic {
        limits: table_4_1(),
    };
    let calm = Vector3::zeros();
    let fly = |l: &KinematicRclf| {
        let h = 0.05;
        let mut x = SVector::<f64, 6>::new(0.0, 2.0, 0.0, 0.0, 0.0, 10.0);
        let mut turn = Vec::new();
        let mut climb = Vec::new();
        for k in 0..1200 {
            let t = k as f64 * h;
            let r = line_reference(t, 0.0, 0.0, 10.0);
            let u = l.control(&x, &r, &calm).expect("one point").control;
            turn.push(u[1]);
            climb.push(u[0]);
            x += model.derivative(&x, &model.saturate(&u), &WindSample::calm()) * h;
        }
        let end = line_reference(1200.0 * h, 0.0, 0.0, 10.0).state;
        let error = (x.fixed_rows::<3>(0) - end.fixed_rows::<3>(0)).norm();
        // The chatter figure's threshold: a tenth of each bound.
        let limits = table_4_1();
        let changes = sign_changes(&turn, 0.1 * limits.turn_rate_radps.1)
            + sign_changes(&climb, 0.1 * limits.climb_rate_radps.1);
        (changes, error)
    };
    let (thesis_changes, thesis_error) = fly(&thesis);
    let (smooth_changes, smooth_error) = fly(&smooth);
    // 60 s at 20 Hz: the thesis's flips are counted in the hundreds.
    assert!(
        thesis_changes > 100,
        "thesis: {thesis_changes} sign changes"
    );
    assert!(smooth_changes <= 6, "smooth: {smooth_changes} sign changes");
    // Both on the track within a decimetre after a minute (from 2 m off).
    assert!(
        thesis_error < 0.1 && smooth_error < 0.1,
        "{thesis_error} {smooth_error}"
    );
}
