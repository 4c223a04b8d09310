// The extension packaged as users install it, and checked (`npm run package -- OUT.vsix`, run by
// .ci/run): `vsce package` (which first bundles extension.js and its dependencies with esbuild,
// the `vscode:prepublish` script) must succeed without printing a warning; the .vsix must hold
// exactly the files an installed extension reads (no tests, no sources, no node_modules); the
// bundle read back from it must require nothing but `vscode` and Node's modules, and activate,
// against the stand-in `vscode` module, as the sources do. Exits non-zero on any failure.
"use strict";

const assert = require("node:assert/strict");
const { spawnSync } = require("node:child_process");
const fs = require("node:fs");
const { builtinModules } = require("node:module");
const os = require("node:os");
const path = require("node:path");
const zlib = require("node:zlib");
const { activatesWithoutServer } = require("../test/support/stand-in");

const root = path.join(__dirname, "..");

/// What the .vsix holds, and nothing else.
const EXPECTED = [
  "[Content_Types].xml",
  "extension.vsixmanifest",
  "extension/LICENSE.txt",
  "extension/dist/extension.js",
  "extension/language-configuration.json",
  "extension/package.json",
  "extension/readme.md",
  "extension/snippets/mission.json",
  "extension/syntaxes/mission.tmLanguage.json",
];

/// `vsce package --out vsix`; its output printed, and refused if it warns.
function pack(vsix) {
  const vsce = path.join(root, "node_modules", ".bin", "vsce");
  const run = spawnSync(vsce, ["package", "--out", vsix], {
    cwd: root,
    encoding: "utf8",
    env: { ...process.env, NO_COLOR: "1", FORCE_COLOR: "0" },
  });
  const output = `${run.stdout ?? ""}${run.stderr ?? ""}`;
  process.stdout.write(output);
  assert.equal(run.status, 0, `vsce package failed (${run.error ?? `exit ${run.status}`})`);
  const warnings = output.split("\n").filter((l) => /warn/i.test(l));
  assert.deepEqual(warnings, [], "vsce package printed warnings");
}

/// The entries of a zip archive: name -> contents (stored or deflated, as vsce writes them).
function unzip(bytes) {
  const end = bytes.lastIndexOf(Buffer.from([0x50, 0x4b, 0x05, 0x06]));
  assert.ok(end >= 0, "not a zip archive: no end of central directory");
  const count = bytes.readUInt16LE(end + 10);
  let at = bytes.readUInt32LE(end + 16);
  const entries = new Map();
  for (let i = 0; i < count; i++) {
    assert.equal(bytes.readUInt32LE(at), 0x02014b50, "a central directory entry");
    const method = bytes.readUInt16LE(at + 10);
    const size = bytes.readUInt32LE(at + 20);
    const [nameLength, extraLength, commentLength] = [28, 30, 32].map((o) => bytes.readUInt16LE(at + o));
    const local = bytes.readUInt32LE(at + 42);
    const name = bytes.toString("utf8", at + 46, at + 46 + nameLength);
    const start = local + 30 + bytes.readUInt16LE(local + 26) + bytes.readUInt16LE(local + 28);
    const data = bytes.subarray(start, start + size);
    assert.ok(method === 0 || method === 8, `${name}: compression method ${method}`);
    entries.set(name, method === 8 ? zlib.inflateRawSync(data) : data);
    at += 46 + nameLength + extraLength + commentLength;
  }
  return entries;
}

async function main() {
  const vsix = path.resolve(process.argv[2] ?? path.join(root, "missionc-mission.vsix"));
  pack(vsix);
  const entries = unzip(fs.readFileSync(vsix));
  assert.deepEqual([...entries.keys()].sort(), [...EXPECTED].sort(), "the files of the .vsix");
  const manifest = JSON.parse(entries.get("extension/package.json"));
  assert.equal(manifest.main, "./dist/extension.js");
  assert.equal(manifest.dependencies, undefined, "the bundle holds the dependencies");
  // The bundle loads nothing but VS Code and Node's own modules: the language client it starts
  // only once a server is found is inside it, not left to a node_modules the .vsix lacks.
  const code = entries.get("extension/dist/extension.js").toString("utf8");
  const required = [...code.matchAll(/\brequire\(\s*["'`]([^"'`]+)["'`]\s*\)/g)].map((m) => m[1]);
  const foreign = required.filter((r) => r !== "vscode" && !builtinModules.includes(r.replace(/^node:/, "")));
  assert.deepEqual([...new Set(foreign)], [], "the bundle requires modules it does not hold");
  assert.ok(required.includes("vscode"));
  // The packaged bundle, from a folder of its own (no node_modules to fall back on).
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "missionc-vsix-"));
  try {
    const bundle = path.join(dir, "extension.js");
    fs.writeFileSync(bundle, entries.get("extension/dist/extension.js"));
    await activatesWithoutServer(() => require(bundle));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
  console.log(`${path.basename(vsix)}: ${entries.size} files, no warning; the bundle activates`);
}

main().catch((e) => {
  console.error(e.stack ?? e);
  process.exit(1);
});
