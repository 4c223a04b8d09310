//! `missionc lsp`: the language server on stdio. lsp-server frames the JSON-RPC messages;
//! `missionc::lsp::Session` answers them.

use super::{EXIT_ERRORS, EXIT_USAGE};
use lsp_server::{Connection, Message};
use missionc::lsp::{capabilities, Session};
use std::process::ExitCode;

/// How the session ended.
enum End {
    /// `shutdown` then `exit`, or the client closed the connection.
    Clean,
    /// `exit` without `shutdown`: exit code 1, as the protocol asks.
    ExitWithoutShutdown,
}

pub fn lsp() -> ExitCode {
    let (connection, io_threads) = Connection::stdio();
    let served = serve(&connection);
    // The writer thread ends once every sender is gone.
    drop(connection);
    let joined = io_threads.join();
    match (served, joined) {
        (Ok(End::Clean), Ok(())) => ExitCode::SUCCESS,
        (Ok(End::ExitWithoutShutdown), _) => ExitCode::from(EXIT_ERRORS),
        (Err(e), _) => {
            eprintln!("error: missionc lsp: {e}");
            ExitCode::from(EXIT_USAGE)
        }
        (_, Err(e)) => {
            eprintln!("error: missionc lsp: {e}");
            ExitCode::from(EXIT_USAGE)
        }
    }
}

fn serve(connection: &Connection) -> Result<End, String> {
    let caps = serde_json::to_value(capabilities()).map_err(|e| e.to_string())?;
    connection.initialize(caps).map_err(|e| e.to_string())?;
    let mut session = Session::new();
    for message in &connection.receiver {
        match message {
            Message::Request(request) => {
                if connection
                    .handle_shutdown(&request)
                    .map_err(|e| e.to_string())?
                {
                    return Ok(End::Clean);
                }
                for out in session
                    .handle(Message::Request(request))
                    .map_err(|e| e.to_string())?
                {
                    send(connection, out)?;
                }
            }
            Message::Notification(n) => {
                if n.method == "exit" {
                    return Ok(End::ExitWithoutShutdown);
                }
                for out in session
                    .handle(Message::Notification(n))
                    .map_err(|e| e.to_string())?
                {
                    send(connection, out)?;
                }
            }
            Message::Response(_) => {}
        }
    }
    Ok(End::Clean)
}

fn send(connection: &Connection, message: Message) -> Result<(), String> {
    connection
        .sender
        .send(message)
        .map_err(|e| format!("the client is gone: {e}"))
}
