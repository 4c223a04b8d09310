// The editor grammars' keyword and unit lists against the compiler's: the pest grammar's
// `keyword` rule, the classes of src/check/schema.rs and the units of src/units.rs.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const language = require("./support/language");
const { textmateWords, vimWords, driftProblems } = require("./support/drift");
const { GRAMMAR_PATH } = require("./support/textmate");

const VIM_SYNTAX = path.join(language.ROOT, "editors/vim/syntax/mission.vim");

function compiler() {
  return {
    keywords: language.pestKeywords(),
    classOf: language.keywordClasses(),
    units: language.unitNames(),
  };
}

const readGrammar = () => JSON.parse(fs.readFileSync(GRAMMAR_PATH, "utf8"));

test("the compiler's lists are read (not vacuously empty) and agree with each other", () => {
  const { keywords, classOf, units } = compiler();
  assert.ok(keywords.length >= 70, `only ${keywords.length} keywords read from grammar/mission.pest`);
  assert.ok(units.length >= 15, `only ${units.length} units read from src/units.rs`);
  // The schema's words are the pest keywords (the Rust test schema_words_are_exactly_the_grammar_keywords).
  assert.deepEqual([...classOf.keys()].sort(), [...keywords].sort());
  assert.ok(keywords.every((w) => !units.includes(w)), "a keyword is also a unit");
});

test("the TextMate grammar lists exactly the compiler's keywords, classes and units", () => {
  assert.deepEqual(driftProblems(textmateWords(readGrammar()), "tmLanguage", compiler()), []);
});

test("the Vim syntax lists exactly the compiler's keywords, classes and units", () => {
  const vim = vimWords(fs.readFileSync(VIM_SYNTAX, "utf8"));
  assert.deepEqual(driftProblems(vim, "mission.vim", compiler()), []);
});

test("the drift check reports a missing, an extra and a misclassified word", () => {
  const grammar = readGrammar();
  const repo = grammar.repository;
  repo["keyword-field"].match = repo["keyword-field"].match.replace("|dwell|", "|dwel|");
  repo["keyword-choice"].match = repo["keyword-choice"].match.replace("fast|", "fast|rclf|");
  repo.unit.match = repo.unit.match.replace("|kn|", "|kt|");
  assert.deepEqual(driftProblems(textmateWords(grammar), "tm", compiler()).sort(), [
    "tm class choice (vs src/check/schema.rs): `rclf` is not in the compiler's list",
    "tm class field (vs src/check/schema.rs): `dwel` is not in the compiler's list",
    "tm class field (vs src/check/schema.rs): missing `dwell`",
    "tm keywords (vs grammar/mission.pest): `dwel` is not in the compiler's list",
    "tm keywords (vs grammar/mission.pest): `rclf` is listed twice",
    "tm keywords (vs grammar/mission.pest): missing `dwell`",
    "tm units (vs src/units.rs): `kt` is not in the compiler's list",
    "tm units (vs src/units.rs): missing `kn`",
  ]);
});

test("the drift check reports a keyword class the grammar never uses", () => {
  const grammar = readGrammar();
  grammar.repository.keywords.patterns = grammar.repository.keywords.patterns.filter(
    (p) => p.include !== "#keyword-vehicle",
  );
  assert.deepEqual(driftProblems(textmateWords(grammar), "tm", compiler()), [
    "repository.keyword-vehicle is not in repository.keywords",
  ]);
});

test("the drift check reads the compiler's sources, not a copy", () => {
  const pest = fs.readFileSync(path.join(language.ROOT, "grammar/mission.pest"), "utf8");
  const fewer = pest.replace(/"dwell"\s*\|\s*/, "");
  assert.notEqual(fewer, pest);
  const changed = { ...compiler(), keywords: language.pestKeywords(fewer) };
  assert.deepEqual(driftProblems(textmateWords(readGrammar()), "tm", changed), [
    "tm keywords (vs grammar/mission.pest): `dwell` is not in the compiler's list",
    "tm class field (vs src/check/schema.rs): `dwell` is not in the compiler's list",
  ]);
});
