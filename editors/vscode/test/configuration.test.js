// language-configuration.json: comments, brackets and the indentation rules on real lines.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const config = require("../language-configuration.json");

test("comments are `//`, brackets `{}` and `()`, names auto-close outside strings and comments", () => {
  assert.deepEqual(config.comments, { lineComment: "//" });
  assert.deepEqual(config.brackets, [["{", "}"], ["(", ")"]]);
  const quote = config.autoClosingPairs.find((p) => p.open === '"');
  assert.deepEqual(quote.notIn, ["string", "comment"]);
});

test("indentation grows after a line opening a block, not after a `{` in a name or a comment", () => {
  const increase = new RegExp(config.indentationRules.increaseIndentPattern);
  const decrease = new RegExp(config.indentationRules.decreaseIndentPattern);
  for (const line of ['mission "Viaduct {north}" {', '  vehicle "q" quadrotor {   // one battery', "  limits {"]) {
    assert.ok(increase.test(line), line);
  }
  for (const line of ['  box "{" (0, 0, 0) m .. (1, 1, 1) m', "  speed 1 m/s .. 2 m/s  // {", "  wind { steady (1, 0, 0) m/s }"]) {
    assert.ok(!increase.test(line), line);
  }
  assert.ok(decrease.test("  }"));
  assert.ok(!decrease.test("  speed 1 m/s"));
});

test("a word is a keyword or a number, as the language's", () => {
  const word = new RegExp(`^(?:${config.wordPattern})$`);
  for (const w of ["point_mass", "R_scale", "2.5E-3", "-30", ".5"]) assert.ok(word.test(w), w);
  assert.ok(!word.test("m/s"));
});
