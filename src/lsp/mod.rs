//! `missionc lsp`: the language server's logic, free of I/O. The document store, diagnostics
//! from `check_source` (byte spans to UTF-16 positions), hover, completion, the outline, go to
//! definition and formatting; [`session::Session`] answers each protocol message, and
//! `src/cli/lsp.rs` runs it on stdio (lsp-server). Capabilities: `docs/tooling.md`.

pub mod completion;
pub mod definition;
pub mod diagnostics;
pub mod hover;
mod locate;
mod messages;
pub mod position;
pub mod session;
pub mod store;
pub mod symbols;

pub use session::Session;

use lsp_types::{
    CompletionOptions, HoverProviderCapability, OneOf, ServerCapabilities,
    TextDocumentSyncCapability, TextDocumentSyncKind,
};

/// What the server announces in its `initialize` answer.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions::default()),
        document_symbol_provider: Some(OneOf::Left(true)),
        definition_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}

#[cfg(test)]
mod tests;
