#![doc = include_str!("../ARCHITECTURE.md")]
#![cfg_attr(not(test), deny(clippy::unwrap_used))]

pub mod check;
pub mod control;
pub mod corpus;
pub mod diagnostic;
pub mod emit;
pub mod format;
#[doc(hidden)]
pub mod fuzz;
pub mod ir;
pub mod lsp;
pub mod model;
pub mod plan;
pub mod route;
pub mod sim;
pub mod span;
mod suggest;
pub mod syntax;
#[cfg(test)]
mod testing;
pub mod units;
pub mod wind;

pub use diagnostic::Problem;
pub use ir::Mission;

/// The result of checking one source text: the IR when it has no errors, and every diagnostic.
#[derive(Debug, Clone)]
pub struct CheckOutcome {
    pub mission: Option<Mission>,
    pub problems: Vec<Problem>,
}

impl CheckOutcome {
    pub fn has_errors(&self) -> bool {
        self.problems.iter().any(Problem::is_error)
    }
}

/// Parses and checks a mission source: `syntax::parse` then `check::check`.
pub fn check_source(source: &str) -> CheckOutcome {
    match syntax::parse(source) {
        Err(e) => CheckOutcome {
            mission: None,
            problems: vec![Problem::Syntax(e)],
        },
        Ok(file) => {
            let checked = check::check(source, &file);
            CheckOutcome {
                mission: checked.mission,
                problems: checked
                    .diagnostics
                    .into_iter()
                    .map(Problem::Check)
                    .collect(),
            }
        }
    }
}
