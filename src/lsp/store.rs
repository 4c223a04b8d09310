//! The open documents, as the client last sent them (full-text synchronisation). Each is
//! parsed and checked once per change; hover, definition and the outline reuse its tree.

use super::position::LineIndex;
use crate::diagnostic::Problem;
use crate::syntax::ast::File;
use lsp_types::Uri;
use std::collections::HashMap;

#[derive(Debug, Clone)]
pub struct Document {
    pub text: String,
    pub version: i32,
    pub index: LineIndex,
    /// The syntax tree; none when the text has a syntax error.
    pub tree: Option<File>,
    /// Every problem, as `missionc::check_source` reports them.
    pub problems: Vec<Problem>,
    /// How many points each survey makes (the checker's counts).
    pub surveys: Vec<crate::check::survey::SurveyCount>,
}

impl Document {
    pub fn new(text: String, version: i32) -> Document {
        let index = LineIndex::new(&text);
        let (tree, problems, surveys) = match crate::syntax::parse(&text) {
            Ok(tree) => {
                let checked = crate::check::check(&text, &tree);
                let problems = checked.diagnostics.into_iter().map(Problem::Check);
                (Some(tree), problems.collect(), checked.surveys)
            }
            Err(e) => (None, vec![Problem::Syntax(e)], Vec::new()),
        };
        Document {
            text,
            version,
            index,
            tree,
            problems,
            surveys,
        }
    }
}

#[derive(Debug, Default)]
pub struct Documents {
    open: HashMap<Uri, Document>,
}

impl Documents {
    /// Opens or replaces a document.
    pub fn set(&mut self, uri: Uri, text: String, version: i32) {
        self.open.insert(uri, Document::new(text, version));
    }

    pub fn close(&mut self, uri: &Uri) {
        self.open.remove(uri);
    }

    pub fn get(&self, uri: &Uri) -> Option<&Document> {
        self.open.get(uri)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_has_the_problems_of_check_source() {
        for text in ["mission \"m\" {\n  speed 1\n}\n", "mission {", ""] {
            let doc = Document::new(text.to_string(), 1);
            assert_eq!(doc.problems, crate::check_source(text).problems);
            assert_eq!(doc.tree.is_some(), crate::syntax::parse(text).is_ok());
        }
    }
}
