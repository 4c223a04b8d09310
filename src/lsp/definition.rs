//! Go to definition. The language has one namespace of names (`base`, `inspect`, `waypoint`,
//! `box`, `cylinder`, `gust`, `venturi`; docs/language.md, `duplicate_name`) and values checked
//! against a limit: from a name, the first item that declares it (where a duplicate's name is
//! defined); from a configuration's `speed` or `path_angle` (key or value), the `limits` field
//! it must lie in.

use super::locate::{locate, Target};
use crate::span::Span;
use crate::syntax::ast::{Atom, File, Statement};

/// The items whose names share one namespace.
const NAMED: &[&str] = &[
    "base", "inspect", "waypoint", "box", "cylinder", "gust", "venturi",
];

/// Statements whose `speed` and `path_angle` are checked against `limits`.
const CONFIGURATIONS: &[&str] = &[
    "base",
    "inspect",
    "waypoint",
    "initial",
    "line",
    "turn",
    "operating_point",
];

/// The span of the definition of what is at `offset` of the parsed file, if there is one.
pub fn definition(file: &File, offset: usize) -> Option<Span> {
    let found = locate(file, offset)?;
    let stmt = found.statement();
    let head = stmt.head.as_str();
    let Target::Atom { atom, key } = found.target else {
        return None;
    };
    match atom {
        Atom::Str(s) if NAMED.contains(&head) => {
            let mut first = None;
            visit(file, &mut |st| {
                if first.is_none() && NAMED.contains(&st.head.as_str()) {
                    if let Some(Atom::Str(n)) = st.atoms.first() {
                        if n.value == s.value {
                            first = Some(n.span);
                        }
                    }
                }
            });
            first
        }
        _ if CONFIGURATIONS.contains(&head) => {
            let field = match (atom, key) {
                (Atom::Word(w), _) => w.as_str(),
                (_, Some(k)) => k.as_str(),
                _ => return None,
            };
            if !matches!(field, "speed" | "path_angle") {
                return None;
            }
            let mut limit = None;
            visit(file, &mut |st| {
                if st.head.as_str() == "limits" {
                    if let Some(block) = &st.block {
                        let f = block.statements.iter().find(|f| f.head.as_str() == field);
                        limit = limit.or(f.map(|f| f.span));
                    }
                }
            });
            limit
        }
        _ => None,
    }
}

/// Every statement of the file, in source order.
fn visit<'a>(file: &'a File, f: &mut impl FnMut(&'a Statement)) {
    fn walk<'a>(stmts: &'a [Statement], f: &mut impl FnMut(&'a Statement)) {
        for s in stmts {
            f(s);
            if let Some(b) = &s.block {
                walk(&b.statements, f);
            }
        }
    }
    walk(&file.statements, f);
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "mission \"m\" {\n  limits {\n    speed 1 m/s .. 2 m/s\n  }\n  obstacles {\n    box \"P1\" (0, 0, 0) m .. (1, 1, 1) m\n  }\n  inspect \"P1\" at (5, 5, 5) m speed 1 m/s\n}\n";

    fn tree() -> File {
        crate::syntax::parse(SRC).expect("parses")
    }

    fn target(needle: &str, nth: usize) -> Option<&'static str> {
        let offset = SRC.match_indices(needle).nth(nth).expect("in the text").0 + 1;
        definition(&tree(), offset).map(|s| &SRC[s.start..s.end])
    }

    #[test]
    fn a_duplicate_name_leads_to_its_first_declaration() {
        let first = SRC.find("\"P1\"").expect("in the text");
        let offset = SRC.rfind("\"P1\"").expect("in the text") + 1;
        assert_eq!(definition(&tree(), offset).map(|s| s.start), Some(first));
    }

    #[test]
    fn a_configuration_speed_leads_to_the_limit() {
        assert_eq!(target("speed", 1), Some("speed 1 m/s .. 2 m/s"));
        assert_eq!(target("1 m/s", 1), Some("speed 1 m/s .. 2 m/s"));
        assert_eq!(target("at", 0), None);
    }
}
