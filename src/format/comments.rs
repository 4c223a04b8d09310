//! The comments of a source text. The grammar drops them (`COMMENT` is silent), so the formatter
//! finds them again by scanning the text: `//` outside a name runs to the end of the line
//! (`docs/language.md`, 1.1).

use crate::span::Span;

/// One `//` comment as written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    /// From `//` to the last non-blank character of the line.
    pub span: Span,
    /// The text, `//` included, trailing blanks removed.
    pub text: String,
    /// Column of `//` in characters from the start of its line (0-based).
    pub column: usize,
}

/// Every comment of `source`, in order. Names (`"..."`, with `\"` and `\\` escapes) may contain
/// `//`; they end at their closing quote or, in text that does not parse, at the line break.
pub fn collect(source: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    let mut chars = source.char_indices().peekable();
    let mut column = 0;
    let mut in_string = false;
    while let Some((i, c)) = chars.next() {
        match c {
            '\n' | '\r' => {
                in_string = false;
                column = 0;
                continue;
            }
            // The escaped character cannot end the name.
            '\\' if in_string && chars.next_if(|&(_, n)| n != '\n' && n != '\r').is_some() => {
                column += 1;
            }
            '"' => in_string = !in_string,
            '/' if !in_string && source[i..].starts_with("//") => {
                let end = source[i..]
                    .find(['\n', '\r'])
                    .map_or(source.len(), |n| i + n);
                let text = source[i..end].trim_end();
                out.push(Comment {
                    span: Span::new(i, i + text.len()),
                    text: text.to_string(),
                    column,
                });
                while chars.next_if(|&(j, _)| j < end).is_some() {}
                continue;
            }
            _ => {}
        }
        column += 1;
    }
    out
}

/// The number of line breaks (`\n`, `\r\n` or `\r`) in `text`.
pub fn line_breaks(text: &str) -> usize {
    let bytes = text.as_bytes();
    bytes
        .iter()
        .enumerate()
        .filter(|&(i, &b)| b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n')))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_outside_names_are_found_with_their_columns() {
        let src = "a \"x // y\" 1 // one  \n  // two\r\nb \"q\\\"//\" // three";
        let all = collect(src);
        let found: Vec<(&str, usize)> = all.iter().map(|c| (c.text.as_str(), c.column)).collect();
        assert_eq!(found, vec![("// one", 13), ("// two", 2), ("// three", 10)]);
        let first = &all[0];
        assert_eq!(&src[first.span.start..first.span.end], "// one");
    }

    #[test]
    fn line_breaks_count_each_convention_once() {
        assert_eq!(line_breaks("a\nb\r\nc\rd"), 3);
        assert_eq!(line_breaks("\r\n\r\n"), 2);
        assert_eq!(line_breaks("no break"), 0);
    }
}
