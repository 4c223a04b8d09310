// A stand-in for the `vscode` module (the real one exists only inside VS Code): enough of the
// API for the extension to activate, recording what it shows. Used by test/server.test.js on
// extension.js and by scripts/package.js on the packaged bundle.
"use strict";

const assert = require("node:assert/strict");
const Module = require("node:module");

/// The stand-in, its setting `missionc.path` at `serverPath`, and what it records.
function standIn(serverPath) {
  const calls = { warnings: [], lines: [], commands: [] };
  const vscode = {
    workspace: {
      workspaceFolders: undefined,
      getConfiguration: () => ({ get: () => serverPath }),
      onDidChangeConfiguration: () => ({ dispose() {} }),
    },
    window: {
      createOutputChannel: () => ({ appendLine: (l) => calls.lines.push(l), dispose() {} }),
      showWarningMessage: async (message, ...items) => {
        calls.warnings.push({ message, items });
        return undefined;
      },
      showErrorMessage: async (message) => assert.fail(`error message: ${message}`),
    },
    commands: {
      registerCommand: (name) => {
        calls.commands.push(name);
        return { dispose() {} };
      },
      executeCommand: async () => {},
    },
  };
  return { vscode, calls };
}

/// Runs `fn` with `require("vscode")` answering `vscode`, and any load of the language client
/// failing (it must not load without a server).
async function withModule(vscode, fn) {
  const load = Module._load;
  Module._load = function (request, ...rest) {
    if (request === "vscode") return vscode;
    if (request.startsWith("vscode-languageclient")) assert.fail("the language client is loaded without a server");
    return load.call(this, request, ...rest);
  };
  try {
    return await fn();
  } finally {
    Module._load = load;
  }
}

/// Activates `extension` (its exports) without a server at "/nonexistent/missionc": one warning
/// naming the setting, the restart command, three subscriptions; then deactivates it.
async function activatesWithoutServer(loadExtension) {
  const { vscode, calls } = standIn("/nonexistent/missionc");
  await withModule(vscode, async () => {
    const extension = loadExtension();
    const context = { subscriptions: [] };
    await extension.activate(context);
    assert.equal(calls.warnings.length, 1);
    assert.match(calls.warnings[0].message, /missionc\.path is "\/nonexistent\/missionc", which is not an executable file/);
    assert.deepEqual(calls.warnings[0].items, ["Open Settings"]);
    assert.deepEqual(calls.commands, ["missionc.restartServer"]);
    assert.equal(context.subscriptions.length, 3);
    await extension.deactivate();
  });
}

module.exports = { standIn, withModule, activatesWithoutServer };
