//! Completion of items, fields, clause keys, choices and units. It reads the text before the
//! cursor rather than the syntax tree, so that it works on the unfinished line being typed
//! (which rarely parses).

use crate::check::{docs, schema};

/// What a completion inserts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// An item or a field (the head of a statement).
    Field,
    /// A clause key on a line (`at`, `heading`, ...).
    Key,
    /// A choice word (`quadrotor`, `fast`, `rclf`).
    Choice,
    Unit,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: Kind,
    pub doc: Option<&'static str>,
}

/// Units offered after a number: the named ones and the compounds the language's fields use.
const COMPOUND_UNITS: &[&str] = &[
    "m/s", "m/s^2", "deg/s", "rad/s", "km/h", "N/s", "m^3", "kg*m^2",
];

/// The completions at byte `offset` of `text` (the client filters them by the word typed).
pub fn complete(text: &str, offset: usize) -> Vec<Completion> {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let Some((blocks, line)) = context(before) else {
        return Vec::new();
    };
    let container = blocks.last().map_or("", |b| b.head.as_str());
    // Words of the statement so far; the last one may be partly typed.
    let words: Vec<&str> = line.split_whitespace().collect();
    let typing = !line.ends_with([' ', '\t']);
    let done = if typing {
        words.len().saturating_sub(1)
    } else {
        words.len()
    };
    if done == 0 {
        let fields = schema::fields_of(container, blocks.last().map_or(&[][..], |b| &b.words));
        return list(fields, Kind::Field, container);
    }
    let previous = words[done - 1];
    let partial = if typing { words[done] } else { "" };
    let after_number = ends_with_value(previous)
        || partial.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        || (typing
            && partial.starts_with(|c: char| c.is_ascii_alphabetic())
            && glued_to_number(line));
    if after_number {
        let mut out = list_units();
        if let Some((head, keys)) = keys_of(words[0]) {
            out.extend(unused(keys, &words[1..done]).map(|k| key(head, k)));
        }
        return out;
    }
    match (words[0], done) {
        ("vehicle", n) if n >= 2 => list(schema::VEHICLE_KINDS, Kind::Choice, "vehicle"),
        ("trajectory", 1) => list(schema::TRAJECTORY_METHODS, Kind::Choice, "planner"),
        ("control", 1) => list(schema::CONTROL_KINDS, Kind::Choice, "control"),
        (head, _) => match keys_of(head) {
            Some((head, keys)) => unused(keys, &words[1..done])
                .map(|k| key(head, k))
                .collect(),
            None => Vec::new(),
        },
    }
}

fn key(head: &str, word: &'static str) -> Completion {
    Completion {
        label: word.to_string(),
        kind: Kind::Key,
        doc: docs::doc(head, word),
    }
}

fn unused<'k>(
    keys: &'k [&'static str],
    written: &'k [&str],
) -> impl Iterator<Item = &'static str> + 'k {
    keys.iter().copied().filter(move |k| !written.contains(k))
}

fn list(words: &[&'static str], kind: Kind, container: &str) -> Vec<Completion> {
    words
        .iter()
        .map(|w| Completion {
            label: w.to_string(),
            kind,
            doc: docs::doc(container, w),
        })
        .collect()
}

fn list_units() -> Vec<Completion> {
    crate::units::unit_names()
        .chain(COMPOUND_UNITS.iter().copied())
        .map(|u| Completion {
            label: u.to_string(),
            kind: Kind::Unit,
            doc: None,
        })
        .collect()
}

/// The clause keys of a one-line item.
fn keys_of(head: &str) -> Option<(&str, &'static [&'static str])> {
    let keys = match head {
        "origin" => schema::ORIGIN_KEYS,
        "steady" => schema::STEADY_KEYS,
        "gust" => schema::GUST_KEYS,
        "venturi" => schema::VENTURI_KEYS,
        "cylinder" => schema::CYLINDER_KEYS,
        "base" | "waypoint" => schema::NODE_KEYS,
        "inspect" => schema::INSPECT_KEYS,
        "initial" => schema::INITIAL_KEYS,
        "line" | "turn" => schema::SEGMENT_KEYS,
        "operating_point" => schema::OPERATING_POINT_KEYS,
        _ => return None,
    };
    Some((head, keys))
}

/// A token that ends a number or a vector: a unit may follow it.
fn ends_with_value(token: &str) -> bool {
    token.ends_with(')') && !token.starts_with("diag")
        || token.parse::<f64>().is_ok()
            && token.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c))
}

/// `3m` typed without a space: the partial word starts right after a digit.
fn glued_to_number(line: &str) -> bool {
    let word_start =
        line.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || "_*/^".contains(c));
    let rest = &line[word_start.len()..];
    rest.starts_with(|c: char| c.is_ascii_digit())
}

/// An open block: the head of its statement and the words before its `{`.
struct Open {
    head: String,
    words: Vec<String>,
}

/// The blocks open at the end of `before` (outermost first) and the text of the statement
/// being written, skipping names and comments; none when `before` ends inside a name or a
/// comment.
fn context(before: &str) -> Option<(Vec<Open>, &str)> {
    let mut blocks = Vec::new();
    let mut statement_start = 0;
    let mut in_string = false;
    let mut in_comment = false;
    let mut chars = before.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        match c {
            '\n' | '\r' => {
                in_string = false;
                in_comment = false;
                statement_start = i + 1;
            }
            _ if in_comment => {}
            '\\' if in_string => {
                chars.next();
            }
            '"' => in_string = !in_string,
            _ if in_string => {}
            '/' if before[i..].starts_with("//") => in_comment = true,
            ';' => statement_start = i + 1,
            '{' => {
                let words: Vec<String> = before[statement_start..i]
                    .split_whitespace()
                    .map(str::to_string)
                    .collect();
                let head = words.first().cloned().unwrap_or_default();
                blocks.push(Open { head, words });
                statement_start = i + 1;
            }
            '}' => {
                blocks.pop();
                statement_start = i + 1;
            }
            _ => {}
        }
    }
    (!in_comment && !in_string).then(|| (blocks, &before[statement_start..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(text: &str) -> Vec<String> {
        complete(text, text.len())
            .into_iter()
            .map(|c| c.label)
            .collect()
    }

    #[test]
    fn heads_come_from_the_enclosing_block() {
        assert_eq!(labels(""), vec!["mission"]);
        let mission = labels("mission \"m\" {\n  ");
        assert!(
            mission.contains(&"vehicle".to_string()) && mission.contains(&"inspect".to_string())
        );
        let quad = labels("mission \"m\" {\n  vehicle \"q\" quadrotor {\n    ma");
        assert!(
            quad.contains(&"mass".to_string()) && !quad.contains(&"volume".to_string()),
            "{quad:?}"
        );
        let limits = labels(
            "mission \"m\" {\n  vehicle \"q\" point_mass {}\n  limits { speed 1 m/s .. 2 m/s; ",
        );
        assert_eq!(limits, schema::LIMITS_FIELDS.to_vec());
    }

    #[test]
    fn clause_keys_leave_out_the_ones_written() {
        let keys = labels("mission \"m\" {\n  base \"b\" at (0, 0, 0) m ");
        assert!(keys.contains(&"heading".to_string()) && !keys.contains(&"at".to_string()));
        assert!(!keys.contains(&"dwell".to_string()));
    }

    #[test]
    fn units_follow_numbers_and_choices_follow_their_field() {
        let after = labels("mission \"m\" {\n  limits {\n    speed 3 ");
        assert!(after.contains(&"m/s".to_string()) && after.contains(&"km".to_string()));
        let glued = labels("mission \"m\" {\n  limits {\n    speed 3k");
        assert!(glued.contains(&"kn".to_string()), "{glued:?}");
        assert_eq!(
            labels("mission \"m\" {\n  planner {\n    trajectory "),
            vec!["optimal", "fast"]
        );
        assert_eq!(
            labels("mission \"m\" {\n  vehicle \"v\" "),
            vec!["point_mass", "quadrotor", "airship"]
        );
    }

    #[test]
    fn nothing_inside_names_or_comments() {
        assert!(labels("mission \"m\" {\n  // a comm").is_empty());
        let in_name = labels("mission \"m\" {\n  base \"b {");
        assert!(!in_name.contains(&"mass".to_string()));
    }
}
