// The TextMate grammar, loaded as VS Code loads it, against the reference lexer on every
// example mission, the diagnostics corpus and hand-picked lines.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const language = require("./support/language");
const { loadGrammar, disagreements, GRAMMAR_PATH } = require("./support/textmate");
const { lexLine } = require("./support/reference-lexer");

const lang = {
  classOf: language.keywordClasses(),
  units: new Set(language.unitNames()),
};

function missionFiles(dir) {
  const full = path.join(language.ROOT, dir);
  return fs
    .readdirSync(full)
    .filter((f) => f.endsWith(".mission"))
    .sort()
    .map((f) => ({ name: `${dir}/${f}`, text: fs.readFileSync(path.join(full, f), "utf8") }));
}

test("every example in missions/ is highlighted as the reference lexer reads it", async () => {
  const grammar = await loadGrammar();
  const files = missionFiles("missions");
  assert.ok(files.length >= 5, `only ${files.length} files in missions/`);
  const problems = files.flatMap((f) => disagreements(grammar, f.text, lang, f.name));
  assert.deepEqual(problems, []);

  // The check is not vacuous: the examples use every kind of token.
  const kinds = new Set(
    files.flatMap((f) => f.text.split(/\r\n|\r|\n/).flatMap((l) => lexLine(l, lang).map((t) => t.kind))),
  );
  assert.deepEqual([...kinds].sort(), Object.keys(language.SCOPES).sort());
});

test("the diagnostics corpus (invalid missions) is highlighted as the reference lexer reads it", async () => {
  const grammar = await loadGrammar();
  const files = missionFiles("tests/data/diag");
  assert.ok(files.length >= 20, `only ${files.length} files in tests/data/diag/`);
  const problems = files.flatMap((f) => disagreements(grammar, f.text, lang, f.name));
  assert.deepEqual(problems, []);
});

test("the code blocks of docs/language.md and README.md are highlighted as the reference lexer reads them", async () => {
  const grammar = await loadGrammar();
  const problems = [];
  let blocks = 0;
  for (const doc of ["docs/language.md", "README.md"]) {
    const text = fs.readFileSync(path.join(language.ROOT, doc), "utf8");
    // Unlabelled fences: the documents' mission text (other languages are labelled: sh, json).
    for (const m of text.matchAll(/^```(\w*)\n([\s\S]*?)^```/gm)) {
      if (m[1] !== "" && m[1] !== "mission") continue;
      const line = text.slice(0, m.index).split("\n").length + 1;
      problems.push(...disagreements(grammar, m[2], lang, `${doc} (block at line ${line})`));
      blocks++;
    }
  }
  assert.ok(blocks >= 20, `only ${blocks} code blocks`);
  assert.deepEqual(problems, []);
});

// Lines where a naive grammar goes wrong (docs/language.md section 1).
const TRICKY = [
  "limits { speed 0.2 m/s .. 4 m/s; turn_rate -30 deg/s .. 30 deg/s; accel -1 m/s^2 .. 1 m/s^2 }",
  'venturi "under deck" factor 1.4 in box (0, -12, 0) m .. (300, 12, 18) m',
  'inspect "P1 // not a comment" at (1,2,3)m heading 90deg speed .5 m/s dwell 1e2 s // "not a name" 3 m',
  'gust "say \\"hi\\" \\\\ in 3 m" (0, 0, -2) m/s at 400 s for 60 s',
  'base "P1"at (0, 0, 0) m speed -20 deg..20 deg',
  "inertia (0.02, 0.02, 0.04) kg*m^2",
  "thrust_rate -50 N/s .. 50 N/s; volume 2181.7 m^3; accel 2.5E-3 m/s^-2 .. +3 km/h/s",
  "speed 3 M/s .. 4 Mass*s",
  "heading 90 dgr; speed 3e m; dwell 5.s; factor 1.4in box; speed 2kn",
  "Q diag(100, 100, 1e4, 10, 10, 10)",
  "M diag (1, 2) m",
  "trajectory optimal; trajectory fast; seed 11",
  'vehicle "x" point_mass { endurance 4 h }',
  'vehicle "y" airship {}; vehicle "z" quadrotor {',
  "control rclf {",
  "  operating_point path_angle 0 deg heading 90 deg speed 3 m/s   // eastbound",
  "turn path_angle 10 deg heading 0 deg .. 90 deg speed 7 m/s for 150 s",
  "mass_flow 3 kg; x1 1; _speed 2 m",
  'cylinder "pier" center (60, 0) m radius 2.5 m height 0 m .. 20 m',
  '"unterminated name at 3 m',
  "origin lat 48.629 deg lon 2.441 deg alt 35 m",
];

test("hand-picked lines are highlighted as the reference lexer reads them", async () => {
  const grammar = await loadGrammar();
  // All in one document: an unterminated name must not run into the next line.
  const problems = disagreements(grammar, TRICKY.join("\n"), lang, "tricky");
  assert.deepEqual(problems, []);
});

test("a lone keyword after a number is a keyword, a keyword in a compound unit is not", () => {
  const kinds = (line) => lexLine(line, lang).map((t) => `${t.kind}:${line.slice(t.start, t.end)}`);
  assert.deepEqual(kinds("factor 1.4 in box"), ["field:factor", "number:1.4", "field:in", "item:box"]);
  assert.deepEqual(kinds("speed 3 M/s"), ["field:speed", "number:3", "unit:s"]);
  assert.deepEqual(kinds("accel 1 m/s^-2"), ["field:accel", "number:1", "unit:m", "unit:s", "number:-2"]);
  assert.deepEqual(kinds('"a \\" b" 1..2'), ['string:"a \\" b"', "number:1", "range:..", "number:2"]);
  assert.deepEqual(kinds("Q diag(1, 2) m"), ["field:Q", "function:diag", "number:1", "number:2"]);
});

test("the check fails when the grammar loses a keyword", async () => {
  const raw = JSON.parse(fs.readFileSync(GRAMMAR_PATH, "utf8"));
  const field = raw.repository["keyword-field"];
  assert.ok(field.match.includes("|dwell|"));
  field.match = field.match.replace("|dwell|", "|");
  const grammar = await loadGrammar(JSON.stringify(raw));
  const problems = disagreements(grammar, '  inspect "P" at (1, 2, 3) m dwell 60 s', lang, "mutated");
  assert.equal(problems.length, 1, problems.join("\n"));
  assert.match(problems[0], /mutated:1:30: field "dwell" should be entity\.other\.attribute-name\.field/);
});

test("the check fails when the grammar highlights a unit inside a name", async () => {
  const raw = JSON.parse(fs.readFileSync(GRAMMAR_PATH, "utf8"));
  raw.repository.string.patterns.push({ include: "#unit" });
  const grammar = await loadGrammar(JSON.stringify(raw));
  const problems = disagreements(grammar, 'base "3 m" at (0, 0, 0) m', lang, "mutated");
  assert.ok(problems.some((p) => /mutated:1:9: "m" is keyword\.other\.unit, expected string/.test(p)), problems.join("\n"));
});
