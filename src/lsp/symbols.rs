//! The outline: the mission, and in it the vehicle, limits, wind (steady segments, gusts,
//! Venturi regions), obstacles, places, the track and its segments, and the settings blocks.

use super::position::LineIndex;
use crate::syntax::ast::{Atom, File, Statement};
use lsp_types::{DocumentSymbol, SymbolKind};

/// The outline of `text`, parsed as `file`.
pub fn symbols(text: &str, file: &File, index: &LineIndex) -> Vec<DocumentSymbol> {
    file.statements
        .iter()
        .map(|s| symbol(text, index, s))
        .collect()
}

/// Blocks whose statements are listed as children; the fields of the others are not items.
const LISTED: &[&str] = &["mission", "wind", "obstacles", "track"];

fn symbol(text: &str, index: &LineIndex, stmt: &Statement) -> DocumentSymbol {
    let head = stmt.head.as_str();
    let name_atom = stmt.atoms.iter().find_map(|a| match a {
        Atom::Str(s) if !s.value.trim().is_empty() => Some(s),
        _ => None,
    });
    let name = name_atom.map_or_else(|| head.to_string(), |s| s.value.clone());
    // The detail says what the item is: its head, and a vehicle's or controller's kind.
    let kind_word = stmt.atoms.iter().find_map(|a| match a {
        Atom::Word(w) if matches!(head, "vehicle" | "control") => Some(w.as_str()),
        _ => None,
    });
    let detail = match kind_word {
        Some(k) => format!("{head} {k}"),
        None => head.to_string(),
    };
    let children = match (&stmt.block, LISTED.contains(&head)) {
        (Some(block), true) => Some(
            block
                .statements
                .iter()
                .map(|s| symbol(text, index, s))
                .collect(),
        ),
        _ => None,
    };
    let selection = name_atom.map_or(stmt.head.span, |s| s.span);
    #[allow(deprecated)] // `deprecated` is a required field of the struct, superseded by tags.
    DocumentSymbol {
        name,
        detail: Some(detail),
        kind: kind(head),
        tags: None,
        deprecated: None,
        range: index.range(text, stmt.span),
        selection_range: index.range(text, selection),
        children,
    }
}

fn kind(head: &str) -> SymbolKind {
    match head {
        "mission" => SymbolKind::MODULE,
        "vehicle" => SymbolKind::CLASS,
        "base" | "inspect" | "waypoint" | "initial" => SymbolKind::CONSTANT,
        "box" | "cylinder" => SymbolKind::OBJECT,
        "steady" | "gust" | "venturi" => SymbolKind::EVENT,
        "line" | "turn" => SymbolKind::FUNCTION,
        "wind" | "obstacles" | "track" => SymbolKind::NAMESPACE,
        _ => SymbolKind::PROPERTY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_outline_lists_items_with_their_names() {
        let text = "mission \"m\" {\n  vehicle \"q\" quadrotor {\n    mass 1 kg\n  }\n  wind {\n    gust \"G1\" (0, 1, 0) m/s at 1 s for 1 s\n  }\n  inspect \"P1\" at (0, 0, 0) m\n}\n";
        let file = crate::syntax::parse(text).expect("parses");
        let outline = symbols(text, &file, &LineIndex::new(text));
        assert_eq!(outline.len(), 1);
        assert_eq!(outline[0].name, "m");
        let children = outline[0].children.as_ref().expect("items");
        let names: Vec<(&str, Option<&str>)> = children
            .iter()
            .map(|c| (c.name.as_str(), c.detail.as_deref()))
            .collect();
        assert_eq!(
            names,
            vec![
                ("q", Some("vehicle quadrotor")),
                ("wind", Some("wind")),
                ("P1", Some("inspect"))
            ]
        );
        assert!(children[0].children.is_none(), "fields are not listed");
        let gusts = children[1].children.as_ref().expect("wind items");
        assert_eq!(gusts[0].name, "G1");
        assert_eq!(
            gusts[0].selection_range.start,
            lsp_types::Position::new(5, 9)
        );
    }
}
