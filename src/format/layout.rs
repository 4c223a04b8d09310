//! The printer: statements and comments of a parsed file laid out in canonical lines.
//!
//! A block's contents are first turned into entries (statements with the comments that end
//! their lines, and comments on lines of their own), then into lines, then aligned. The rules
//! are stated in `docs/tooling.md`.

use super::atoms;
use super::comments::{line_breaks, Comment};
use crate::syntax::ast::{File, Statement};

const INDENT: &str = "  ";

/// Comments need at least this many spaces after the code they follow.
const COMMENT_GAP: usize = 2;

/// One item of a block, in source order.
enum Entry<'a> {
    Statement {
        stmt: &'a Statement,
        blank_before: bool,
        /// The comment at the end of the statement's (last) line, then its continuation lines.
        comments: Vec<&'a Comment>,
    },
    Comment {
        comment: &'a Comment,
        blank_before: bool,
    },
}

impl Entry<'_> {
    fn blank_before(&self) -> bool {
        match self {
            Entry::Statement { blank_before, .. } | Entry::Comment { blank_before, .. } => {
                *blank_before
            }
        }
    }
}

/// One output line before alignment.
struct Line {
    indent: usize,
    code: String,
    comments: Vec<String>,
    /// Lines of one group align their comments to one column.
    group: Option<usize>,
}

impl Line {
    fn width(&self) -> usize {
        self.indent * INDENT.len() + self.code.chars().count()
    }
}

struct Printer<'a> {
    source: &'a str,
    /// Every comment of the file, in order.
    comments: &'a [Comment],
    lines: Vec<Line>,
    groups: usize,
}

/// The canonical text of a parsed file.
pub fn file(source: &str, file: &File, comments: &[Comment]) -> String {
    let mut p = Printer {
        source,
        comments,
        lines: Vec::new(),
        groups: 0,
    };
    let (_, entries) = p.entries(&file.statements, 0, source.len(), false);
    p.entries_lines(&entries, 0);
    p.finish()
}

impl<'a> Printer<'a> {
    /// The entries of the statements `stmts` of one block (or the file), whose text spans
    /// `lo..hi`; with `opener`, the comments ending the line of the block's `{` come first.
    fn entries(
        &self,
        stmts: &'a [Statement],
        lo: usize,
        hi: usize,
        opener: bool,
    ) -> (Vec<&'a Comment>, Vec<Entry<'a>>) {
        let first = self.comments.partition_point(|c| c.span.start < lo);
        let last = self.comments.partition_point(|c| c.span.start < hi);
        // Comments inside a child statement belong to its block.
        let own = self.comments[first..last].iter().filter(|c| {
            let i = stmts.partition_point(|s| s.span.start <= c.span.start);
            i == 0 || stmts[i - 1].span.end <= c.span.start
        });
        let mut items: Vec<(usize, Result<&'a Statement, &'a Comment>)> = stmts
            .iter()
            .map(|s| (s.span.start, Ok(s)))
            .chain(own.map(|c| (c.span.start, Err(c))))
            .collect();
        items.sort_by_key(|(start, _)| *start);

        let mut opener_comments = Vec::new();
        let mut entries: Vec<Entry<'a>> = Vec::new();
        // Whose line the text at `prev_end` is on: the opener, the last entry, or nobody.
        let mut owner_is_opener = opener;
        let mut owner_is_entry = false;
        let mut last_trailing_column: Option<usize> = None;
        let mut prev_end = lo;
        for (start, item) in items {
            let breaks = line_breaks(self.source.get(prev_end..start).unwrap_or(""));
            match item {
                Err(c) => {
                    let continues = breaks == 1 && last_trailing_column == Some(c.column);
                    let trailing =
                        (breaks == 0 || continues) && (owner_is_opener || owner_is_entry);
                    if trailing {
                        if owner_is_entry {
                            if let Some(Entry::Statement { comments, .. }) = entries.last_mut() {
                                comments.push(c);
                            }
                        } else {
                            opener_comments.push(c);
                        }
                        if !continues {
                            last_trailing_column = Some(c.column);
                        }
                    } else {
                        entries.push(Entry::Comment {
                            comment: c,
                            blank_before: breaks >= 2 && !entries.is_empty(),
                        });
                        owner_is_opener = false;
                        owner_is_entry = false;
                        last_trailing_column = None;
                    }
                    prev_end = c.span.end;
                }
                Ok(s) => {
                    entries.push(Entry::Statement {
                        stmt: s,
                        blank_before: breaks >= 2 && !entries.is_empty(),
                        comments: Vec::new(),
                    });
                    owner_is_opener = false;
                    owner_is_entry = true;
                    last_trailing_column = None;
                    prev_end = s.span.end;
                }
            }
        }
        (opener_comments, entries)
    }

    fn entries_lines(&mut self, entries: &[Entry<'a>], indent: usize) {
        let mut i = 0;
        while i < entries.len() {
            // A run: consecutive one-line statements, no blank line or comment line between.
            let run_len = entries[i..]
                .iter()
                .enumerate()
                .take_while(|(k, e)| {
                    matches!(e, Entry::Statement { stmt, .. } if stmt.block.is_none())
                        && (*k == 0 || !e.blank_before())
                })
                .count();
            if run_len == 0 {
                match &entries[i] {
                    Entry::Comment {
                        comment,
                        blank_before,
                    } => {
                        self.blank(*blank_before);
                        self.push(indent, comment.text.clone(), Vec::new(), None);
                    }
                    Entry::Statement {
                        stmt,
                        blank_before,
                        comments,
                    } => {
                        self.blank(*blank_before);
                        self.statement(stmt, indent, 0, None, comments);
                    }
                }
                i += 1;
                continue;
            }
            let run = &entries[i..i + run_len];
            let pad = aligned_head_width(run);
            let group = Some(self.groups);
            self.groups += 1;
            for (k, e) in run.iter().enumerate() {
                if let Entry::Statement {
                    stmt,
                    blank_before,
                    comments,
                } = e
                {
                    self.blank(k == 0 && *blank_before);
                    self.statement(stmt, indent, pad, group, comments);
                }
            }
            i += run_len;
        }
    }

    fn statement(
        &mut self,
        stmt: &'a Statement,
        indent: usize,
        pad: usize,
        group: Option<usize>,
        comments: &[&Comment],
    ) {
        let mut code = stmt.head.as_str().to_string();
        if !stmt.atoms.is_empty() {
            let head_width = code.chars().count();
            code.extend(std::iter::repeat_n(' ', pad.saturating_sub(head_width)));
            for a in &stmt.atoms {
                code.push(' ');
                code.push_str(&atoms::atom(self.source, a));
            }
        }
        let trailing: Vec<String> = comments.iter().map(|c| c.text.clone()).collect();
        let Some(block) = &stmt.block else {
            self.push(indent, code, trailing, group);
            return;
        };
        let (opener, entries) = self.entries(
            &block.statements,
            block.span.start + 1,
            block.span.end.saturating_sub(1),
            true,
        );
        if entries.is_empty() && opener.is_empty() {
            self.push(indent, code + " {}", trailing, None);
            return;
        }
        let opener = opener.iter().map(|c| c.text.clone()).collect();
        self.push(indent, code + " {", opener, None);
        self.entries_lines(&entries, indent + 1);
        self.push(indent, "}".to_string(), trailing, None);
    }

    fn blank(&mut self, wanted: bool) {
        if wanted {
            self.push(0, String::new(), Vec::new(), None);
        }
    }

    fn push(&mut self, indent: usize, code: String, comments: Vec<String>, group: Option<usize>) {
        self.lines.push(Line {
            indent,
            code,
            comments,
            group,
        });
    }

    /// Joins the lines, comments aligned per group.
    fn finish(self) -> String {
        let mut columns = vec![0; self.groups];
        for line in &self.lines {
            if let (Some(g), false) = (line.group, line.comments.is_empty()) {
                columns[g] = columns[g].max(line.width() + COMMENT_GAP);
            }
        }
        let mut out = String::new();
        for line in &self.lines {
            if !line.code.is_empty() {
                for _ in 0..line.indent {
                    out.push_str(INDENT);
                }
                out.push_str(&line.code);
            }
            let column = match line.group {
                Some(g) => columns[g],
                None => line.width() + COMMENT_GAP,
            };
            for (k, comment) in line.comments.iter().enumerate() {
                let at = if k == 0 {
                    line.width()
                } else {
                    out.push('\n');
                    0
                };
                out.extend(std::iter::repeat_n(' ', column - at));
                out.push_str(comment);
            }
            out.push('\n');
        }
        out
    }
}

/// The width heads are padded to in a run of one-line statements: the longest head when the
/// run has two or more statements, each with a value, no head twice (a block of fields such as
/// `limits`); 0 (no padding) otherwise, e.g. for a list of `inspect` lines.
fn aligned_head_width(run: &[Entry<'_>]) -> usize {
    let heads: Vec<&str> = run
        .iter()
        .filter_map(|e| match e {
            Entry::Statement { stmt, .. } if !stmt.atoms.is_empty() => Some(stmt.head.as_str()),
            _ => None,
        })
        .collect();
    let mut distinct = heads.clone();
    distinct.sort_unstable();
    distinct.dedup();
    if heads.len() < 2 || heads.len() != run.len() || distinct.len() != heads.len() {
        return 0;
    }
    heads.iter().map(|h| h.chars().count()).max().unwrap_or(0)
}
