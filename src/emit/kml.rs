//! The plan as a KML 2.2 document (OGC 07-147r2), for Google Earth and other globe viewers: the
//! 3D paths, the points and the structure's obstacles. Coordinates are `lon,lat,alt` in WGS-84
//! degrees (KML's order), converted from the local frame by [`super::geodesy`], so the mission
//! needs its `origin`; every geometry has `altitudeMode` `absolute`, the altitude being the
//! height in the origin's altitude reference (the origin's `alt` plus the local height).
//!
//! The `Document` (named after the mission) holds one `Style` per tour (`tour-1`, ...: line
//! colours from a fixed palette), a style for the track's `reference` and one for obstacles,
//! then three `Folder`s:
//! - `Paths`: a `LineString` `Placemark` per tour (every planned sample of its legs in order),
//!   or the reference of a track mission;
//! - `Points`: a `Point` `Placemark` per node (the base first), its `description` and
//!   `ExtendedData` giving the kind, the tour that reaches it, the dwell (s) and the heading
//!   (compass degrees, clockwise from north);
//! - `Obstacles`: a `Placemark` per obstacle. One standing on the ground (its bottom at or below
//!   the base) is its top face, a `Polygon` with `extrude` 1, which the viewer extends down to
//!   the ground; one above the base (a deck) is its closed surface as a `MultiGeometry` of
//!   polygons (bottom, top and sides), so that the space under it stays visible. Cylinders are
//!   drawn as the prism on the regular polygon of [`CYLINDER_SIDES`] sides circumscribed about
//!   them (it contains the cylinder; its corners are 0.5 % beyond the radius).
//!
//! Outer rings are counterclockwise seen from above and closed (the first vertex repeated).
//! Text is XML-escaped; numbers are written in the shortest form that reads back to the same
//! `f64`, each checked finite first.

use super::geodesy::{enu_to_geodetic, Geodetic};
use super::tour::compass_deg;
use super::{origin_of, EmitError};
use crate::ir::{Mission, Obstacle, Shape};
use crate::plan::compile::{NodeRole, Plan};
use nalgebra::{Vector2, Vector3};
use std::fmt::Write;

/// Sides of the polygon that stands for a cylinder.
pub const CYLINDER_SIDES: usize = 32;

/// Line colours of the tours, KML's `aabbggrr`, used in turn.
const PALETTE: [&str; 6] = [
    "ffb4771f", "ff0e7fff", "ff2ca02c", "ff2827d6", "ffbd6794", "ff4b568c",
];

/// The document (module doc), newline-terminated.
pub fn plan_kml(plan: &Plan, mission: &Mission) -> Result<String, EmitError> {
    let origin = Geodetic::from(origin_of(mission, "kml")?);
    super::json::check_finite(plan)?;
    let mut w = Kml {
        text: String::new(),
        origin,
    };
    w.text
        .push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    w.text
        .push_str("<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
    w.element("name", &mission.name);
    for k in 1..=plan.tours.len() {
        w.line_style(&format!("tour-{k}"), PALETTE[(k - 1) % PALETTE.len()]);
    }
    if plan.reference.is_some() {
        w.line_style("reference", PALETTE[0]);
    }
    w.text.push_str(
        "<Style id=\"obstacle\"><LineStyle><color>ff595959</color><width>1</width></LineStyle>\
         <PolyStyle><color>99999999</color></PolyStyle></Style>\n",
    );
    w.text.push_str("<Folder>\n");
    w.element("name", "Paths");
    for (k, tour) in plan.tours.iter().enumerate() {
        let mut points: Vec<Vector3<f64>> = Vec::new();
        for leg in &tour.legs {
            // Each leg starts where the previous one ended.
            let skip = usize::from(!points.is_empty());
            points.extend(
                leg.trajectory
                    .samples
                    .iter()
                    .skip(skip)
                    .map(|s| s.position_m),
            );
        }
        let name = format!("Tour {}", k + 1);
        let about = format!(
            "{} legs, flight time {:.1} s",
            tour.legs.len(),
            tour.flight_time_s
        );
        w.path(&name, &about, &format!("tour-{}", k + 1), &points)?;
    }
    if let Some(r) = &plan.reference {
        let points: Vec<_> = r.samples.iter().map(|s| s.position_m).collect();
        let about = format!("track reference, {:.1} s", r.duration_s());
        w.path("Reference", &about, "reference", &points)?;
    }
    w.text.push_str("</Folder>\n<Folder>\n");
    w.element("name", "Points");
    for (i, node) in plan.nodes.iter().enumerate() {
        let tour = (node.role != NodeRole::Base)
            .then(|| {
                plan.tours
                    .iter()
                    .position(|t| t.nodes.iter().skip(1).any(|&j| j == i))
            })
            .flatten();
        w.point(node, tour.map(|k| k + 1))?;
    }
    w.text.push_str("</Folder>\n");
    if !mission.obstacles.items.is_empty() {
        w.text.push_str("<Folder>\n");
        w.element("name", "Obstacles");
        let ground_m = mission.base.config.position_m.z;
        for o in &mission.obstacles.items {
            w.obstacle(o, ground_m)?;
        }
        w.text.push_str("</Folder>\n");
    }
    w.text.push_str("</Document>\n</kml>\n");
    Ok(w.text)
}

struct Kml {
    text: String,
    origin: Geodetic,
}

impl Kml {
    fn element(&mut self, tag: &str, content: &str) {
        let _ = writeln!(self.text, "<{tag}>{}</{tag}>", escape(content));
    }

    fn line_style(&mut self, id: &str, color: &str) {
        let _ = writeln!(
            self.text,
            "<Style id=\"{id}\"><LineStyle><color>{color}</color><width>3</width></LineStyle></Style>"
        );
    }

    /// `lon,lat,alt` tuples separated by spaces, or the path of the first non-finite number.
    fn coordinates(&mut self, what: &str, points: &[Vector3<f64>]) -> Result<(), EmitError> {
        self.text.push_str("<coordinates>");
        for (i, p) in points.iter().enumerate() {
            let g = enu_to_geodetic(&self.origin, p);
            let tuple = [g.lon_deg(), g.lat_deg(), g.height_m];
            if let Some(bad) = tuple.iter().position(|x| !x.is_finite()) {
                return Err(EmitError::NonFinite {
                    path: format!("kml: {what}, coordinate {i}, value {}", bad + 1),
                });
            }
            let sep = if i == 0 { "" } else { " " };
            let _ = write!(self.text, "{sep}{},{},{}", tuple[0], tuple[1], tuple[2]);
        }
        self.text.push_str("</coordinates>");
        Ok(())
    }

    fn path(
        &mut self,
        name: &str,
        about: &str,
        style: &str,
        points: &[Vector3<f64>],
    ) -> Result<(), EmitError> {
        self.text.push_str("<Placemark>\n");
        self.element("name", name);
        self.element("description", about);
        let _ = writeln!(self.text, "<styleUrl>#{style}</styleUrl>");
        self.text
            .push_str("<LineString><altitudeMode>absolute</altitudeMode>");
        self.coordinates(name, points)?;
        self.text.push_str("</LineString>\n</Placemark>\n");
        Ok(())
    }

    fn point(
        &mut self,
        node: &crate::plan::compile::PlanNode,
        tour: Option<usize>,
    ) -> Result<(), EmitError> {
        let kind = match node.role {
            NodeRole::Base => "base",
            NodeRole::Inspect => "inspect",
            NodeRole::Waypoint => "waypoint",
        };
        let heading_deg = compass_deg(node.config.heading_rad);
        if !(heading_deg.is_finite() && node.dwell_s.is_finite()) {
            return Err(EmitError::NonFinite {
                path: format!("kml: point {}", node.name),
            });
        }
        let reached = tour.map_or(String::new(), |k| format!(", tour {k}"));
        self.text.push_str("<Placemark>\n");
        self.element("name", &node.name);
        self.element(
            "description",
            &format!(
                "{kind}{reached}, dwell {} s, heading {heading_deg:.1} deg",
                node.dwell_s
            ),
        );
        self.text.push_str("<ExtendedData>");
        let tour_text = tour.map(|k| k.to_string());
        let data = [
            ("kind", Some(kind.to_string())),
            ("tour", tour_text),
            ("dwell_s", Some(node.dwell_s.to_string())),
            ("heading_deg", Some(heading_deg.to_string())),
        ];
        for (name, value) in data {
            if let Some(v) = value {
                let _ = write!(self.text, "<Data name=\"{name}\"><value>{v}</value></Data>");
            }
        }
        self.text
            .push_str("</ExtendedData>\n<Point><altitudeMode>absolute</altitudeMode>");
        self.coordinates(&node.name, &[node.config.position_m])?;
        self.text.push_str("</Point>\n</Placemark>\n");
        Ok(())
    }

    fn obstacle(&mut self, o: &Obstacle, ground_m: f64) -> Result<(), EmitError> {
        let (ring, z_min, z_max) = outline(&o.shape);
        self.text.push_str("<Placemark>\n");
        self.element("name", &o.name);
        self.text.push_str("<styleUrl>#obstacle</styleUrl>\n");
        let at = |z: f64| -> Vec<Vector3<f64>> {
            ring.iter().map(|p| Vector3::new(p.x, p.y, z)).collect()
        };
        if z_min <= ground_m {
            self.polygon(&o.name, true, &at(z_max))?;
        } else {
            self.text.push_str("<MultiGeometry>\n");
            let mut bottom = at(z_min);
            bottom.reverse();
            self.polygon(&o.name, false, &bottom)?;
            self.polygon(&o.name, false, &at(z_max))?;
            for w in ring.windows(2) {
                let side = [
                    Vector3::new(w[0].x, w[0].y, z_min),
                    Vector3::new(w[1].x, w[1].y, z_min),
                    Vector3::new(w[1].x, w[1].y, z_max),
                    Vector3::new(w[0].x, w[0].y, z_max),
                    Vector3::new(w[0].x, w[0].y, z_min),
                ];
                self.polygon(&o.name, false, &side)?;
            }
            self.text.push_str("</MultiGeometry>\n");
        }
        self.text.push_str("</Placemark>\n");
        Ok(())
    }

    fn polygon(
        &mut self,
        what: &str,
        extrude: bool,
        ring: &[Vector3<f64>],
    ) -> Result<(), EmitError> {
        self.text.push_str("<Polygon>");
        if extrude {
            self.text.push_str("<extrude>1</extrude>");
        }
        self.text
            .push_str("<altitudeMode>absolute</altitudeMode><outerBoundaryIs><LinearRing>");
        self.coordinates(what, ring)?;
        self.text
            .push_str("</LinearRing></outerBoundaryIs></Polygon>\n");
        Ok(())
    }
}

/// An obstacle's horizontal outline (closed, counterclockwise seen from above) and its
/// vertical extent.
pub fn outline(shape: &Shape) -> (Vec<Vector2<f64>>, f64, f64) {
    match *shape {
        Shape::Box(b) => {
            let (lo, hi) = (b.min_m, b.max_m);
            let ring = vec![
                Vector2::new(lo.x, lo.y),
                Vector2::new(hi.x, lo.y),
                Vector2::new(hi.x, hi.y),
                Vector2::new(lo.x, hi.y),
                Vector2::new(lo.x, lo.y),
            ];
            (ring, lo.z, hi.z)
        }
        Shape::Cylinder {
            center_m,
            radius_m,
            z_min_m,
            z_max_m,
        } => {
            let step = std::f64::consts::TAU / CYLINDER_SIDES as f64;
            // The circumscribed polygon: its sides touch the circle.
            let corner_m = radius_m / (0.5 * step).cos();
            let ring = (0..=CYLINDER_SIDES)
                .map(|k| {
                    let a = step * (k % CYLINDER_SIDES) as f64;
                    center_m + corner_m * Vector2::new(a.cos(), a.sin())
                })
                .collect();
            (ring, z_min_m, z_max_m)
        }
    }
}

/// Text as XML character data: the five special characters escaped, the characters XML 1.0
/// forbids (control characters other than tab and line breaks) replaced by U+FFFD.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_forbidden_characters_replaced() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(escape("x\u{1}y\tz"), "x\u{fffd}y\tz");
    }

    #[test]
    fn a_cylinder_is_inside_its_closed_circumscribed_polygon() {
        let shape = Shape::Cylinder {
            center_m: Vector2::new(40.0, -3.0),
            radius_m: 2.0,
            z_min_m: 0.0,
            z_max_m: 20.0,
        };
        let (ring, lo, hi) = outline(&shape);
        assert_eq!(ring.len(), CYLINDER_SIDES + 1);
        assert_eq!(ring.first(), ring.last());
        assert_eq!((lo, hi), (0.0, 20.0));
        let c = Vector2::new(40.0, -3.0);
        let mut area2 = 0.0;
        for w in ring.windows(2) {
            // Each side's midpoint is on the circle (to rounding), and the corners outside it.
            let mid = 0.5 * (w[0] + w[1]);
            assert!(((mid - c).norm() - 2.0).abs() < 1e-12);
            assert!((w[0] - c).norm() > 2.0);
            area2 += (w[0] - c).perp(&(w[1] - c));
        }
        // Counterclockwise: positive signed area; n r^2 tan(pi/n) for the circumscribed polygon.
        let n = CYLINDER_SIDES as f64;
        let expected = n * 4.0 * (std::f64::consts::PI / n).tan();
        assert!((0.5 * area2 - expected).abs() < 1e-9, "{area2}");
    }
}
