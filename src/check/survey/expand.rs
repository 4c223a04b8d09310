//! Surveys to inspection points, once every item is read: the obstacle is resolved, the
//! layout counted (at most [`MAX_POINTS`]) and generated, and the mission's rules applied to
//! the survey as a whole, one diagnostic per survey rather than one per point:
//!
//! * the standoff must be at least the clearance (`out_of_domain`): the points are then clear
//!   of their own surface by construction;
//! * a point closer than the clearance to another obstacle (or inside it) is left out, and the
//!   survey warns with the count (`survey_points_dropped`): a ring that meets the deck, a soffit
//!   grid around a pier. A survey left with no point is an error (`empty_survey`);
//! * the points' speed (the survey's `speed`, or the `speed` limit's minimum) is within the
//!   limits (`outside_limits`); in a planar mission every point must be at the base's altitude
//!   (`not_planar`);
//! * a hovering vehicle looks at the surface (`Station::facing_rad`); a vehicle that cannot
//!   hover flies through each point along the ring or row (`Station::along_rad`).
//!
//! Names and the endurance bound are checked with the other points by `rules.rs`.

use super::{cylinder, face, Survey, MAX_POINTS};
use crate::check::error::CheckError;
use crate::check::items::LimitSpans;
use crate::check::values::{fmt_num, Reader};
use crate::ir::{
    ConfigSpans, Configuration, Limits, Node, Obstacle, Obstacles, Shape, VehicleKind,
};
use crate::span::Span;

/// Positions farther than this from the origin are refused, as for written points.
const MAX_COORDINATE_M: f64 = 1e7;

/// What one survey made, for the language server's hover.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SurveyCount {
    /// The survey statement.
    pub span: Span,
    /// The points it made (after those too close to other obstacles were left out).
    pub points: usize,
    /// The points left out.
    pub dropped: usize,
}

/// Every survey's points, in the order written, and the counts.
#[derive(Debug, Clone, Default)]
pub struct Expanded {
    pub nodes: Vec<Node>,
    pub counts: Vec<SurveyCount>,
}

/// What the surveys need of the rest of the mission.
pub struct Context<'a> {
    pub obstacles: &'a Obstacles,
    pub limits: Option<&'a Limits>,
    pub limit_spans: &'a LimitSpans,
    pub vehicle: Option<&'a VehicleKind>,
    /// The base's altitude, for planar missions.
    pub base_z_m: Option<f64>,
}

pub fn expand(r: &mut Reader<'_>, surveys: &[super::Survey], cx: &Context<'_>) -> Expanded {
    let mut out = Expanded::default();
    for survey in surveys {
        let Some(obstacle) = resolve(r, survey, cx.obstacles) else {
            continue;
        };
        let Some(stations) = layout(r, survey, obstacle, cx) else {
            continue;
        };
        let total = stations.len();
        let kept = keep_clear(r, survey, obstacle, stations, cx.obstacles);
        out.counts.push(SurveyCount {
            span: survey.span,
            points: kept.len(),
            dropped: total - kept.len(),
        });
        if kept.is_empty() || !within_limits(r, survey, &kept, cx) {
            continue;
        }
        let hovers = matches!(cx.vehicle, Some(VehicleKind::Quadrotor(_)));
        let speed = survey
            .speed_mps
            .map(|(v, _)| v)
            .or(cx.limits.map(|l| l.speed_mps.min))
            .unwrap_or(0.0);
        let speed_span = survey.speed_mps.map_or(survey.span, |(_, s)| s);
        for (k, s) in kept.iter().enumerate() {
            out.nodes.push(Node {
                name: format!("{}/{}", survey.name, k + 1),
                config: Configuration {
                    position_m: s.position_m,
                    path_angle_rad: 0.0,
                    heading_rad: if hovers { s.facing_rad } else { s.along_rad },
                    speed_mps: speed,
                },
                dwell_s: survey.dwell_s,
                span: survey.span,
                spans: ConfigSpans {
                    position: survey.span,
                    path_angle: None,
                    speed: speed_span,
                },
            });
        }
    }
    out
}

/// The obstacle `of` names.
fn resolve<'o>(
    r: &mut Reader<'_>,
    survey: &Survey,
    obstacles: &'o Obstacles,
) -> Option<&'o Obstacle> {
    let (name, span) = &survey.target;
    if let Some(o) = obstacles.items.iter().find(|o| &o.name == name) {
        return Some(o);
    }
    let names = obstacles.items.iter().map(|o| o.name.as_str());
    let help = match crate::suggest::closest(name, names) {
        Some(s) => format!("did you mean \"{s}\"?"),
        None if obstacles.items.is_empty() => {
            "the mission has no obstacles: a survey covers a `box` or `cylinder` of `obstacles`"
                .to_string()
        }
        None => format!(
            "the obstacles are {}",
            obstacles
                .items
                .iter()
                .map(|o| format!("\"{}\"", o.name))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    r.sink.push(CheckError::UnknownObstacle {
        name: name.clone(),
        span: *span,
        help,
    });
    None
}

fn not_for(r: &mut Reader<'_>, field: &str, kind: &str, owners: &str, span: Span, help: &str) {
    r.sink.push(CheckError::FieldNotForKind {
        field: field.to_string(),
        kind: kind.to_string(),
        owners: owners.to_string(),
        span,
        help: help.to_string(),
    });
}

fn empty(r: &mut Reader<'_>, survey: &Survey, why: String, help: &str) {
    r.sink.push(CheckError::EmptySurvey {
        survey: survey.name.clone(),
        why,
        span: survey.span,
        help: help.to_string(),
    });
}

/// The points of a layout, given its two counts.
type Generate = Box<dyn Fn((usize, usize)) -> Vec<super::Station>>;

/// The generated points before the obstacle rules, or `None` with a diagnostic.
fn layout(
    r: &mut Reader<'_>,
    survey: &Survey,
    obstacle: &Obstacle,
    cx: &Context<'_>,
) -> Option<Vec<super::Station>> {
    let (standoff, standoff_span) = survey.standoff_m;
    let clearance = cx.obstacles.clearance_m;
    if standoff < clearance {
        r.sink.push(CheckError::OutOfDomain {
            field: "standoff".to_string(),
            requirement: format!("at least the clearance of {} m", fmt_num(clearance)),
            value: r.text(standoff_span),
            span: standoff_span,
            help: "the points would be closer to the surface they survey than the clearance every point keeps: raise the standoff or lower the clearance".to_string(),
        });
        return None;
    }
    let spacing = survey.spacing.metres(standoff);
    let (counts, stations): ((f64, f64), Generate) = match obstacle.shape {
        Shape::Cylinder {
            center_m,
            radius_m,
            z_min_m,
            z_max_m,
        } => {
            let mut ok = true;
            if let Some((_, span)) = survey.face {
                not_for(
                    r,
                    "face",
                    "a survey of a cylinder",
                    "surveys of a box",
                    span,
                    "a cylinder is surveyed in rings all round: remove `face`",
                );
                ok = false;
            }
            if let Some((_, span)) = survey.region {
                not_for(
                    r,
                    "box",
                    "a survey of a cylinder",
                    "surveys of a box face",
                    span,
                    "restrict a cylinder's survey with `height z0 .. z1`",
                );
                ok = false;
            }
            if !ok {
                return None;
            }
            let band = match survey.height_m {
                Some((low, high, _)) => (low.max(z_min_m), high.min(z_max_m)),
                None => (z_min_m, z_max_m),
            };
            if band.0 >= band.1 {
                empty(
                    r,
                    survey,
                    format!(
                        "its height band misses \"{}\", which spans z = {} m .. {} m",
                        obstacle.name,
                        fmt_num(z_min_m),
                        fmt_num(z_max_m)
                    ),
                    "give a `height` range that meets the cylinder",
                );
                return None;
            }
            let counts = cylinder::layout(radius_m, band, spacing);
            (
                counts,
                Box::new(move |n| cylinder::stations(center_m, radius_m, band, standoff, n)),
            )
        }
        Shape::Box(b) => {
            if let Some((_, _, span)) = survey.height_m {
                not_for(
                    r,
                    "height",
                    "a survey of a box face",
                    "surveys of a cylinder",
                    span,
                    "restrict a face with `in box (x, y, z) m .. (x, y, z) m`",
                );
                return None;
            }
            let Some((face_kind, _)) = survey.face else {
                r.sink.push(CheckError::MissingField {
                        item: "survey".to_string(),
                        field: "face".to_string(),
                        span: survey.target.1,
                        help: format!(
                            "\"{}\" is a box: name the face to survey, e.g. `face bottom` (a soffit) or `face south`",
                            obstacle.name
                        ),
                    });
                return None;
            };
            let region = survey.region.map(|(a, _)| a);
            let Some(rect) = face::rectangle(&b, face_kind, region.as_ref()) else {
                empty(
                    r,
                    survey,
                    format!(
                        "its `in box` region leaves nothing of the face of \"{}\"",
                        obstacle.name
                    ),
                    "give a region that overlaps the face",
                );
                return None;
            };
            let counts = face::layout(rect, spacing);
            (
                counts,
                Box::new(move |n| face::stations(&b, face_kind, rect, standoff, n)),
            )
        }
    };
    let total = counts.0 * counts.1;
    if total.is_nan() || total > MAX_POINTS as f64 {
        let span = survey.spacing.span();
        r.sink.push(CheckError::OutOfDomain {
            field: match survey.spacing {
                super::Spacing::Given { .. } => "spacing".to_string(),
                super::Spacing::Camera { .. } => "fov".to_string(),
            },
            requirement: format!("coarse enough for at most {MAX_POINTS} points"),
            value: r.text(span),
            span,
            help: format!(
                "a spacing of {} m on this surface makes {} points: widen it, or survey a smaller part",
                fmt_num(spacing),
                fmt_num(total)
            ),
        });
        return None;
    }
    let stations = stations((counts.0 as usize, counts.1 as usize));
    if stations.iter().any(|s| {
        s.position_m
            .iter()
            .any(|x| !x.is_finite() || x.abs() > MAX_COORDINATE_M)
    }) {
        r.sink.push(CheckError::OutOfDomain {
            field: "standoff".to_string(),
            requirement: "such that every point is within 10,000 km of the origin".to_string(),
            value: r.text(standoff_span),
            span: standoff_span,
            help: "positions are in the mission's local east-north-up frame, in metres from its origin".to_string(),
        });
        return None;
    }
    Some(stations)
}

/// The stations clear of every other obstacle (module doc); warns about the others.
fn keep_clear(
    r: &mut Reader<'_>,
    survey: &Survey,
    own: &Obstacle,
    stations: Vec<super::Station>,
    obstacles: &Obstacles,
) -> Vec<super::Station> {
    let clearance = obstacles.clearance_m;
    let others: Vec<&Obstacle> = obstacles
        .items
        .iter()
        .filter(|o| o.name != own.name)
        .collect();
    let total = stations.len();
    // How many points each obstacle took, by index in `others`.
    let mut hits = vec![0usize; others.len()];
    let kept: Vec<super::Station> = stations
        .into_iter()
        .filter(|s| {
            let hit = others.iter().position(|o| {
                let d = o.shape.distance(&s.position_m);
                d < clearance || d == 0.0
            });
            if let Some(i) = hit {
                hits[i] += 1;
            }
            hit.is_none()
        })
        .collect();
    let dropped = total - kept.len();
    if dropped == 0 {
        return kept;
    }
    let culprits: Vec<(usize, &Obstacle)> = hits
        .iter()
        .copied()
        .zip(others.iter().copied())
        .filter(|(n, _)| *n > 0)
        .collect();
    let names = culprits
        .iter()
        .map(|(_, o)| format!("\"{}\"", o.name))
        .collect::<Vec<_>>()
        .join(", ");
    let first = culprits.first().map_or(own.span, |(_, o)| o.span);
    let obstacle_words = if culprits.len() == 1 {
        "obstacle"
    } else {
        "obstacles"
    };
    if kept.is_empty() {
        empty(
            r,
            survey,
            format!(
                "all its {total} points are closer than the clearance of {} m to {obstacle_words} {names}",
                fmt_num(clearance)
            ),
            "move the survey clear of the other obstacles (a larger standoff, another face or height band), or lower the clearance",
        );
        return kept;
    }
    r.sink.push(CheckError::SurveyPointsDropped {
        survey: survey.name.clone(),
        dropped,
        total,
        relation: format!(
            "closer than the clearance of {} m to {obstacle_words} {names}",
            fmt_num(clearance)
        ),
        span: survey.span,
        obstacle_span: first,
        help: "they are left out of the mission; restrict the survey to silence this (`height z0 .. z1` around a cylinder, `in box ...` on a face)".to_string(),
    });
    kept
}

/// The points' speed against the limits, and the base's altitude in a planar mission. The
/// points all share the survey's speed and a zero path angle: one check for the survey.
#[allow(clippy::float_cmp)] // A planar mission flies at the base's altitude exactly.
fn within_limits(
    r: &mut Reader<'_>,
    survey: &Survey,
    kept: &[super::Station],
    cx: &Context<'_>,
) -> bool {
    let Some(limits) = cx.limits else {
        return true;
    };
    let mut ok = true;
    if let Some((v, span)) = survey.speed_mps {
        if !limits.speed_mps.contains(v) {
            let l = limits.speed_mps;
            r.sink.push(CheckError::OutsideLimits {
                what: format!("the speed of the points of survey \"{}\"", survey.name),
                value: format!("{} m/s", fmt_num(v)),
                limit: format!("{} m/s .. {} m/s", fmt_num(l.min), fmt_num(l.max)),
                span,
                limit_span: Some(cx.limit_spans.speed),
                help: "change the value or widen the limit in the `limits` block".to_string(),
            });
            ok = false;
        }
    }
    if let (None, Some(z)) = (&limits.vertical, cx.base_z_m) {
        let off = kept.iter().filter(|s| s.position_m.z != z).count();
        if off > 0 {
            r.sink.push(CheckError::NotPlanar {
                what: format!(
                    "{off} of the {} points of survey \"{}\" are not at the base's altitude {} m",
                    kept.len(),
                    survey.name,
                    fmt_num(z)
                ),
                span: survey.span,
                label: "points at other altitudes".to_string(),
                help: "a survey covers a surface at several heights: add `path_angle` and `climb_rate` limits to make the mission 3D".to_string(),
            });
            ok = false;
        }
    }
    ok
}

#[cfg(test)]
mod tests {
    use crate::check::tests::codes;
    use crate::ir::{Mission, Task};
    use std::f64::consts::{FRAC_PI_2, TAU};

    const BRIDGE: &str = include_str!("../../../missions/bridge-survey.mission");

    /// The bridge survey with its three surveys replaced by `surveys`.
    fn with(surveys: &str) -> String {
        let start = BRIDGE
            .find("  survey \"P1 rings\"")
            .expect("the first survey");
        let end = BRIDGE.find("\n\n  planner").expect("the planner");
        format!("{}{surveys}{}", &BRIDGE[..start], &BRIDGE[end..])
    }

    fn points(src: &str) -> Vec<crate::ir::Node> {
        let outcome = crate::check_source(src);
        match outcome.mission {
            Some(Mission {
                task: Task::Inspect(p),
                ..
            }) => p,
            _ => panic!(
                "expected an inspection mission, got {:#?}",
                outcome.problems
            ),
        }
    }

    fn angle_gap(a: f64, b: f64) -> f64 {
        let d = (a - b).rem_euclid(TAU);
        d.min(TAU - d)
    }

    #[test]
    fn the_example_makes_its_closed_form_counts_in_source_order() {
        let p = points(BRIDGE);
        // 4 x 4 per pier (module doc of the mission), 12 x 3 under the soffit.
        assert_eq!(p.len(), 16 + 16 + 36);
        assert_eq!(p[0].name, "P1 rings/1");
        assert_eq!(p[16].name, "P2 rings/1");
        assert_eq!(p[32].name, "span 1 soffit/1");
        assert_eq!(p[67].name, "span 1 soffit/36");
        for n in &p {
            assert!((n.dwell_s - 10.0).abs() < 1e-12);
            // The default speed is the limit's minimum.
            assert!((n.config.speed_mps - 0.2).abs() < 1e-12);
        }
    }

    #[test]
    fn a_quadrotor_looks_at_the_axis_and_a_point_mass_flies_round_it() {
        let p = points(BRIDGE);
        for n in p.iter().filter(|n| n.name.starts_with("P2 rings/")) {
            let to_axis = nalgebra::Vector2::new(120.0, 0.0) - n.config.position_m.xy();
            assert!((to_axis.norm() - 6.5).abs() < 1e-9);
            let bearing = to_axis.y.atan2(to_axis.x);
            assert!(
                angle_gap(n.config.heading_rad, bearing) < 1e-9,
                "{}",
                n.name
            );
        }
        let point_mass = with(
            "  survey \"P2 rings\" of \"pier P2\" height 0 m .. 16 m standoff 4 m spacing 4 m speed 1 m/s",
        )
        .replace(
            "vehicle \"quad-x8\" quadrotor {\n    mass       2.4 kg\n    inertia    (0.03, 0.03, 0.05) kg*m^2\n    arm        0.3 m\n    thrust     0 N .. 50 N\n",
            "vehicle \"quad-x8\" point_mass {\n",
        );
        for n in points(&point_mass) {
            let outward = n.config.position_m.xy() - nalgebra::Vector2::new(120.0, 0.0);
            // Flying counter-clockwise: the heading is the outward bearing plus 90 deg.
            let tangent = outward.y.atan2(outward.x) + FRAC_PI_2;
            assert!(
                angle_gap(n.config.heading_rad, tangent) < 1e-9,
                "{}",
                n.name
            );
            assert!((n.config.speed_mps - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn the_camera_gives_the_spacing_and_side_faces_are_faced() {
        // fov 90 deg, overlap 0.5, standoff 4 m: s = 2 * 4 * 1 * 0.5 = 4 m. The south face of
        // the deck is 240 m x 3 m: 60 columns by 1 row, at y = -10 m, looking north.
        let p = points(&with(
            "  survey \"south\" of \"deck\" face south standoff 4 m fov 90 deg overlap 0.5",
        ));
        assert_eq!(p.len(), 60);
        for n in &p {
            assert!((n.config.position_m.y + 10.0).abs() < 1e-9);
            assert!((n.config.position_m.z - 21.5).abs() < 1e-9);
            assert!(angle_gap(n.config.heading_rad, FRAC_PI_2) < 1e-12);
        }
        assert!((p[1].config.position_m.x - p[0].config.position_m.x - 4.0).abs() < 1e-9);
        // The west face of abutment A1 (x = 240 m) is looked at from the west, heading 0 deg
        // (its top row, beside the deck, is left out with a warning).
        let west = points(&with(
            "  survey \"A1 face\" of \"abutment A1\" face west standoff 3 m spacing 4 m",
        ));
        assert!(west
            .iter()
            .all(|n| n.config.heading_rad.abs() < 1e-12
                && (n.config.position_m.x - 237.0).abs() < 1e-9));
    }

    #[test]
    fn rules_are_reported_once_per_survey() {
        // Standoff below the clearance.
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 1 m spacing 3 m"
            )),
            vec!["mission::out_of_domain"]
        );
        // Too fine a spacing: 2 pi 2.5 / 0.01 per ring times 1600 rings.
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 4 m spacing 1 cm"
            )),
            vec!["mission::out_of_domain"]
        );
        // The speed of every point out of the limits: one diagnostic.
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 4 m spacing 3 m speed 9 m/s"
            )),
            vec!["mission::outside_limits"]
        );
        // A misspelled obstacle, with a suggestion.
        let outcome = crate::check_source(&with(
            "  survey \"s\" of \"pier P4\" standoff 4 m spacing 3 m",
        ));
        assert_eq!(outcome.problems.len(), 1);
        assert_eq!(
            outcome.problems[0].code_string(),
            "mission::unknown_obstacle"
        );
        // Both forms of spacing; a face on a cylinder; a box without a face.
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 4 m spacing 3 m fov 60 deg overlap 0.2"
            )),
            vec![
                "mission::unexpected_argument",
                "mission::unexpected_argument"
            ]
        );
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" face top standoff 4 m spacing 3 m"
            )),
            vec!["mission::field_not_for_kind"]
        );
        assert_eq!(
            codes(&with("  survey \"s\" of \"deck\" standoff 4 m spacing 3 m")),
            vec!["mission::missing_field"]
        );
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"deck\" face up standoff 4 m spacing 3 m"
            )),
            vec!["mission::unknown_choice"]
        );
        assert_eq!(
            codes(&with(
                "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 4 m fov 180 deg overlap 1"
            )),
            vec!["mission::out_of_domain", "mission::out_of_domain"]
        );
    }

    #[test]
    fn generated_names_clash_once_and_surveys_mix_with_written_points() {
        let clash = with(
            "  survey \"s\" of \"pier P1\" height 0 m .. 16 m standoff 4 m spacing 3 m\n  inspect \"s/2\" at (0, -20, 5) m heading 0 deg speed 1 m/s",
        );
        assert_eq!(codes(&clash), vec!["mission::duplicate_name"]);
        let mixed = with(
            "  inspect \"first\" at (0, -20, 5) m heading 0 deg speed 1 m/s\n  survey \"s\" of \"pier P1\" height 2 m .. 6 m standoff 4 m spacing 4 m",
        );
        let p = points(&mixed);
        assert_eq!(p[0].name, "first");
        assert_eq!(p.len(), 1 + 4);
    }

    #[test]
    fn an_unreachable_survey_is_one_diagnostic_with_its_count() {
        let short = with("  survey \"s\" of \"pier P3\" standoff 4 m spacing 3 m dwell 10 s")
            .replace("endurance  12 min", "endurance  60 s")
            .replace("reserve    60 s", "reserve    0 s");
        let outcome = crate::check_source(&short);
        let unreachable: Vec<_> = outcome
            .problems
            .iter()
            .filter(|p| p.code_string() == "mission::unreachable_point")
            .collect();
        assert_eq!(unreachable.len(), 1, "{:#?}", outcome.problems);
    }
}
