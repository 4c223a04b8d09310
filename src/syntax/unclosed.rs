//! Which block a missing `}` belongs to. pest reads a file with one `}` too few to its end, and
//! the brace still open there is the outermost one (the later `}` closed the inner block
//! instead). As rustc does for unclosed delimiters, the layout says which block was left open:
//! the first statement that cannot belong to the innermost open block ends it, either because
//!
//! - the block does not admit it and an enclosing block does (`wind` inside `limits`; the
//!   language's shape, `check::schema::fields_of`),
//! - it is indented no deeper than the block's opening line, when the block's first statement
//!   was indented deeper,
//! - or it is a `}` indented less than the block's opening line (the `}` of an outer block).
//!
//! Without such a statement, the block is the one still open at the end of the file.

use crate::check::schema;
use crate::span::Span;

/// The block left open, and the statement that shows it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Unclosed {
    /// The block's keyword (`limits`) and where it is.
    pub head: String,
    pub head_span: Span,
    /// Offset of its `{`.
    pub brace: usize,
    pub culprit: Option<Culprit>,
}

/// The first statement that cannot belong to the block.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Culprit {
    pub span: Span,
    /// 1-based line.
    pub line: usize,
    pub why: Why,
}

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Why {
    /// The block does not admit this statement (its keyword); an enclosing block does.
    Foreign(String),
    /// The statement (its keyword) is indented as the block's own line, not as its content.
    Outdented(String),
    /// A `}` indented as this enclosing block's line, which it closes by its layout.
    ClosesOuter(String),
}

/// A block open at some point of the scan.
struct Open {
    brace: usize,
    /// Indentation of the line of its `{`, and that line (0-based).
    indent: usize,
    line: usize,
    head: String,
    head_span: Span,
    /// The words of its statement (a vehicle's kind is among them).
    words: Vec<String>,
    /// Indentation of its first statement on a later line.
    content_indent: Option<usize>,
}

impl Open {
    fn admits(&self, word: &str) -> bool {
        schema::fields_of(&self.head, &self.words).contains(&word)
    }
}

/// The block a missing `}` belongs to (module doc); `None` when every `{` is closed.
pub(super) fn find(source: &str) -> Option<Unclosed> {
    let mut stack: Vec<Open> = Vec::new();
    let mut offset = 0;
    for (number, line) in source.split_inclusive('\n').enumerate() {
        let indent = line.len() - line.trim_start_matches([' ', '\t']).len();
        let rest = &line[indent..];
        let code = !rest.trim().is_empty() && !rest.starts_with("//");
        if let Some(top) = stack.last().filter(|top| code && top.line < number) {
            let span = Span::new(offset + indent, offset + indent + token_len(rest));
            if let Some(why) = why_outside(&stack, top, rest, indent) {
                return Some(Unclosed {
                    head: top.head.clone(),
                    head_span: top.head_span,
                    brace: top.brace,
                    culprit: Some(Culprit {
                        span,
                        line: number + 1,
                        why,
                    }),
                });
            }
        }
        if let Some(top) = stack.last_mut() {
            if code && top.line < number && top.content_indent.is_none() && !rest.starts_with('}') {
                top.content_indent = Some(indent);
            }
        }
        scan_line(line, offset, number, indent, &mut stack);
        offset += line.len();
    }
    stack.pop().map(|top| Unclosed {
        head: top.head,
        head_span: top.head_span,
        brace: top.brace,
        culprit: None,
    })
}

/// Why the statement starting `rest` (at `indent`) cannot be inside `top` (module doc).
fn why_outside(stack: &[Open], top: &Open, rest: &str, indent: usize) -> Option<Why> {
    let indented = top.content_indent.is_some_and(|c| c > top.indent);
    if rest.starts_with('}') {
        if !indented || indent >= top.indent {
            return None;
        }
        let outer = stack.iter().rev().find(|o| o.indent == indent)?;
        return Some(Why::ClosesOuter(outer.head.clone()));
    }
    let word = &rest[..token_len(rest)];
    let enclosing = stack[..stack.len() - 1].iter().any(|o| o.admits(word))
        || schema::fields_of("", &[] as &[&str]).contains(&word);
    let known = !schema::fields_of(&top.head, &top.words).is_empty();
    if !word.is_empty() && known && !top.admits(word) && enclosing {
        return Some(Why::Foreign(word.to_string()));
    }
    (indented && indent <= top.indent).then(|| Why::Outdented(word.to_string()))
}

/// The length of the keyword (or the one character) at the start of a statement.
fn token_len(rest: &str) -> usize {
    let word = rest
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    if word > 0 {
        word
    } else {
        rest.chars().next().map_or(0, char::len_utf8)
    }
}

/// The braces of one line, outside strings and comments: a `{` opens a block headed by its
/// statement's first word, a `}` closes the innermost.
fn scan_line(line: &str, offset: usize, number: usize, indent: usize, stack: &mut Vec<Open>) {
    let mut in_string = false;
    let mut prev = ' ';
    let mut statement = indent;
    for (i, c) in line.char_indices() {
        match c {
            '"' if prev != '\\' => in_string = !in_string,
            _ if in_string => {}
            '/' if line[i..].starts_with("//") => break,
            ';' => statement = i + 1,
            '{' => {
                let text = &line[statement..i];
                let lead = text.len() - text.trim_start().len();
                let words: Vec<String> = text.split_whitespace().map(str::to_string).collect();
                let head = words.first().cloned().unwrap_or_default();
                let start = offset + statement + lead;
                stack.push(Open {
                    brace: offset + i,
                    indent,
                    line: number,
                    head_span: Span::new(start, start + head.len()),
                    head,
                    words,
                    content_indent: None,
                });
                statement = i + 1;
            }
            '}' => {
                stack.pop();
                statement = i + 1;
            }
            _ => {}
        }
        prev = c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn culprit(source: &str) -> (String, Option<(usize, Why)>) {
        let u = find(source).expect("a block is open");
        (u.head, u.culprit.map(|c| (c.line, c.why)))
    }

    #[test]
    fn a_statement_its_block_does_not_admit_ends_it() {
        let text = "mission \"m\" {\n  limits {\n    speed 1 m/s .. 2 m/s\n  wind {\n  }\n}\n";
        assert_eq!(
            culprit(text),
            ("limits".into(), Some((4, Why::Foreign("wind".into()))))
        );
        // Whatever its indentation.
        let flush = "mission \"m\" {\nlimits {\nspeed 1 m/s .. 2 m/s\nwind {\n}\n}\n";
        assert_eq!(
            culprit(flush),
            ("limits".into(), Some((4, Why::Foreign("wind".into()))))
        );
    }

    #[test]
    fn a_statement_indented_as_the_block_ends_it() {
        // `sped` is no field anywhere: only the layout says it is after `limits`.
        let text = "mission \"m\" {\n  limits {\n    speed 1 m/s .. 2 m/s\n  sped 3\n}\n";
        assert_eq!(
            culprit(text),
            ("limits".into(), Some((4, Why::Outdented("sped".into()))))
        );
        // Without indentation there is no layout to go by.
        let flush = "mission \"m\" {\nlimits {\nspeed 1 m/s .. 2 m/s\nsped 3\n}\n";
        assert_eq!(culprit(flush), ("mission".into(), None));
    }

    #[test]
    fn a_closing_brace_indented_as_an_outer_block_closes_it() {
        let text = "mission \"m\" {\n  planner {\n    seed 3\n}\n";
        assert_eq!(
            culprit(text),
            (
                "planner".into(),
                Some((4, Why::ClosesOuter("mission".into())))
            )
        );
    }

    #[test]
    fn otherwise_the_block_open_at_the_end() {
        let text = "mission \"m\" {\n  vehicle \"v\" quadrotor {\n    mass 1 kg; arm 0.2 m\n  }\n  limits { speed 1 m/s .. 2 m/s }\n  // a comment\n\n  base \"b\" at (0, 0, 0) m\n";
        let u = find(text).expect("open");
        assert_eq!((u.head.as_str(), u.culprit), ("mission", None));
        assert_eq!(&text[u.head_span.start..u.head_span.end], "mission");
        assert_eq!(&text[u.brace..=u.brace], "{");
        // Braces in names and comments are not braces.
        assert_eq!(find("mission \"{\" {\n  // {\n}\n"), None);
    }
}
