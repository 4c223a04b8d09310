//! A plan bound to its mission: the digest a plan records (`ir::digest`) checked against the
//! mission it is read with, and, when they differ, what changed (the sections whose digests
//! differ; the points by name, from the plan's nodes), in words and labelled in the mission's
//! text (`emit::mission_changed`).

use super::json::{Document, MissionDigest as DigestDoc};
use super::read::same;
use super::EmitError;
use crate::ir::digest::{from_hex, MissionDigest, Section};
use crate::ir::{Mission, Node, Task};
use miette::{LabeledSpan, SourceSpan};

/// Labels on changed points at most; more are counted in words.
const MAX_POINT_LABELS: usize = 6;

/// Refuses the plan unless it records the digest of `mission` (module doc); returns that
/// digest.
pub(super) fn check(doc: &Document, mission: &Mission) -> Result<MissionDigest, EmitError> {
    let recorded = parse(&doc.mission_digest)?;
    let ours = MissionDigest::of(mission);
    if recorded.whole == ours.whole {
        return Ok(ours);
    }
    let mut words = Vec::new();
    let mut labels = Vec::new();
    for section in recorded.changed(&ours) {
        let (what, label) = changed(section, doc, mission, &mut labels);
        words.push(what);
        if let Some((span, text)) = label {
            labels.push(LabeledSpan::new_with_span(Some(text), span));
        }
    }
    let changed = if words.is_empty() {
        // The sections agree but the whole does not: the digest itself was edited.
        "the plan's digest is not the one its sections give (the plan was edited)".to_string()
    } else {
        format!("{} changed since it was planned", join_and(&words))
    };
    Err(EmitError::MissionChanged { changed, labels })
}

fn parse(doc: &DigestDoc) -> Result<MissionDigest, EmitError> {
    let hex = |path: String, text: &str| {
        from_hex(text).ok_or_else(|| EmitError::InvalidPlan {
            path,
            message: format!("`{text}` is not a SHA-256 digest (64 hexadecimal digits)"),
        })
    };
    let whole = hex("mission_digest.sha256".into(), &doc.sha256)?;
    let mut sections = [[0u8; 32]; 10];
    for ((out, text), section) in sections
        .iter_mut()
        .zip(doc.sections.in_order())
        .zip(Section::ALL)
    {
        *out = hex(format!("mission_digest.sections.{}", section.key()), text)?;
    }
    Ok(MissionDigest { whole, sections })
}

/// A changed section in words, and the label of where it is in the mission, when it says.
/// Points push their own labels (one per changed point).
fn changed(
    section: Section,
    doc: &Document,
    mission: &Mission,
    labels: &mut Vec<LabeledSpan>,
) -> (String, Option<(SourceSpan, String)>) {
    let since = "changed since the plan".to_string();
    match section {
        Section::Name => ("its name".into(), None),
        Section::Origin => ("its `origin`".into(), None),
        Section::Vehicle => (
            "the vehicle".into(),
            Some((super::item_head(mission.vehicle.span, "vehicle"), since)),
        ),
        Section::Limits => (
            "the limits".into(),
            Some((super::item_head(mission.limits.span, "limits"), since)),
        ),
        Section::Wind => {
            let w = &mission.wind;
            let first = w
                .steady
                .iter()
                .map(|s| s.span)
                .chain(w.gusts.iter().map(|g| g.span))
                .chain(w.venturi.iter().map(|v| v.span))
                .min_by_key(|s| s.start)
                .map(SourceSpan::from);
            (
                "the wind".into(),
                first.map(|s| (s, "the wind (from here) changed since the plan".into())),
            )
        }
        Section::Obstacles => {
            let first = mission.obstacles.items.first().map(|o| o.span.into());
            (
                "the obstacles (or the clearance)".into(),
                first.map(|s| (s, "the obstacles (from here) changed since the plan".into())),
            )
        }
        Section::Points => (points(doc, mission, labels), None),
        Section::Supervision => ("the `supervise` block".into(), None),
        Section::Planner => ("the `planner` block".into(), None),
        Section::Control => ("the `control` block".into(), None),
    }
}

/// The points' change in words, each changed or added point labelled: the plan's nodes say
/// what the points were.
fn points(doc: &Document, mission: &Mission, labels: &mut Vec<LabeledSpan>) -> String {
    let mut nodes: Vec<&Node> = vec![&mission.base];
    match &mission.task {
        Task::Inspect(p) | Task::Waypoints(p) => nodes.extend(p),
        Task::Track(t) => {
            labels.push(LabeledSpan::new_with_span(
                Some("the base or the track changed since the plan".into()),
                t.initial_span,
            ));
            return "the base or the track".into();
        }
    }
    let mut moved = Vec::new();
    let mut added = Vec::new();
    for n in &nodes {
        let c = &n.config;
        match doc.nodes.iter().find(|p| p.name == n.name) {
            None => added.push(*n),
            Some(p) => {
                let agree = (0..3).all(|k| same(p.position_m[k].0, c.position_m[k]))
                    && same(p.path_angle_rad.0, c.path_angle_rad)
                    && same(p.heading_rad.0, c.heading_rad)
                    && same(p.speed_mps.0, c.speed_mps)
                    && same(p.dwell_s.0, n.dwell_s);
                if !agree {
                    moved.push(*n);
                }
            }
        }
    }
    let removed: Vec<String> = doc
        .nodes
        .iter()
        .filter(|p| !nodes.iter().any(|n| n.name == p.name))
        .map(|p| format!("`{}`", p.name))
        .collect();
    for (n, text) in moved
        .iter()
        .map(|n| (n, "changed since the plan"))
        .chain(added.iter().map(|n| (n, "not in the plan")))
        .take(MAX_POINT_LABELS)
    {
        labels.push(LabeledSpan::new_with_span(Some(text.into()), n.span));
    }
    let names = |ns: &[&Node]| {
        ns.iter()
            .map(|n| format!("`{}`", n.name))
            .collect::<Vec<_>>()
    };
    let mut parts = Vec::new();
    if !moved.is_empty() {
        parts.push(format!("{} changed", join_and(&names(&moved))));
    }
    if !added.is_empty() {
        parts.push(format!("{} added", join_and(&names(&added))));
    }
    if !removed.is_empty() {
        parts.push(format!("{} removed", join_and(&removed)));
    }
    if parts.is_empty() {
        "the points (their order)".into()
    } else {
        format!("the points ({})", parts.join("; "))
    }
}

fn join_and(words: &[String]) -> String {
    match words {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}
