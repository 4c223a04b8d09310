//! The digest of a checked mission: SHA-256 (FIPS 180-4) of a canonical form of its IR, whole
//! and by section. Every plan records it (`docs/plan-format.md`, "Bound to its mission"), so
//! that a plan is only ever read against the mission it was compiled from, and a refusal can
//! say which part of the mission changed.
//!
//! The canonical form is a sequence of tokens, each a type byte then its content:
//! `r` a number (the 8 big-endian bytes of its IEEE-754 binary64, `-0` written as `+0`),
//! `i` an integer (8 big-endian bytes), `s` a string (its UTF-8 length as an `i` content,
//! then its bytes). Words (`quadrotor`, `some`, `none`) are strings; a list is its length as
//! an integer, then its items. Spans are not part of it: comments, layout, `missionc fmt` and
//! the units a value was written in (up to their rounding) leave the digest unchanged.
//!
//! A section's digest is the SHA-256 of its key (a string token) and its tokens; the whole
//! digest is the SHA-256 of [`DOMAIN`] (a string token) then every section's key and tokens,
//! in [`Section::ALL`] order.

use super::{
    Configuration, Control, Interval, Limits, Mission, Node, Obstacles, Shape, Task, Vehicle,
    VehicleKind, Wind,
};
use nalgebra::Vector3;
use sha2::{Digest as _, Sha256};

/// The first token of the whole digest: the version of the canonical form.
pub const DOMAIN: &str = "missionc.mission/1";

/// A part of the mission with its own digest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    Name,
    Origin,
    Vehicle,
    Limits,
    Wind,
    Obstacles,
    /// The base and the points, waypoints or track.
    Points,
    Supervision,
    Planner,
    Control,
}

impl Section {
    pub const ALL: [Section; 10] = [
        Section::Name,
        Section::Origin,
        Section::Vehicle,
        Section::Limits,
        Section::Wind,
        Section::Obstacles,
        Section::Points,
        Section::Supervision,
        Section::Planner,
        Section::Control,
    ];

    /// Its key in the plan's `mission_digest.sections`.
    pub fn key(self) -> &'static str {
        match self {
            Section::Name => "name",
            Section::Origin => "origin",
            Section::Vehicle => "vehicle",
            Section::Limits => "limits",
            Section::Wind => "wind",
            Section::Obstacles => "obstacles",
            Section::Points => "points",
            Section::Supervision => "supervision",
            Section::Planner => "planner",
            Section::Control => "control",
        }
    }
}

/// SHA-256 digests of a mission, whole and by section ([`Section::ALL`] order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MissionDigest {
    pub whole: [u8; 32],
    pub sections: [[u8; 32]; 10],
}

impl MissionDigest {
    /// The digest of a checked mission (module doc).
    pub fn of(mission: &Mission) -> Self {
        let mut whole = Sha256::new();
        let mut domain = Canon::default();
        domain.str(DOMAIN);
        whole.update(&domain.0);
        let sections = Section::ALL.map(|section| {
            let mut c = Canon::default();
            c.str(section.key());
            section_tokens(&mut c, mission, section);
            whole.update(&c.0);
            Sha256::digest(&c.0).into()
        });
        MissionDigest {
            whole: whole.finalize().into(),
            sections,
        }
    }

    /// The sections whose digests differ, in [`Section::ALL`] order.
    pub fn changed(&self, other: &MissionDigest) -> Vec<Section> {
        Section::ALL
            .iter()
            .zip(self.sections.iter().zip(&other.sections))
            .filter(|(_, (a, b))| a != b)
            .map(|(s, _)| *s)
            .collect()
    }
}

/// Lower-case hexadecimal, two digits a byte.
pub fn to_hex(bytes: &[u8; 32]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bytes of 64 hexadecimal digits (either case); `None` for anything else.
pub fn from_hex(text: &str) -> Option<[u8; 32]> {
    let digits = text.as_bytes();
    // (`from_str_radix` alone would take a sign: `+f`.)
    if digits.len() != 64 || !digits.iter().all(u8::is_ascii_hexdigit) {
        return None;
    }
    let mut out = [0u8; 32];
    for (i, pair) in digits.chunks(2).enumerate() {
        let pair = std::str::from_utf8(pair).ok()?;
        out[i] = u8::from_str_radix(pair, 16).ok()?;
    }
    Some(out)
}

fn section_tokens(c: &mut Canon, m: &Mission, section: Section) {
    match section {
        Section::Name => c.str(&m.name),
        Section::Origin => match &m.origin {
            Some(o) => {
                c.str("some");
                c.reals(&[o.lat_rad, o.lon_rad, o.alt_m]);
            }
            None => c.str("none"),
        },
        Section::Vehicle => vehicle(c, &m.vehicle),
        Section::Limits => limits(c, &m.limits),
        Section::Wind => wind(c, &m.wind),
        Section::Obstacles => obstacles(c, &m.obstacles),
        Section::Points => points(c, &m.base, &m.task),
        Section::Supervision => {
            let s = &m.supervision;
            c.reals(&[
                s.period_s,
                s.position_tolerance_m,
                s.arrival_tolerance_s,
                s.point_tolerance_m,
            ]);
        }
        Section::Planner => {
            let p = &m.planner;
            c.str(match p.trajectory {
                super::TrajectoryMethod::Optimal => "optimal",
                super::TrajectoryMethod::Fast => "fast",
            });
            c.int(u64::from(p.intervals));
            c.real(p.routing_time_s);
            c.int(p.seed);
        }
        Section::Control => control(c, &m.control),
    }
}

fn vehicle(c: &mut Canon, v: &Vehicle) {
    c.str(&v.name);
    c.str(v.kind.keyword());
    match &v.kind {
        VehicleKind::PointMass => {}
        VehicleKind::Quadrotor(q) => {
            c.real(q.mass_kg);
            c.vec3(&q.inertia_kg_m2);
            c.real(q.arm_m);
            c.interval(&q.thrust_n);
        }
        VehicleKind::Airship(a) => {
            c.reals(&[a.volume_m3, a.mass_kg]);
            c.vec3(&a.added_mass_coefficients);
            c.reals(&[a.lift_coefficient, a.drag_coefficient]);
            for i in [
                &a.thrust_n,
                &a.thrust_rate_n_per_s,
                &a.bank_rad,
                &a.bank_rate_radps,
                &a.attack_rad,
                &a.attack_rate_radps,
            ] {
                c.interval(i);
            }
        }
    }
    c.option(v.endurance_s);
    c.reals(&[v.turnaround_s, v.reserve_s]);
}

fn limits(c: &mut Canon, l: &Limits) {
    c.interval(&l.speed_mps);
    match &l.vertical {
        Some(v) => {
            c.str("some");
            c.interval(&v.path_angle_rad);
            c.interval(&v.climb_rate_radps);
        }
        None => c.str("none"),
    }
    c.interval(&l.turn_rate_radps);
    c.interval(&l.accel_mps2);
}

fn wind(c: &mut Canon, w: &Wind) {
    c.len(w.steady.len());
    for s in &w.steady {
        c.vec3(&s.velocity_mps);
        c.real(s.from_s);
    }
    c.len(w.gusts.len());
    for g in &w.gusts {
        c.str(&g.name);
        c.vec3(&g.peak_mps);
        c.reals(&[g.start_s, g.duration_s]);
    }
    c.len(w.venturi.len());
    for v in &w.venturi {
        c.str(&v.name);
        c.real(v.factor);
        c.vec3(&v.region.min_m);
        c.vec3(&v.region.max_m);
    }
}

fn obstacles(c: &mut Canon, o: &Obstacles) {
    c.real(o.clearance_m);
    c.len(o.items.len());
    for item in &o.items {
        c.str(&item.name);
        match &item.shape {
            Shape::Box(b) => {
                c.str("box");
                c.vec3(&b.min_m);
                c.vec3(&b.max_m);
            }
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => {
                c.str("cylinder");
                c.reals(&[center_m.x, center_m.y, *radius_m, *z_min_m, *z_max_m]);
            }
        }
    }
}

fn points(c: &mut Canon, base: &Node, task: &Task) {
    node(c, base);
    let nodes = |c: &mut Canon, word: &str, nodes: &[Node]| {
        c.str(word);
        c.len(nodes.len());
        for n in nodes {
            node(c, n);
        }
    };
    match task {
        Task::Inspect(points) => nodes(c, "inspect", points),
        Task::Waypoints(points) => nodes(c, "waypoint", points),
        Task::Track(track) => {
            c.str("track");
            configuration(c, &track.initial);
            c.len(track.segments.len());
            for s in &track.segments {
                c.str(match s.kind {
                    super::SegmentKind::Line => "line",
                    super::SegmentKind::Turn => "turn",
                });
                c.reals(&[
                    s.path_angle_rad,
                    s.heading_start_rad,
                    s.heading_end_rad,
                    s.speed_mps,
                    s.duration_s,
                ]);
            }
        }
    }
}

fn node(c: &mut Canon, n: &Node) {
    c.str(&n.name);
    configuration(c, &n.config);
    c.real(n.dwell_s);
}

fn configuration(c: &mut Canon, k: &Configuration) {
    c.vec3(&k.position_m);
    c.reals(&[k.path_angle_rad, k.heading_rad, k.speed_mps]);
}

fn control(c: &mut Canon, k: &Control) {
    c.len(k.q_diag.len());
    c.reals(&k.q_diag);
    c.real(k.r_scale);
    c.len(k.m_diag.len());
    c.reals(&k.m_diag);
    c.len(k.operating_points.len());
    for o in &k.operating_points {
        c.reals(&[o.path_angle_rad, o.heading_rad, o.speed_mps]);
    }
    c.str(match k.law {
        super::ControlLaw::Thesis => "thesis",
        super::ControlLaw::Product => "product",
    });
}

/// The canonical form being written (module doc).
#[derive(Default)]
struct Canon(Vec<u8>);

impl Canon {
    fn real(&mut self, x: f64) {
        // -0 and +0 are the same quantity.
        let x = if x == 0.0 { 0.0 } else { x };
        self.0.push(b'r');
        self.0.extend_from_slice(&x.to_bits().to_be_bytes());
    }
    fn reals(&mut self, xs: &[f64]) {
        for &x in xs {
            self.real(x);
        }
    }
    fn int(&mut self, n: u64) {
        self.0.push(b'i');
        self.0.extend_from_slice(&n.to_be_bytes());
    }
    fn len(&mut self, n: usize) {
        self.int(n as u64);
    }
    fn str(&mut self, s: &str) {
        self.0.push(b's');
        self.0.extend_from_slice(&(s.len() as u64).to_be_bytes());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn vec3(&mut self, v: &Vector3<f64>) {
        self.reals(&[v.x, v.y, v.z]);
    }
    fn interval(&mut self, i: &Interval) {
        self.reals(&[i.min, i.max]);
    }
    fn option(&mut self, x: Option<f64>) {
        match x {
            Some(x) => {
                self.str("some");
                self.real(x);
            }
            None => self.str("none"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIVE: &str = include_str!("../../tests/data/emit/five-points.mission");

    fn digest(source: &str) -> MissionDigest {
        MissionDigest::of(&crate::check_source(source).mission.expect("checks"))
    }

    #[test]
    fn the_canonical_form_ignores_layout_comments_and_units() {
        let a = digest(FIVE);
        let b = digest(
            &FIVE
                .replace("  limits {", "  // the limits\n  limits {")
                .replace("accel -1.25 m/s^2", "accel   -1.25 m/s^2")
                .replace("endurance 150 s", "endurance 2.5 min"),
        );
        assert_eq!(a, b);
    }

    #[test]
    fn an_edit_changes_its_section_and_the_whole_only() {
        let a = digest(FIVE);
        for (from, to, section) in [
            (
                "speed 0.2 m/s .. 4 m/s",
                "speed 0.2 m/s .. 3 m/s",
                Section::Limits,
            ),
            ("(0.5, 0.2, 0) m/s", "(0.5, 0.3, 0) m/s", Section::Wind),
            ("radius 2 m", "radius 2.5 m", Section::Obstacles),
            ("(50, 10, 5) m", "(50, 10, 6) m", Section::Points),
            ("seed 3", "seed 4", Section::Planner),
            ("turnaround 60 s", "turnaround 61 s", Section::Vehicle),
            ("lat 48.629 deg", "lat 48.63 deg", Section::Origin),
        ] {
            assert!(FIVE.contains(from), "{from}");
            let b = digest(&FIVE.replace(from, to));
            assert_eq!(a.changed(&b), vec![section], "{from} -> {to}");
            assert_ne!(a.whole, b.whole, "{from} -> {to}");
        }
    }

    #[test]
    fn hex_round_trips_and_refuses_other_text() {
        let d = digest(FIVE).whole;
        let hex = to_hex(&d);
        assert_eq!(hex.len(), 64);
        assert_eq!(from_hex(&hex), Some(d));
        assert_eq!(from_hex(&hex.to_uppercase()), Some(d));
        assert_eq!(from_hex(&hex[1..]), None);
        assert_eq!(from_hex(&format!("{}g", &hex[1..])), None);
        // Multi-byte characters of the right byte length are refused, not split.
        assert_eq!(from_hex(&format!("é{}", &hex[2..])), None);
        assert_eq!(from_hex(&format!("+f{}", &hex[2..])), None);
    }
}
