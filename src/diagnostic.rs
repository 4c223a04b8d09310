//! One type for every problem the front end reports, and its machine-readable form
//! (`missionc check --format json`). Rendering for people is miette's.

use crate::check::CheckError;
use crate::syntax::SyntaxError;
use miette::{Diagnostic, Severity};
use serde::Serialize;
use thiserror::Error;

#[derive(Debug, Clone, Error, Diagnostic, PartialEq)]
pub enum Problem {
    #[error(transparent)]
    #[diagnostic(transparent)]
    Syntax(SyntaxError),
    #[error(transparent)]
    #[diagnostic(transparent)]
    Check(CheckError),
}

impl Problem {
    pub fn severity_or_error(&self) -> Severity {
        self.severity().unwrap_or(Severity::Error)
    }
    pub fn is_error(&self) -> bool {
        self.severity_or_error() == Severity::Error
    }
    /// The stable code, e.g. `mission::unit_mismatch`.
    pub fn code_string(&self) -> String {
        self.code().map(|c| c.to_string()).unwrap_or_default()
    }
    /// Turns a warning into an error (`--deny-warnings`): same code and text.
    pub fn is_warning(&self) -> bool {
        self.severity_or_error() == Severity::Warning
    }
}

/// One file's report as JSON: `{"file": ..., "diagnostics": [...]}`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JsonFile {
    pub file: String,
    pub diagnostics: Vec<JsonDiagnostic>,
}

/// A diagnostic as JSON: `{"severity", "code", "message", "help", "labels": [...]}`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JsonDiagnostic {
    pub severity: &'static str,
    pub code: String,
    pub message: String,
    pub help: Option<String>,
    pub labels: Vec<JsonLabel>,
}

/// A labelled span; `line` and `column` are 1-based, the column counted in characters.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JsonLabel {
    pub offset: usize,
    pub length: usize,
    pub line: usize,
    pub column: usize,
    pub label: Option<String>,
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = source.get(..offset).unwrap_or(source);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

pub fn to_json(source: &str, problem: &Problem, deny_warnings: bool) -> JsonDiagnostic {
    let severity = match problem.severity_or_error() {
        Severity::Error => "error",
        Severity::Warning if deny_warnings => "error",
        Severity::Warning => "warning",
        Severity::Advice => "advice",
    };
    let labels = problem
        .labels()
        .map(|labels| {
            labels
                .map(|l| {
                    let (line, column) = line_column(source, l.offset());
                    JsonLabel {
                        offset: l.offset(),
                        length: l.len(),
                        line,
                        column,
                        label: l.label().map(str::to_string),
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    JsonDiagnostic {
        severity,
        code: problem.code_string(),
        message: problem.to_string(),
        help: problem.help().map(|h| h.to_string()),
        labels,
    }
}

/// Renders a problem for people, with the source excerpt. `color` for terminals; without it the
/// output is plain Unicode, stable for snapshot tests.
pub fn render(file_name: &str, source: &str, problem: &Problem, color: bool) -> String {
    render_diagnostic(file_name, source, problem.clone(), color)
}

/// Any stage's diagnostic rendered like [`render`]'s (plan, emit and route errors).
pub fn render_diagnostic<D>(file_name: &str, source: &str, problem: D, color: bool) -> String
where
    D: Diagnostic + Send + Sync + 'static,
{
    use miette::{GraphicalReportHandler, GraphicalTheme, NamedSource};
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_links(false);
    let fallback = format!(
        "{}: {problem}\n",
        problem.code().map(|c| c.to_string()).unwrap_or_default()
    );
    let report = miette::Report::new(problem)
        .with_source_code(NamedSource::new(file_name, source.to_string()));
    let mut out = String::new();
    match handler.render_report(&mut out, report.as_ref()) {
        Ok(()) => out,
        Err(_) => fallback,
    }
}

#[cfg(test)]
mod tests {
    use super::line_column;

    #[test]
    fn lines_and_columns_are_one_based() {
        let s = "ab\ncd\né f";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 3), (2, 1));
        assert_eq!(line_column(s, 4), (2, 2));
        // 'é' is two bytes but one column.
        assert_eq!(line_column(s, 8), (3, 2));
        assert_eq!(line_column(s, 100), (3, 4));
    }
}
