//! The server's state and its answers, message by message, without any I/O: the stdio loop
//! (`src/cli/lsp.rs`) hands every request and notification here and sends back what comes out.

use super::store::Documents;
use super::{completion, definition, diagnostics, hover, symbols};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, Notification,
};
use lsp_types::request::{
    Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest, Request,
};
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionResponse, DocumentSymbolResponse,
    GotoDefinitionResponse, Hover, HoverContents, Location, MarkupContent, MarkupKind,
    PublishDiagnosticsParams, TextEdit, Uri,
};
use serde::de::DeserializeOwned;
use serde_json::Value;

/// JSON-RPC and LSP error codes used in answers.
pub const INVALID_PARAMS: i32 = -32602;
pub const METHOD_NOT_FOUND: i32 = -32601;
pub const REQUEST_FAILED: i32 = -32803;

/// An error answer to a request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RequestError {
    pub code: i32,
    pub message: String,
}

#[derive(Debug, Default)]
pub struct Session {
    documents: Documents,
}

impl Session {
    pub fn new() -> Session {
        Session::default()
    }

    /// The answer to a request (`null` where there is nothing to show).
    pub fn request(&self, method: &str, params: Value) -> Result<Value, RequestError> {
        let result = match method {
            HoverRequest::METHOD => {
                let p: lsp_types::HoverParams = parse(params)?;
                let at = &p.text_document_position_params;
                to_value(
                    self.with_offset(&at.text_document.uri, at.position, |doc, offset| {
                        hover::hover(&doc.text, doc.tree.as_ref()?, offset, &doc.surveys).map(|h| {
                            Hover {
                                contents: HoverContents::Markup(MarkupContent {
                                    kind: MarkupKind::Markdown,
                                    value: h.markdown,
                                }),
                                range: Some(doc.index.range(&doc.text, h.span)),
                            }
                        })
                    }),
                )
            }
            Completion::METHOD => {
                let p: lsp_types::CompletionParams = parse(params)?;
                let at = &p.text_document_position;
                to_value(
                    self.with_offset(&at.text_document.uri, at.position, |doc, offset| {
                        let items = completion::complete(&doc.text, offset)
                            .into_iter()
                            .map(completion_item)
                            .collect();
                        Some(CompletionResponse::Array(items))
                    }),
                )
            }
            DocumentSymbolRequest::METHOD => {
                let p: lsp_types::DocumentSymbolParams = parse(params)?;
                // None while the text has a syntax error.
                let outline = self.documents.get(&p.text_document.uri).and_then(|doc| {
                    let tree = doc.tree.as_ref()?;
                    let outline = symbols::symbols(&doc.text, tree, &doc.index);
                    Some(DocumentSymbolResponse::Nested(outline))
                });
                to_value(outline)
            }
            GotoDefinition::METHOD => {
                let p: lsp_types::GotoDefinitionParams = parse(params)?;
                let at = &p.text_document_position_params;
                let uri = &at.text_document.uri;
                to_value(self.with_offset(uri, at.position, |doc, offset| {
                    definition::definition(doc.tree.as_ref()?, offset).map(|span| {
                        GotoDefinitionResponse::Scalar(Location::new(
                            uri.clone(),
                            doc.index.range(&doc.text, span),
                        ))
                    })
                }))
            }
            Formatting::METHOD => {
                let p: lsp_types::DocumentFormattingParams = parse(params)?;
                let Some(doc) = self.documents.get(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let formatted = crate::format::format(&doc.text).map_err(|e| RequestError {
                    code: REQUEST_FAILED,
                    message: format!("cannot format: {}", e.message),
                })?;
                let edits = if formatted == doc.text {
                    Vec::new()
                } else {
                    let whole = crate::span::Span::new(0, doc.text.len());
                    vec![TextEdit::new(doc.index.range(&doc.text, whole), formatted)]
                };
                to_value(Some(edits))
            }
            other => {
                return Err(RequestError {
                    code: METHOD_NOT_FOUND,
                    message: format!("missionc lsp does not answer `{other}`"),
                })
            }
        };
        result.map_err(|e| RequestError {
            code: REQUEST_FAILED,
            message: format!("internal: cannot encode the answer: {e}"),
        })
    }

    /// Applies a notification; returns the diagnostics to publish. Unknown notifications and
    /// unreadable parameters are ignored, as the protocol asks.
    pub fn notification(&mut self, method: &str, params: Value) -> Vec<PublishDiagnosticsParams> {
        match method {
            DidOpenTextDocument::METHOD => {
                let Ok(p) = parse::<lsp_types::DidOpenTextDocumentParams>(params) else {
                    return Vec::new();
                };
                let d = p.text_document;
                self.documents.set(d.uri.clone(), d.text, d.version);
                self.publish(d.uri)
            }
            DidChangeTextDocument::METHOD => {
                let Ok(p) = parse::<lsp_types::DidChangeTextDocumentParams>(params) else {
                    return Vec::new();
                };
                // Full synchronisation: the last change holds the whole text.
                let Some(change) = p.content_changes.into_iter().last() else {
                    return Vec::new();
                };
                let uri = p.text_document.uri;
                self.documents
                    .set(uri.clone(), change.text, p.text_document.version);
                self.publish(uri)
            }
            DidCloseTextDocument::METHOD => {
                let Ok(p) = parse::<lsp_types::DidCloseTextDocumentParams>(params) else {
                    return Vec::new();
                };
                self.documents.close(&p.text_document.uri);
                vec![PublishDiagnosticsParams::new(
                    p.text_document.uri,
                    Vec::new(),
                    None,
                )]
            }
            _ => Vec::new(),
        }
    }

    fn publish(&self, uri: Uri) -> Vec<PublishDiagnosticsParams> {
        let Some(doc) = self.documents.get(&uri) else {
            return Vec::new();
        };
        let found = diagnostics::diagnostics(&uri, &doc.text, &doc.index, &doc.problems);
        vec![PublishDiagnosticsParams::new(uri, found, Some(doc.version))]
    }

    fn with_offset<T>(
        &self,
        uri: &Uri,
        position: lsp_types::Position,
        f: impl FnOnce(&super::store::Document, usize) -> Option<T>,
    ) -> Option<T> {
        let doc = self.documents.get(uri)?;
        let offset = doc.index.offset(&doc.text, position);
        f(doc, offset)
    }
}

fn parse<T: DeserializeOwned>(params: Value) -> Result<T, RequestError> {
    serde_json::from_value(params).map_err(|e| RequestError {
        code: INVALID_PARAMS,
        message: format!("invalid parameters: {e}"),
    })
}

fn to_value<T: serde::Serialize>(value: T) -> Result<Value, serde_json::Error> {
    serde_json::to_value(value)
}

fn completion_item(c: completion::Completion) -> CompletionItem {
    let kind = match c.kind {
        completion::Kind::Field => CompletionItemKind::FIELD,
        completion::Kind::Key => CompletionItemKind::PROPERTY,
        completion::Kind::Choice => CompletionItemKind::ENUM_MEMBER,
        completion::Kind::Unit => CompletionItemKind::UNIT,
    };
    CompletionItem {
        label: c.label,
        kind: Some(kind),
        detail: c.doc.map(str::to_string),
        ..CompletionItem::default()
    }
}
