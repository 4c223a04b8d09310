// The language as the compiler defines it, read from the repository's sources so that the
// editor grammars are checked against the compiler and cannot drift from it:
// - every keyword: the `keyword` rule of grammar/mission.pest;
// - every unit: the `KNOWN` table of src/units.rs (the pest grammar reads any word as a unit);
// - the class of each keyword: the word lists of src/check/schema.rs.
"use strict";

const fs = require("node:fs");
const path = require("node:path");

const ROOT = path.resolve(__dirname, "../../../..");

function read(relative) {
  return fs.readFileSync(path.join(ROOT, relative), "utf8");
}

/** The body of `name = @{ ... }` (or `_{`, `{`, ...) in a pest grammar: up to the first line that is `}`. */
function pestRule(grammar, name) {
  const start = grammar.search(new RegExp(`^${name}\\s*=\\s*[@_$!]?\\{`, "m"));
  if (start < 0) throw new Error(`grammar/mission.pest has no rule \`${name}\``);
  const end = grammar.indexOf("\n}", start);
  if (end < 0) throw new Error(`grammar/mission.pest: rule \`${name}\` is not closed`);
  return grammar.slice(start, end);
}

/** The words of the pest `keyword` rule, in the grammar's order. */
function pestKeywords(grammar = read("grammar/mission.pest")) {
  const rule = pestRule(grammar, "keyword");
  return [...rule.matchAll(/"([^"\\]*)"/g)].map((m) => m[1]);
}

/** The names of the `KNOWN` units of src/units.rs. */
function unitNames(source = read("src/units.rs")) {
  const start = source.indexOf("const KNOWN: &[Named] = &[");
  if (start < 0) throw new Error("src/units.rs has no `KNOWN` table");
  const end = source.indexOf("\n];", start);
  return [...source.slice(start, end).matchAll(/name:\s*"([^"]+)"/g)].map((m) => m[1]);
}

/** Every `pub const NAME: &[&str] = &[...]` of src/check/schema.rs, as a map of word lists. */
function schemaLists(source = read("src/check/schema.rs")) {
  const lists = new Map();
  for (const m of source.matchAll(/pub const (\w+): &\[&str\] = &\[([^\]]*)\]/g)) {
    lists.set(m[1], [...m[2].matchAll(/"([^"]+)"/g)].map((w) => w[1]));
  }
  return lists;
}

// The classes of keywords, each highlighted with its own scope. A word that is both an item
// and a clause key (`box`: an obstacle, and `venturi ... in box`) is an item: the classes are
// taken in this order and each word goes to the first class that lists it. `field` takes every
// word no earlier class has (fields of blocks and keys of clauses).
const CLASSES = [
  ["item", ["TOP", "MISSION_ITEMS", "WIND_ITEMS", "OBSTACLE_ITEMS", "TRACK_ITEMS"]],
  ["vehicle", ["VEHICLE_KINDS"]],
  ["controller", ["CONTROL_KINDS"]],
  ["choice", ["TRAJECTORY_METHODS", "CONTROL_LAWS", "SURVEY_FACES"]],
  ["function", ["CALLS"]],
  ["field", null],
];

/** Map from every schema word to its class (see `CLASSES`). */
function keywordClasses(lists = schemaLists()) {
  const classOf = new Map();
  for (const [name, sources] of CLASSES) {
    const words = sources
      ? sources.flatMap((list) => {
          if (!lists.has(list)) throw new Error(`src/check/schema.rs has no list ${list}`);
          return lists.get(list);
        })
      : [...lists.values()].flat();
    for (const w of words) if (!classOf.has(w)) classOf.set(w, name);
  }
  return classOf;
}

/** The scope (a TextMate scope prefix) each kind of token must have. */
const SCOPES = {
  comment: "comment.line.double-slash",
  string: "string.quoted.double",
  number: "constant.numeric",
  unit: "keyword.other.unit",
  range: "keyword.operator.range",
  item: "keyword.other.item",
  field: "entity.other.attribute-name.field",
  vehicle: "support.type.vehicle",
  controller: "support.type.controller",
  choice: "constant.language.choice",
  function: "support.function",
};

module.exports = {
  ROOT,
  read,
  pestKeywords,
  unitNames,
  schemaLists,
  keywordClasses,
  CLASSES,
  SCOPES,
};
