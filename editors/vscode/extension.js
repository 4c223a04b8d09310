// The VS Code side of the mission language: highlighting, brackets and snippets are declared in
// package.json; this starts `missionc lsp` (diagnostics, formatting, ...) over stdio with
// vscode-languageclient, and says so clearly when the binary cannot be found.
"use strict";

const vscode = require("vscode");
const { resolveServer } = require("./server");

let client = null;
let output = null;

async function start() {
  const folder = vscode.workspace.workspaceFolders?.[0]?.uri.fsPath;
  const server = resolveServer(vscode.workspace.getConfiguration("missionc").get("path"), {
    cwd: folder || process.cwd(),
  });
  if (server.error) {
    output.appendLine(server.error);
    // Not awaited: activation must not wait for the user to close the message.
    vscode.window.showWarningMessage(server.error, "Open Settings").then((choice) => {
      if (choice === "Open Settings") {
        vscode.commands.executeCommand("workbench.action.openSettings", "missionc.path");
      }
    });
    return;
  }
  // Loaded only once there is a server to talk to.
  const { LanguageClient, TransportKind } = require("vscode-languageclient/node");
  const executable = { command: server.command, args: server.args, transport: TransportKind.stdio };
  // The client id `missionc` makes it follow the `missionc.trace.server` setting.
  const candidate = new LanguageClient(
    "missionc",
    "missionc",
    { run: executable, debug: executable },
    {
      documentSelector: [
        { scheme: "file", language: "mission" },
        { scheme: "untitled", language: "mission" },
      ],
      outputChannel: output,
    },
  );
  try {
    await candidate.start();
    client = candidate;
  } catch (err) {
    output.appendLine(`${server.command} lsp: ${err && err.message ? err.message : err}`);
    vscode.window.showErrorMessage(
      `missionc lsp could not be started (${server.command}): ${err && err.message ? err.message : err}. ` +
        "Is it a missionc with the `lsp` subcommand? See the \"missionc\" output.",
    );
  }
}

async function stop() {
  const running = client;
  client = null;
  if (running) {
    try {
      await running.stop();
    } catch (err) {
      output.appendLine(`stopping missionc lsp: ${err && err.message ? err.message : err}`);
    }
  }
}

async function restart() {
  await stop();
  await start();
}

async function activate(context) {
  output = vscode.window.createOutputChannel("missionc");
  context.subscriptions.push(
    output,
    vscode.commands.registerCommand("missionc.restartServer", restart),
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration("missionc.path")) restart();
    }),
  );
  await start();
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate };
