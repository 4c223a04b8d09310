//! Tests of the RCLF law: its algebra (no division by zero, limits, Lyapunov decrease), the
//! gain schedule, and the thesis's line-form scenario flown in closed loop.
// Exact comparisons below are of values copied through unchanged (a clamp bound, a zero).
#![allow(clippy::float_cmp)]

use super::*;
use crate::ir::Task;
use crate::model::kinematic::Kinematic;
use crate::model::{Dynamics, WindSample};
use crate::sim::{simulate, Method, Settings, Trace};
use crate::wind::WindField;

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
        limits: table_4_1(),
    };
    let reference = line_reference(10.0, 0.0, 0.0, 10.0);
    let mut x = reference.state;
    x[0] += 5.0;
    let out = law.control(&x, &reference).expect("one point");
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
        let u = law.control(&x, &reference).expect("one point").control;
        assert!(u.iter().all(|v| v.is_finite()));
        assert!(u[0] >= l.climb_rate_radps.0 && u[0] <= l.climb_rate_radps.1);
        assert!(u[1] >= l.turn_rate_radps.0 && u[1] <= l.turn_rate_radps.1);
        assert!(u[2] >= l.accel_mps2.0 && u[2] <= l.accel_mps2.1);
    }
}

#[test]
fn unsaturated_the_law_makes_l_decrease_at_least_at_rate_phi_v() {
    // Near the reference the control stays within the limits, and the min-norm law gives
    // L' = g_p . (V_air - p_ref' + W) + g_u . v <= -phi_v for any |W| <= w_max (thesis 4.8).
    let law = law(&[(15f64.to_radians(), 60f64.to_radians(), 13.0)], 1e3);
    let reference = line_reference(50.0, 15f64.to_radians(), 60f64.to_radians(), 13.0);
    let model = Kinematic {
        limits: table_4_1(),
    };
    let mut x = reference.state;
    x[0] += 0.3;
    x[2] -= 0.2;
    x[4] += 0.001;
    let out = law.control(&x, &reference).expect("one point");
    let p = &law.schedule.points[0].p;
    for w in [
        Vector3::zeros(),
        Vector3::new(1.5, 0.0, 0.0),
        Vector3::new(0.0, -0.9, 1.2),
    ] {
        let e = x - reference.state;
        let de = model.derivative(&x, &out.control, &WindSample::steady(w))
            - SVector::<f64, 6>::new(
                reference.ground_velocity_mps.x,
                reference.ground_velocity_mps.y,
                reference.ground_velocity_mps.z,
                0.0,
                0.0,
                0.0,
            );
        let l_dot = (p * e).dot(&de);
        let phi_v: f64 = (0..6).map(|i| law.m_diag[i] * e[i] * e[i]).sum();
        // Exact algebra up to rounding of terms of size |P e| |e'| ~ 1e3.
        assert!(
            l_dot <= -phi_v + 1e-9 * (1.0 + phi_v),
            "L' = {l_dot}, -phi_v = {}",
            -phi_v
        );
    }
}

/// Largest relative position error on x, y, z over `[from_s, to_s]`: |e_i| / |p_ref_i|.
fn relative_errors(
    trace: &Trace<6, 3>,
    reference: impl Fn(f64) -> Reference,
    from_s: f64,
    to_s: f64,
) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for (i, t) in trace.t_s.iter().enumerate() {
        if *t < from_s || *t > to_s {
            continue;
        }
        let r = reference(*t).state;
        for k in 0..3 {
            worst[k] = worst[k].max((trace.x[i][k] - r[k]).abs() / r[k].abs());
        }
    }
    worst
}

#[test]
fn the_line_form_scenario_converges_before_the_gusts() {
    // Thesis 4.4.1.1 from missions/tracking-line.mission: limits of Table 4.1, Table 4.2's
    // initial (0, 0, 5 m/s) and desired (15 deg, 60 deg, 13 m/s) configurations, Q/R/M of
    // (4.31)-(4.33) with Q33 = 1e3 (the P of 4.34), gusts of 46 % and 120 % of 13 m/s.
    let outcome = crate::check_source(include_str!("../../../missions/tracking-line.mission"));
    let mission = outcome.mission.expect("the example checks");
    let Task::Track(track) = &mission.task else {
        panic!("a track mission")
    };
    let segment = track.segments[0];
    let limits = RateLimits::from_limits(&mission.limits);
    let vertical = mission.limits.vertical.expect("3D");
    let metric = ScheduleMetric {
        path_angle_span_rad: vertical.path_angle_rad.max - vertical.path_angle_rad.min,
        speed_span_mps: mission.limits.speed_mps.max - mission.limits.speed_mps.min,
    };
    let points: Vec<_> = mission
        .control
        .operating_points
        .iter()
        .map(|o| (o.path_angle_rad, o.heading_rad, o.speed_mps))
        .collect();
    let schedule = kinematic_schedule(
        &points,
        &mission.control.q_diag,
        mission.control.r_scale,
        &limits,
        metric,
    )
    .expect("synthesis");
    let field = WindField::new(&mission.wind);
    let law = KinematicRclf {
        schedule,
        m_diag: SVector::<f64, 6>::from_column_slice(&mission.control.m_diag),
        // The law knows the forecast's strength, not the gusts.
        wind_bound_mps: mission
            .wind
            .steady
            .iter()
            .map(|s| s.velocity_mps.norm())
            .fold(0.0, f64::max)
            + std::env::var("WEXTRA").map_or(0.0, |v| v.parse::<f64>().unwrap_or(0.0)),
        limits,
        envelope: Envelope::from_limits(&mission.limits),
    };
    let reference = |t: f64| {
        line_reference(
            t,
            segment.path_angle_rad,
            segment.heading_start_rad,
            segment.speed_mps,
        )
    };
    let model = Kinematic { limits };
    let c = track.initial;
    let x0 = SVector::<f64, 6>::new(
        c.position_m.x,
        c.position_m.y,
        c.position_m.z,
        c.path_angle_rad,
        c.heading_rad,
        c.speed_mps,
    );
    let settings = Settings {
        start_s: 0.0,
        end_s: segment.duration_s,
        control_period_s: 0.05,
        output_period_s: 0.5,
        method: Method::Rk4 { step_s: 0.05 },
    };
    let mut trace = Trace::for_run(&settings);
    let controller = |t: f64, x: &SVector<f64, 6>| {
        law.control(x, &reference(t))
            .map_or(SVector::zeros(), |o| o.control)
    };
    simulate(
        &model,
        &x0,
        &settings,
        controller,
        |t, p| field.truth_sample(t, p),
        &mut trace,
    )
    .expect("flies");
    if std::env::var("DUMP").is_ok() {
        for (i, t) in trace.t_s.iter().enumerate() {
            if (*t as i64) % 20 == 0 && (t.fract() == 0.0) {
                let r = reference(*t).state;
                let e = trace.x[i] - r;
                eprintln!("{t:6.0} e=({:8.2},{:8.2},{:8.2}) g={:6.1} c={:6.1} V={:5.2} u={:?}", e[0], e[1], e[2], trace.x[i][3].to_degrees(), trace.x[i][4].to_degrees(), trace.x[i][5], trace.u[i].as_slice());
            }
        }
    }
    // Converged before the gusts: the steady 1.5 m/s wind leaves an offset of a few metres
    // (the law has no integral action): within the 0.5 % order the thesis reports.
    let before = relative_errors(&trace, reference, 200.0, 400.0);
    let gusts = relative_errors(&trace, reference, 400.0, 1200.0);
    eprintln!(
        "line-form scenario, largest relative position error: 200-400 s x {:.3} % y {:.3} % z {:.3} %; \
         400-1200 s (gusts) x {:.3} % y {:.3} % z {:.3} % (thesis: 0.5, 0.22, 0.75 %)",
        100.0 * before[0],
        100.0 * before[1],
        100.0 * before[2],
        100.0 * gusts[0],
        100.0 * gusts[1],
        100.0 * gusts[2]
    );
    for (axis, e) in ["x", "y", "z"].iter().zip(before) {
        assert!(
            e < 0.005,
            "relative error on {axis} before the gusts: {:.3} %",
            100.0 * e
        );
    }
}
