// Finding `missionc` (server.js), and the extension's behaviour when it is missing, with a
// stand-in for the `vscode` module (the real one exists only inside VS Code).
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { resolveServer } = require("../server");
const { activatesWithoutServer } = require("./support/stand-in");

function withBin(fn) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "missionc-bin-"));
  try {
    const bin = path.join(dir, "missionc");
    fs.writeFileSync(bin, "#!/bin/sh\nexit 0\n", { mode: 0o755 });
    fs.writeFileSync(path.join(dir, "not-executable"), "", { mode: 0o644 });
    return fn(dir, bin);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

test("an empty setting finds missionc on PATH and runs `missionc lsp`", { skip: process.platform === "win32" }, () => {
  withBin((dir, bin) => {
    assert.deepEqual(resolveServer("", { env: { PATH: dir } }), { command: bin, args: ["lsp"] });
    assert.deepEqual(resolveServer(undefined, { env: { PATH: `/nonexistent${path.delimiter}${dir}` } }), {
      command: bin,
      args: ["lsp"],
    });
  });
});

test("missionc missing from PATH is a message naming the setting", () => {
  const r = resolveServer("", { env: { PATH: "/nonexistent" } });
  assert.equal(r.command, undefined);
  assert.match(r.error, /missionc was not found on PATH/);
  assert.match(r.error, /missionc\.path/);
});

test("the setting may be an absolute path, a relative path or a command name", { skip: process.platform === "win32" }, () => {
  withBin((dir, bin) => {
    const env = { PATH: "/nonexistent" };
    assert.equal(resolveServer(bin, { env }).command, bin);
    assert.equal(resolveServer(`  ${bin}  `, { env }).command, bin);
    assert.equal(resolveServer("./missionc", { env, cwd: dir }).command, bin);
    assert.equal(resolveServer("missionc", { env: { PATH: dir } }).command, bin);
  });
});

test("a setting that is not an executable is a message quoting it", { skip: process.platform === "win32" }, () => {
  withBin((dir) => {
    const env = { PATH: dir };
    const missing = resolveServer(path.join(dir, "nope"), { env });
    assert.match(missing.error, /missionc\.path is ".*nope", which is not an executable file/);
    const plain = resolveServer(path.join(dir, "not-executable"), { env });
    assert.match(plain.error, /which is not an executable file/);
    assert.match(resolveServer("missionc-old", { env }).error, /"missionc-old", which is not a command on PATH/);
  });
});

test("`~` in the setting is the home directory", { skip: process.platform === "win32" }, () => {
  withBin((dir, bin) => {
    const home = process.env.HOME;
    process.env.HOME = dir; // os.homedir() reads HOME
    try {
      assert.equal(resolveServer("~/missionc", { env: { PATH: "" }, cwd: "/" }).command, bin);
      const missing = resolveServer("~/nope", { env: { PATH: "" } });
      assert.match(missing.error, /missionc\.path is "~\/nope", which is not an executable file/);
    } finally {
      process.env.HOME = home;
    }
  });
});

test("the extension activates without missionc: a warning, no exception, no client", async () => {
  await activatesWithoutServer(() => require("../extension"));
});

test("package.json declares what extension.js and the tests rely on", () => {
  const pkg = require("../package.json");
  // The packaged extension runs the bundle of extension.js (scripts/package.js checks it).
  assert.equal(pkg.main, "./dist/extension.js");
  assert.match(pkg.scripts.bundle, /^esbuild extension\.js --bundle .*--external:vscode .*--outfile=dist\/extension\.js$/);
  assert.equal(pkg.scripts["vscode:prepublish"], "npm run bundle");
  assert.ok(pkg.activationEvents.includes("onLanguage:mission"));
  assert.deepEqual(pkg.contributes.languages[0].extensions, [".mission"]);
  assert.equal(pkg.contributes.grammars[0].scopeName, "source.mission");
  assert.ok("missionc.path" in pkg.contributes.configuration.properties);
  assert.ok(pkg.contributes.commands.some((c) => c.command === "missionc.restartServer"));
  for (const file of [pkg.contributes.grammars[0].path, pkg.contributes.snippets[0].path, pkg.contributes.languages[0].configuration]) {
    assert.ok(fs.existsSync(path.join(__dirname, "..", file)), `${file} is missing`);
  }
});
