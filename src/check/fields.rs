//! Splitting statements into their parts: positional atoms and `key value...` clauses of one
//! line, or the `field value` statements of a block. Unknown and repeated keys are reported here.

use super::error::CheckError;
use super::schema;
use super::values::Reader;
use crate::span::Span;
use crate::suggest;
use crate::syntax::ast::{Atom, Statement, Word};

/// The parts of one statement: `head positional... key value... key value...`.
pub struct Clauses<'a> {
    pub positional: Vec<&'a Atom>,
    pub clauses: Vec<(&'a Word, &'a [Atom])>,
}

impl<'a> Clauses<'a> {
    pub fn get(&self, key: &str) -> Option<(&'a Word, &'a [Atom])> {
        self.clauses.iter().find(|(w, _)| w.text == key).copied()
    }
}

/// Help text for an unknown word among `known`.
pub fn unknown_help(word: &str, known: &[&str], what: &str) -> String {
    if known.is_empty() {
        return match schema::home_of(word) {
            Some(home) => {
                format!("`{word}` belongs in {home}; nothing more is expected on this line")
            }
            None => "nothing more is expected on this line".to_string(),
        };
    }
    match suggest::closest(word, known.iter().copied()) {
        Some(s) => format!("did you mean `{s}`?"),
        None => {
            let list = known
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ");
            match schema::home_of(word) {
                Some(home) => format!("`{word}` belongs in {home}; {what} are {list}"),
                None => format!("{what} are {list}"),
            }
        }
    }
}

/// Splits a statement's atoms. Up to `positional_words` bare words that are not keys are taken
/// as positional (e.g. the vehicle kind); after that every word starts a clause.
pub fn clauses<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    keys: &[&str],
    positional_words: usize,
) -> Clauses<'a> {
    no_block(r, stmt);
    clauses_before_block(r, stmt, keys, positional_words)
}

/// As [`clauses`], for the statements that open a block (`vehicle`, `control`, `mission`).
pub fn clauses_before_block<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    keys: &[&str],
    positional_words: usize,
) -> Clauses<'a> {
    split(r, stmt, keys, positional_words, &[])
}

/// As [`clauses`], where the keys of `word_valued` take a bare word as their value (`face
/// bottom`): the word right after such a key is its value, not the next clause.
pub fn clauses_with_words<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    keys: &[&str],
    word_valued: &[&str],
) -> Clauses<'a> {
    no_block(r, stmt);
    split(r, stmt, keys, 0, word_valued)
}

fn split<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    keys: &[&str],
    positional_words: usize,
    word_valued: &[&str],
) -> Clauses<'a> {
    let item = stmt.head.as_str();
    let mut positional = Vec::new();
    let mut starts = Vec::new();
    let mut words_taken = 0;
    for (i, atom) in stmt.atoms.iter().enumerate() {
        let Atom::Word(w) = atom else {
            if starts.is_empty() {
                positional.push(atom);
            }
            continue;
        };
        if starts.is_empty() && words_taken < positional_words && !keys.contains(&w.as_str()) {
            words_taken += 1;
            positional.push(atom);
        } else if starts.last().is_some_and(|&s| {
            s + 1 == i
                && matches!(&stmt.atoms[s], Atom::Word(k) if word_valued.contains(&k.as_str()))
        }) {
            // The value of a word-valued key.
        } else {
            starts.push(i);
        }
    }
    let mut clauses: Vec<(&Word, &[Atom])> = Vec::new();
    for (n, &start) in starts.iter().enumerate() {
        let end = starts.get(n + 1).copied().unwrap_or(stmt.atoms.len());
        let Atom::Word(key) = &stmt.atoms[start] else {
            continue;
        };
        let values = &stmt.atoms[start + 1..end];
        if !keys.contains(&key.as_str()) {
            r.sink.push(CheckError::UnknownField {
                field: key.text.to_string(),
                item: item.to_string(),
                span: key.span,
                help: unknown_help(&key.text, keys, &format!("the fields of `{item}`")),
            });
            continue;
        }
        if let Some((first, _)) = clauses.iter().find(|(w, _)| w.text == key.text) {
            r.sink.push(CheckError::DuplicateItem {
                item: key.text.to_string(),
                span: key.span,
                first: first.span,
            });
            continue;
        }
        clauses.push((key, values));
    }
    Clauses {
        positional,
        clauses,
    }
}

/// The leading name of a statement (`inspect "P1" ...`), reported when missing or empty.
pub fn name(r: &mut Reader<'_>, stmt: &Statement, positional: &[&Atom]) -> Option<(String, Span)> {
    let item = &stmt.head.text;
    match positional.first() {
        Some(Atom::Str(s)) if !s.value.trim().is_empty() => Some((s.value.clone(), s.span)),
        Some(Atom::Str(s)) => {
            r.sink.push(CheckError::MissingName {
                item: item.to_string(),
                span: s.span,
                help: "names must not be empty".to_string(),
            });
            None
        }
        _ => {
            r.sink.push(CheckError::MissingName {
                item: item.to_string(),
                span: Span::new(stmt.head.span.end, stmt.head.span.end),
                help: format!("write `{item} \"a name\" ...`"),
            });
            None
        }
    }
}

/// Reports positional atoms past the `expected` first ones.
pub fn no_more_positional(
    r: &mut Reader<'_>,
    stmt: &Statement,
    positional: &[&Atom],
    expected: usize,
) {
    if let Some(extra) = positional.get(expected) {
        let last = positional.last().map_or(extra.span(), |a| a.span());
        r.sink.push(CheckError::UnexpectedArgument {
            item: stmt.head.text.to_string(),
            found: super::values::describe(extra).to_string(),
            span: extra.span().join(last),
            help: format!("see docs/language.md for the form of `{}`", stmt.head.text),
        });
    }
}

/// The field statements of a block, each known and given once; `other_kind` names fields that
/// exist elsewhere (e.g. for another vehicle kind) to give a better message.
pub fn block_fields<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    fields: &[&str],
    other_kind: &dyn Fn(&str) -> Option<CheckError>,
) -> Option<Vec<&'a Statement>> {
    let item = stmt.head.as_str();
    let Some(block) = &stmt.block else {
        r.sink.push(CheckError::MissingValue {
            field: item.to_string(),
            span: stmt.head.span,
            expected: "a `{ ... }` block".to_string(),
            help: format!("open the block with `{{` at the end of the `{item}` line, one field per line, closed by `}}`"),
        });
        return None;
    };
    let mut seen: Vec<&Statement> = Vec::new();
    for field in &block.statements {
        let name = field.head.as_str();
        if !fields.contains(&name) {
            if let Some(error) = other_kind(name) {
                r.sink.push(error);
            } else if item == "mission" {
                r.sink.push(CheckError::UnknownItem {
                    name: name.to_string(),
                    context: "the mission".to_string(),
                    span: field.head.span,
                    help: unknown_help(name, fields, "the items of a mission"),
                });
            } else {
                r.sink.push(CheckError::UnknownField {
                    field: name.to_string(),
                    item: item.to_string(),
                    span: field.head.span,
                    help: unknown_help(name, fields, &format!("the fields of `{item}`")),
                });
            }
            continue;
        }
        if let Some(first) = seen.iter().find(|s| s.head.text == name) {
            // Repeated entries are the point of these fields.
            if !matches!(
                name,
                "operating_point"
                    | "box"
                    | "cylinder"
                    | "steady"
                    | "gust"
                    | "venturi"
                    | "inspect"
                    | "survey"
                    | "waypoint"
                    | "line"
                    | "turn"
            ) {
                r.sink.push(CheckError::DuplicateItem {
                    item: name.to_string(),
                    span: field.head.span,
                    first: first.head.span,
                });
                continue;
            }
        }
        seen.push(field);
    }
    Some(seen)
}

/// Reports a nested block on a statement that takes none.
pub fn no_block(r: &mut Reader<'_>, stmt: &Statement) {
    if let Some(block) = &stmt.block {
        r.sink.push(CheckError::UnexpectedArgument {
            item: stmt.head.text.to_string(),
            found: "a block".to_string(),
            span: block.span,
            help: format!(
                "`{}` takes its value on the same line, without braces",
                stmt.head.text
            ),
        });
    }
}
