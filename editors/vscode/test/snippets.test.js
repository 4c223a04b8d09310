// The snippets: each expands (with its default values) to text the grammar highlights as the
// reference lexer reads it, and whole missions assembled from them pass `missionc check
// --deny-warnings`. The check needs the binary: $MISSIONC (set by .ci/run, then required), else
// the repository's target/debug/missionc if built, else it is skipped.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { spawnSync } = require("node:child_process");
const language = require("./support/language");
const { loadGrammar, disagreements } = require("./support/textmate");

const SNIPPETS = require("../snippets/mission.json");
const lang = { classOf: language.keywordClasses(), units: new Set(language.unitNames()) };

/** The snippets `expand` was called on since this set was last cleared. */
const expanded = new Set();

/**
 * A snippet body with every placeholder at its default: `${1:text}` is `text`, `${1|a,b|}` is
 * `a`, `$1`, `${1}` and `$0` are empty, or `$0` is `children` (lines), indented like it.
 * Without `$0`, children go before the last line (the closing `}`). `typed` maps a tab stop's
 * number to what a user typed there instead of its default (`${1:text}` stops only).
 */
function expand(name, children = [], typed = {}) {
  expanded.add(name);
  const snippet = SNIPPETS[name];
  assert.ok(snippet, `no snippet ${name}`);
  const lines = snippet.body.map((l) => l.replace(/\t/g, "  "));
  const plain = (l) =>
    l
      .replace(/\$\{(\d+):([^}]*)\}/g, (_, k, text) => (k in typed ? typed[k] : text))
      .replace(/\$\{\d+\|([^,|]*)[^}]*\|\}/g, "$1")
      .replace(/\$\{\d+\}|\$\d+/g, "");
  const out = [];
  const at = lines.findIndex((l) => l.includes("$0"));
  const insert = (indent) => children.flatMap((c) => c.split("\n")).map((c) => indent + c);
  lines.forEach((l, i) => {
    if (i === at) out.push(...insert(l.slice(0, l.indexOf("$0"))));
    else {
      if (at < 0 && i === lines.length - 1 && i > 0) out.push(...insert("  "));
      out.push(plain(l));
    }
  });
  return out.join("\n");
}

test("snippet placeholders expand as VS Code's defaults do", () => {
  assert.equal(expand("gust"), 'gust "G1" (0, 0, -2) m/s at 400 s for 60 s');
  assert.equal(expand("obstacles", ["box"]), "obstacles {\n  clearance 2 m\n  box\n}");
  assert.match(expand("planner"), /trajectory optimal\n/);
  for (const name of Object.keys(SNIPPETS)) assert.doesNotMatch(expand(name), /\$/, name);
});

test("every snippet is highlighted as the reference lexer reads it", async () => {
  const grammar = await loadGrammar();
  const names = Object.keys(SNIPPETS);
  assert.ok(names.length >= 20);
  const problems = names.flatMap((n) => disagreements(grammar, expand(n), lang, `snippet ${n}`));
  assert.deepEqual(problems, []);
});

test("every snippet has a prefix, a description and starts with a keyword", () => {
  for (const [name, s] of Object.entries(SNIPPETS)) {
    assert.ok(s.prefix && s.prefix.length > 0, name);
    assert.ok(typeof s.description === "string" && s.description.length > 0, name);
    const head = s.body[0].split(/\s/)[0];
    assert.ok(lang.classOf.has(head), `${name} starts with ${head}, not a keyword`);
  }
});

// Missions made only of snippets, every snippet used at least once.
function missions() {
  const mission = (name, items) => expand("mission", []).split("\n")[0].replace("name", name) + "\n" +
    items.flatMap((i) => i.split("\n")).map((l) => "  " + l).join("\n") + "\n}";
  return {
    "mission snippet": expand("mission"),
    "inspection, quadrotor": mission("inspection", [
      expand("origin"),
      expand("vehicle quadrotor"),
      expand("limits"),
      expand("wind", [expand("gust"), expand("venturi")]),
      expand("obstacles", [expand("box"), expand("cylinder")]),
      expand("base"),
      expand("inspect"),
      expand("survey"),
      expand("survey face"),
      expand("supervise"),
      expand("planner"),
      expand("control", [expand("operating_point")]),
    ]),
    // The limits' defaults are a quadrotor's: an airship's are what it can fly at its speeds
    // (`mission::limits_beyond_vehicle` otherwise), typed into the same tab stops.
    "waypoints, airship": mission("waypoints", [
      expand("vehicle airship"),
      expand("limits", [], { 1: "8", 2: "10", 3: "5", 4: "0.5", 5: "0.5", 6: "0.6" }),
      expand("wind", [expand("gust")]), // its first line is the steady snippet
      expand("base", [], { 4: "8" }),
      expand("waypoint", [], { 4: "8" }),
    ]),
    "track, point mass": mission("track", [
      expand("vehicle point_mass"),
      expand("limits"),
      expand("base"),
      expand("track", [expand("turn"), expand("line")]),
    ]),
  };
}

function missionc() {
  if (process.env.MISSIONC) return process.env.MISSIONC;
  const built = path.join(language.ROOT, "target/debug/missionc");
  return fs.existsSync(built) ? built : null;
}

test("missions assembled from the snippets pass `missionc check --deny-warnings`", { skip: missionc() ? false : "no missionc: set MISSIONC or cargo build" }, () => {
  const bin = missionc();
  assert.ok(fs.existsSync(bin), `MISSIONC=${bin} does not exist`);
  expanded.clear();
  const all = missions();
  // Expanded, or contained in one that was (the wind snippet's first line is the steady one).
  const used = new Set(expanded);
  for (const text of Object.values(all)) {
    for (const name of Object.keys(SNIPPETS)) if (text.includes(expand(name).split("\n")[0])) used.add(name);
  }
  assert.deepEqual(Object.keys(SNIPPETS).filter((n) => !used.has(n)), [], "snippets not in any mission");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mission-snippets-"));
  try {
    for (const [name, text] of Object.entries(all)) {
      const file = path.join(dir, `${name.replace(/\W+/g, "-")}.mission`);
      fs.writeFileSync(file, text + "\n");
      const run = spawnSync(bin, ["check", "--deny-warnings", file], { encoding: "utf8", timeout: 60_000 });
      assert.equal(run.status, 0, `${name}:\n${text}\n${run.stdout}${run.stderr}`);
    }
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
