//! One protocol message in, the messages to send back out: the server's pure entry point,
//! which the stdio loop (`src/cli/lsp.rs`) and the fuzz target of the server
//! (`missionc::fuzz::lsp`) both drive. The lifecycle (`initialize`, `shutdown`, `exit`) is
//! the loop's: lsp-server's `Connection` handles it.

use super::Session;
use lsp_server::{Message, Notification, Response, ResponseError};

impl Session {
    /// A request gets exactly one response (its answer or an error); a notification may
    /// publish diagnostics; a response (to a request the server never sends) is ignored. Fails
    /// only if published diagnostics cannot be encoded.
    pub fn handle(&mut self, message: Message) -> Result<Vec<Message>, serde_json::Error> {
        match message {
            Message::Request(request) => {
                let response = match self.request(&request.method, request.params) {
                    Ok(result) => Response {
                        id: request.id,
                        result: Some(result),
                        error: None,
                    },
                    Err(e) => Response {
                        id: request.id,
                        result: None,
                        error: Some(ResponseError {
                            code: e.code,
                            message: e.message,
                            data: None,
                        }),
                    },
                };
                Ok(vec![response.into()])
            }
            Message::Notification(n) => self
                .notification(&n.method, n.params)
                .into_iter()
                .map(|published| {
                    Ok(Notification {
                        method: "textDocument/publishDiagnostics".to_string(),
                        params: serde_json::to_value(published)?,
                    }
                    .into())
                })
                .collect(),
            Message::Response(_) => Ok(Vec::new()),
        }
    }
}
