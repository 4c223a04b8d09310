//! The shape of the language: which items, fields and words exist where. The checker's lowering
//! (`items.rs`) follows these lists, "did you mean" suggestions come from them, and a test keeps
//! them equal to the grammar's keyword list.

/// Items of the `mission { ... }` block.
pub const MISSION_ITEMS: &[&str] = &[
    "origin",
    "vehicle",
    "limits",
    "wind",
    "obstacles",
    "base",
    "inspect",
    "waypoint",
    "track",
    "survey",
    "supervise",
    "planner",
    "control",
];

pub const ORIGIN_KEYS: &[&str] = &["lat", "lon", "alt"];

pub const VEHICLE_KINDS: &[&str] = &["point_mass", "quadrotor", "airship"];

pub const POINT_MASS_FIELDS: &[&str] = &["endurance", "reserve", "turnaround"];
pub const QUADROTOR_FIELDS: &[&str] = &[
    "mass",
    "inertia",
    "arm",
    "thrust",
    "endurance",
    "reserve",
    "turnaround",
];
pub const AIRSHIP_FIELDS: &[&str] = &[
    "volume",
    "mass",
    "added_mass_coefficients",
    "lift_coefficient",
    "drag_coefficient",
    "thrust",
    "thrust_rate",
    "bank",
    "bank_rate",
    "attack",
    "attack_rate",
    "endurance",
    "reserve",
    "turnaround",
];

pub const LIMITS_FIELDS: &[&str] = &["speed", "path_angle", "climb_rate", "turn_rate", "accel"];

pub const WIND_ITEMS: &[&str] = &["steady", "gust", "venturi"];
pub const STEADY_KEYS: &[&str] = &["from"];
pub const GUST_KEYS: &[&str] = &["at", "for"];
pub const VENTURI_KEYS: &[&str] = &["factor", "in", "box"];

pub const OBSTACLE_ITEMS: &[&str] = &["clearance", "box", "cylinder"];
pub const CYLINDER_KEYS: &[&str] = &["center", "radius", "height"];

pub const NODE_KEYS: &[&str] = &["at", "path_angle", "heading", "speed"];
pub const INSPECT_KEYS: &[&str] = &["at", "path_angle", "heading", "speed", "dwell"];

/// The clauses of `survey` (docs/language.md 4.7).
pub const SURVEY_KEYS: &[&str] = &[
    "of", "face", "standoff", "spacing", "fov", "overlap", "height", "in", "box", "speed", "dwell",
];
/// The faces of a box a `survey ... face` names: the box's top and bottom, and its side faces
/// by the direction their outward normal points.
pub const SURVEY_FACES: &[&str] = &["top", "bottom", "east", "west", "north", "south"];

pub const TRACK_ITEMS: &[&str] = &["initial", "line", "turn"];
pub const INITIAL_KEYS: &[&str] = &["at", "path_angle", "heading", "speed"];
pub const SEGMENT_KEYS: &[&str] = &["path_angle", "heading", "speed", "for"];

pub const SUPERVISE_FIELDS: &[&str] = &[
    "period",
    "position_tolerance",
    "arrival_tolerance",
    "point_tolerance",
];

pub const PLANNER_FIELDS: &[&str] = &["trajectory", "intervals", "routing_time", "seed"];
pub const TRAJECTORY_METHODS: &[&str] = &["optimal", "fast"];

pub const CONTROL_KINDS: &[&str] = &["rclf"];
pub const CONTROL_FIELDS: &[&str] = &["Q", "R_scale", "M", "operating_point", "law"];
/// The values of `control rclf { law ... }`.
pub const CONTROL_LAWS: &[&str] = &["thesis", "product"];
pub const OPERATING_POINT_KEYS: &[&str] = &["path_angle", "heading", "speed"];

/// Function-like values: `diag(...)`.
pub const CALLS: &[&str] = &["diag"];

/// The top-level item.
pub const TOP: &[&str] = &["mission"];

/// Every word the language uses, each once.
pub fn all_words() -> Vec<&'static str> {
    let lists: &[&[&str]] = &[
        TOP,
        MISSION_ITEMS,
        ORIGIN_KEYS,
        VEHICLE_KINDS,
        POINT_MASS_FIELDS,
        QUADROTOR_FIELDS,
        AIRSHIP_FIELDS,
        LIMITS_FIELDS,
        WIND_ITEMS,
        STEADY_KEYS,
        GUST_KEYS,
        VENTURI_KEYS,
        OBSTACLE_ITEMS,
        CYLINDER_KEYS,
        NODE_KEYS,
        INSPECT_KEYS,
        SURVEY_KEYS,
        SURVEY_FACES,
        TRACK_ITEMS,
        INITIAL_KEYS,
        SEGMENT_KEYS,
        SUPERVISE_FIELDS,
        PLANNER_FIELDS,
        TRAJECTORY_METHODS,
        CONTROL_KINDS,
        CONTROL_FIELDS,
        CONTROL_LAWS,
        OPERATING_POINT_KEYS,
        CALLS,
    ];
    let mut words: Vec<&str> = lists.iter().flat_map(|l| l.iter().copied()).collect();
    words.sort_unstable();
    words.dedup();
    words
}

/// The statements a block admits, by its item's keyword (`""`: the file's top level); a
/// vehicle's depend on its kind, among the `words` of its line (an airship's when none is).
/// Empty for an item that has no block. Used by completion and by the syntax error of an
/// unclosed block (a statement its block does not admit cannot be inside it).
pub fn fields_of<S: AsRef<str>>(container: &str, words: &[S]) -> &'static [&'static str] {
    match container {
        "" => TOP,
        "mission" => MISSION_ITEMS,
        "vehicle" => match words
            .iter()
            .find_map(|w| VEHICLE_KINDS.iter().find(|k| **k == w.as_ref()))
        {
            Some(&"point_mass") => POINT_MASS_FIELDS,
            Some(&"quadrotor") => QUADROTOR_FIELDS,
            _ => AIRSHIP_FIELDS,
        },
        "limits" => LIMITS_FIELDS,
        "wind" => WIND_ITEMS,
        "obstacles" => OBSTACLE_ITEMS,
        "track" => TRACK_ITEMS,
        "supervise" => SUPERVISE_FIELDS,
        "planner" => PLANNER_FIELDS,
        "control" => CONTROL_FIELDS,
        _ => &[],
    }
}

/// Where a word is a field, for "`mass` belongs in the `vehicle` block" hints.
pub fn home_of(word: &str) -> Option<&'static str> {
    let homes: &[(&[&str], &str)] = &[
        (AIRSHIP_FIELDS, "the `vehicle` block"),
        (QUADROTOR_FIELDS, "the `vehicle` block"),
        (LIMITS_FIELDS, "the `limits` block"),
        (WIND_ITEMS, "the `wind` block"),
        (OBSTACLE_ITEMS, "the `obstacles` block"),
        (TRACK_ITEMS, "the `track` block"),
        (SUPERVISE_FIELDS, "the `supervise` block"),
        (PLANNER_FIELDS, "the `planner` block"),
        (CONTROL_FIELDS, "the `control rclf` block"),
        (MISSION_ITEMS, "the `mission` block"),
    ];
    homes
        .iter()
        .find(|(list, _)| list.contains(&word))
        .map(|(_, home)| *home)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_words_are_exactly_the_grammar_keywords() {
        let mut grammar = crate::syntax::grammar_keywords();
        grammar.sort_unstable();
        assert_eq!(grammar, all_words());
    }
}
