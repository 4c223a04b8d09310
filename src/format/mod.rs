//! `missionc fmt`: the canonical layout of a `.mission` source.
//!
//! The formatter works from the syntax tree (`syntax::parse`) and the comments found again in
//! the text ([`comments::collect`]); it writes every value exactly as it was spelled (numbers,
//! units and names are copied from the source), so formatting never changes what a file means:
//! the tree and the checked IR before and after are equal up to spans
//! (`tests/integration/format.rs`). The rules (`docs/tooling.md`):
//!
//! * one statement per line (`;` separators become line breaks), two spaces of indentation per
//!   block level, `{` at the end of its statement's line, `}` on a line of its own, an empty
//!   block as `{}`;
//! * one space between atoms, `low .. high` for ranges, `(x, y, z) unit` for vectors,
//!   `diag(a, b)` for matrices;
//! * in a run of one-line statements (no blank line or comment line between) with distinct
//!   heads, each with a value, the values start in one column (`limits`, `vehicle`, `supervise`);
//! * comments are kept: a comment after code stays at the end of its line, two spaces after
//!   the code, and the comments of one run are aligned to one column; a comment line that
//!   continues the one above it (same column) stays aligned under it; other comment lines are
//!   indented like the statements around them;
//! * blank lines between statements are kept, several as one; none at the start or end of a
//!   block or the file; the file ends with one line break (`\n`).
//!
//! The result is a fixed point: `format(format(x)) == format(x)`.

mod atoms;
pub mod comments;
mod layout;

use crate::syntax::{self, SyntaxError};

/// The canonical text of a mission source, or the syntax error that prevents reading it.
pub fn format(source: &str) -> Result<String, SyntaxError> {
    let file = syntax::parse(source)?;
    let comments = comments::collect(source);
    Ok(layout::file(source, &file, &comments))
}

#[cfg(test)]
mod tests;
