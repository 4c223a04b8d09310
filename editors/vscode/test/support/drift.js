// The word lists of the editor grammars, and how they differ from the compiler's.
"use strict";

const { CLASSES } = require("./language");

/** The words of the (first) alternation of words `(?:a|b|c)` in a regex source. */
function alternation(regex, where) {
  const m = /\(\?:([A-Za-z0-9_|]+)\)/.exec(regex);
  if (!m) throw new Error(`${where}: no (?:word|...) alternation in ${JSON.stringify(regex)}`);
  return m[1].split("|");
}

/** The TextMate grammar's keyword classes (`keyword-<class>` rules) and units (`unit` rule). */
function textmateWords(grammar) {
  const repo = grammar.repository || {};
  const classes = new Map();
  for (const [name, rule] of Object.entries(repo)) {
    if (name.startsWith("keyword-")) classes.set(name.slice(8), alternation(rule.match, `repository.${name}`));
  }
  const included = ((repo.keywords || {}).patterns || []).map((p) => p.include);
  const unused = [...classes.keys()].filter((c) => !included.includes(`#keyword-${c}`));
  const units = repo.unit ? alternation(repo.unit.match, "repository.unit") : [];
  return { classes, units, unused: unused.map((c) => `repository.keyword-${c} is not in repository.keywords`) };
}

// The Vim syntax's groups for each class.
const VIM_GROUPS = {
  item: "missionItem",
  field: "missionField",
  vehicle: "missionVehicle",
  controller: "missionController",
  choice: "missionChoice",
  function: "missionFunction",
};

/** The Vim syntax's `syn keyword` lists by class, and its units (`let s:units = '...'`). */
function vimWords(text) {
  const classes = new Map();
  const byGroup = new Map(Object.entries(VIM_GROUPS).map(([c, g]) => [g, c]));
  const unused = [];
  // Continuation lines (`\` at the start of the next line) join the statement.
  const joined = text.replace(/\n\s*\\/g, " ");
  for (const m of joined.matchAll(/^\s*syn(?:tax)?\s+keyword\s+(\w+)\s+(.*)$/gm)) {
    const cls = byGroup.get(m[1]);
    if (!cls) {
      unused.push(`syn keyword group ${m[1]} is not one of ${[...byGroup.keys()].join(", ")}`);
      continue;
    }
    const words = m[2].split(/\s+/).filter((w) => w !== "" && !w.includes("="));
    classes.set(cls, [...(classes.get(cls) || []), ...words]);
  }
  const u = /^let s:units = '([^']*)'/m.exec(text);
  if (!u) throw new Error("editors/vim/syntax/mission.vim has no `let s:units = '...'` line");
  return { classes, units: u[1].split("\\|"), unused };
}

function difference(label, have, want) {
  const problems = [];
  const haveSet = new Set(have);
  const wantSet = new Set(want);
  for (const w of want) if (!haveSet.has(w)) problems.push(`${label}: missing \`${w}\``);
  for (const w of have) if (!wantSet.has(w)) problems.push(`${label}: \`${w}\` is not in the compiler's list`);
  const seen = new Set();
  for (const w of have) {
    if (seen.has(w)) problems.push(`${label}: \`${w}\` is listed twice`);
    seen.add(w);
  }
  return problems;
}

/**
 * Differences between an editor grammar's words (`{ classes, units, unused }`) and the
 * compiler's: the keywords of the pest grammar, the class of each (schema.rs) and the units of
 * units.rs. No allow-list: every keyword is in exactly one class, no other word is.
 */
function driftProblems(editor, name, { keywords, classOf, units }) {
  const problems = [...editor.unused];
  const all = [...editor.classes.values()].flat();
  problems.push(...difference(`${name} keywords (vs grammar/mission.pest)`, all, keywords));
  for (const [cls] of CLASSES) {
    const want = keywords.filter((w) => classOf.get(w) === cls);
    problems.push(...difference(`${name} class ${cls} (vs src/check/schema.rs)`, editor.classes.get(cls) || [], want));
  }
  problems.push(...difference(`${name} units (vs src/units.rs)`, editor.units, units));
  return problems;
}

module.exports = { textmateWords, vimWords, driftProblems, VIM_GROUPS };
