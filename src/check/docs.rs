//! One line of documentation per word of the schema, where it is used (editors show it on
//! hover and completion). The text follows `docs/language.md`, section 4; a test keeps every
//! word of every list of `schema.rs` documented.

use super::schema;

/// `(container, word, doc)`. The container is the head of the statement or block the word
/// appears in: `""` for the top level, `mission` for its items, `place` for the clauses of
/// `base`, `inspect`, `waypoint` and the track's `initial`, `segment` for `line` and `turn`.
const DOCS: &[(&str, &str, &str)] = &[
    ("", "mission", "The mission: a name and a block of items (exactly one per file)."),
    ("mission", "origin", "Optional WGS-84 anchor of the local east-north-up frame."),
    ("mission", "vehicle", "The vehicle: a name, its kind (`point_mass`, `quadrotor`, `airship`) and its fields."),
    ("mission", "limits", "State and control limits of the kinematic model (thesis Table 4.1)."),
    ("mission", "wind", "The forecast wind (`steady`), unknown gusts and Venturi regions; calm when absent."),
    ("mission", "obstacles", "Obstacles (boxes, vertical cylinders) and the clearance kept from them."),
    ("mission", "base", "The base configuration: where every tour starts and ends."),
    ("mission", "inspect", "An inspection point, visited once in a tour chosen by the router."),
    ("mission", "waypoint", "A way-configuration, flown from the base in the order written."),
    ("mission", "survey", "Inspection points generated over an obstacle's surface: rings around a cylinder, a grid on a box face."),
    ("mission", "track", "A reference for the controller to follow (thesis 4.4.1), no planning."),
    ("mission", "supervise", "The supervision level (thesis 3.3.3): periodic and anticipated updates."),
    ("mission", "planner", "Trajectory generator and routing settings."),
    ("mission", "control", "The `rclf` tracking controller (thesis 4.4, 4.5) and its weights."),
    ("origin", "lat", "Latitude of the local frame's origin, an angle within -90 deg .. 90 deg."),
    ("origin", "lon", "Longitude of the local frame's origin, an angle within -180 deg .. 180 deg."),
    ("origin", "alt", "Altitude of the origin, a length (default 0 m)."),
    ("vehicle", "point_mass", "The kinematic point-mass model alone (thesis 4.24)."),
    ("vehicle", "quadrotor", "A quadrotor: 12-state rigid body flown by the autopilot on the kinematic reference."),
    ("vehicle", "airship", "An airship: the augmented 9-state model (thesis 4.39-4.48)."),
    ("vehicle", "endurance", "Maximum flight time of one tour (one battery), a duration > 0."),
    ("vehicle", "reserve", "Flight time kept in reserve on every tour: the planner fits tours in endurance minus reserve, a duration >= 0 below the endurance; default 0 s."),
    ("vehicle", "turnaround", "Ground time at the base between two tours (battery swap), a duration >= 0; default 0 s."),
    ("vehicle", "mass", "Vehicle mass m, > 0."),
    ("vehicle", "inertia", "Principal moments of inertia about body x, y, z (kg*m^2), each > 0."),
    ("vehicle", "arm", "Distance from the centre to each rotor, a length > 0."),
    ("vehicle", "thrust", "Thrust range min .. max: total collective rotor thrust (quadrotor, max must reach m*g0) or propulsive thrust T (airship); min >= 0."),
    ("vehicle", "volume", "Hull volume, > 0."),
    ("vehicle", "added_mass_coefficients", "k_x, k_y, k_z (plain): the added masses are k*rho*volume; each >= 0."),
    ("vehicle", "lift_coefficient", "Lift coefficient C_L0 (plain), >= 0."),
    ("vehicle", "drag_coefficient", "Drag coefficient C_D0 (plain), >= 0."),
    ("vehicle", "thrust_rate", "Bounds of the thrust rate T-dot, a force rate range."),
    ("vehicle", "bank", "Bounds of the bank angle sigma."),
    ("vehicle", "bank_rate", "Bounds of the bank rate sigma-dot, an angular rate range."),
    ("vehicle", "attack", "Bounds of the angle of attack alpha."),
    ("vehicle", "attack_rate", "Bounds of the attack rate alpha-dot, an angular rate range."),
    ("limits", "speed", "Airspeed V range; min > 0, max is the V_max of the wind and endurance rules."),
    ("limits", "path_angle", "Flight-path angle gamma range, strictly inside -90 deg .. 90 deg (with `climb_rate`: a 3D mission)."),
    ("limits", "climb_rate", "Path-angle rate gamma-dot range, an angular rate (not a vertical speed); must contain 0."),
    ("limits", "turn_rate", "Heading rate chi-dot range, an angular rate; must contain 0."),
    ("limits", "accel", "Airspeed rate V-dot range, an acceleration; must contain 0."),
    ("wind", "steady", "A piecewise-constant forecast segment known to the planner: wind velocity (x, y, z) from a time on."),
    ("wind", "gust", "A 1-cosine gust unknown to the planner: peak velocity, start and duration."),
    ("wind", "venturi", "A box where the wind is multiplied by a factor (Venturi effect)."),
    ("steady", "from", "Mission time at which this segment starts, a duration >= 0 (default 0 s)."),
    ("gust", "at", "Start time t0 of the gust, a duration >= 0."),
    ("gust", "for", "Duration d of the gust, > 0."),
    ("venturi", "factor", "Multiplier F of the wind inside the box (plain), > 0."),
    ("venturi", "in", "Connective word before `box`."),
    ("venturi", "box", "The region: an axis-aligned box, low corner .. high corner (lengths)."),
    ("obstacles", "clearance", "Minimum distance kept from every obstacle, a length >= 0 (default 1 m)."),
    ("obstacles", "box", "A solid axis-aligned box obstacle: name, low corner .. high corner."),
    ("obstacles", "cylinder", "A vertical cylinder obstacle: name, `center`, `radius`, `height`."),
    ("cylinder", "center", "(x, y) of the cylinder's vertical axis, a length."),
    ("cylinder", "radius", "Radius of the cylinder, a length > 0."),
    ("cylinder", "height", "Vertical extent z0 .. z1 of the cylinder."),
    ("place", "at", "Position (x, y, z) in the local east-north-up frame."),
    ("place", "path_angle", "Flight-path angle gamma of the configuration (default 0; 0 in a planar mission)."),
    ("place", "heading", "Heading chi from +x (east) toward +y (north), normalised to [0 deg, 360 deg)."),
    ("place", "speed", "Airspeed V of the configuration, within the `speed` limits."),
    ("place", "dwell", "Time spent inspecting at the point, a duration >= 0 (`inspect` only; default 0 s)."),
    ("survey", "of", "The obstacle surveyed, by name: a `cylinder` (rings around it) or a `box` (a grid on one `face`)."),
    ("survey", "face", "The face of a box surveyed: `top`, `bottom` (the soffit of a deck) or a side, `east`, `west`, `north`, `south`."),
    ("survey", "standoff", "Distance from the surface to the points, a length >= the clearance."),
    ("survey", "spacing", "Largest distance between neighbouring image centres on the surface, a length > 0 (or `fov` and `overlap`)."),
    ("survey", "fov", "Camera field of view, an angle in (0, 180) deg: spacing = 2 standoff tan(fov / 2) (1 - overlap)."),
    ("survey", "overlap", "Overlap of neighbouring images with `fov`, a plain fraction in [0, 1)."),
    ("survey", "height", "Vertical band z0 .. z1 of a cylinder surveyed (default: the whole cylinder)."),
    ("survey", "in", "Connective word before `box`."),
    ("survey", "box", "Restricts a box face to its part inside this box, low corner .. high corner."),
    ("survey", "speed", "Airspeed V of the generated points, within the limits (default: the `speed` limit's minimum)."),
    ("survey", "dwell", "Time spent at each generated point, a duration >= 0 (default 0 s)."),
    ("survey", "top", "The top face of the box; the camera looks down."),
    ("survey", "bottom", "The bottom face of the box (a deck's soffit); the camera looks up."),
    ("survey", "east", "The face of the box facing +x (east)."),
    ("survey", "west", "The face of the box facing -x (west)."),
    ("survey", "north", "The face of the box facing +y (north)."),
    ("survey", "south", "The face of the box facing -y (south)."),
    ("track", "initial", "The reference's starting configuration (exactly once)."),
    ("track", "line", "A straight segment: constant path angle, heading and speed for a duration."),
    ("track", "turn", "A turn: heading swept linearly from H0 to H1 over a duration."),
    ("segment", "path_angle", "Constant flight-path angle gamma of the segment (default 0)."),
    ("segment", "heading", "Heading: constant (line), or the range H0 .. H1 swept by a turn (not normalised)."),
    ("segment", "speed", "Constant airspeed V of the segment."),
    ("segment", "for", "Duration of the segment, > 0."),
    ("supervise", "period", "Period of the periodic re-planning updates, a duration > 0 (default 2 s)."),
    ("supervise", "position_tolerance", "Distance to the reference above which an anticipated update occurs, > 0 (default 1.5 m)."),
    ("supervise", "arrival_tolerance", "Arrival-time drift above which an anticipated update occurs (3.84), > 0 (default 3 s)."),
    ("supervise", "point_tolerance", "Inspection accuracy: a hovering vehicle holds a point once this close, > 0 (default 0.3 m)."),
    ("planner", "trajectory", "Trajectory generator: `optimal` (direct collocation, default) or `fast` (Algorithm 3.1)."),
    ("planner", "optimal", "Minimum-time trajectories by direct collocation."),
    ("planner", "fast", "The geometric generator of Algorithm 3.1 (spirals and common tangent)."),
    ("planner", "intervals", "Collocation intervals N, a whole number 2 .. 10000 (default 60)."),
    ("planner", "routing_time", "Time budget of the routing metaheuristic, > 0 (default 5 s)."),
    ("planner", "seed", "Random seed, a whole number 0 .. 2^53 (default 0)."),
    ("control", "rclf", "The robust control Lyapunov function controller (thesis 4.4, 4.5)."),
    ("control", "Q", "State weight of the Riccati equation (4.26), `diag(...)` of n entries >= 0."),
    ("control", "R_scale", "S in R = S diag(1/u_max^2) (4.32), plain, > 0 (default 1e4)."),
    ("control", "M", "Weight of phi_v(e) = e'Me in the min-norm law (4.30), `diag(...)` of n entries >= 0."),
    ("control", "operating_point", "A gain-schedule point: `path_angle`, `heading`, `speed` (repeatable)."),
    ("control", "law", "`product` (default: smooth commands, a wind estimate) or `thesis` (the law as in the thesis)."),
    ("law", "thesis", "The thesis's min-norm law (4.23, 4.30), told the forecast wind."),
    ("law", "product", "The min-norm law made continuous, told a wind estimate from measured air and ground velocity."),
    ("operating_point", "path_angle", "Path angle gamma of the operating point (default 0)."),
    ("operating_point", "heading", "Heading chi of the operating point, normalised to [0 deg, 360 deg)."),
    ("operating_point", "speed", "Airspeed V of the operating point, within the `speed` limits."),
    ("Q", "diag", "A diagonal matrix: `diag(a, b, ...)`, plain numbers."),
];

/// The container a statement's words are documented under: its head, with the places and the
/// track segments, which share their clauses, folded together.
pub fn container(head: &str) -> &str {
    match head {
        "base" | "inspect" | "waypoint" | "initial" => "place",
        "line" | "turn" => "segment",
        "M" => "Q",
        other => other,
    }
}

/// The documentation of `word` used inside `container` (a statement's or block's head; see
/// [`container`]). `diag` is documented everywhere.
pub fn doc(container_head: &str, word: &str) -> Option<&'static str> {
    let c = container(container_head);
    DOCS.iter()
        .find(|(k, w, _)| *k == c && *w == word)
        .or_else(|| DOCS.iter().find(|(_, w, _)| *w == word && word == "diag"))
        .map(|(_, _, d)| *d)
}

/// Every `(container, list)` of the schema, for the test that keeps the docs complete.
pub fn schema_lists() -> Vec<(&'static str, &'static [&'static str])> {
    vec![
        ("", schema::TOP),
        ("mission", schema::MISSION_ITEMS),
        ("origin", schema::ORIGIN_KEYS),
        ("vehicle", schema::VEHICLE_KINDS),
        ("vehicle", schema::POINT_MASS_FIELDS),
        ("vehicle", schema::QUADROTOR_FIELDS),
        ("vehicle", schema::AIRSHIP_FIELDS),
        ("limits", schema::LIMITS_FIELDS),
        ("wind", schema::WIND_ITEMS),
        ("steady", schema::STEADY_KEYS),
        ("gust", schema::GUST_KEYS),
        ("venturi", schema::VENTURI_KEYS),
        ("obstacles", schema::OBSTACLE_ITEMS),
        ("cylinder", schema::CYLINDER_KEYS),
        ("base", schema::NODE_KEYS),
        ("inspect", schema::INSPECT_KEYS),
        ("survey", schema::SURVEY_KEYS),
        ("survey", schema::SURVEY_FACES),
        ("track", schema::TRACK_ITEMS),
        ("initial", schema::INITIAL_KEYS),
        ("line", schema::SEGMENT_KEYS),
        ("supervise", schema::SUPERVISE_FIELDS),
        ("planner", schema::PLANNER_FIELDS),
        ("planner", schema::TRAJECTORY_METHODS),
        ("control", schema::CONTROL_KINDS),
        ("control", schema::CONTROL_FIELDS),
        ("law", schema::CONTROL_LAWS),
        ("operating_point", schema::OPERATING_POINT_KEYS),
        ("Q", schema::CALLS),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_word_is_documented_where_it_is_used() {
        let missing: Vec<String> = schema_lists()
            .into_iter()
            .flat_map(|(c, list)| list.iter().map(move |w| (c, *w)))
            .filter(|(c, w)| doc(c, w).is_none())
            .map(|(c, w)| format!("{c}/{w}"))
            .collect();
        assert!(missing.is_empty(), "undocumented: {missing:?}");
    }

    #[test]
    fn every_doc_entry_is_a_schema_word_of_its_container() {
        let lists = schema_lists();
        for (c, w, _) in DOCS {
            let used = lists
                .iter()
                .any(|(k, list)| container(k) == *c && list.contains(w));
            assert!(used, "{c}/{w} is documented but not in the schema there");
        }
    }

    #[test]
    fn places_share_their_clause_docs() {
        assert_eq!(doc("inspect", "speed"), doc("base", "speed"));
        assert_ne!(doc("inspect", "speed"), doc("limits", "speed"));
        assert!(doc("limits", "dwell").is_none());
    }
}
