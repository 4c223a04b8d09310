//! Stage 1: source text to the spanned syntax tree ([`ast::File`]).
//!
//! pest does the parsing; its types never leave this module. pest stops at the first syntax
//! error, which is reported as one [`SyntaxError`] with the expected tokens named in plain words;
//! at the end of a file with a block left open, labelled at that block (`unclosed`).

pub mod ast;
mod lower;
mod unclosed;

use crate::span::Span;
use miette::Diagnostic;
use pest::Parser as _;
use thiserror::Error;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/mission.pest"]
struct MissionParser;

/// The only syntax error: where pest stopped, and what it expected there.
#[derive(Debug, Clone, Error, Diagnostic, PartialEq)]
#[error("{message}")]
#[diagnostic(code(mission::syntax))]
pub struct SyntaxError {
    pub message: String,
    #[label("{label}")]
    pub span: Span,
    pub label: String,
    /// Secondary labels (an unclosed block's `{`, the statement that ends it).
    #[label(collection)]
    pub related: Vec<miette::LabeledSpan>,
    #[help]
    pub help: Option<String>,
}

/// Parses a whole `.mission` source into its syntax tree.
pub fn parse(source: &str) -> Result<ast::File, SyntaxError> {
    too_deep(source)?;
    match MissionParser::parse(Rule::file, source) {
        Ok(mut pairs) => match pairs.next() {
            Some(file) => lower::file(file),
            None => Err(internal("the parser returned no file")),
        },
        Err(error) => Err(describe(source, &error)),
    }
}

/// The keywords the grammar declares, in the order it lists them.
pub fn grammar_keywords() -> Vec<&'static str> {
    let grammar = include_str!("../../grammar/mission.pest");
    let Some(start) = grammar.find("keyword = @{") else {
        return Vec::new();
    };
    grammar[start..]
        .split('"')
        .skip(1)
        .step_by(2)
        .collect::<Vec<_>>()
}

/// Blocks nest at most this deep (a mission uses two levels: `mission { vehicle { } }`); deeper
/// input is rejected before pest's recursive descent could exhaust the stack.
const MAX_DEPTH: i64 = 32;

fn too_deep(source: &str) -> Result<(), SyntaxError> {
    let mut depth = 0;
    let mut in_string = false;
    let mut in_comment = false;
    let mut prev = ' ';
    for (i, c) in source.char_indices() {
        match c {
            '\n' => {
                in_string = false;
                in_comment = false;
            }
            _ if in_comment => {}
            '"' if prev != '\\' => in_string = !in_string,
            '/' if !in_string && source[i..].starts_with("//") => in_comment = true,
            '{' if !in_string => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(SyntaxError {
                        message: format!("blocks are nested more than {MAX_DEPTH} deep"),
                        span: Span::new(i, i + 1),
                        label: "too deep".into(),
                        related: Vec::new(),
                        help: Some(
                            "a mission nests blocks two deep: `mission { vehicle { ... } }`".into(),
                        ),
                    });
                }
            }
            '}' if !in_string => depth -= 1,
            _ => {}
        }
        prev = c;
    }
    Ok(())
}

fn internal(what: &str) -> SyntaxError {
    SyntaxError {
        message: format!("internal error in the parser: {what}"),
        span: Span::new(0, 0),
        label: "here".into(),
        related: Vec::new(),
        help: Some("this is a bug in missionc; please report it with the input".into()),
    }
}

/// Turns pest's error into plain words: what was found, what was expected.
fn describe(source: &str, error: &pest::error::Error<Rule>) -> SyntaxError {
    use pest::error::{ErrorVariant, InputLocation};
    let pos = match error.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let expected = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => {
            let mut words: Vec<&str> = positives.iter().filter_map(|r| plain(*r)).collect();
            words.sort_unstable();
            words.dedup();
            words
        }
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let found = found_at(source, pos);
    let span = Span::new(pos, pos + found.len());
    let braces = braces(&source[..pos.min(source.len())]);
    let at_eof = source[pos.min(source.len())..].trim().is_empty();
    let expected_words = join_or(&expected);
    let plain_label = if expected.is_empty() {
        "here".to_string()
    } else {
        format!("expected {expected_words}")
    };
    if at_eof && !braces.open.is_empty() {
        if let Some(u) = unclosed::find(source) {
            return unclosed_block(&u);
        }
    }
    let (message, span, label, help) = if at_eof && !braces.open.is_empty() {
        let open = braces.open[braces.open.len() - 1];
        (
            "unexpected end of file: a `{` block is never closed".to_string(),
            Span::new(open, open + 1),
            "this `{` has no matching `}`".to_string(),
            "add the missing `}`".to_string(),
        )
    } else if found.starts_with('"') && !found[1..].contains('"') {
        (
            "unterminated string".to_string(),
            span,
            "this name is not closed".to_string(),
            "close the name with `\"` on the same line".to_string(),
        )
    } else if found == "}" && braces.open.is_empty() {
        let help = match braces.first_close_to_top {
            Some(at) => format!(
                "the `mission` block was already closed on line {}: remove this `}}` or the earlier one",
                source[..at].matches('\n').count() + 1
            ),
            None => "remove this `}`".to_string(),
        };
        (
            "this `}` closes no block".to_string(),
            span,
            "no block to close".to_string(),
            help,
        )
    } else if found.starts_with('(') {
        (
            "cannot read this vector".to_string(),
            span,
            plain_label,
            "vectors are written `(x, y, z) unit`, components separated by commas".to_string(),
        )
    } else {
        let what = if found.is_empty() && at_eof {
            "end of file".to_string()
        } else if found.is_empty() {
            "end of line".to_string()
        } else {
            format!("`{found}`")
        };
        let message = if expected.is_empty() {
            format!("unexpected {what}")
        } else {
            format!("unexpected {what}, expected {expected_words}")
        };
        let help = if found.starts_with(',') {
            "vectors are written `(x, y, z) unit`".to_string()
        } else {
            "each statement is a field name followed by its values, one per line".to_string()
        };
        (message, span, plain_label, help)
    };
    SyntaxError {
        message,
        span,
        label,
        related: Vec::new(),
        help: Some(help),
    }
}

/// The end of file inside a block: labelled at the block left open, its `{` and the statement
/// that shows where it ends (`unclosed`).
fn unclosed_block(u: &unclosed::Unclosed) -> SyntaxError {
    use unclosed::Why;
    let head = &u.head;
    let mut related = vec![miette::LabeledSpan::new_with_span(
        Some("this `{` has no matching `}`".into()),
        Span::new(u.brace, u.brace + 1),
    )];
    let help = match &u.culprit {
        Some(c) => {
            let (label, before) = match &c.why {
                Why::Foreign(word) => (
                    format!("`{word}` cannot be inside `{head}`"),
                    format!("before `{word}` on line {}", c.line),
                ),
                Why::Outdented(word) => (
                    format!("`{word}` is not indented inside `{head}`"),
                    format!("before `{word}` on line {}", c.line),
                ),
                Why::ClosesOuter(outer) => (
                    format!("by its indentation, this `}}` closes `{outer}`"),
                    format!("before line {}", c.line),
                ),
            };
            related.push(miette::LabeledSpan::new_with_span(Some(label), c.span));
            format!("close the `{head}` block: add its `}}` {before}")
        }
        None => "add the missing `}`".to_string(),
    };
    SyntaxError {
        message: format!("unexpected end of file: the `{head}` block is never closed"),
        span: u.head_span,
        label: format!("this `{head}` block is not closed"),
        related,
        help: Some(help),
    }
}

/// The token-ish text at `pos`: a word, a number, a string start, or one character.
fn found_at(source: &str, pos: usize) -> String {
    let rest = source.get(pos..).unwrap_or("");
    let mut chars = rest.chars();
    let Some(first) = chars.next() else {
        return String::new();
    };
    if first == '\n' || first == '\r' {
        return String::new();
    }
    if first.is_alphanumeric() || first == '_' || first == '.' {
        rest.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.')
            .collect()
    } else if first == '"' {
        rest.lines().next().unwrap_or("").to_string()
    } else {
        first.to_string()
    }
}

/// Brace structure of a text prefix, outside strings and comments.
struct Braces {
    /// Offsets of the `{` still open, outermost first.
    open: Vec<usize>,
    /// Offset of the first `}` that closed every block (the end of the first top-level block).
    first_close_to_top: Option<usize>,
}

fn braces(text: &str) -> Braces {
    let mut open = Vec::new();
    let mut first_close_to_top = None;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let mut in_string = false;
        let mut prev = ' ';
        for (i, c) in line.char_indices() {
            match c {
                '"' if prev != '\\' => in_string = !in_string,
                '/' if !in_string && line[i..].starts_with("//") => break,
                '{' if !in_string => open.push(offset + i),
                '}' if !in_string
                    && open.pop().is_some()
                    && open.is_empty()
                    && first_close_to_top.is_none() =>
                {
                    first_close_to_top = Some(offset + i);
                }
                _ => {}
            }
            prev = c;
        }
        offset += line.len();
    }
    Braces {
        open,
        first_close_to_top,
    }
}

fn join_or(words: &[&str]) -> String {
    match words {
        [] => String::new(),
        [one] => one.to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// Plain words for the grammar rules pest may name as expected.
fn plain(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::statement | Rule::word | Rule::keyword => "a field or item name",
        Rule::block => "a `{ ... }` block",
        Rule::quantity => "a number",
        Rule::range_op => "`..`",
        Rule::vector => "a vector `(x, y, z) unit`",
        Rule::call => "`diag(...)`",
        Rule::unit => "a unit",
        Rule::string => "a name in double quotes",
        Rule::EOI => "the end of the file",
        Rule::file | Rule::atom | Rule::value | Rule::sep => return None,
        _ => return None,
    })
}

// Exact comparisons here are of values copied or zero by construction, not computed.
#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::ast::File;
    use super::ast::{Atom, RangeEnd};

    /// Parses input the test knows to be valid; a syntax error fails the test with its message.
    fn parse(src: &str) -> File {
        match super::parse(src) {
            Ok(file) => file,
            Err(e) => panic!("{src:?} should parse: {}", e.message),
        }
    }

    /// The syntax error of input the test knows to be invalid.
    fn syntax_error(src: &str) -> super::SyntaxError {
        match super::parse(src) {
            Ok(_) => panic!("{src:?} should not parse"),
            Err(e) => e,
        }
    }

    fn atoms(src: &str) -> Vec<Atom> {
        parse(src).statements[0].atoms.clone()
    }

    #[test]
    fn every_node_carries_its_span() {
        let src = "speed 0.2 m/s .. 4 m/s";
        let file = parse(src);
        let stmt = &file.statements[0];
        assert_eq!(&src[stmt.head.span.start..stmt.head.span.end], "speed");
        let Atom::Range(r) = &stmt.atoms[0] else {
            panic!("expected a range")
        };
        assert_eq!(&src[r.span.start..r.span.end], "0.2 m/s .. 4 m/s");
        let RangeEnd::Quantity(low) = r.low.as_ref() else {
            panic!("scalar low end")
        };
        assert_eq!(&src[low.number.span.start..low.number.span.end], "0.2");
        let Some(unit) = low.unit.as_ref() else {
            panic!("a unit")
        };
        assert_eq!(&src[unit.span.start..unit.span.end], "m/s");
    }

    #[test]
    fn unit_factors_fold_division_into_powers() {
        let a = atoms("accel 3 kg*m/s^2");
        let Atom::Quantity(q) = &a[0] else {
            panic!("quantity")
        };
        let Some(unit) = q.unit.as_ref() else {
            panic!("a unit")
        };
        let f: Vec<(&str, i32)> = unit.factors().map(|f| (f.name, f.power)).collect();
        assert_eq!(f, vec![("kg", 1), ("m", 1), ("s", -2)]);
    }

    #[test]
    fn a_keyword_after_a_number_is_a_word_not_a_unit() {
        let a = atoms("venturi \"v\" factor 1.4 in box (0, 0, 0) m .. (1, 1, 1) m");
        assert!(matches!(&a[2], Atom::Quantity(q) if q.unit.is_none() && q.number.value == 1.4));
        assert!(matches!(&a[3], Atom::Word(w) if w.as_str() == "in"));
        assert!(matches!(&a[4], Atom::Word(w) if w.as_str() == "box"));
        assert!(matches!(&a[5], Atom::Range(_)));
        // Also after a vector: the keyword is the next clause.
        let a = atoms("inspect \"p\" at (1, 2, 3) heading 0 deg");
        assert!(matches!(&a[2], Atom::Vector(v) if v.unit.is_none() && v.components.len() == 3));
        assert!(matches!(&a[3], Atom::Word(w) if w.as_str() == "heading"));
    }

    #[test]
    fn vectors_and_calls_read_their_numbers_with_spans() {
        let src = "Q diag(100, 1e4 ,  -2.5)";
        let a = atoms(src);
        let Atom::Call(c) = &a[0] else { panic!("call") };
        let values: Vec<f64> = c.args.iter().map(|n| n.value).collect();
        assert_eq!(values, vec![100.0, 1e4, -2.5]);
        let texts: Vec<&str> = c
            .args
            .iter()
            .map(|n| &src[n.span.start..n.span.end])
            .collect();
        assert_eq!(texts, vec!["100", "1e4", "-2.5"]);
    }

    #[test]
    fn strings_resolve_escapes() {
        let a = atoms(r#"base "pier \"P1\"""#);
        assert!(matches!(&a[0], Atom::Str(s) if s.value == "pier \"P1\""));
    }

    #[test]
    fn comments_and_semicolons_separate_statements() {
        let file = parse("mission \"m\" { // c\n  a 1; b 2 // c\n}\n");
        let Some(block) = file.statements[0].block.as_ref() else {
            panic!("a block")
        };
        let heads: Vec<&str> = block.statements.iter().map(|s| s.head.as_str()).collect();
        assert_eq!(heads, vec!["a", "b"]);
    }

    #[test]
    fn syntax_errors_name_what_was_expected() {
        let e = syntax_error("mission \"m\" {\n  speed 1 m/s ..\n}");
        assert!(e.message.contains("expected a number"), "{}", e.message);
        let e = syntax_error("mission \"m\" {\n  base \"home\n}");
        assert_eq!(e.message, "unterminated string");
        let e = syntax_error("mission \"m\" {\n  limits {\n");
        assert!(e.message.contains("`limits` block is never closed"));
        assert_eq!(e.span.start, "mission \"m\" {\n  ".len());
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = "a {\n".repeat(10_000);
        let e = syntax_error(&deep);
        assert!(e.message.contains("nested"));
    }
}
