//! Whole-mission rules, once every item has been read: required items, unique names, the
//! thesis's structural conditions (strong accessibility, complete controllability in wind),
//! configurations within the limits, obstacles and endurance. Then the IR is assembled.

use super::error::CheckError;
use super::items::{LimitSpans, Parts};
use super::survey::{self, SurveyCount};
use super::values::{fmt_num, Reader};
use crate::ir::{
    Control, Interval, Limits, Mission, Node, SegmentKind, Task, Track, Vehicle, VehicleKind, Wind,
};
use crate::span::Span;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;

/// Standard gravity, m/s^2.
const G0: f64 = 9.80665;

/// The mission, when it could be assembled, and the count of every survey's points.
pub fn finish(r: &mut Reader<'_>, parts: Parts) -> (Option<Mission>, Vec<SurveyCount>) {
    let head = Span::new(parts.span.start, parts.span.start + "mission".len());
    required(r, &parts, head);
    task_kind(r, &parts, head);
    unique_names(r, &parts);
    let surveyed = {
        let vehicle = match &parts.vehicle {
            Some(Some(v)) => Some(&v.kind),
            _ => None,
        };
        let limits = match &parts.limits {
            Some(Some(l)) => Some(l),
            _ => None,
        };
        let cx = survey::Context {
            obstacles: &parts.obstacles,
            limits,
            limit_spans: &parts.limit_spans,
            vehicle,
            base_z_m: parts
                .base
                .iter()
                .flatten()
                .next()
                .map(|b| b.config.position_m.z),
        };
        survey::expand(r, &parts.surveys, &cx)
    };
    surveyed_names(r, &parts, &surveyed.nodes);
    let counts = surveyed.counts;
    let mission = rules_and_assembly(r, parts, surveyed.nodes, head);
    (mission, counts)
}

fn rules_and_assembly(
    r: &mut Reader<'_>,
    mut parts: Parts,
    mut surveyed: Vec<Node>,
    head: Span,
) -> Option<Mission> {
    check_wind_order(r, &parts.wind);
    let vehicle = parts.vehicle.clone().flatten();
    let mut limits = parts.limits.flatten();
    if let Some(limits) = &limits {
        accessibility(r, limits, &parts.limit_spans);
        within_limits(r, &parts, limits);
        controllability(r, &parts.wind, limits, &parts.limit_spans);
    }
    if let Some(Vehicle {
        kind: VehicleKind::Quadrotor(q),
        ..
    }) = &vehicle
    {
        let weight = q.mass_kg * G0;
        if q.thrust_n.max < weight {
            r.sink.push(CheckError::CannotHover {
                max_thrust_n: fmt_num(q.thrust_n.max),
                weight_n: fmt_num(weight),
                span: parts
                    .vehicle_spans
                    .thrust
                    .unwrap_or_else(|| parts.vehicle_span_or(head)),
                help: format!(
                    "raise the thrust limit above m*g = {} N, or lower the mass",
                    fmt_num(weight)
                ),
            });
        }
    }
    if let (
        Some(Vehicle {
            kind: VehicleKind::Quadrotor(q),
            name,
            ..
        }),
        Some(limits),
    ) = (&vehicle, &mut limits)
    {
        if q.thrust_n.max >= q.mass_kg * G0 {
            let wind_mps = strongest_wind_mps(&parts.wind);
            super::capability::quadrotor_limits(r, name, q, limits, &parts.limit_spans, wind_mps);
            within_speed_range(&mut parts, &mut surveyed, limits.speed_mps);
        }
    }
    if let (
        Some(Vehicle {
            kind: VehicleKind::Airship(a),
            name,
            ..
        }),
        Some(limits),
    ) = (&vehicle, &mut limits)
    {
        let operating = match &parts.control {
            Some(Some(c)) => c.operating_points.first().map(|o| o.speed_mps),
            _ => None,
        };
        super::capability::airship_limits(r, name, a, limits, &parts.limit_spans, operating);
        within_speed_range(&mut parts, &mut surveyed, limits.speed_mps);
    }
    if let (Some(asked), Some(flown)) = (parts.limits.as_ref().and_then(|l| l.as_ref()), &limits) {
        controllable_as_cut(r, &parts.wind, asked, flown, &parts.limit_spans);
    }
    clear_of_obstacles(r, &parts);
    if let (Some(vehicle), Some(limits)) = (&vehicle, &limits) {
        reachable(r, &parts, &surveyed, vehicle, limits);
    }
    assemble(parts, surveyed, vehicle, limits)
}

impl Parts {
    fn vehicle_span_or(&self, fallback: Span) -> Span {
        match &self.vehicle {
            Some(Some(v)) => Span::new(v.span.start, v.span.start + "vehicle".len()),
            _ => fallback,
        }
    }

    /// Every named node that could be read, base first.
    fn nodes(&self) -> impl Iterator<Item = (&'static str, &Node)> {
        let base = self.base.iter().flatten().map(|n| ("base", n));
        base.chain(self.inspect.iter().map(|n| ("inspection point", n)))
            .chain(self.waypoints.iter().map(|n| ("waypoint", n)))
    }
}

/// The base's and the points' speeds brought into `speed` (after a capability cut: the
/// airship's warning says so, docs/language.md for both kinds).
fn within_speed_range(parts: &mut Parts, surveyed: &mut [Node], speed: Interval) {
    let base = parts.base.iter_mut().flatten();
    for node in base
        .chain(parts.inspect.iter_mut())
        .chain(parts.waypoints.iter_mut())
        .chain(surveyed.iter_mut())
    {
        node.config.speed_mps = node.config.speed_mps.clamp(speed.min, speed.max);
    }
}

fn required(r: &mut Reader<'_>, parts: &Parts, head: Span) {
    let present = [
        (
            "vehicle",
            parts.vehicle.is_some(),
            "add `vehicle \"name\" quadrotor { ... }`",
        ),
        (
            "limits",
            parts.limits.is_some(),
            "add `limits { speed ..; turn_rate ..; accel .. }`",
        ),
        (
            "base",
            parts.base.is_some(),
            "add `base \"home\" at (0, 0, 0) m heading 0 deg speed 1 m/s`",
        ),
    ];
    for (item, seen, help) in present {
        if !seen {
            r.sink.push(CheckError::MissingItem {
                item: item.to_string(),
                container: "mission".to_string(),
                span: head,
                help: help.to_string(),
            });
        }
    }
}

fn task_kind(r: &mut Reader<'_>, parts: &Parts, head: Span) {
    let Some(&(first_kind, first)) = parts.task_kinds.first() else {
        r.sink.push(CheckError::MissingTask { span: head });
        return;
    };
    // Surveys make inspection points: one kind of task with `inspect`.
    fn family(k: &str) -> &str {
        if k == "survey" {
            "inspect"
        } else {
            k
        }
    }
    if let Some(&(second_kind, span)) = parts
        .task_kinds
        .iter()
        .find(|(k, _)| family(k) != family(first_kind))
    {
        r.sink.push(CheckError::MixedTask {
            first_kind: first_kind.to_string(),
            second_kind: second_kind.to_string(),
            span,
            first,
            help: "split the flight into two missions".to_string(),
        });
    }
}

fn unique_names(r: &mut Reader<'_>, parts: &Parts) {
    let mut seen: HashMap<&str, Span> = HashMap::new();
    let mut names: Vec<(&str, Span)> = parts
        .nodes()
        .map(|(_, n)| (n.name.as_str(), n.span))
        .collect();
    names.extend(
        parts
            .obstacles
            .items
            .iter()
            .map(|o| (o.name.as_str(), o.span)),
    );
    names.extend(parts.wind.gusts.iter().map(|g| (g.name.as_str(), g.span)));
    names.extend(parts.wind.venturi.iter().map(|v| (v.name.as_str(), v.span)));
    names.extend(parts.surveys.iter().map(|s| (s.name.as_str(), s.span)));
    names.sort_by_key(|(_, s)| s.start);
    for (name, span) in names {
        if let Some(first) = seen.get(name) {
            r.sink.push(CheckError::DuplicateName {
                name: name.to_string(),
                span,
                first: *first,
            });
        } else {
            seen.insert(name, span);
        }
    }
}

/// The generated points' names (`"survey/k"`) against every other name and each other: one
/// `duplicate_name` per survey, at its first clash.
fn surveyed_names(r: &mut Reader<'_>, parts: &Parts, surveyed: &[Node]) {
    let mut seen: HashMap<&str, Span> = parts
        .nodes()
        .map(|(_, n)| (n.name.as_str(), n.span))
        .chain(
            parts
                .obstacles
                .items
                .iter()
                .map(|o| (o.name.as_str(), o.span)),
        )
        .chain(parts.wind.gusts.iter().map(|g| (g.name.as_str(), g.span)))
        .chain(parts.wind.venturi.iter().map(|v| (v.name.as_str(), v.span)))
        .chain(parts.surveys.iter().map(|s| (s.name.as_str(), s.span)))
        .collect();
    let mut reported: Vec<Span> = Vec::new();
    for node in surveyed {
        match seen.get(node.name.as_str()) {
            Some(first) if !reported.contains(&node.span) => {
                r.sink.push(CheckError::DuplicateName {
                    name: node.name.clone(),
                    span: node.span,
                    first: *first,
                });
                reported.push(node.span);
            }
            Some(_) => {}
            None => {
                seen.insert(node.name.as_str(), node.span);
            }
        }
    }
}

// Equal `from` times are equal as written: both went through the same conversion.
#[allow(clippy::float_cmp)]
fn check_wind_order(r: &mut Reader<'_>, wind: &Wind) {
    for pair in wind.steady.windows(2) {
        let (prev, next) = (&pair[0], &pair[1]);
        if next.from_s < prev.from_s {
            r.sink.push(CheckError::WindOutOfOrder {
                from_s: fmt_num(next.from_s),
                previous_s: fmt_num(prev.from_s),
                span: next.span,
                previous: prev.span,
            });
        } else if next.from_s == prev.from_s {
            r.sink.push(CheckError::WindOverlap {
                from_s: fmt_num(next.from_s),
                span: next.span,
                previous: prev.span,
            });
        }
    }
}

/// Thesis chapter 2 (abstract): the kinematic vehicle is strongly accessible only if V > 0
/// and |gamma| < pi/2.
fn accessibility(r: &mut Reader<'_>, limits: &Limits, spans: &LimitSpans) {
    if limits.speed_mps.min <= 0.0 {
        r.sink.push(CheckError::NotAccessible {
            reason: format!("the speed lower bound is {} m/s", fmt_num(limits.speed_mps.min)),
            span: spans.speed,
            label: "the speed must stay above 0".to_string(),
            help: "a kinematic vehicle is strongly accessible only with a positive minimum airspeed: raise the lower bound (e.g. 0.1 m/s)".to_string(),
        });
    }
    if let Some(v) = &limits.vertical {
        if v.path_angle_rad.min <= -FRAC_PI_2 || v.path_angle_rad.max >= FRAC_PI_2 {
            r.sink.push(CheckError::NotAccessible {
                reason: format!(
                    "the path-angle bounds {} deg .. {} deg reach ±90 deg",
                    fmt_num(v.path_angle_rad.min.to_degrees()),
                    fmt_num(v.path_angle_rad.max.to_degrees())
                ),
                span: spans.path_angle.unwrap_or(limits.span),
                label: "must stay strictly inside -90 deg .. 90 deg".to_string(),
                help: "narrow the path-angle range, e.g. -45 deg .. 45 deg".to_string(),
            });
        }
    }
}

fn outside(
    r: &mut Reader<'_>,
    what: String,
    value: String,
    limit: String,
    span: Span,
    limit_span: Option<Span>,
) {
    r.sink.push(CheckError::OutsideLimits {
        what,
        value,
        limit,
        span,
        limit_span,
        help: "change the value or widen the limit in the `limits` block".to_string(),
    });
}

fn deg(x: f64) -> String {
    format!("{} deg", fmt_num(x.to_degrees()))
}

/// Speed and path angle of one configuration against the limits.
/// `who` names the configuration in messages; it is only built when there is a problem.
/// `at` is where the speed and the path angle were written.
fn check_config(
    r: &mut Reader<'_>,
    limits: &Limits,
    spans: &LimitSpans,
    who: &dyn Fn() -> String,
    gamma: f64,
    speed: f64,
    at: (Span, Span),
) {
    let (speed_span, gamma_span) = at;
    let speed_ok = limits.speed_mps.contains(speed);
    let gamma_ok = match &limits.vertical {
        Some(v) => v.path_angle_rad.contains(gamma),
        None => gamma == 0.0,
    };
    if speed_ok && gamma_ok {
        return;
    }
    let who = who();
    if !speed_ok {
        let l = limits.speed_mps;
        outside(
            r,
            format!("the speed of {who}"),
            format!("{} m/s", fmt_num(speed)),
            format!("{} m/s .. {} m/s", fmt_num(l.min), fmt_num(l.max)),
            speed_span,
            Some(spans.speed),
        );
    }
    match &limits.vertical {
        Some(v) if !v.path_angle_rad.contains(gamma) => {
            let l = v.path_angle_rad;
            outside(r, format!("the path angle of {who}"), deg(gamma), format!("{} .. {}", deg(l.min), deg(l.max)), gamma_span, spans.path_angle);
        }
        None if gamma != 0.0 => r.sink.push(CheckError::NotPlanar {
            what: format!("{who} has a path angle of {}", deg(gamma)),
            span: gamma_span,
            label: "path angle must be 0".to_string(),
            help: "the limits give no `path_angle`, so the mission is flown at fixed altitude: remove the path angle, or add `path_angle` and `climb_rate` limits".to_string(),
        }),
        _ => {}
    }
}

// A planar mission flies at the base's altitude exactly, as written.
#[allow(clippy::float_cmp)]
fn within_limits(r: &mut Reader<'_>, parts: &Parts, limits: &Limits) {
    let spans = &parts.limit_spans;
    let base_z = parts
        .base
        .iter()
        .flatten()
        .next()
        .map(|b| b.config.position_m.z);
    for (kind, node) in parts.nodes() {
        let who = || format!("{kind} \"{}\"", node.name);
        let c = &node.config;
        let at = (node.spans.speed, node.spans.path_angle.unwrap_or(node.span));
        check_config(r, limits, spans, &who, c.path_angle_rad, c.speed_mps, at);
        if let (None, Some(z)) = (&limits.vertical, base_z) {
            if c.position_m.z != z {
                let who = who();
                r.sink.push(CheckError::NotPlanar {
                    what: format!("{who} is at altitude {} m, the base at {} m", fmt_num(c.position_m.z), fmt_num(z)),
                    span: node.spans.position,
                    label: "different altitude".to_string(),
                    help: "a planar mission (no `path_angle` limit) flies at the base's altitude: give every point the same z, or add `path_angle` and `climb_rate` limits".to_string(),
                });
            }
        }
    }
    if let Some(Some(track)) = &parts.track {
        track_limits(r, limits, spans, track);
        if let (None, Some(z)) = (&limits.vertical, base_z) {
            if track.initial.position_m.z != z {
                r.sink.push(CheckError::NotPlanar {
                    what: format!("the track starts at altitude {} m, the base at {} m", fmt_num(track.initial.position_m.z), fmt_num(z)),
                    span: track.initial_spans.position,
                    label: "different altitude".to_string(),
                    help: "a planar mission (no `path_angle` limit) flies at the base's altitude: start the track there, or add `path_angle` and `climb_rate` limits".to_string(),
                });
            }
        }
    }
    if let Some(Some(control)) = &parts.control {
        for (i, op) in control.operating_points.iter().enumerate() {
            let who = || format!("operating point {}", i + 1);
            check_config(
                r,
                limits,
                spans,
                &who,
                op.path_angle_rad,
                op.speed_mps,
                (op.span, op.span),
            );
        }
    }
}

fn track_limits(r: &mut Reader<'_>, limits: &Limits, spans: &LimitSpans, track: &Track) {
    let c = &track.initial;
    let at = (
        track.initial_spans.speed,
        track.initial_spans.path_angle.unwrap_or(track.initial_span),
    );
    check_config(
        r,
        limits,
        spans,
        &|| "the track's initial configuration".to_string(),
        c.path_angle_rad,
        c.speed_mps,
        at,
    );
    for (i, s) in track.segments.iter().enumerate() {
        let who = || format!("track segment {}", i + 1);
        check_config(
            r,
            limits,
            spans,
            &who,
            s.path_angle_rad,
            s.speed_mps,
            (s.span, s.span),
        );
        if s.kind == SegmentKind::Turn {
            let rate = (s.heading_end_rad - s.heading_start_rad) / s.duration_s;
            if !limits.turn_rate_radps.contains(rate) {
                let l = limits.turn_rate_radps;
                outside(
                    r,
                    format!("the turn rate of {}", who()),
                    format!("{}/s", deg(rate)),
                    format!("{}/s .. {}/s", deg(l.min), deg(l.max)),
                    s.span,
                    Some(spans.turn_rate),
                );
            }
        }
    }
}

/// The largest Venturi factor a wind can be multiplied by (1 outside every region).
fn max_factor(wind: &Wind) -> (f64, Option<&str>) {
    wind.venturi
        .iter()
        .filter(|v| v.factor > 1.0)
        .max_by(|a, b| a.factor.total_cmp(&b.factor))
        .map_or((1.0, None), |v| (v.factor, Some(v.name.as_str())))
}

/// ` with the Venturi factor F of "NAME"` for the largest factor, or nothing: where a wind
/// diagnostic's speed comes from.
fn venturi_note(wind: &Wind) -> String {
    match max_factor(wind) {
        (factor, Some(name)) => {
            format!(" with the Venturi factor {} of \"{name}\"", fmt_num(factor))
        }
        (_, None) => String::new(),
    }
}

/// The strongest steady forecast wind, the largest Venturi factor applied (as
/// [`controllability`] takes it), m/s.
fn strongest_wind_mps(wind: &Wind) -> f64 {
    let (factor, _) = max_factor(wind);
    wind.steady
        .iter()
        .map(|s| s.velocity_mps.norm() * factor)
        .fold(0.0, f64::max)
}

/// [`controllability`] again when a capability cut lowered the top speed (`flown` against the
/// `asked` limits) below the forecast wind that the asked speed was above: the cut keeps a
/// quadrotor's speed above the wind where its tilt allows (`capability`), so this is the case
/// it could not, or an airship's.
fn controllable_as_cut(
    r: &mut Reader<'_>,
    wind: &Wind,
    asked: &Limits,
    flown: &Limits,
    spans: &LimitSpans,
) {
    let w = strongest_wind_mps(wind);
    let (vmax, asked_max) = (flown.speed_mps.max, asked.speed_mps.max);
    if vmax >= asked_max || w >= asked_max || w < vmax {
        return;
    }
    let (factor, _) = max_factor(wind);
    let Some(s) = wind
        .steady
        .iter()
        .find(|s| s.velocity_mps.norm() * factor >= vmax)
    else {
        return;
    };
    r.sink.push(CheckError::WindExceedsSpeed {
        wind_mps: fmt_num(w),
        max_mps: fmt_num(vmax),
        span: s.span,
        where_: venturi_note(wind),
        limit_span: spans.speed,
        help: format!(
            "the limits' {} m/s is more than the vehicle can fly (mission::limits_beyond_vehicle): it flies at most {} m/s, which this wind exceeds; fly in less wind, or a vehicle with more thrust",
            fmt_num(asked_max),
            fmt_num(vmax)
        ),
    });
}

/// Thesis chapter 2 (abstract): complete controllability needs the wind speed strictly below
/// the vehicle's speed. Forecast wind is an error; a gust (unknown to the planner) a warning.
fn controllability(r: &mut Reader<'_>, wind: &Wind, limits: &Limits, spans: &LimitSpans) {
    let vmax = limits.speed_mps.max;
    let (factor, _) = max_factor(wind);
    let where_ = venturi_note(wind);
    for s in &wind.steady {
        let w = s.velocity_mps.norm() * factor;
        if w >= vmax {
            r.sink.push(CheckError::WindExceedsSpeed {
                wind_mps: fmt_num(w),
                max_mps: fmt_num(vmax),
                span: s.span,
                where_: where_.clone(),
                limit_span: spans.speed,
                help: "a vehicle is completely controllable only in wind slower than itself: raise the maximum speed or do not fly in this wind".to_string(),
            });
        }
    }
    for g in &wind.gusts {
        let (start, end) = (g.start_s, g.start_s + g.duration_s);
        // The steady segments active at some time of the gust window.
        let mut active: Vec<Vector3<f64>> = Vec::new();
        for (i, s) in wind.steady.iter().enumerate() {
            let until = wind.steady.get(i + 1).map_or(f64::INFINITY, |n| n.from_s);
            if s.from_s < end && until > start {
                active.push(s.velocity_mps);
            }
        }
        if wind.steady.first().is_none_or(|s| s.from_s > start) {
            active.push(Vector3::zeros());
        }
        let w = active
            .iter()
            .map(|s| (s + g.peak_mps).norm() * factor)
            .fold(0.0, f64::max);
        if w >= vmax {
            r.sink.push(CheckError::GustExceedsSpeed {
                gust: g.name.clone(),
                wind_mps: fmt_num(w),
                max_mps: fmt_num(vmax),
                from_s: fmt_num(start),
                to_s: fmt_num(end),
                span: g.span,
                help: "the vehicle may be blown off its reference while the gust lasts; the simulator will show how far".to_string(),
            });
        }
    }
}

fn clear_of_obstacles(r: &mut Reader<'_>, parts: &Parts) {
    let clearance = parts.obstacles.clearance_m;
    let initial = match &parts.track {
        Some(Some(track)) => Some((None, track.initial.position_m, track.initial_spans.position)),
        _ => None,
    };
    let points = parts
        .nodes()
        .map(|(kind, n)| {
            (
                Some((kind, n.name.as_str())),
                n.config.position_m,
                n.spans.position,
            )
        })
        .chain(initial);
    for (who, p, span) in points {
        for o in &parts.obstacles.items {
            let d = o.shape.distance(&p);
            if d < clearance || d == 0.0 {
                r.sink.push(CheckError::PointInObstacle {
                    point: match who {
                        Some((kind, name)) => format!("{kind} \"{name}\""),
                        None => "the track's initial position".to_string(),
                    },
                    relation: if d == 0.0 {
                        format!("inside obstacle \"{}\"", o.name)
                    } else {
                        format!(
                            "{} m from obstacle \"{}\", closer than the clearance of {} m",
                            fmt_num(d),
                            o.name,
                            fmt_num(clearance)
                        )
                    },
                    span,
                    obstacle_span: o.span,
                    help: "move the point away from the obstacle, or lower the clearance"
                        .to_string(),
                });
            }
        }
    }
}

/// The reserve must leave flight time (`reserve_exceeds_endurance`); then a lower bound of the
/// out-and-back flight time to each inspection point, plus its dwell, against the endurance
/// less the reserve. Outbound and back each take at least
/// max(d / (V_max + W_max), |dz| / (V_max sin(gamma_max) + W_max)), where W_max is the
/// strongest forecast wind times the largest Venturi factor (wind can only help up to that).
fn reachable(
    r: &mut Reader<'_>,
    parts: &Parts,
    surveyed: &[Node],
    vehicle: &Vehicle,
    limits: &Limits,
) {
    let Some(endurance) = vehicle.endurance_s else {
        return;
    };
    if vehicle.reserve_s >= endurance {
        r.sink.push(CheckError::ReserveExceedsEndurance {
            reserve_s: fmt_num(vehicle.reserve_s),
            endurance_s: fmt_num(endurance),
            span: parts.vehicle_spans.reserve.unwrap_or(vehicle.span),
            endurance_span: parts.vehicle_spans.endurance.unwrap_or(vehicle.span),
        });
        return;
    }
    // Every tour keeps the reserve.
    let full_endurance = endurance;
    let Some(endurance) = vehicle.tour_budget_s() else {
        return;
    };
    let Some(Some(base)) = &parts.base else {
        return;
    };
    let (factor, _) = max_factor(&parts.wind);
    let wmax = parts
        .wind
        .steady
        .iter()
        .map(|s| s.velocity_mps.norm())
        .fold(0.0, f64::max)
        * factor;
    let ground = limits.speed_mps.max + wmax;
    let climb = match &limits.vertical {
        Some(v) => limits.speed_mps.max * v.path_angle_rad.max_abs().sin() + wmax,
        None => f64::INFINITY,
    };
    let bound = |p: &Node| {
        let delta = p.config.position_m - base.config.position_m;
        let one_way = (delta.norm() / ground).max(delta.z.abs() / climb);
        2.0 * one_way + p.dwell_s
    };
    // A survey's points are reported once, at the first one out of reach, with their count.
    let mut reported: Vec<Span> = Vec::new();
    let written = parts.inspect.iter().map(|p| (p, false));
    for (p, of_survey) in written.chain(surveyed.iter().map(|p| (p, true))) {
        if of_survey && reported.contains(&p.span) {
            continue;
        }
        let point_bound = bound(p);
        if point_bound > endurance {
            let help = if of_survey {
                reported.push(p.span);
                let out = surveyed
                    .iter()
                    .filter(|q| q.span == p.span && bound(q) > endurance)
                    .count();
                format!("{out} points of this survey are out of reach: move the base closer, shorten the dwell, or use a vehicle with more endurance")
            } else {
                "move the base closer, shorten the dwell, or use a vehicle with more endurance"
                    .to_string()
            };
            r.sink.push(CheckError::UnreachablePoint {
                point: p.name.clone(),
                bound_s: fmt_num(point_bound),
                endurance_s: if vehicle.reserve_s > 0.0 {
                    format!(
                        "{} (less the reserve of {} s)",
                        fmt_num(full_endurance),
                        fmt_num(vehicle.reserve_s)
                    )
                } else {
                    fmt_num(endurance)
                },
                span: p.span,
                endurance_span: parts.vehicle_spans.endurance.unwrap_or(vehicle.span),
                help,
            });
        }
    }
}

fn assemble(
    parts: Parts,
    surveyed: Vec<Node>,
    vehicle: Option<Vehicle>,
    limits: Option<Limits>,
) -> Option<Mission> {
    let vehicle = vehicle?;
    let limits = limits?;
    let base = parts.base.flatten()?;
    let task = match parts.task_kinds.first()?.0 {
        "inspect" | "survey" => {
            // In the order written: a survey's points where the survey is (a stable sort
            // keeps each survey's own order).
            let mut points = parts.inspect;
            points.extend(surveyed);
            points.sort_by_key(|p| p.span.start);
            Task::Inspect(points)
        }
        "waypoint" => Task::Waypoints(parts.waypoints),
        _ => Task::Track(parts.track.flatten()?),
    };
    let control: Control = match parts.control {
        Some(c) => c?,
        None => super::control::default_control(&vehicle.kind),
    };
    Some(Mission {
        name: parts.name,
        span: parts.span,
        origin: parts.origin,
        vehicle,
        limits,
        wind: parts.wind,
        obstacles: parts.obstacles,
        base,
        task,
        supervision: parts.supervision,
        planner: parts.planner,
        control,
    })
}
