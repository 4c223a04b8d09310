//! Reader of VRPLIB / TSPLIB instances (`KEY : value` headers, `*_SECTION` blocks, `EOF`):
//! TYPE CVRP, DCVRP, ACVRP, ADCVRP or ATSP; EDGE_WEIGHT_TYPE EUC_2D / EXACT_2D / FLOAT_2D
//! (unrounded Euclidean doubles) or EXPLICIT FULL_MATRIX; CAPACITY, DISTANCE (maximum tour
//! duration), SERVICE_TIME or SERVICE_TIME_SECTION, VEHICLES (a fleet bound for ACVRP only),
//! NODE_COORD / DEMAND / DEPOT / EDGE_WEIGHT sections. The depot becomes index 0 and the
//! clients follow in increasing node id; `Instance::id` gives the file's node ids back.
//! ATSP is one tour: one vehicle, no capacity, duration or service.

use super::error::VrplibError;
use super::instance::Instance;
use crate::span::Span;
use std::collections::BTreeMap;

/// Largest DIMENSION read (the matrix is dense: 5000^2 doubles is 200 MB).
pub const MAX_DIMENSION: usize = 5000;

const HEADERS: [&str; 12] = [
    "NAME",
    "TYPE",
    "COMMENT",
    "DIMENSION",
    "CAPACITY",
    "DISTANCE",
    "SERVICE_TIME",
    "VEHICLES",
    "EDGE_WEIGHT_TYPE",
    "EDGE_WEIGHT_FORMAT",
    "DISPLAY_DATA_TYPE",
    "NODE_COORD_TYPE",
];
const SECTIONS: [&str; 6] = [
    "NODE_COORD_SECTION",
    "DEMAND_SECTION",
    "DEPOT_SECTION",
    "EDGE_WEIGHT_SECTION",
    "SERVICE_TIME_SECTION",
    "DISPLAY_DATA_SECTION",
];
const TYPES: [&str; 5] = ["CVRP", "DCVRP", "ACVRP", "ADCVRP", "ATSP"];

/// A read instance and what the file said about it.
#[derive(Debug, Clone)]
pub struct Vrplib {
    pub name: String,
    pub problem_type: String,
    pub instance: Instance,
}

type Token<'a> = (&'a str, Span);
type Scanned<'a> = (
    BTreeMap<&'a str, Header<'a>>,
    BTreeMap<&'a str, Section<'a>>,
);

struct Header<'a> {
    value: &'a str,
    span: Span,
}

struct Section<'a> {
    span: Span,
    lines: Vec<Vec<Token<'a>>>,
}

fn parse_error(message: String, span: Span, label: &str, help: &str) -> VrplibError {
    VrplibError::Parse {
        message,
        span,
        label: label.into(),
        help: help.into(),
    }
}

fn inconsistent(message: String, span: Span, label: &str, help: &str) -> VrplibError {
    VrplibError::Inconsistent {
        message,
        span,
        label: label.into(),
        help: help.into(),
    }
}

/// Splits a line into tokens with their byte spans (offset of the line given).
fn tokens(line: &str, offset: usize) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, ch) in line.char_indices() {
        match (ch.is_whitespace(), start) {
            (true, Some(s)) => {
                out.push((&line[s..i], Span::new(offset + s, offset + i)));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((&line[s..], Span::new(offset + s, offset + line.len())));
    }
    out
}

fn number((text, span): Token<'_>, what: &str) -> Result<f64, VrplibError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(_) => Err(parse_error(
            format!("{what} `{text}` must be finite and non-negative"),
            span,
            "out of range",
            "travel costs, demands, service times and limits are non-negative numbers",
        )),
        Err(_) => Err(parse_error(
            format!("`{text}` is not a number"),
            span,
            &format!("expected {what}"),
            "write numbers like `12`, `3.5` or `1e-3`",
        )),
    }
}

fn integer((text, span): Token<'_>, what: &str) -> Result<usize, VrplibError> {
    text.parse::<usize>().map_err(|_| {
        parse_error(
            format!("`{text}` is not a non-negative integer"),
            span,
            &format!("expected {what}"),
            "node ids, DIMENSION and VEHICLES are integers",
        )
    })
}

/// Splits the text into headers and sections.
fn scan(text: &str) -> Result<Scanned<'_>, VrplibError> {
    let mut headers: BTreeMap<&str, Header> = BTreeMap::new();
    let mut sections: BTreeMap<&str, Section> = BTreeMap::new();
    let mut current: Option<&str> = None;
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let line_offset = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let toks = tokens(line, line_offset);
        let Some(&(first, first_span)) = toks.first() else {
            continue;
        };
        if first == "EOF" {
            break;
        }
        if !first.starts_with(|c: char| c.is_ascii_alphabetic()) {
            match current.and_then(|name| sections.get_mut(name)) {
                Some(section) => section.lines.push(toks),
                None => {
                    return Err(parse_error(
                        "data outside a section".into(),
                        first_span,
                        "not under a `*_SECTION` line",
                        "data lines follow a section line such as `NODE_COORD_SECTION`",
                    ))
                }
            }
            continue;
        }
        let trimmed = line.trim_start();
        let key_start = line_offset + (line.len() - trimmed.len());
        let (key, value, value_offset) = match trimmed.find(':') {
            Some(i) => (
                trimmed[..i].trim_end(),
                &trimmed[i + 1..],
                key_start + i + 1,
            ),
            None => (first, "", first_span.end),
        };
        let key_span = Span::new(key_start, key_start + key.len());
        if key.ends_with("_SECTION") {
            if !SECTIONS.contains(&key) {
                let help = match crate::suggest::closest(key, SECTIONS) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("known sections: {}", SECTIONS.join(", ")),
                };
                return Err(parse_error(
                    format!("unknown section `{key}`"),
                    key_span,
                    "unknown section",
                    &help,
                ));
            }
            if sections.contains_key(key) {
                return Err(parse_error(
                    format!("`{key}` appears twice"),
                    key_span,
                    "second occurrence",
                    "give each section once",
                ));
            }
            let rest = tokens(value, value_offset);
            let mut lines = Vec::new();
            if !rest.is_empty() {
                lines.push(rest);
            }
            sections.insert(
                key,
                Section {
                    span: key_span,
                    lines,
                },
            );
            current = Some(key);
            continue;
        }
        if !HEADERS.contains(&key) {
            let help = match crate::suggest::closest(key, HEADERS) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("known keys: {}", HEADERS.join(", ")),
            };
            return Err(parse_error(
                format!("unknown key `{key}`"),
                key_span,
                "unknown key",
                &help,
            ));
        }
        if trimmed.find(':').is_none() {
            return Err(parse_error(
                format!("`{key}` has no value"),
                key_span,
                "expected `KEY : value`",
                "header lines read `KEY : value`",
            ));
        }
        if headers.contains_key(key) {
            return Err(parse_error(
                format!("`{key}` appears twice"),
                key_span,
                "second occurrence",
                "give each key once",
            ));
        }
        let value_trimmed = value.trim();
        let lead = value.len() - value.trim_start().len();
        let span = Span::new(
            value_offset + lead,
            value_offset + lead + value_trimmed.len(),
        );
        headers.insert(
            key,
            Header {
                value: value_trimmed,
                span,
            },
        );
        current = None;
    }
    Ok((headers, sections))
}

/// Reads a VRPLIB text. `ignore_capacity` drops CAPACITY, the demands and the ACVRP fleet
/// bound (duration and service only: the mission's problem).
pub fn parse(text: &str, ignore_capacity: bool) -> Result<Vrplib, VrplibError> {
    let (headers, sections) = scan(text)?;
    let top = Span::new(0, text.find('\n').unwrap_or(text.len()));
    let missing = |what: &str, help: &str| VrplibError::Missing {
        what: what.into(),
        span: top,
        help: help.into(),
    };
    let header = |key: &str| headers.get(key).map(|h| (h.value, h.span));
    let problem_type = match header("TYPE") {
        None => "CVRP".to_string(),
        Some((t, span)) => {
            let upper = t.to_ascii_uppercase();
            if !TYPES.contains(&upper.as_str()) {
                return Err(VrplibError::Unsupported {
                    what: "TYPE".into(),
                    found: t.into(),
                    span,
                    help: format!("supported types: {}", TYPES.join(", ")),
                });
            }
            upper
        }
    };
    let (dim_text, dim_span) = header("DIMENSION").ok_or_else(|| {
        missing(
            "DIMENSION",
            "add `DIMENSION : n` (the depot plus the clients)",
        )
    })?;
    let dim = integer((dim_text, dim_span), "the number of nodes")?;
    if dim == 0 || dim > MAX_DIMENSION {
        return Err(VrplibError::Unsupported {
            what: "DIMENSION".into(),
            found: dim_text.into(),
            span: dim_span,
            help: format!("DIMENSION is between 1 (the depot alone) and {MAX_DIMENSION}"),
        });
    }
    let matrix = read_matrix(&headers, &sections, dim, top)?;
    let per_node = |name: &str, what: &str| -> Result<Option<Vec<f64>>, VrplibError> {
        let Some(section) = sections.get(name) else {
            return Ok(None);
        };
        let mut values = vec![0.0; dim];
        let mut seen = vec![false; dim];
        for line in &section.lines {
            let [id, value] = line[..] else {
                let span = line[0].1.join(line[line.len() - 1].1);
                return Err(parse_error(
                    format!("expected `id {what}`"),
                    span,
                    "in this line",
                    &format!("each line of {name} reads `node-id {what}`"),
                ));
            };
            let k = node_index(id, dim, &mut seen)?;
            values[k] = number(value, what)?;
        }
        Ok(Some(values))
    };
    let demand = per_node("DEMAND_SECTION", "demand")?;
    let mut service = per_node("SERVICE_TIME_SECTION", "service time")?;
    if let Some((value, span)) = header("SERVICE_TIME") {
        if service.is_some() {
            return Err(inconsistent(
                "both SERVICE_TIME and SERVICE_TIME_SECTION".into(),
                span,
                "constant service time",
                "give either one service time for every client or a section",
            ));
        }
        service = Some(vec![number((value, span), "a service time")?; dim]);
    }
    let depot = read_depot(&sections, dim)?;
    let atsp = problem_type == "ATSP";
    // Re-index: depot first, then the clients in increasing node id.
    let order: Vec<usize> = std::iter::once(depot)
        .chain((0..dim).filter(|&k| k != depot))
        .collect();
    let travel: Vec<Vec<f64>> = order
        .iter()
        .map(|&i| order.iter().map(|&j| matrix[i * dim + j]).collect())
        .collect();
    let service: Vec<f64> = match (&service, atsp) {
        (Some(s), false) => order.iter().map(|&k| s[k]).collect(),
        _ => vec![0.0; dim],
    };
    let invalid = |e: super::RouteError| {
        inconsistent(
            e.to_string(),
            top,
            "in this instance",
            "check the sections against DIMENSION",
        )
    };
    let mut instance = Instance::new(travel, service)
        .and_then(|i| i.with_ids(order.iter().map(|k| k + 1).collect()))
        .map_err(invalid)?;
    if !atsp && !ignore_capacity {
        if let Some((value, span)) = header("CAPACITY") {
            let capacity = number((value, span), "a capacity")?;
            let demand = demand.ok_or_else(|| {
                missing(
                    "DEMAND_SECTION",
                    "CAPACITY needs a DEMAND_SECTION (`node-id demand` lines)",
                )
            })?;
            let demand = order.iter().map(|&k| demand[k]).collect();
            instance = instance.with_capacity(capacity, demand).map_err(invalid)?;
        }
    }
    if !atsp {
        if let Some((value, span)) = header("DISTANCE") {
            let limit = number((value, span), "a maximum duration")?;
            instance = instance.with_max_duration(limit).map_err(invalid)?;
        }
    }
    let fleet = if atsp {
        Some(1)
    } else if problem_type == "ACVRP" && !ignore_capacity {
        match header("VEHICLES") {
            Some(v) => Some(integer(v, "a number of vehicles")?),
            None => None,
        }
    } else {
        None
    };
    if let Some(k) = fleet {
        instance = instance.with_max_vehicles(k).map_err(|e| {
            let span = header("VEHICLES").map_or(top, |(_, s)| s);
            inconsistent(e.to_string(), span, "fleet size", "VEHICLES is at least 1")
        })?;
    }
    Ok(Vrplib {
        name: header("NAME").map_or_else(String::new, |(n, _)| n.to_string()),
        problem_type,
        instance,
    })
}

/// The 0-based index of a node id in 1..=dim, marking it seen (duplicates are an error).
fn node_index(token: Token<'_>, dim: usize, seen: &mut [bool]) -> Result<usize, VrplibError> {
    let id = integer(token, "a node id")?;
    if id == 0 || id > dim {
        return Err(inconsistent(
            format!("node id {id} is outside 1..={dim}"),
            token.1,
            "no such node",
            "node ids run from 1 to DIMENSION",
        ));
    }
    if seen[id - 1] {
        return Err(inconsistent(
            format!("node {id} is given twice"),
            token.1,
            "second entry",
            "give each node once per section",
        ));
    }
    seen[id - 1] = true;
    Ok(id - 1)
}

fn read_depot(sections: &BTreeMap<&str, Section<'_>>, dim: usize) -> Result<usize, VrplibError> {
    let Some(section) = sections.get("DEPOT_SECTION") else {
        return Ok(0);
    };
    let ids: Vec<Token> = section
        .lines
        .iter()
        .flatten()
        .copied()
        .take_while(|(t, _)| *t != "-1")
        .collect();
    let mut seen = vec![false; dim];
    match ids[..] {
        [] => Err(VrplibError::Missing {
            what: "a depot in DEPOT_SECTION".into(),
            span: section.span,
            help: "list the depot's node id, then `-1`".into(),
        }),
        [one] => node_index(one, dim, &mut seen),
        [_, second, ..] => Err(VrplibError::Unsupported {
            what: "second depot".into(),
            found: second.0.into(),
            span: second.1,
            help: "one depot (the base) per instance".into(),
        }),
    }
}

/// The dim x dim travel matrix (row-major, file order).
fn read_matrix(
    headers: &BTreeMap<&str, Header<'_>>,
    sections: &BTreeMap<&str, Section<'_>>,
    dim: usize,
    top: Span,
) -> Result<Vec<f64>, VrplibError> {
    let Some(kind) = headers.get("EDGE_WEIGHT_TYPE") else {
        return Err(VrplibError::Missing {
            what: "EDGE_WEIGHT_TYPE".into(),
            span: top,
            help: "add `EDGE_WEIGHT_TYPE : EUC_2D` (coordinates) or `EXPLICIT` (a matrix)".into(),
        });
    };
    let section = |name: &str, help: &str| {
        sections.get(name).ok_or_else(|| VrplibError::Missing {
            what: name.into(),
            span: kind.span,
            help: help.into(),
        })
    };
    match kind.value.to_ascii_uppercase().as_str() {
        "EUC_2D" | "EXACT_2D" | "FLOAT_2D" => {
            let coords = section("NODE_COORD_SECTION", "coordinates need `id x y` lines")?;
            let mut xy = vec![(0.0, 0.0); dim];
            let mut seen = vec![false; dim];
            for line in &coords.lines {
                let [id, x, y] = line[..] else {
                    let span = line[0].1.join(line[line.len() - 1].1);
                    return Err(parse_error(
                        "expected `id x y`".into(),
                        span,
                        "in this line",
                        "each coordinate line reads `node-id x y` (2-D)",
                    ));
                };
                let k = node_index(id, dim, &mut seen)?;
                xy[k] = (signed(x)?, signed(y)?);
            }
            if let Some(k) = seen.iter().position(|s| !s) {
                return Err(inconsistent(
                    format!("node {} has no coordinates", k + 1),
                    coords.span,
                    "in this section",
                    "give DIMENSION coordinate lines",
                ));
            }
            Ok((0..dim * dim)
                .map(|k| {
                    let (a, b) = (xy[k / dim], xy[k % dim]);
                    (a.0 - b.0).hypot(a.1 - b.1)
                })
                .collect())
        }
        "EXPLICIT" => {
            match headers.get("EDGE_WEIGHT_FORMAT") {
                None => {
                    return Err(VrplibError::Missing {
                        what: "EDGE_WEIGHT_FORMAT".into(),
                        span: kind.span,
                        help: "add `EDGE_WEIGHT_FORMAT : FULL_MATRIX`".into(),
                    })
                }
                Some(f) if !f.value.eq_ignore_ascii_case("FULL_MATRIX") => {
                    return Err(VrplibError::Unsupported {
                        what: "EDGE_WEIGHT_FORMAT".into(),
                        found: f.value.into(),
                        span: f.span,
                        help: "only FULL_MATRIX is read".into(),
                    })
                }
                Some(_) => {}
            }
            let weights = section(
                "EDGE_WEIGHT_SECTION",
                "EXPLICIT needs an EDGE_WEIGHT_SECTION with DIMENSION^2 numbers",
            )?;
            let values: Vec<Token> = weights.lines.iter().flatten().copied().collect();
            if values.len() != dim * dim {
                let span = values.get(dim * dim).map_or(weights.span, |t| t.1);
                return Err(inconsistent(
                    format!(
                        "EDGE_WEIGHT_SECTION has {} numbers, a full {dim} x {dim} matrix has {}",
                        values.len(),
                        dim * dim
                    ),
                    span,
                    if values.len() > dim * dim {
                        "first extra number"
                    } else {
                        "too few numbers"
                    },
                    "FULL_MATRIX lists DIMENSION rows of DIMENSION numbers",
                ));
            }
            values
                .into_iter()
                .map(|t| number(t, "a travel cost"))
                .collect()
        }
        _ => Err(VrplibError::Unsupported {
            what: "EDGE_WEIGHT_TYPE".into(),
            found: kind.value.into(),
            span: kind.span,
            help: "supported: EUC_2D, EXACT_2D, FLOAT_2D (unrounded Euclidean) and EXPLICIT".into(),
        }),
    }
}

/// A coordinate (may be negative).
fn signed((text, span): Token<'_>) -> Result<f64, VrplibError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(parse_error(
            format!("`{text}` is not a number"),
            span,
            "expected a coordinate",
            "write numbers like `12`, `-3.5` or `1e-3`",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "NAME : t\nTYPE : DCVRP\nDIMENSION : 3\nCAPACITY : 5\nDISTANCE : 30\n\
        SERVICE_TIME : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 3 4\n3 0 -1\n\
        DEMAND_SECTION\n1 2\n2 3\n3 0\nDEPOT_SECTION\n3\n-1\nEOF\n";

    #[test]
    fn coordinates_depot_reindexing_and_limits() {
        let v = parse(SMALL, false).unwrap();
        let i = &v.instance;
        assert_eq!((v.name.as_str(), v.problem_type.as_str()), ("t", "DCVRP"));
        // Depot is node 3 -> index 0; clients 1 and 2 follow.
        assert_eq!((i.id(0), i.id(1), i.id(2)), (3, 1, 2));
        assert!((i.travel(0, 1) - 1.0).abs() < 1e-15);
        assert!((i.travel(0, 2) - 34f64.sqrt()).abs() < 1e-12);
        assert_eq!((i.service(0), i.service(1)), (0.0, 2.0));
        assert_eq!(
            (i.capacity(), i.demand(1), i.demand(2)),
            (Some(5.0), 2.0, 3.0)
        );
        assert_eq!(i.max_duration(), Some(30.0));
        assert_eq!(i.max_vehicles(), None);
        let free = parse(SMALL, true).unwrap();
        assert_eq!(free.instance.capacity(), None);
    }

    #[test]
    fn explicit_matrix_wraps_lines_and_atsp_is_one_tour() {
        let text = "NAME: a\nTYPE: ATSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\n\
            EDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n9 1 2 3\n9 4\n5 6 9\nEOF\n";
        let i = parse(text, false).unwrap().instance;
        assert_eq!(
            (
                i.travel(0, 0),
                i.travel(0, 2),
                i.travel(1, 0),
                i.travel(2, 1)
            ),
            (0.0, 2.0, 3.0, 6.0)
        );
        assert_eq!(i.max_vehicles(), Some(1));
    }

    #[test]
    fn errors_point_at_the_offending_text() {
        let bad = SMALL.replace("2 3 4", "2 3 x");
        let e = parse(&bad, false).unwrap_err();
        let VrplibError::Parse { span, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(&bad[span.start..span.end], "x");
        let e = parse(&SMALL.replace("DIMENSION : 3", "DIMENSION : 4"), false).unwrap_err();
        assert!(matches!(e, VrplibError::Inconsistent { .. }), "{e:?}");
        let e = parse(&SMALL.replace("EUC_2D", "GEO"), false).unwrap_err();
        assert!(matches!(e, VrplibError::Unsupported { .. }), "{e:?}");
        let e = parse(&SMALL.replace("DIMENSION : 3\n", ""), false).unwrap_err();
        assert!(matches!(e, VrplibError::Missing { .. }), "{e:?}");
        let e = parse(&SMALL.replace("CAPACITY", "CAPACITI"), false).unwrap_err();
        assert!(e.to_string().contains("unknown key"), "{e}");
    }
}
