//! The corpus's scenes: a structure's obstacles, the inspection points around it and the base.

use super::vehicles::Profile;
use super::{num, Draw, Structure, Vehicle};
use crate::ir::{Aabb, Shape};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// A Venturi region.
#[derive(Debug, Clone)]
pub(crate) struct Region {
    pub name: String,
    pub factor: f64,
    pub min_m: Vector3<f64>,
    pub max_m: Vector3<f64>,
}

#[derive(Debug, Clone)]
pub(crate) struct Obstacle {
    pub name: String,
    pub shape: Shape,
}

impl Obstacle {
    pub(crate) fn text(&self) -> String {
        match &self.shape {
            Shape::Box(b) => format!("box \"{}\" {}", self.name, corners(&b.min_m, &b.max_m)),
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => format!(
                "cylinder \"{}\" center ({}, {}) m radius {} m height {} m .. {} m",
                self.name,
                num(center_m.x, 2),
                num(center_m.y, 2),
                num(*radius_m, 2),
                num(*z_min_m, 2),
                num(*z_max_m, 2)
            ),
        }
    }
}

/// `(x, y, z) m .. (x, y, z) m`.
pub(crate) fn corners(min: &Vector3<f64>, max: &Vector3<f64>) -> String {
    let v = |p: &Vector3<f64>| format!("({}, {}, {}) m", num(p.x, 2), num(p.y, 2), num(p.z, 2));
    format!("{} .. {}", v(min), v(max))
}

/// The base or an inspection point.
#[derive(Debug, Clone)]
pub(crate) struct Place {
    pub name: String,
    pub position_m: Vector3<f64>,
    pub heading_rad: f64,
    pub speed_mps: f64,
    pub dwell_s: f64,
}

impl Place {
    pub(crate) fn text(&self, head: &str) -> String {
        let p = &self.position_m;
        let heading = self.heading_rad.to_degrees().rem_euclid(360.0);
        let mut s = format!(
            "{head} \"{}\" at ({}, {}, {}) m heading {} deg speed {} m/s",
            self.name,
            num(p.x, 2),
            num(p.y, 2),
            num(p.z, 2),
            num(heading, 1),
            num(self.speed_mps, 2)
        );
        if head == "inspect" {
            s.push_str(&format!(" dwell {} s", num(self.dwell_s, 0)));
        }
        s
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Scene {
    pub clearance_m: f64,
    pub obstacles: Vec<Obstacle>,
    pub venturi: Option<Region>,
    pub base: Place,
    pub points: Vec<Place>,
}

/// A candidate inspection point: where, and the heading it looks (or flies) at.
struct Candidate {
    what: &'static str,
    position_m: Vector3<f64>,
    /// Facing the surface inspected.
    facing_rad: f64,
}

pub(crate) fn scene(rng: &mut Draw, structure: Structure, vehicle: Vehicle, p: &Profile) -> Scene {
    let clearance_m = match structure {
        Structure::Survey => rng.uniform(20.0, 50.0).round(),
        _ => [1.0, 1.5, 2.0, 2.0, 2.5, 3.0][rng.below(6)],
    };
    let builder = match structure {
        Structure::Bridge => bridge(rng, clearance_m, p.planar()),
        Structure::Tower => tower(rng, clearance_m, p.planar()),
        Structure::Facade => facade(rng, clearance_m, p.planar()),
        Structure::Survey => survey(rng),
    };
    let count = match structure {
        Structure::Bridge => rng.int(4, 14),
        Structure::Tower | Structure::Facade => rng.int(3, 10),
        Structure::Survey => rng.int(3, 7),
    };
    let base = builder.base(rng, p);
    let mut points: Vec<Place> = Vec::new();
    let mut attempts = 0;
    while points.len() < count && attempts < 60 * count {
        attempts += 1;
        let c = (builder.candidate)(rng);
        let clear = builder
            .obstacles
            .iter()
            .all(|o| o.shape.distance(&c.position_m) >= clearance_m + builder.margin_m);
        let apart = points
            .iter()
            .chain(std::iter::once(&base))
            .all(|q| (q.position_m - c.position_m).norm() >= builder.spacing_m);
        if !clear || !apart || c.position_m.z < 1.0 {
            continue;
        }
        let heading_rad = match vehicle {
            // A quadrotor's camera faces the surface.
            Vehicle::Quadrotor => c.facing_rad,
            // A point mass faces it or flies past it, either way.
            Vehicle::PointMass => match rng.below(3) {
                0 => c.facing_rad,
                1 => c.facing_rad + FRAC_PI_2,
                _ => c.facing_rad - FRAC_PI_2,
            },
            Vehicle::Airship => c.facing_rad,
        };
        let speed_mps = match vehicle {
            Vehicle::Quadrotor => rng
                .uniform(0.3, 1.5)
                .clamp(p.speed_min_mps, p.speed_max_mps),
            Vehicle::PointMass => rng
                .uniform(
                    p.speed_min_mps,
                    (p.speed_min_mps + 1.5).min(p.speed_max_mps),
                )
                .max(p.speed_min_mps),
            Vehicle::Airship => rng.uniform(p.cruise_mps(), p.speed_max_mps),
        };
        let dwell_s = match vehicle {
            Vehicle::Quadrotor => rng.uniform(10.0, 90.0),
            Vehicle::PointMass => rng.uniform(0.0, 40.0),
            Vehicle::Airship => rng.uniform(0.0, 120.0),
        };
        points.push(Place {
            name: format!("{} {}", c.what, points.len() + 1),
            position_m: c.position_m,
            heading_rad,
            speed_mps: (speed_mps * 100.0).round() / 100.0,
            dwell_s: dwell_s.round(),
        });
    }
    Scene {
        clearance_m,
        obstacles: builder.obstacles,
        venturi: builder.venturi,
        base,
        points,
    }
}

/// A structure being built: its obstacles, where points go, where the base is.
struct Builder {
    obstacles: Vec<Obstacle>,
    venturi: Option<Region>,
    candidate: Box<dyn Fn(&mut Draw) -> Candidate>,
    /// The base is placed at this distance range from `centre_m`, at `base_z_m`.
    centre_m: Vector2<f64>,
    base_distance_m: (f64, f64),
    base_z_m: f64,
    /// Least distance between two points.
    spacing_m: f64,
    /// Least distance of a point outside the clearance of the obstacles it does not inspect.
    margin_m: f64,
}

impl Builder {
    fn base(&self, rng: &mut Draw, p: &Profile) -> Place {
        let clear_of =
            |q: &Vector3<f64>| self.obstacles.iter().all(|o| o.shape.distance(q) >= 10.0);
        let mut position = Vector3::new(self.centre_m.x, self.centre_m.y, self.base_z_m);
        for k in 0..100 {
            let chi = rng.angle();
            let d = rng.uniform(self.base_distance_m.0, self.base_distance_m.1)
                * (1.0 + 0.05 * k as f64);
            position = Vector3::new(
                self.centre_m.x + d * chi.cos(),
                self.centre_m.y + d * chi.sin(),
                self.base_z_m,
            );
            if clear_of(&position) {
                break;
            }
        }
        Place {
            name: "home".to_string(),
            position_m: position,
            heading_rad: rng.angle(),
            speed_mps: p.speed_min_mps,
            dwell_s: 0.0,
        }
    }
}

fn cylinder(name: String, centre: Vector2<f64>, radius_m: f64, z: (f64, f64)) -> Obstacle {
    Obstacle {
        name,
        shape: Shape::Cylinder {
            center_m: centre,
            radius_m,
            z_min_m: z.0,
            z_max_m: z.1,
        },
    }
}

fn cuboid(name: String, min_m: Vector3<f64>, max_m: Vector3<f64>) -> Obstacle {
    Obstacle {
        name,
        shape: Shape::Box(Aabb { min_m, max_m }),
    }
}

/// The distance off a surface an inspection point is placed at: 1.5-4 m outside the clearance.
fn stand_off(rng: &mut Draw, clearance_m: f64) -> f64 {
    clearance_m + rng.uniform(1.5, 4.0)
}

/// A point facing the side of a vertical cylinder (centre, radius) at height `z`.
fn around_cylinder(
    rng: &mut Draw,
    what: &'static str,
    centre: Vector2<f64>,
    radius_m: f64,
    clearance_m: f64,
    z: f64,
) -> Candidate {
    let theta = rng.angle();
    let d = radius_m + stand_off(rng, clearance_m);
    Candidate {
        what,
        position_m: Vector3::new(centre.x + d * theta.cos(), centre.y + d * theta.sin(), z),
        facing_rad: theta + PI,
    }
}

/// A point facing one vertical face of a box (not `skip` faces: 0 -x, 1 +x, 2 -y, 3 +y), at
/// height `z`, anywhere along the face.
fn beside_box(
    rng: &mut Draw,
    what: &'static str,
    b: &Aabb,
    clearance_m: f64,
    z: f64,
    faces: &[usize],
) -> Candidate {
    let face = faces[rng.below(faces.len())];
    let d = stand_off(rng, clearance_m);
    let (x, y, facing) = match face {
        0 => (b.min_m.x - d, rng.uniform(b.min_m.y, b.max_m.y), 0.0),
        1 => (b.max_m.x + d, rng.uniform(b.min_m.y, b.max_m.y), PI),
        2 => (rng.uniform(b.min_m.x, b.max_m.x), b.min_m.y - d, FRAC_PI_2),
        _ => (rng.uniform(b.min_m.x, b.max_m.x), b.max_m.y + d, -FRAC_PI_2),
    };
    Candidate {
        what,
        position_m: Vector3::new(x, y, z),
        facing_rad: facing,
    }
}

/// A multi-span bridge along x: a deck on piers between two abutments.
fn bridge(rng: &mut Draw, c: f64, planar: bool) -> Builder {
    let spans = rng.int(1, 5);
    let span_m = rng.uniform(20.0, 60.0).round();
    let length = spans as f64 * span_m;
    let width = rng.uniform(6.0, 16.0).round();
    let soffit = rng.uniform(8.0, 25.0).round();
    let thickness = rng.uniform(1.5, 3.5);
    let top = soffit + thickness;
    let abutment = rng.uniform(4.0, 10.0).round();
    let half = 0.5 * width;
    let mut obstacles = vec![
        cuboid(
            "deck".into(),
            Vector3::new(0.0, -half, soffit),
            Vector3::new(length, half, top),
        ),
        cuboid(
            "abutment west".into(),
            Vector3::new(-abutment, -half - 1.0, 0.0),
            Vector3::new(0.0, half + 1.0, top),
        ),
        cuboid(
            "abutment east".into(),
            Vector3::new(length, -half - 1.0, 0.0),
            Vector3::new(length + abutment, half + 1.0, top),
        ),
    ];
    // The piers: single columns, twin columns or walls.
    let kind = rng.below(3);
    let radius = match kind {
        0 => rng.uniform(1.0, 3.0),
        _ => rng.uniform(0.6, 1.5),
    };
    let wall = (rng.uniform(1.5, 3.0), rng.uniform(0.5, 0.85) * half);
    // (centre, radius) of every column, and every wall.
    let mut columns: Vec<(Vector2<f64>, f64)> = Vec::new();
    let mut walls: Vec<Aabb> = Vec::new();
    for k in 1..spans {
        let x = k as f64 * span_m;
        match kind {
            0 => columns.push((Vector2::new(x, 0.0), radius)),
            1 => {
                columns.push((Vector2::new(x, -0.5 * half), radius));
                columns.push((Vector2::new(x, 0.5 * half), radius));
            }
            _ => walls.push(Aabb {
                min_m: Vector3::new(x - 0.5 * wall.0, -wall.1, 0.0),
                max_m: Vector3::new(x + 0.5 * wall.0, wall.1, soffit),
            }),
        }
    }
    for (i, (centre, r)) in columns.iter().enumerate() {
        obstacles.push(cylinder(
            format!("pier P{}", i + 1),
            *centre,
            *r,
            (0.0, soffit),
        ));
    }
    for (i, w) in walls.iter().enumerate() {
        obstacles.push(cuboid(format!("pier P{}", i + 1), w.min_m, w.max_m));
    }
    let venturi = rng.chance(0.6).then(|| Region {
        name: "under deck".into(),
        factor: rng.uniform(1.1, 1.5),
        min_m: Vector3::new(0.0, -half, 0.0),
        max_m: Vector3::new(length, half, soffit),
    });
    let planar_z = rng.uniform(2.0, (soffit - c - 2.0).max(2.5));
    let ends = [
        Aabb {
            min_m: Vector3::new(-abutment, -half - 1.0, 0.0),
            max_m: Vector3::new(0.0, half + 1.0, top),
        },
        Aabb {
            min_m: Vector3::new(length, -half - 1.0, 0.0),
            max_m: Vector3::new(length + abutment, half + 1.0, top),
        },
    ];
    let candidate = move |rng: &mut Draw| -> Candidate {
        let pier_z = |rng: &mut Draw| {
            if planar {
                planar_z
            } else {
                rng.uniform(1.5, (soffit - c - 1.0).max(2.0))
            }
        };
        let along = |rng: &mut Draw| rng.uniform(2.0, length - 2.0);
        let roll = rng.below(100);
        let has_piers = !columns.is_empty() || !walls.is_empty();
        if planar || (has_piers && roll < 35) {
            if has_piers && (!planar || rng.chance(0.8)) {
                let z = pier_z(rng);
                if !columns.is_empty() {
                    let (centre, r) = columns[rng.below(columns.len())];
                    return around_cylinder(rng, "pier", centre, r, c, z);
                }
                let w = walls[rng.below(walls.len())];
                return beside_box(rng, "pier", &w, c, z, &[0, 1, 2, 3]);
            }
            let z = pier_z(rng);
            let end = rng.below(2);
            return beside_box(rng, "abutment", &ends[end], c, z, &[1 - end, 2, 3]);
        }
        match roll {
            0..=54 => {
                // Under the deck, at the soffit, heading along the deck or anywhere.
                let z = soffit - stand_off(rng, c);
                let facing = if rng.chance(0.6) {
                    [0.0, PI][rng.below(2)]
                } else {
                    rng.angle()
                };
                Candidate {
                    what: "soffit",
                    position_m: Vector3::new(along(rng), rng.uniform(-half, half), z),
                    facing_rad: facing,
                }
            }
            55..=64 => Candidate {
                // Between the piers, low under the deck.
                what: "under deck",
                position_m: Vector3::new(
                    along(rng),
                    rng.uniform(-half, half),
                    rng.uniform(2.0, 0.5 * soffit),
                ),
                facing_rad: [0.0, PI, FRAC_PI_2, -FRAC_PI_2][rng.below(4)],
            },
            65..=84 => {
                // Beside a deck edge (the fascia), facing it.
                let side = [-1.0, 1.0][rng.below(2)];
                let y = side * (half + stand_off(rng, c));
                Candidate {
                    what: "fascia",
                    position_m: Vector3::new(along(rng), y, rng.uniform(soffit, top)),
                    facing_rad: if side > 0.0 { -FRAC_PI_2 } else { FRAC_PI_2 },
                }
            }
            85..=94 => Candidate {
                what: "deck top",
                position_m: Vector3::new(
                    along(rng),
                    rng.uniform(-half, half),
                    top + stand_off(rng, c),
                ),
                facing_rad: if rng.chance(0.5) {
                    [0.0, PI][rng.below(2)]
                } else {
                    rng.angle()
                },
            },
            _ => {
                let end = rng.below(2);
                let z = pier_z(rng);
                beside_box(rng, "abutment", &ends[end], c, z, &[1 - end])
            }
        }
    };
    Builder {
        obstacles,
        venturi,
        candidate: Box::new(candidate),
        centre_m: Vector2::new(0.5 * length, 0.0),
        base_distance_m: (0.5 * length + 15.0, 0.5 * length + 50.0),
        base_z_m: if planar { planar_z } else { 0.0 },
        spacing_m: 3.0,
        margin_m: 0.5,
    }
}

/// A tower or a pylon with cross-arms.
fn tower(rng: &mut Draw, c: f64, planar: bool) -> Builder {
    let height = rng.uniform(25.0, 80.0).round();
    let round = rng.chance(0.5);
    let radius = rng.uniform(1.5, 5.0);
    let half = rng.uniform(2.0, 5.0);
    let mut obstacles = vec![if round {
        cylinder("tower".into(), Vector2::zeros(), radius, (0.0, height))
    } else {
        cuboid(
            "tower".into(),
            Vector3::new(-half, -half, 0.0),
            Vector3::new(half, half, height),
        )
    }];
    let size = if round { radius } else { half };
    // A pylon's cross-arm, along y, a few metres below the top.
    let arm = rng.chance(0.4).then(|| {
        let span = rng.uniform(6.0, 15.0);
        let z = height - rng.uniform(3.0, 8.0);
        let t = rng.uniform(0.5, 1.0);
        Aabb {
            min_m: Vector3::new(-t, -span, z),
            max_m: Vector3::new(t, span, z + 1.5),
        }
    });
    if let Some(a) = arm {
        obstacles.push(cuboid("cross-arm".into(), a.min_m, a.max_m));
    }
    let planar_z = rng.uniform(3.0, height - 1.0);
    let body = Aabb {
        min_m: Vector3::new(-half, -half, 0.0),
        max_m: Vector3::new(half, half, height),
    };
    let candidate = move |rng: &mut Draw| -> Candidate {
        let z = if planar {
            planar_z
        } else {
            rng.uniform(3.0, height - 1.0)
        };
        let roll = rng.below(100);
        if planar || roll < 70 {
            return if round {
                around_cylinder(rng, "side", Vector2::zeros(), radius, c, z)
            } else {
                beside_box(rng, "side", &body, c, z, &[0, 1, 2, 3])
            };
        }
        match (roll, arm) {
            (70..=84, Some(a)) => {
                // Under or at the tip of the cross-arm.
                let side = [-1.0, 1.0][rng.below(2)];
                if rng.chance(0.5) {
                    Candidate {
                        what: "arm tip",
                        position_m: Vector3::new(
                            0.0,
                            side * (a.max_m.y + stand_off(rng, c)),
                            rng.uniform(a.min_m.z, a.max_m.z),
                        ),
                        facing_rad: if side > 0.0 { -FRAC_PI_2 } else { FRAC_PI_2 },
                    }
                } else {
                    Candidate {
                        what: "under arm",
                        position_m: Vector3::new(
                            0.0,
                            side * rng.uniform(size + c + 2.0, a.max_m.y),
                            a.min_m.z - stand_off(rng, c),
                        ),
                        facing_rad: [0.0, PI][rng.below(2)],
                    }
                }
            }
            _ => Candidate {
                what: "top",
                position_m: Vector3::new(
                    rng.uniform(-size, size),
                    rng.uniform(-size, size),
                    height + stand_off(rng, c),
                ),
                facing_rad: rng.angle(),
            },
        }
    };
    Builder {
        obstacles,
        venturi: None,
        candidate: Box::new(candidate),
        centre_m: Vector2::zeros(),
        base_distance_m: (20.0, 60.0),
        base_z_m: if planar { planar_z } else { 0.0 },
        spacing_m: 3.0,
        margin_m: 0.5,
    }
}

/// A building, sometimes with a lower wing on its east side.
fn facade(rng: &mut Draw, c: f64, planar: bool) -> Builder {
    let lx = rng.uniform(20.0, 80.0).round();
    let ly = rng.uniform(10.0, 30.0).round();
    let height = rng.uniform(10.0, 40.0).round();
    let main = Aabb {
        min_m: Vector3::zeros(),
        max_m: Vector3::new(lx, ly, height),
    };
    let mut obstacles = vec![cuboid("building".into(), main.min_m, main.max_m)];
    let wing = rng.chance(0.5).then(|| Aabb {
        min_m: Vector3::new(lx, 0.0, 0.0),
        max_m: Vector3::new(
            lx + rng.uniform(8.0, 20.0).round(),
            rng.uniform(8.0, ly).round(),
            rng.uniform(5.0, (height - 3.0).max(6.0)).round(),
        ),
    });
    if let Some(w) = wing {
        obstacles.push(cuboid("wing".into(), w.min_m, w.max_m));
    }
    let low = wing.map_or(height, |w| w.max_m.z);
    let planar_z = rng.uniform(2.0, (low - 1.0).max(2.5));
    let candidate = move |rng: &mut Draw| -> Candidate {
        let roll = rng.below(100);
        if planar || roll < 75 {
            let on_wing = wing.is_some() && rng.chance(0.25);
            let (b, faces): (Aabb, &[usize]) = match wing {
                Some(w) if on_wing => (w, &[1, 2, 3]),
                Some(_) => (main, &[0, 2, 3]),
                None => (main, &[0, 1, 2, 3]),
            };
            let z = if planar {
                planar_z
            } else {
                rng.uniform(2.0, b.max_m.z - 1.0)
            };
            return beside_box(rng, "facade", &b, c, z, faces);
        }
        let b = match wing {
            Some(w) if rng.chance(0.3) => w,
            _ => main,
        };
        Candidate {
            what: "roof",
            position_m: Vector3::new(
                rng.uniform(b.min_m.x, b.max_m.x),
                rng.uniform(b.min_m.y, b.max_m.y),
                b.max_m.z + stand_off(rng, c),
            ),
            facing_rad: rng.angle(),
        }
    };
    Builder {
        obstacles,
        venturi: None,
        candidate: Box::new(candidate),
        centre_m: Vector2::new(0.5 * lx, 0.5 * ly),
        base_distance_m: (0.5 * lx + 15.0, 0.5 * lx + 50.0),
        base_z_m: if planar { planar_z } else { 0.0 },
        spacing_m: 3.0,
        margin_m: 0.5,
    }
}

/// An airship survey: points a few kilometres apart at altitude, a few masts.
fn survey(rng: &mut Draw) -> Builder {
    let radius = rng.uniform(1000.0, 4000.0);
    let obstacles: Vec<Obstacle> = (0..rng.below(3))
        .map(|k| {
            let chi = rng.angle();
            let d = rng.uniform(0.3, 0.9) * radius;
            cylinder(
                format!("mast {}", k + 1),
                Vector2::new(d * chi.cos(), d * chi.sin()),
                rng.uniform(5.0, 15.0).round(),
                (0.0, rng.uniform(100.0, 300.0).round()),
            )
        })
        .collect();
    let candidate = move |rng: &mut Draw| -> Candidate {
        let chi = rng.angle();
        let d = radius * rng.uniform(0.2, 1.0);
        Candidate {
            what: "survey",
            position_m: Vector3::new(
                (d * chi.cos()).round(),
                (d * chi.sin()).round(),
                rng.uniform(80.0, 300.0).round(),
            ),
            facing_rad: rng.angle(),
        }
    };
    Builder {
        obstacles,
        venturi: None,
        candidate: Box::new(candidate),
        centre_m: Vector2::zeros(),
        base_distance_m: (0.0, 200.0),
        base_z_m: 0.0,
        spacing_m: 400.0,
        margin_m: 100.0,
    }
}

impl Scene {
    /// An endurance for one to three tours: a nearest-neighbour tour of every point at the
    /// vehicle's cruise speed with its dwells (a loiter's whole orbits for a vehicle that cannot
    /// hover), split into tours, and at least twice the
    /// out-and-back to the farthest point.
    pub(crate) fn endurance_s(&self, p: &Profile, rng: &mut Draw) -> f64 {
        let v = p.cruise_mps();
        let turn_s = 360.0 / p.turn_rate_degps;
        let mut left: Vec<&Place> = self.points.iter().collect();
        let mut at = self.base.position_m;
        let mut total = 0.0;
        while !left.is_empty() {
            let (k, d) = left
                .iter()
                .enumerate()
                .map(|(k, q)| (k, (q.position_m - at).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0, 0.0));
            let q = left.swap_remove(k);
            total += d / v + p.on_point_s(q.dwell_s) + turn_s;
            at = q.position_m;
        }
        total += (at - self.base.position_m).norm() / v;
        let single = self
            .points
            .iter()
            .map(|q| {
                2.0 * (q.position_m - self.base.position_m).norm() / v
                    + p.on_point_s(q.dwell_s)
                    + 2.0 * turn_s
            })
            .fold(0.0, f64::max);
        let tours = rng.int(1, 3) as f64;
        (1.4 * total / tours).max(2.0 * single) + 60.0
    }
}
