//! Byte offsets (what the parser's spans count) to LSP positions and back. LSP counts lines
//! broken by `\n`, `\r\n` or `\r` (the same breaks as the grammar) and columns in UTF-16 code
//! units, the encoding every client supports.

use crate::span::Span;
use lsp_types::{Position, Range};

/// The start offsets of the lines of one text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        for (i, &b) in bytes.iter().enumerate() {
            let breaks = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
            if breaks {
                starts.push(i + 1);
            }
        }
        LineIndex { starts }
    }

    /// The position of byte `offset` (clamped to the text, moved back to a character start).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let character = text[start..offset]
            .chars()
            .map(char::len_utf16)
            .sum::<usize>();
        Position::new(to_u32(line), to_u32(character))
    }

    pub fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start),
            self.position(text, span.end),
        )
    }

    /// The byte offset of `position`; a column past the end of its line is the line's end (the
    /// protocol's rule), a line past the end of the text is the end of the text.
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return text.len();
        };
        let line_end = self
            .starts
            .get(position.line as usize + 1)
            .copied()
            .unwrap_or(text.len());
        let line = text[start..line_end].trim_end_matches(['\n', '\r']);
        let mut units = 0;
        for (i, c) in line.char_indices() {
            if units >= position.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        start + line.len()
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_utf16_units_and_lines_every_break() {
        // 'é' is 2 bytes and 1 UTF-16 unit; '𝜒' is 4 bytes and 2 units.
        let text = "ab\r\né𝜒x\ry\nz";
        let index = LineIndex::new(text);
        assert_eq!(index.position(text, 0), Position::new(0, 0));
        assert_eq!(index.position(text, 4), Position::new(1, 0));
        assert_eq!(index.position(text, 6), Position::new(1, 1));
        assert_eq!(index.position(text, 10), Position::new(1, 3));
        assert_eq!(index.position(text, 12), Position::new(2, 0));
        assert_eq!(index.position(text, 14), Position::new(3, 0));
        // Inside a character: its start.
        assert_eq!(index.position(text, 7), Position::new(1, 1));
        assert_eq!(index.position(text, 999), Position::new(3, 1));
    }

    #[test]
    fn offsets_invert_positions() {
        let text = "ab\r\né𝜒x\ry\nz";
        let index = LineIndex::new(text);
        for offset in [0, 1, 2, 4, 6, 10, 11, 12, 14, 15] {
            let p = index.position(text, offset);
            assert_eq!(index.offset(text, p), offset, "{p:?}");
        }
        // Past the line's end: the line's end, before its break.
        assert_eq!(index.offset(text, Position::new(0, 40)), 2);
        assert_eq!(index.offset(text, Position::new(9, 0)), text.len());
    }
}
