//! The properties the fuzz targets check (`fuzz/`, `docs/tooling.md`, "Fuzzing"), one function
//! per target, each taking the fuzzer's bytes and panicking when the property fails. They live
//! in the library so that the fuzz targets (nightly, cargo-fuzz) and the corpus replay of
//! `cargo test` (`tests/integration/fuzz_corpus.rs`, stable) run the same code: a fuzz target
//! is one line that calls one of these. Not part of the compiler's interface.
//!
//! * [`check_source`]: the front end never panics, and its diagnostics point inside the text;
//! * [`fmt`]: the formatter's output re-parses, is a fixed point and keeps the meaning;
//! * [`read_plan`]: a mutated plan is refused with a diagnostic or is one that verifies and
//!   reads back equal;
//! * [`vrplib`]: the VRPLIB reader refuses with a spanned diagnostic, or reads an instance the
//!   router solves to a solution its checker accepts;
//! * [`lsp`]: a sequence of editor messages: every request answered once, every range inside
//!   its document.

mod front;
mod lsp;
mod plan;
mod vrplib;

pub use front::{check_source, fmt};
pub use lsp::lsp;
pub use plan::{read_plan, PlanSeed};
pub use vrplib::vrplib;

use miette::Diagnostic;

/// The fuzzer's bytes read as small decisions, front to back; once they run out every read
/// gives zero (or empty), so any input decodes.
pub(crate) struct Bytes<'a> {
    rest: &'a [u8],
}

impl<'a> Bytes<'a> {
    pub(crate) fn new(data: &'a [u8]) -> Self {
        Bytes { rest: data }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.rest.is_empty()
    }

    pub(crate) fn byte(&mut self) -> u8 {
        match self.rest.split_first() {
            Some((&b, rest)) => {
                self.rest = rest;
                b
            }
            None => 0,
        }
    }

    /// Two bytes, little end first.
    pub(crate) fn u16(&mut self) -> u16 {
        u16::from(self.byte()) | (u16::from(self.byte()) << 8)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            usize::from(self.u16()) % n
        }
    }

    /// Up to `max` bytes: a length byte, then that many (fewer at the end).
    pub(crate) fn slice(&mut self, max: usize) -> &'a [u8] {
        let n = usize::from(self.byte()).min(max).min(self.rest.len());
        let (taken, rest) = self.rest.split_at(n);
        self.rest = rest;
        taken
    }

    /// A short text ([`Bytes::slice`] read as UTF-8, invalid sequences replaced).
    pub(crate) fn text(&mut self, max: usize) -> String {
        String::from_utf8_lossy(self.slice(max)).into_owned()
    }

    /// Everything left.
    pub(crate) fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.rest)
    }
}

/// A diagnostic's labels lie inside `source`, on character boundaries, and (if `render`) it
/// renders.
pub(crate) fn assert_labels_inside<D>(source: &str, diagnostic: &D, render: bool)
where
    D: Diagnostic + Clone + Send + Sync + 'static,
{
    for label in diagnostic.labels().into_iter().flatten() {
        let end = label.offset() + label.len();
        assert!(
            end <= source.len()
                && source.is_char_boundary(label.offset())
                && source.is_char_boundary(end),
            "label {:?} at {}..{end} outside the {} bytes of the text ({diagnostic:?})",
            label.label(),
            label.offset(),
            source.len()
        );
    }
    if render {
        let rendered =
            crate::diagnostic::render_diagnostic("fuzz", source, diagnostic.clone(), false);
        assert!(!rendered.is_empty(), "an empty rendering of {diagnostic:?}");
    }
}
