// Where the language server is: the `missionc.path` setting, or `missionc` on PATH. Kept apart
// from extension.js (no `vscode` import) so that it is tested with plain Node.
"use strict";

const os = require("node:os");
const path = require("node:path");
const which = require("which");

const INSTALL_HINT =
  "Install missionc (`cargo install --path .` in its repository) or set `missionc.path` to the binary. " +
  "Highlighting and snippets work without it.";

/**
 * The command that starts the server, `{ command, args }`, or `{ error }` with a message for
 * the user. `setting` is `missionc.path`: empty for `missionc` on PATH, else a command name, an
 * absolute path, a path relative to `cwd` (the first workspace folder) or starting with `~`.
 */
function resolveServer(setting, { env = process.env, cwd = process.cwd() } = {}) {
  const configured = typeof setting === "string" ? setting.trim() : "";
  let wanted = configured === "" ? "missionc" : configured;
  if (wanted === "~" || wanted.startsWith("~/") || wanted.startsWith("~\\")) {
    wanted = path.join(os.homedir(), wanted.slice(1));
  }
  const isPath = wanted.includes("/") || wanted.includes("\\");
  if (isPath && !path.isAbsolute(wanted)) wanted = path.resolve(cwd, wanted);
  const found = which.sync(wanted, { nothrow: true, path: env.PATH || "", pathExt: env.PATHEXT });
  if (found) return { command: found, args: ["lsp"] };
  if (configured === "") {
    return { error: `missionc was not found on PATH, so there are no diagnostics or formatting. ${INSTALL_HINT}` };
  }
  return {
    error: `missionc.path is "${configured}", which is not ${isPath ? "an executable file" : "a command on PATH"}. ${INSTALL_HINT}`,
  };
}

module.exports = { resolveServer };
