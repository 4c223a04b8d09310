//! Every diagnostic the checker can report. Codes are stable: tools and tests match on them.
//! Messages say what was found and what was expected; the help line proposes the fix.

use crate::span::Span;
use miette::Diagnostic;
use thiserror::Error;

#[derive(Debug, Clone, Error, Diagnostic, PartialEq)]
pub enum CheckError {
    #[error("unknown item `{name}` in {context}")]
    #[diagnostic(code(mission::unknown_item))]
    UnknownItem {
        name: String,
        context: String,
        #[label("not an item of {context}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("unknown field `{field}` in `{item}`")]
    #[diagnostic(code(mission::unknown_field))]
    UnknownField {
        field: String,
        item: String,
        #[label("unknown field")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` belongs to {owners}, not to {kind}")]
    #[diagnostic(code(mission::field_not_for_kind))]
    FieldNotForKind {
        field: String,
        /// E.g. "an airship vehicle".
        kind: String,
        owners: String,
        #[label("not a field of {kind}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("unknown {what} `{found}`")]
    #[diagnostic(code(mission::unknown_choice))]
    UnknownChoice {
        what: String,
        found: String,
        #[label("expected one of {options}")]
        span: Span,
        options: String,
        #[help]
        help: String,
    },

    #[error("unknown unit `{unit}`")]
    #[diagnostic(code(mission::unknown_unit))]
    UnknownUnit {
        unit: String,
        #[label("unknown unit")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("unit exponent out of range in `{unit}`")]
    #[diagnostic(
        code(mission::unit_exponent),
        help("unit exponents are small integers such as `m^3` or `s^-2`")
    )]
    UnitExponent {
        unit: String,
        #[label("exponent too large")]
        span: Span,
    },

    #[error("`{field}` expects {expected}, found {found}")]
    #[diagnostic(code(mission::unit_mismatch))]
    UnitMismatch {
        field: String,
        expected: String,
        found: String,
        #[label("this is {found}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` needs a unit: it is {expected}")]
    #[diagnostic(code(mission::missing_unit))]
    MissingUnit {
        field: String,
        expected: String,
        #[label("a bare number is dimensionless")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` is a plain number and takes no unit")]
    #[diagnostic(code(mission::unexpected_unit))]
    UnexpectedUnit {
        field: String,
        #[label("remove this unit")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` expects {expected}, found {found}")]
    #[diagnostic(code(mission::wrong_value))]
    WrongValue {
        field: String,
        expected: String,
        found: String,
        #[label("expected {expected}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` expects {expected} components, found {found}")]
    #[diagnostic(code(mission::vector_length))]
    VectorLength {
        field: String,
        expected: usize,
        found: usize,
        #[label("{found} components")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` has no value")]
    #[diagnostic(code(mission::missing_value))]
    MissingValue {
        field: String,
        #[label("expected {expected} after this")]
        span: Span,
        expected: String,
        #[help]
        help: String,
    },

    #[error("{found} is not expected in `{item}`")]
    #[diagnostic(code(mission::unexpected_argument))]
    UnexpectedArgument {
        item: String,
        found: String,
        #[label("not expected here")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{item}` needs a name")]
    #[diagnostic(code(mission::missing_name))]
    MissingName {
        item: String,
        #[label("name missing here")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{item}` is missing its `{field}`")]
    #[diagnostic(code(mission::missing_field))]
    MissingField {
        item: String,
        field: String,
        #[label("`{field}` missing")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("the {container} has no `{item}`")]
    #[diagnostic(code(mission::missing_item))]
    MissingItem {
        item: String,
        container: String,
        #[label("this {container} needs a `{item}`")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{item}` is given twice")]
    #[diagnostic(code(mission::duplicate_item), help("keep one of them"))]
    DuplicateItem {
        item: String,
        #[label("second `{item}`")]
        span: Span,
        #[label("first given here")]
        first: Span,
    },

    #[error("the name \"{name}\" is used twice")]
    #[diagnostic(
        code(mission::duplicate_name),
        help("names identify points, obstacles, gusts and regions in plans and reports: make each unique")
    )]
    DuplicateName {
        name: String,
        #[label("second use")]
        span: Span,
        #[label("first use")]
        first: Span,
    },

    #[error("the range of `{field}` is empty: both ends are {value}")]
    #[diagnostic(code(mission::empty_range))]
    EmptyRange {
        field: String,
        value: String,
        #[label("empty range")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("the range of `{field}` is inverted: {low} is above {high}")]
    #[diagnostic(
        code(mission::inverted_range),
        help("write the smaller value first: `{high} .. {low}`")
    )]
    InvertedRange {
        field: String,
        low: String,
        high: String,
        #[label("low end above high end")]
        span: Span,
    },

    #[error("`{field}` must be {requirement}, found {value}")]
    #[diagnostic(code(mission::out_of_domain))]
    OutOfDomain {
        field: String,
        requirement: String,
        value: String,
        #[label("must be {requirement}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("`{field}` must be a whole number from {min} to {max}, found {value}")]
    #[diagnostic(code(mission::not_an_integer))]
    NotAnInteger {
        field: String,
        value: String,
        min: String,
        max: String,
        #[label("not a whole number from {min} to {max}")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("number too large: `{text}` overflows a double-precision number (in SI units)")]
    #[diagnostic(
        code(mission::number_not_finite),
        help("numbers must be finite double-precision values (magnitude below about 1.8e308)")
    )]
    NumberNotFinite {
        text: String,
        #[label("overflows")]
        span: Span,
    },

    #[error("a mission has inspection points, waypoints or a track, not both `{first_kind}` and `{second_kind}`")]
    #[diagnostic(code(mission::mixed_task))]
    MixedTask {
        first_kind: String,
        second_kind: String,
        #[label("`{second_kind}` here")]
        span: Span,
        #[label("but the mission already has `{first_kind}`")]
        first: Span,
        #[help]
        help: String,
    },

    #[error("the mission has nothing to fly")]
    #[diagnostic(
        code(mission::missing_task),
        help("add `inspect` points (routed tours), `waypoint`s (flown in order) or a `track {{ ... }}` reference")
    )]
    MissingTask {
        #[label("no inspect, waypoint or track in this mission")]
        span: Span,
    },

    #[error("{what} is {value}, outside the limit {limit}")]
    #[diagnostic(code(mission::outside_limits))]
    OutsideLimits {
        what: String,
        value: String,
        limit: String,
        #[label("outside the limits")]
        span: Span,
        #[label("limit set here")]
        limit_span: Option<Span>,
        #[help]
        help: String,
    },

    #[error("the vehicle is not strongly accessible: {reason}")]
    #[diagnostic(code(mission::not_accessible))]
    NotAccessible {
        reason: String,
        #[label("{label}")]
        span: Span,
        label: String,
        #[help]
        help: String,
    },

    #[error("the forecast wind reaches {wind_mps} m/s, not below the maximum speed {max_mps} m/s: the vehicle is not controllable")]
    #[diagnostic(code(mission::wind_exceeds_speed))]
    WindExceedsSpeed {
        wind_mps: String,
        max_mps: String,
        #[label("wind of {wind_mps} m/s{where_}")]
        span: Span,
        where_: String,
        #[label("maximum speed")]
        limit_span: Span,
        #[help]
        help: String,
    },

    #[error("the limits ask more of {kind} \"{vehicle}\" than {capacity}: {demand}")]
    #[diagnostic(code(mission::limits_beyond_vehicle), severity(Warning))]
    LimitsBeyondVehicle {
        /// `quadrotor` or `airship`.
        kind: &'static str,
        vehicle: String,
        /// What bounds it: "its tilt gives", "its lift and bank give".
        capacity: &'static str,
        demand: String,
        #[label("{label}")]
        span: Span,
        label: String,
        #[help]
        help: String,
    },

    #[error("gust \"{gust}\" reaches {wind_mps} m/s between {from_s} s and {to_s} s, not below the maximum speed {max_mps} m/s")]
    #[diagnostic(code(mission::gust_exceeds_speed), severity(Warning))]
    GustExceedsSpeed {
        gust: String,
        wind_mps: String,
        max_mps: String,
        from_s: String,
        to_s: String,
        #[label("the vehicle cannot hold its ground in this gust")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("{point} is {relation}")]
    #[diagnostic(code(mission::point_in_obstacle))]
    PointInObstacle {
        point: String,
        /// "inside obstacle \"deck\"" or "1.5 m from obstacle \"deck\", closer than ...".
        relation: String,
        #[label("too close")]
        span: Span,
        #[label("obstacle")]
        obstacle_span: Span,
        #[help]
        help: String,
    },

    #[error("no tour can serve \"{point}\": flying out and back and dwelling takes at least {bound_s} s, more than the endurance of {endurance_s} s")]
    #[diagnostic(code(mission::unreachable_point))]
    UnreachablePoint {
        point: String,
        bound_s: String,
        endurance_s: String,
        #[label("unreachable within one battery")]
        span: Span,
        #[label("endurance")]
        endurance_span: Span,
        #[help]
        help: String,
    },

    #[error("the reserve of {reserve_s} s leaves no flight time out of the endurance of {endurance_s} s")]
    #[diagnostic(
        code(mission::reserve_exceeds_endurance),
        help("the reserve is kept on every tour: make it shorter than the endurance")
    )]
    ReserveExceedsEndurance {
        reserve_s: String,
        endurance_s: String,
        #[label("reserve")]
        span: Span,
        #[label("endurance")]
        endurance_span: Span,
    },

    #[error("wind segments are out of time order: {from_s} s comes after {previous_s} s")]
    #[diagnostic(
        code(mission::wind_out_of_order),
        help("list `steady` segments by increasing `from` time")
    )]
    WindOutOfOrder {
        from_s: String,
        previous_s: String,
        #[label("starts before the previous segment")]
        span: Span,
        #[label("previous segment")]
        previous: Span,
    },

    #[error("two wind segments start at the same time, {from_s} s")]
    #[diagnostic(
        code(mission::wind_overlap),
        help("a `steady` segment lasts until the next one starts: remove one of the two, or change its `from`")
    )]
    WindOverlap {
        from_s: String,
        #[label("overlaps")]
        span: Span,
        #[label("also starts at {from_s} s")]
        previous: Span,
    },

    #[error("venturi region \"{name}\" is degenerate: {why}")]
    #[diagnostic(code(mission::degenerate_region))]
    DegenerateRegion {
        name: String,
        why: String,
        #[label("degenerate region")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("obstacle \"{name}\" is degenerate: {why}")]
    #[diagnostic(code(mission::degenerate_obstacle))]
    DegenerateObstacle {
        name: String,
        why: String,
        #[label("degenerate obstacle")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("planar mission: {what}")]
    #[diagnostic(code(mission::not_planar))]
    NotPlanar {
        what: String,
        #[label("{label}")]
        span: Span,
        label: String,
        #[help]
        help: String,
    },

    #[error("the quadrotor cannot hover: maximum thrust {max_thrust_n} N is below its weight {weight_n} N")]
    #[diagnostic(code(mission::cannot_hover))]
    CannotHover {
        max_thrust_n: String,
        weight_n: String,
        #[label("maximum thrust")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("survey of \"{name}\": there is no such obstacle")]
    #[diagnostic(code(mission::unknown_obstacle))]
    UnknownObstacle {
        name: String,
        #[label("not the name of an obstacle")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("survey \"{survey}\" makes no inspection point: {why}")]
    #[diagnostic(code(mission::empty_survey))]
    EmptySurvey {
        survey: String,
        why: String,
        #[label("no point")]
        span: Span,
        #[help]
        help: String,
    },

    #[error("{dropped} of the {total} points of survey \"{survey}\" are {relation}")]
    #[diagnostic(code(mission::survey_points_dropped), severity(Warning))]
    SurveyPointsDropped {
        survey: String,
        dropped: usize,
        total: usize,
        /// "closer than the clearance of 2 m to obstacle \"deck\"".
        relation: String,
        #[label("{dropped} points left out")]
        span: Span,
        #[label("obstacle")]
        obstacle_span: Span,
        #[help]
        help: String,
    },
}
