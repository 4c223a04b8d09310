// A small reference lexer for one line of a .mission file, written from grammar/mission.pest
// and docs/language.md (section 1), independently of the TextMate grammar. It returns the
// tokens an editor must highlight: comments, names (strings), numbers, known units after a
// number or a vector, keywords (with their class) and the range operator `..`. Everything
// else (spaces, punctuation, unknown words) is not a token here.
"use strict";

const isDigit = (c) => c !== undefined && c >= "0" && c <= "9";
const isWordStart = (c) => c !== undefined && /[A-Za-z_]/.test(c);
const isWordChar = (c) => c !== undefined && /[A-Za-z0-9_]/.test(c);

/** End of the pest `number` starting at `i`, or -1 if none starts there. */
function numberEnd(line, i) {
  let j = i;
  if (line[j] === "+" || line[j] === "-") j++;
  if (isDigit(line[j])) {
    while (isDigit(line[j])) j++;
    // A fraction needs digits: `5.` is not a number, `1..2` is `1`, `..`, `2`.
    if (line[j] === "." && isDigit(line[j + 1])) {
      j++;
      while (isDigit(line[j])) j++;
    }
  } else if (line[j] === "." && isDigit(line[j + 1])) {
    j++;
    while (isDigit(line[j])) j++;
  } else {
    return -1;
  }
  // An exponent only if digits follow: `3e` is `3` then the unit `e`.
  if (line[j] === "e" || line[j] === "E") {
    let k = j + 1;
    if (line[k] === "+" || line[k] === "-") k++;
    if (isDigit(line[k])) {
      while (isDigit(line[k])) k++;
      j = k;
    }
  }
  return j;
}

function wordEnd(line, i) {
  let j = i;
  while (isWordChar(line[j])) j++;
  return j;
}

/**
 * Lexes the unit that may follow a number or a vector's `)` at `i` (after optional spaces):
 * factors `name(^-?digits)?` joined by `*` or `/`. Pushes known unit names as `unit` and
 * exponents as `number`; unknown names are not tokens. A single bare keyword is not a unit
 * but that keyword (docs/language.md 1.3), also right after the number (`1.4in`). Returns where
 * lexing continues.
 */
function lexUnit(line, i, lang, out) {
  let j = i;
  while (line[j] === " " || line[j] === "\t") j++;
  if (!isWordStart(line[j])) return i;
  const factors = [];
  for (;;) {
    const start = j;
    j = wordEnd(line, j);
    const factor = { name: line.slice(start, j), start, end: j, exponent: null };
    if (line[j] === "^") {
      const k = line[j + 1] === "-" ? j + 2 : j + 1;
      if (isDigit(line[k])) {
        let e = k;
        while (isDigit(line[e])) e++;
        factor.exponent = { start: j + 1, end: e };
        j = e;
      }
    }
    factors.push(factor);
    if ((line[j] === "*" || line[j] === "/") && isWordStart(line[j + 1])) {
      j++;
      continue;
    }
    break;
  }
  const [first] = factors;
  if (factors.length === 1 && first.exponent === null && lang.classOf.has(first.name)) {
    out.push({ kind: lang.classOf.get(first.name), start: first.start, end: first.end });
    return first.end;
  }
  for (const f of factors) {
    if (lang.units.has(f.name)) out.push({ kind: "unit", start: f.start, end: f.end });
    if (f.exponent) out.push({ kind: "number", ...f.exponent });
  }
  return j;
}

/**
 * The tokens of one line. `lang` is `{ classOf: Map<word, class>, units: Set<name> }`.
 * Tokens are `{ kind, start, end }` with `kind` a key of `SCOPES` (language.js) and UTF-16
 * offsets into `line`.
 */
function lexLine(line, lang) {
  const out = [];
  const parens = []; // true for a call's `(`, false for a vector's
  const n = line.length;
  let i = 0;
  while (i < n) {
    const c = line[i];
    if (c === "/" && line[i + 1] === "/") {
      out.push({ kind: "comment", start: i, end: n });
      break;
    }
    if (c === '"') {
      // A name ends at the next unescaped `"`, or (unterminated) at the end of the line.
      let j = i + 1;
      while (j < n && line[j] !== '"') j += line[j] === "\\" ? 2 : 1;
      const end = Math.min(j + 1, n);
      out.push({ kind: "string", start: i, end });
      i = end;
      continue;
    }
    if (c === "." && line[i + 1] === ".") {
      out.push({ kind: "range", start: i, end: i + 2 });
      i += 2;
      continue;
    }
    if (!isWordChar(line[i - 1])) {
      const end = numberEnd(line, i);
      if (end > 0) {
        out.push({ kind: "number", start: i, end });
        i = parens.length === 0 ? lexUnit(line, end, lang, out) : end;
        continue;
      }
    }
    if (isWordStart(c) && !isWordChar(line[i - 1])) {
      const end = wordEnd(line, i);
      const word = line.slice(i, end);
      if (lang.classOf.has(word)) out.push({ kind: lang.classOf.get(word), start: i, end });
      if (line[end] === "(") {
        parens.push(true);
        i = end + 1;
      } else {
        i = end;
      }
      continue;
    }
    if (c === "(") {
      parens.push(false);
      i++;
      continue;
    }
    if (c === ")") {
      const call = parens.pop();
      i++;
      if (call === false && parens.length === 0) i = lexUnit(line, i, lang, out);
      continue;
    }
    i++;
  }
  return out;
}

module.exports = { lexLine };
