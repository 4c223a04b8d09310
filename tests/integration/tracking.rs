//! Thesis 4.4.1's closed-loop scenarios: the kinematic vehicle tracks the references of
//! `missions/tracking-line.mission` and `missions/tracking-curved.mission` with the RCLF law
//! (thesis 4.30) under the true wind (forecast + gusts), integrated with RK4.
//!
//! The relative position error on an axis is `|p_i - p_ref,i| / max_{t' <= t} |p_ref,i(t')|`:
//! the thesis's `e_x %` of Figures 4.2-4.4 (error over the reference coordinate) with the
//! coordinate replaced by the largest one the reference has reached so far, which is the same
//! on a line flown away from the origin and stays defined where a circle crosses an axis.

use missionc::control::rclf::{KinematicRclf, Reference};
use missionc::control::synthesis::kinematic_law;
use missionc::ir::{Mission, Task};
use missionc::model::kinematic::{Kinematic, RateLimits};
use missionc::plan::track::TrackReference;
use missionc::sim::flight::WIND_ESTIMATE_S;
use missionc::sim::{simulate, Method, Settings, Trace};
use missionc::wind::WindField;
use nalgebra::{SVector, Vector3};
use std::cell::RefCell;

struct Flight {
    trace: Trace<6, 3>,
    reference: TrackReference,
    /// (time, active operating point) at every control update.
    active: Vec<(f64, usize)>,
    law: KinematicRclf,
}

fn mission(source: &str) -> Mission {
    missionc::check_source(source)
        .mission
        .expect("the example checks")
}

/// Control periods the scenarios are flown at (RK4 at the same step, zero-order hold): the law
/// is not tuned to one of them (issue 4 asks the figures to hold, not to be a lucky step).
const STEPS_S: [f64; 4] = [0.01, 0.02, 0.05, 0.1];

fn fly(mission: &Mission, step_s: f64) -> Flight {
    fly_told(mission, step_s, Told::Forecast)
}

/// The wind the law is told.
#[derive(Clone, Copy, PartialEq)]
enum Told {
    /// The forecast at the vehicle (the thesis's runs).
    Forecast,
    /// The product's wind estimate, as `sim::flight` makes it: the wind at the vehicle (its
    /// ground velocity less its air velocity, measured exactly here) through a first-order
    /// filter of time constant `WIND_ESTIMATE_S`, started at the forecast.
    Estimate,
}

fn fly_told(mission: &Mission, step_s: f64, told: Told) -> Flight {
    let Task::Track(track) = &mission.task else {
        panic!("a track mission")
    };
    let reference = TrackReference::new(track);
    let law = kinematic_law(mission, &[]).expect("the thesis operating points are stabilisable");
    let field = WindField::new(&mission.wind);
    let limits = RateLimits::from_limits(&mission.limits);
    let c = track.initial;
    let x0 = SVector::<f64, 6>::new(
        c.position_m.x,
        c.position_m.y,
        c.position_m.z,
        c.path_angle_rad,
        c.heading_rad,
        c.speed_mps,
    );
    // Control every `step_s`, RK4 at the same step: the law switches at most once a step.
    let settings = Settings {
        start_s: 0.0,
        end_s: reference.duration_s(),
        control_period_s: step_s,
        output_period_s: 0.5,
        method: Method::Rk4 { step_s },
    };
    let mut trace = Trace::for_run(&settings);
    let active = RefCell::new(Vec::new());
    // The law is told the forecast at the vehicle, not the gusts (or the estimate).
    let estimate = RefCell::new(None::<Vector3<f64>>);
    let controller = |t: f64, x: &SVector<f64, 6>| {
        let p = Vector3::new(x[0], x[1], x[2]);
        let known = match told {
            Told::Forecast => field.forecast(t, &p),
            Told::Estimate => {
                let mut e = estimate.borrow_mut();
                let w = e.map_or(field.forecast(t, &p), |w| {
                    w + (field.truth(t, &p) - w) * (step_s / WIND_ESTIMATE_S).min(1.0)
                });
                *e = Some(w);
                w
            }
        };
        law.control(x, &reference.at(t), &known)
    };
    let controller = |t: f64, x: &SVector<f64, 6>| match controller(t, x) {
        Some(out) => {
            active.borrow_mut().push((t, out.active));
            out.control
        }
        None => SVector::zeros(),
    };
    simulate(
        &Kinematic { limits },
        &x0,
        &settings,
        controller,
        |t, p| field.truth_sample(t, p),
        &mut trace,
    )
    .expect("the flight completes");
    let active = active.into_inner();
    Flight {
        trace,
        reference,
        active,
        law,
    }
}

/// Largest relative error on x, y, z over `[from_s, to_s]` (module doc).
fn relative_errors(f: &Flight, from_s: f64, to_s: f64) -> [f64; 3] {
    largest_relative(f, from_s, to_s, |_, x, r| {
        [x[0] - r.state[0], x[1] - r.state[1], x[2] - r.state[2]]
    })
}

/// Largest `|error_i(t, x)| / max_{t' <= t} |p_ref,i(t')|` over the trace's samples in
/// `[from_s, to_s]`, for a position error the closure gives at each sample (time, state and the
/// reference there).
fn largest_relative(
    f: &Flight,
    from_s: f64,
    to_s: f64,
    error: impl Fn(f64, &SVector<f64, 6>, &Reference) -> [f64; 3],
) -> [f64; 3] {
    let mut reached = [0.0f64; 3];
    let mut worst = [0.0f64; 3];
    for (t, x) in f.trace.t_s.iter().zip(&f.trace.x) {
        let r = f.reference.at(*t);
        let inside = *t >= from_s && *t <= to_s;
        let e = if inside { error(*t, x, &r) } else { [0.0; 3] };
        for k in 0..3 {
            reached[k] = reached[k].max(r.state[k].abs());
            if inside && reached[k] > 0.0 {
                worst[k] = worst[k].max(e[k].abs() / reached[k]);
            }
        }
    }
    worst
}

/// The relative error on x, y, z at which the law's sliding surface holds the path angle,
/// heading and speed the true wind needs, largest over `[from_s, to_s]` (docs/control.md, "Why
/// curved x stays above 2 %").
///
/// The law saturates its rates towards `psi1 = grad_u L = 0`, where `e_u = -K e~_p` with
/// `K = P_uu^-1 P_up` (P of the active operating point, `e~_p` the position error in the frame
/// rotated to the vehicle's heading). The position error stops growing only when the vehicle
/// flies the air velocity the true wind needs, i.e. when `e_u` is the difference `du` between
/// that air velocity's (gamma, chi, V) and the known-wind reference's: at `e~_p = -K^-1 du`.
/// The gusts last 60 s against closed-loop time constants of 1-4 s (the poles of `-A_pu K`), so
/// the error follows this quasi-static value.
fn sliding_surface_errors(f: &Flight, field: &WindField, from_s: f64, to_s: f64) -> [f64; 3] {
    let air_angles = |v: Vector3<f64>| {
        let speed = v.norm();
        Vector3::new((v.z / speed).asin(), v.y.atan2(v.x), speed)
    };
    largest_relative(f, from_s, to_s, |t, x, r| {
        let p = Vector3::new(x[0], x[1], x[2]);
        let need = air_angles(r.ground_velocity_mps - field.truth_sample(t, &p).velocity_mps);
        let known = air_angles(r.ground_velocity_mps - field.forecast(t, &p));
        let mut du = need - known;
        du.y = missionc::control::rclf::wrap_angle(du.y);
        let s = &f.law.schedule;
        let active = s.active(r.state[3], r.state[4], r.state[5]);
        let point = &s.points[active.expect("a point")];
        let p_uu = point.p.fixed_view::<3, 3>(3, 3).into_owned();
        let p_up = point.p.fixed_view::<3, 3>(3, 0).into_owned();
        let k = p_uu.try_inverse().expect("P > 0") * p_up;
        let e = -(k.try_inverse().expect("P_up is regular at these points") * du);
        // Back from the frame of the heading the vehicle then flies.
        let (sd, cd) = (need.y - point.heading_rad).sin_cos();
        [cd * e[0] - sd * e[1], sd * e[0] + cd * e[1], e[2]]
    })
}

fn percent(e: [f64; 3]) -> String {
    format!(
        "x {:.3} %, y {:.3} %, z {:.3} %",
        100.0 * e[0],
        100.0 * e[1],
        100.0 * e[2]
    )
}

/// Every control the law output is within its limits and the path angle and speed stayed in
/// the envelope.
fn assert_within_limits(f: &Flight) {
    let l = &f.law.limits;
    let e = &f.law.envelope;
    // Exact: the law clamps; the envelope barrier keeps the states inside up to the RK4
    // step's overshoot of an exponential approach, far below 1e-9.
    for (x, u) in f.trace.x.iter().zip(&f.trace.u) {
        assert!(u[0] >= l.climb_rate_radps.0 && u[0] <= l.climb_rate_radps.1);
        assert!(u[1] >= l.turn_rate_radps.0 && u[1] <= l.turn_rate_radps.1);
        assert!(u[2] >= l.accel_mps2.0 && u[2] <= l.accel_mps2.1);
        assert!(x[3] >= e.path_angle_rad.0 - 1e-9 && x[3] <= e.path_angle_rad.1 + 1e-9);
        assert!(x[5] >= e.speed_mps.0 - 1e-9 && x[5] <= e.speed_mps.1 + 1e-9);
    }
}

#[test]
fn line_form_scenario() {
    let m = mission(include_str!("../../missions/tracking-line.mission"));
    for step in STEPS_S {
        let f = fly(&m, step);
        assert_within_limits(&f);
        // Converged by 200 s (from 5 m/s at 0 deg to 13 m/s at 15/60 deg), before the first
        // gust.
        let before = relative_errors(&f, 200.0, 400.0);
        let gusts = relative_errors(&f, 400.0, 1200.0);
        eprintln!(
            "line-form, control step {step} s: 200-400 s {}; 400-1200 s (gusts) {} (thesis: \
             about 0.5, 0.22, 0.75 %)",
            percent(before),
            percent(gusts)
        );
        for (axis, (b, g)) in ["x", "y", "z"].iter().zip(before.iter().zip(gusts)) {
            assert!(*b < 0.005, "{axis} before the gusts: {}", percent(before));
            // The issue asks for 2 % on every axis; measured 0.60-0.72 % at every step. 1 %
            // catches the extra loop of a law that differentiates L through the frame's
            // rotation (x 0.9-2.0 %, ErrorFrame::Heading's doc).
            assert!(
                g < 0.01,
                "{axis} with the gusts at {step} s: {}",
                percent(gusts)
            );
        }
    }
}

#[test]
fn curved_form_scenario() {
    let m = mission(include_str!("../../missions/tracking-curved.mission"));
    for step in STEPS_S {
        let f = fly(&m, step);
        assert_within_limits(&f);
        // The schedule (Table 4.3, OP1..OP4 at chi 90, 180, 270, 360 deg) follows the
        // reference's heading, swept at 0.6 deg/s from 0 deg: OP4 until 45 deg (75 s), then OP1
        // until 135 deg (225 s), OP2 until 225 deg (375 s), OP3 until 315 deg (525 s), OP4 to
        // the end. A switch is seen at the first control update at or after its moment: within
        // one step (plus the rounding of the accumulated time).
        let mut switches = Vec::new();
        for w in f.active.windows(2) {
            if w[0].1 != w[1].1 {
                switches.push((w[1].0, w[1].1));
            }
        }
        assert_eq!(f.active[0].1, 3, "starts on OP4");
        let expected = [(75.0, 0), (225.0, 1), (375.0, 2), (525.0, 3)];
        assert_eq!(switches.len(), expected.len(), "{switches:?}");
        for ((t, i), (te, ie)) in switches.iter().zip(expected) {
            assert_eq!(*i, ie, "{switches:?}");
            assert!((t - te).abs() <= step + 1e-9, "{switches:?}");
        }
        // Three windows: the climbing turn with G1 (100-600 s), the reference's own step at
        // 600 s (gamma 10 -> 0 deg, V 7 -> 13 m/s at once) and its recovery (600-700 s), and
        // G2 (700-1200 s). At 600 s the air speed the reference needs in the forecast wind
        // (1, 1, 0.5) m/s jumps from 6.02 to 12.05 m/s; the vehicle's ground speed along x is
        // at most V + 1 m/s and V grows at most 1.25 m/s^2 from 6.02 m/s, so no law within the
        // limits lags the reference's 13 m/s by less than dv^2 / (2 a) with
        // dv = 13 - 1 - 6.02 = 5.98 m/s: 14.3 m of x, 2.17 % of the largest x reached (the
        // circle's radius, 7 cos 10 deg 600 / (2 pi) = 658.3 m). The step window is printed
        // and bounded apart from the gusts.
        let turn = relative_errors(&f, 100.0, 600.0);
        let step_window = relative_errors(&f, 600.0, 700.0);
        let g2 = relative_errors(&f, 700.0, 1200.0);
        let g2_surface = sliding_surface_errors(&f, &WindField::new(&m.wind), 700.0, 1200.0);
        eprintln!(
            "curved-form, control step {step} s: 100-600 s (G1) {}; 600-700 s (reference \
             step) {}; 700-1200 s (G2) {} (thesis, with the gusts: about 1.5, 0.55, 1.65 %), \
             on the sliding surface {}; switches at {:?}",
            percent(turn),
            percent(step_window),
            percent(g2),
            percent(g2_surface),
            switches
        );
        // The speed step's lag is at least 14.3 m (above; 1 % slack for the bound's rounding)
        // and within 10 % of it here.
        let lag_bound = 5.98f64.powi(2) / 2.5 / 658.3;
        assert!(
            step_window[0] >= 0.99 * lag_bound && step_window[0] < 1.1 * lag_bound,
            "x after the reference step at {step} s: {}",
            percent(step_window)
        );
        for (axis, (a, b)) in ["x", "y", "z"].iter().zip(turn.iter().zip(g2)) {
            assert!(
                *a < 0.02,
                "{axis} in the turn at {step} s: {}",
                percent(turn)
            );
            // 2 % asked. Under G2, x stays where the thesis's P puts the sliding surface for the
            // heading G2 needs (2.26 %, checked below; docs/control.md): bounded at 2.5 %, the
            // one figure of issue 4 not met.
            let bound = if *axis == "x" { 0.025 } else { 0.02 };
            assert!(b < bound, "{axis} under G2 at {step} s: {}", percent(g2));
        }
        // Measured 0.96 times the sliding surface's x error at every step. 5 %: the
        // quasi-static value ignores the lag behind a gust that changes over seconds.
        assert!(
            (g2[0] / g2_surface[0] - 1.0).abs() < 0.05,
            "x under G2 at {step} s: {}, sliding surface {}",
            percent(g2),
            percent(g2_surface)
        );
    }
}

/// The two scenarios flown by the product's law (`law product`: the smooth step; the wind the
/// law is told is the forecast here, as in the thesis's runs, since the wind estimate belongs
/// to the flight, `sim::flight`). Printed beside the thesis mode's figures (docs/control.md);
/// the bounds are the measured figures with a margin, at one control step (0.05 s, the sim's).
#[test]
fn both_scenarios_in_the_product_mode() {
    let mut line = mission(include_str!("../../missions/tracking-line.mission"));
    line.control.law = missionc::ir::ControlLaw::Product;
    let f = fly(&line, 0.05);
    assert_within_limits(&f);
    let (before, gusts) = (
        relative_errors(&f, 200.0, 400.0),
        relative_errors(&f, 400.0, 1200.0),
    );
    eprintln!(
        "line-form, product law, 0.05 s: 200-400 s {}; 400-1200 s (gusts) {}",
        percent(before),
        percent(gusts)
    );
    // Measured 0.00 / 0.60-0.81 %, as the thesis mode's: 1 % as for that mode.
    assert!(before.iter().all(|e| *e < 0.005), "{}", percent(before));
    assert!(gusts.iter().all(|e| *e < 0.01), "{}", percent(gusts));
    let mut curved = mission(include_str!("../../missions/tracking-curved.mission"));
    curved.control.law = missionc::ir::ControlLaw::Product;
    let f = fly(&curved, 0.05);
    assert_within_limits(&f);
    let (turn, g2) = (
        relative_errors(&f, 100.0, 600.0),
        relative_errors(&f, 700.0, 1200.0),
    );
    eprintln!(
        "curved-form, product law, 0.05 s: 100-600 s (G1) {}; 700-1200 s (G2) {}",
        percent(turn),
        percent(g2)
    );
    // Measured 0.33, 0.50, 1.51 % and 2.19, 0.79, 0.14 %, as the thesis mode's: its bounds.
    assert!(turn.iter().all(|e| *e < 0.02), "{}", percent(turn));
    assert!(
        g2[0] < 0.025 && g2[1] < 0.02 && g2[2] < 0.02,
        "{}",
        percent(g2)
    );
    // As the product flies: told its wind estimate. The gusts are no longer unknown to the law
    // after the filter's second: the quasi-static error of the sliding surface under G2 (the one
    // figure of issue 4 above 2 %, docs/control.md) goes.
    let f = fly_told(&line, 0.05, Told::Estimate);
    let gusts = relative_errors(&f, 400.0, 1200.0);
    let f = fly_told(&curved, 0.05, Told::Estimate);
    let (turn_e, g2_e) = (
        relative_errors(&f, 100.0, 600.0),
        relative_errors(&f, 700.0, 1200.0),
    );
    eprintln!(
        "product law told its wind estimate, 0.05 s: line 400-1200 s {}; curved 100-600 s {}, 700-1200 s {}",
        percent(gusts),
        percent(turn_e),
        percent(g2_e)
    );
    // Bounds: the measured figures with a margin of about a quarter (docs/control.md).
    assert!(
        gusts.iter().all(|e| *e < ESTIMATE_LINE),
        "{}",
        percent(gusts)
    );
    assert!(
        turn_e.iter().all(|e| *e < ESTIMATE_TURN),
        "{}",
        percent(turn_e)
    );
    assert!(g2_e.iter().all(|e| *e < ESTIMATE_G2), "{}", percent(g2_e));
}

// Measured (2026-12-22): line under the gusts 0.094 / 0.055 / 0.048 %; curved 100-600 s
// 0.057 / 0.066 / 0.101 %, under G2 0.183 / 0.207 / 0.012 % (the thesis: 0.5 / 0.22 / 0.75 %
// and x 1.5 %, y 0.55 % under G2).
const ESTIMATE_LINE: f64 = 0.0012;
const ESTIMATE_TURN: f64 = 0.0013;
const ESTIMATE_G2: f64 = 0.0026;

/// The four segments of thesis 4.5.1 through the way-configurations of Table 4.4 (the
/// waypoints of `missions/airship.mission`): between two configurations with the same heading a
/// straight line, otherwise one circular arc turning the heading (the thesis's left climbing
/// turn to q1 and right turn to q3; Table 4.4's chords bisect the heading changes to 0.4 deg, so
/// one arc fits), each at the constant path angle that makes its altitude change.
fn airship_track(m: &Mission) -> missionc::ir::Track {
    use missionc::ir::{SegmentKind, TrackSegment};
    use missionc::span::Span;
    let Task::Waypoints(points) = &m.task else {
        panic!("a waypoint mission")
    };
    let mut from = m.base.config;
    let mut segments = Vec::new();
    for p in points {
        let to = p.config;
        let d = to.position_m - from.position_m;
        let chord = d.xy().norm();
        let turn = missionc::control::rclf::wrap_angle(to.heading_rad - from.heading_rad);
        let (kind, horizontal) = if turn.abs() < 1e-9 {
            (SegmentKind::Line, chord)
        } else {
            let bisector = from.heading_rad + 0.5 * turn;
            let off = missionc::control::rclf::wrap_angle(d.y.atan2(d.x) - bisector);
            assert!(
                off.abs() < 0.5f64.to_radians(),
                "chord off the bisector by {off}"
            );
            let radius = chord / (2.0 * (0.5 * turn).abs().sin());
            (SegmentKind::Turn, radius * turn.abs())
        };
        let gamma = d.z.atan2(horizontal);
        segments.push(TrackSegment {
            kind,
            path_angle_rad: gamma,
            heading_start_rad: from.heading_rad,
            heading_end_rad: from.heading_rad + turn,
            speed_mps: from.speed_mps,
            duration_s: horizontal / (from.speed_mps * gamma.cos()),
            span: Span::default(),
        });
        from = to;
    }
    missionc::ir::Track {
        initial: m.base.config,
        initial_span: Span::default(),
        initial_spans: Default::default(),
        segments,
    }
}

#[test]
fn airship_scenario() {
    use missionc::control::airship::AirshipReference;
    use missionc::control::synthesis::airship_law;
    use missionc::model::airship::State;
    use missionc::model::WindSample;
    let m = mission(include_str!("../../missions/airship.mission"));
    let track = airship_track(&m);
    let reference = TrackReference::new(&track);
    let law = airship_law(&m, (0.0, 0.0, 10.0)).expect("the heavy airship is stabilisable");
    let model = law.model;
    let calm = WindSample::calm();
    // The 9-state reference: the track's (position, gamma, chi, V) and the actuator states that
    // fly it (a trim at its rates: the steady turn's bank on the arcs).
    let airship_reference = |t: f64| {
        let r = reference.at(t);
        let s = r.state;
        let rates = Vector3::new(r.rates[0], r.rates[1], r.rates[2]);
        let (thrust, bank, attack) = model
            .trim_rates(s[3], s[4], s[5], &rates, &calm)
            .expect("the reference is flyable");
        let state = State::from([s[0], s[1], s[2], s[3], s[4], s[5], thrust, bank, attack]);
        let v = r.ground_velocity_mps;
        let rate = State::from([v.x, v.y, v.z, rates.x, rates.y, rates.z, 0.0, 0.0, 0.0]);
        AirshipReference { state, rate }
    };
    let q0 = m.base.config;
    let x0 = model
        .trim_state(
            &q0.position_m,
            q0.path_angle_rad,
            q0.heading_rad,
            q0.speed_mps,
            &calm,
        )
        .expect("q0 trims");
    let settings = Settings {
        start_s: 0.0,
        end_s: reference.duration_s(),
        control_period_s: 0.05,
        output_period_s: 0.5,
        method: Method::Rk4 { step_s: 0.05 },
    };
    let field = WindField::new(&m.wind);
    let mut trace = Trace::for_run(&settings);
    simulate(
        &model,
        &x0,
        &settings,
        |t: f64, x: &State| {
            let known = field.forecast_sample(t, &Vector3::new(x[0], x[1], x[2]));
            law.control(x, &airship_reference(t), &known).control
        },
        |t, p| field.truth_sample(t, p),
        &mut trace,
    )
    .expect("the flight completes");
    // Position error over the flight, and per segment.
    let starts: Vec<f64> = reference.segment_starts_s().collect();
    let mut worst = [0.0f64; 4];
    let mut worst_any = 0.0f64;
    for (t, x) in trace.t_s.iter().zip(&trace.x) {
        let r = reference.at(*t).state;
        let e = (Vector3::new(x[0], x[1], x[2]) - Vector3::new(r[0], r[1], r[2])).norm();
        let k = starts.partition_point(|s| s <= t).saturating_sub(1).min(3);
        worst[k] = worst[k].max(e);
        worst_any = worst_any.max(e);
        assert!(x.iter().all(|v| v.is_finite()));
    }
    // The way-configurations are passed: nearest approach to each.
    let Task::Waypoints(points) = &m.task else {
        unreachable!()
    };
    let nearest: Vec<f64> = points
        .iter()
        .map(|p| {
            trace
                .x
                .iter()
                .map(|x| (Vector3::new(x[0], x[1], x[2]) - p.config.position_m).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    eprintln!(
        "airship: largest position error {worst_any:.2} m (per segment {:.2?} m); nearest \
         approach to q1, q2, q3, qf {:.2?} m; {:.0} s",
        worst,
        nearest,
        reference.duration_s()
    );
    // Segments 1-3 (through G1, 7 m/s at 330 s) within 100 m of the reference. On segment 4,
    // G2 (12.2 m/s at 800 s) is stronger than the 10 m/s airship, whose thrust, bank and attack
    // move at 50 N/s, 5 deg/s and 2 deg/s: it is blown ahead by ~500 m and catches up before qf
    // (the Fixed frame, the thesis's, loses it: ~5 km behind at the end).
    for (k, e) in worst.iter().enumerate() {
        let bound = if k < 3 { 100.0 } else { 1000.0 };
        assert!(*e < bound, "segment {}: {e} m", k + 1);
    }
    assert!(nearest.iter().all(|d| *d < 20.0), "{nearest:?}");
}
