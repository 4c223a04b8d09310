// Loading the TextMate grammar the way VS Code does (vscode-textmate on the Oniguruma wasm),
// and checking its tokens against the reference lexer.
"use strict";

const fs = require("node:fs");
const path = require("node:path");
const vsctm = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");
const { lexLine } = require("./reference-lexer");
const { SCOPES } = require("./language");

const GRAMMAR_PATH = path.resolve(__dirname, "../../syntaxes/mission.tmLanguage.json");

let onigLib = null;
function onig() {
  // The wasm can be loaded once per process.
  if (onigLib === null) {
    const wasm = fs.readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm"));
    onigLib = oniguruma.loadWASM(wasm).then(() => ({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }));
  }
  return onigLib;
}

/** The grammar from its JSON text (default: the extension's file). */
async function loadGrammar(text = fs.readFileSync(GRAMMAR_PATH, "utf8")) {
  const registry = new vsctm.Registry({
    onigLib: onig(),
    loadGrammar: async (scopeName) =>
      scopeName === "source.mission" ? vsctm.parseRawGrammar(text, GRAMMAR_PATH) : null,
  });
  const grammar = await registry.loadGrammar("source.mission");
  if (grammar === null) throw new Error("source.mission did not load");
  return grammar;
}

const splitLines = (text) => text.split(/\r\n|\r|\n/);

/** The tokens of every line of `text`, carrying the rule stack from line to line. */
function tokenize(grammar, text) {
  let stack = vsctm.INITIAL;
  return splitLines(text).map((line) => {
    const result = grammar.tokenizeLine(line, stack, 0);
    if (result.stoppedEarly) throw new Error(`tokenisation stopped early on ${JSON.stringify(line)}`);
    stack = result.ruleStack;
    return { line, tokens: result.tokens };
  });
}

/** Whether `scope` is `prefix` or starts with `prefix.` (TextMate scope selector semantics). */
const scopeMatches = (scope, prefix) => scope === prefix || scope.startsWith(prefix + ".");

const KINDS = Object.keys(SCOPES);

/** The kind (a key of SCOPES) whose scope one of `scopes` carries, innermost first, or null. */
function kindOf(scopes) {
  for (let s = scopes.length - 1; s >= 0; s--) {
    const kind = KINDS.find((k) => scopeMatches(scopes[s], SCOPES[k]));
    if (kind) return kind;
  }
  return null;
}

/**
 * Every disagreement between the grammar and the reference lexer on `text`, as messages
 * `name:line:col: ...`. Both ways: each reference token is covered, character by character,
 * by grammar tokens carrying its scope; and every character the grammar gives one of the
 * checked scopes belongs to a reference token of that kind (no keyword highlighted in a
 * name, no unit where the language has none).
 */
function disagreements(grammar, text, lang, name) {
  const problems = [];
  tokenize(grammar, text).forEach(({ line, tokens }, index) => {
    const scopesAt = new Array(line.length);
    for (const t of tokens) {
      for (let c = t.startIndex; c < Math.min(t.endIndex, line.length); c++) scopesAt[c] = t.scopes;
    }
    const expectedAt = new Array(line.length).fill(null);
    const where = (c) => `${name}:${index + 1}:${c + 1}`;
    for (const tok of lexLine(line, lang)) {
      const text = line.slice(tok.start, tok.end);
      for (let c = tok.start; c < tok.end; c++) {
        expectedAt[c] = tok.kind;
        const scopes = scopesAt[c] || [];
        if (!scopes.some((s) => scopeMatches(s, SCOPES[tok.kind]))) {
          problems.push(
            `${where(c)}: ${tok.kind} ${JSON.stringify(text)} should be ${SCOPES[tok.kind]}, ` +
              `has [${scopes.join(" ")}]`,
          );
          break;
        }
      }
    }
    for (let c = 0; c < line.length; c++) {
      if (line[c] === " " || line[c] === "\t") continue;
      const kind = kindOf(scopesAt[c] || []);
      if (kind !== null && expectedAt[c] === null) {
        problems.push(`${where(c)}: ${JSON.stringify(line[c])} is ${SCOPES[kind]} but is no ${kind}`);
      } else if (kind !== null && kind !== expectedAt[c]) {
        problems.push(`${where(c)}: ${JSON.stringify(line[c])} is ${SCOPES[kind]}, expected ${expectedAt[c]}`);
      }
    }
  });
  return problems;
}

module.exports = { loadGrammar, tokenize, disagreements, scopeMatches, splitLines, GRAMMAR_PATH };
