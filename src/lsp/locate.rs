//! What is at a byte offset of a parsed file: the chain of statements around it and the word or
//! value under it, with the clause key the value belongs to.

use crate::syntax::ast::{Atom, File, Statement, Word};

/// The statements containing the offset, outermost first, and what the offset is on in the
/// innermost one.
#[derive(Debug)]
pub struct Located<'a> {
    pub path: Vec<&'a Statement>,
    pub target: Target<'a>,
}

#[derive(Debug)]
pub enum Target<'a> {
    /// The head word of the innermost statement.
    Head,
    /// One of its atoms, with the key word of the clause it is the value of (none for
    /// positional atoms and for words, which are keys or choices themselves).
    Atom {
        atom: &'a Atom,
        key: Option<&'a Word>,
    },
}

impl<'a> Located<'a> {
    /// The innermost statement.
    pub fn statement(&self) -> &'a Statement {
        self.path[self.path.len() - 1]
    }

    /// The head of the statement around the innermost one (`""` at the top level).
    pub fn parent_head(&self) -> &'a str {
        match self.path.len() {
            0 | 1 => "",
            n => self.path[n - 2].head.as_str(),
        }
    }
}

/// What `offset` is on; a position just after a token counts as on it (where the cursor stands
/// after typing it).
pub fn locate(file: &File, offset: usize) -> Option<Located<'_>> {
    let mut path = Vec::new();
    let mut statements = &file.statements;
    loop {
        let stmt = statements
            .iter()
            .find(|s| s.span.start <= offset && offset <= s.span.end)?;
        path.push(stmt);
        if let Some(block) = &stmt.block {
            if block.span.start < offset && offset < block.span.end {
                statements = &block.statements;
                continue;
            }
        }
        let on = |s: crate::span::Span| s.start <= offset && offset <= s.end;
        if on(stmt.head.span) {
            return Some(Located {
                path,
                target: Target::Head,
            });
        }
        let index = stmt.atoms.iter().position(|a| on(a.span()))?;
        let atom = &stmt.atoms[index];
        let key = match atom {
            Atom::Word(_) => None,
            _ => stmt.atoms[..index].iter().rev().find_map(|a| match a {
                Atom::Word(w) => Some(w),
                _ => None,
            }),
        };
        return Some(Located {
            path,
            target: Target::Atom { atom, key },
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_know_their_clause_and_statements_their_parents() {
        let src = "mission \"m\" {\n  inspect \"p\" at (1, 2, 3) m speed 2 m/s\n}\n";
        let file = crate::syntax::parse(src).expect("parses");
        let at = src.find("2 m/s").expect("in the text");
        let found = locate(&file, at).expect("on a value");
        assert_eq!(found.statement().head.as_str(), "inspect");
        assert_eq!(found.parent_head(), "mission");
        let Target::Atom { key, .. } = found.target else {
            panic!("an atom")
        };
        assert_eq!(key.map(Word::as_str), Some("speed"));
        let head = locate(&file, src.find("inspect").expect("in the text")).expect("on a head");
        assert!(matches!(head.target, Target::Head));
        assert!(locate(&file, src.rfind('}').expect("in the text")).is_none());
    }
}
