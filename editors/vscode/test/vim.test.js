// The Vim syntax, run for real: Vim (when on PATH) opens each example mission with
// editors/vim on its runtimepath, and the syntax group of every character is compared with the
// reference lexer.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { spawnSync } = require("node:child_process");
const which = require("which");
const language = require("./support/language");
const { lexLine } = require("./support/reference-lexer");
const { splitLines } = require("./support/textmate");
const { VIM_GROUPS } = require("./support/drift");

const lang = { classOf: language.keywordClasses(), units: new Set(language.unitNames()) };

// Syntax group -> token kind (language.js SCOPES).
const KIND_OF_GROUP = {
  missionComment: "comment",
  missionString: "string",
  missionEscape: "string",
  missionBadEscape: "string",
  missionNumber: "number",
  missionUnit: "unit",
  missionRange: "range",
  ...Object.fromEntries(Object.entries(VIM_GROUPS).map(([cls, group]) => [group, cls])),
};

const vim = which.sync("vim", { nothrow: true });

/** Vim's filetype, commentstring and, per line, the syntax group of every byte. */
function vimGroups(file) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mission-vim-"));
  try {
    const out = path.join(dir, "groups.txt");
    const script = path.join(dir, "groups.vim");
    const str = (s) => `'${s.replace(/'/g, "''")}'`;
    fs.writeFileSync(
      script,
      [
        `execute 'set rtp^=' . fnameescape(${str(path.join(language.ROOT, "editors/vim"))})`,
        "filetype plugin on",
        "syntax on",
        `execute 'edit ' . fnameescape(${str(file)})`,
        "let out = [&filetype, &commentstring]",
        "for l in range(1, line('$'))",
        "  let names = []",
        "  for c in range(1, strlen(getline(l)))",
        "    call add(names, synIDattr(synID(l, c, 1), 'name'))",
        "  endfor",
        "  call add(out, join(map(names, 'empty(v:val) ? \"-\" : v:val'), ' '))",
        "endfor",
        `call writefile(out, ${str(out)})`,
        "qa!",
      ].join("\n"),
    );
    const run = spawnSync(vim, ["-N", "-u", "NONE", "-i", "NONE", "-n", "-es", "-S", script], {
      timeout: 30_000,
      encoding: "utf8",
    });
    assert.equal(run.status, 0, `vim failed: ${run.stderr}`);
    const [filetype, commentstring, ...lines] = fs.readFileSync(out, "utf8").split("\n");
    return { filetype, commentstring, lines: lines.map((l) => (l === "" ? [] : l.split(" "))) };
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

function disagreements(file) {
  const name = path.relative(language.ROOT, file);
  const { filetype, commentstring, lines } = vimGroups(file);
  const problems = [];
  if (filetype !== "mission") problems.push(`${name}: filetype is ${JSON.stringify(filetype)}`);
  if (commentstring !== "// %s") problems.push(`${name}: commentstring is ${JSON.stringify(commentstring)}`);
  splitLines(fs.readFileSync(file, "utf8")).forEach((line, index) => {
    const groups = lines[index] || [];
    // Vim columns are bytes, the lexer's offsets UTF-16 code units.
    const groupAt = (c) => groups[Buffer.byteLength(line.slice(0, c))] || "-";
    const expected = new Array(line.length).fill(null);
    for (const t of lexLine(line, lang)) expected.fill(t.kind, t.start, t.end);
    for (let c = 0; c < line.length; c++) {
      if ((line[c] === " " || line[c] === "\t") && expected[c] !== "string" && expected[c] !== "comment") continue;
      const got = KIND_OF_GROUP[groupAt(c)] || null;
      if (got !== expected[c]) {
        problems.push(`${name}:${index + 1}:${c + 1}: ${JSON.stringify(line[c])} is ${groupAt(c)}, expected ${expected[c]}`);
        break; // one per line is enough
      }
    }
  });
  return problems;
}

test("Vim highlights every example mission as the reference lexer reads it", { skip: vim ? false : "vim is not on PATH" }, () => {
  const dir = path.join(language.ROOT, "missions");
  const files = fs.readdirSync(dir).filter((f) => f.endsWith(".mission"));
  assert.ok(files.length >= 5);
  assert.deepEqual(files.flatMap((f) => disagreements(path.join(dir, f))), []);
});

test("Vim highlights the diagnostics corpus as the reference lexer reads it", { skip: vim ? false : "vim is not on PATH" }, () => {
  const dir = path.join(language.ROOT, "tests/data/diag");
  const files = fs.readdirSync(dir).filter((f) => f.endsWith(".mission"));
  assert.ok(files.length >= 20);
  assert.deepEqual(files.flatMap((f) => disagreements(path.join(dir, f))), []);
});
