//! `missionc::check_source` problems as LSP diagnostics: the same codes, messages, help and
//! spans as `missionc check` (the first label is the range; the others are related
//! information, with their label text).

use super::position::LineIndex;
use crate::diagnostic::Problem;
use crate::span::Span;
use lsp_types::{
    Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Uri,
};
use miette::{Diagnostic as _, Severity};

/// The problems of `text` (the document at `uri`, see `Document::problems`), in source order.
pub fn diagnostics(
    uri: &Uri,
    text: &str,
    index: &LineIndex,
    problems: &[Problem],
) -> Vec<Diagnostic> {
    problems
        .iter()
        .map(|p| diagnostic(uri, text, index, p))
        .collect()
}

fn diagnostic(uri: &Uri, text: &str, index: &LineIndex, problem: &Problem) -> Diagnostic {
    let labels: Vec<(Span, Option<String>)> = problem
        .labels()
        .map(|labels| {
            labels
                .map(|l| {
                    (
                        Span::new(l.offset(), l.offset() + l.len()),
                        l.label().map(str::to_string),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let primary = labels.first().map_or(Span::new(0, 0), |(s, _)| *s);
    let related: Vec<DiagnosticRelatedInformation> = labels
        .iter()
        .skip(1)
        .map(|(span, label)| DiagnosticRelatedInformation {
            location: Location::new(uri.clone(), index.range(text, *span)),
            message: label.clone().unwrap_or_else(|| "here".to_string()),
        })
        .collect();
    let mut message = problem.to_string();
    if let Some(help) = problem.help() {
        message.push_str(&format!("\nhelp: {help}"));
    }
    let severity = match problem.severity_or_error() {
        Severity::Error => DiagnosticSeverity::ERROR,
        Severity::Warning => DiagnosticSeverity::WARNING,
        Severity::Advice => DiagnosticSeverity::HINT,
    };
    Diagnostic {
        range: index.range(text, primary),
        severity: Some(severity),
        code: Some(NumberOrString::String(problem.code_string())),
        source: Some("missionc".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Diagnostic::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lsp_types::Position;

    fn uri() -> Uri {
        "file:///m.mission".parse().expect("a valid URI")
    }

    #[test]
    fn a_unit_mismatch_is_reported_on_its_unit_with_its_code() {
        let text = "mission \"m\" {\n  limits {\n    speed 1 deg .. 2 m/s\n  }\n}\n";
        let index = LineIndex::new(text);
        let found = diagnostics(&uri(), text, &index, &crate::check_source(text).problems);
        let mismatch = found
            .iter()
            .find(|d| d.code == Some(NumberOrString::String("mission::unit_mismatch".into())))
            .unwrap_or_else(|| panic!("no unit_mismatch in {found:#?}"));
        assert_eq!(mismatch.range.start, Position::new(2, 12));
        assert_eq!(mismatch.range.end, Position::new(2, 15));
        assert_eq!(mismatch.severity, Some(DiagnosticSeverity::ERROR));
        assert_eq!(mismatch.source.as_deref(), Some("missionc"));
    }

    #[test]
    fn a_syntax_error_is_one_diagnostic() {
        let text = "mission \"m\" {\n  base \"home\n}";
        let problems = crate::check_source(text).problems;
        let found = diagnostics(&uri(), text, &LineIndex::new(text), &problems);
        assert_eq!(found.len(), 1);
        assert_eq!(
            found[0].code,
            Some(NumberOrString::String("mission::syntax".into()))
        );
        assert_eq!(found[0].range.start, Position::new(1, 7));
    }
}
