// Tokenizes every .rules file of the repository with the TextMate grammar of
// editors/vscode, through vscode-textmate and vscode-oniguruma (the engine and regular
// expressions VS Code itself uses), and fails when
//   - a token carries an `invalid.illegal` scope (the grammar's last pattern in every
//     context marks whatever the language does not allow), except the few lexical errors
//     that error fixtures contain on purpose, listed in EXPECTED_ILLEGAL;
//   - a character other than a blank has no scope but the file's and `meta.*` ones;
//   - a file ends inside a rule, stencil or state set of the grammar;
//   - a sample program's tokens do not get the scopes listed in SAMPLE_SCOPES (so that a
//     grammar that gives everything one scope fails);
//   - an illegal character in a small program is not marked (NEGATIVE).
//
//   npm ci --prefix editors && node editors/test/tokenize.mjs

import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const require = createRequire(import.meta.url);
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const editors = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const repo = path.resolve(editors, '..');
const grammarPath = path.join(editors, 'vscode', 'syntaxes', 'gridlore-rules.tmLanguage.json');
const SCOPE = 'source.gridlore-rules';

// ─────────────────────────────── the engine ───────────────────────────────

async function loadGrammar() {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (scopeName) =>
      scopeName === SCOPE ? vsctm.parseRawGrammar(fs.readFileSync(grammarPath, 'utf8'), grammarPath) : null,
  });
  const grammar = await registry.loadGrammar(SCOPE);
  if (!grammar) throw new Error(`${grammarPath}: no grammar for ${SCOPE}`);
  return grammar;
}

/**
 * The tokens of a text as VS Code makes them: a leading byte order mark is not part of
 * the text (VS Code drops it when it reads a file, as gridlore does), lines end at CR LF,
 * LF or CR. Columns count code points from 1, as gridlore's messages do.
 */
function tokenize(grammar, text) {
  const lines = text.replace(/^\uFEFF/, '').split(/\r\n|\r|\n/);
  let stack = vsctm.INITIAL;
  const tokens = [];
  lines.forEach((line, index) => {
    const result = grammar.tokenizeLine(line, stack);
    if (result.stoppedEarly) throw new Error(`line ${index + 1}: tokenizing stopped early`);
    for (const t of result.tokens) {
      const tokenText = line.slice(t.startIndex, t.endIndex);
      if (tokenText === '') continue;
      tokens.push({
        line: index + 1,
        column: [...line.slice(0, t.startIndex)].length + 1,
        text: tokenText,
        scopes: t.scopes,
      });
    }
    stack = result.ruleStack;
  });
  return { tokens, openAtEnd: stack.depth - vsctm.INITIAL.depth };
}

const isIllegal = (token) => token.scopes.some((s) => s.startsWith('invalid.illegal'));
/** A scope that says what the text is: not the file's, not a `meta.*` region's. */
const meaningful = (token) => token.scopes.some((s) => s !== SCOPE && !s.startsWith('meta.'));
const isBlank = (text) => /^[ \t]*$/.test(text);
const show = (text) => JSON.stringify(text);

/** Adjacent illegal tokens as one run each: [line, column, text]. */
function illegalRuns(tokens) {
  const runs = [];
  let last;
  for (const t of tokens) {
    if (!isIllegal(t)) {
      last = undefined;
      continue;
    }
    if (last && last.line === t.line && last.column + [...last.text].length === t.column) {
      last.text += t.text;
    } else {
      last = { line: t.line, column: t.column, text: t.text };
      runs.push(last);
    }
  }
  return runs.map((r) => [r.line, r.column, r.text]);
}

// ──────────────────────────── the shipped files ───────────────────────────

/**
 * Lexical errors that error fixtures contain on purpose: [line, column, text]. Every
 * other `invalid.illegal` token in a shipped file fails the test, and so does one of
 * these that the grammar no longer marks.
 */
const EXPECTED_ILLEGAL = {
  // Not UTF-8: the byte 0xFF reads as U+FFFD, where `gridlore check` reports line 2, column 21.
  'tests/bad/rules_not_utf8.rules': [[2, 21, '\uFFFD']],
  // A stencil row whose closing quote is missing (pest: "expected quote" at 10:7).
  'tests/lang/err/syntax_several.rules': [[10, 3, '"']],
};

function findRulesFiles() {
  const found = [];
  const walk = (dir) => {
    for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
      if (entry.isDirectory()) {
        if (entry.name === 'target' || entry.name === 'node_modules' || entry.name === '.git') continue;
        walk(path.join(dir, entry.name));
      } else if (entry.name.endsWith('.rules')) {
        found.push(path.relative(repo, path.join(dir, entry.name)).split(path.sep).join('/'));
      }
    }
  };
  walk(repo);
  return found.sort();
}

/** The .rules files git knows, when this is a git checkout (so that the walk misses none). */
function gitRulesFiles() {
  try {
    const out = execFileSync('git', ['-C', repo, 'ls-files', '-z', '--', '*.rules'], {
      encoding: 'utf8',
      stdio: ['ignore', 'pipe', 'ignore'],
    });
    return out.split('\0').filter((f) => f !== '');
  } catch {
    return undefined;
  }
}

// ─────────────────────────────── the sample ───────────────────────────────

/**
 * A program with every construct of grammar/rules.pest. It checks: `gridlore check` reports no
 * error on it, beside a walls.rules of one parameter.
 */
const SAMPLE = `# A sample of every construct.
include office
include "walls.rules"
override param wall_len = 7 in 3..40
param unit: weight = 10 in 1..1000  # the unit
param r: ratio = 37.5%
param k: int = 2
stencil chair {
  "LfL"
  ".f."
}
revise occupied weight 20 * mass(here, occupied) @ 1
rule seat weight unit * 2 - 1 @ k {
  at {unknown, conflict}
  for some p in placements(chair on L, rotations)
  when all(n in p.L: fused(n) is occupied) and not any(n in p.f: fused(n) is not empty)
  then count(n in moore(1) except here: cell(n) is empty) >= 3/8
    or cell(here + (1, -1)) is fused(here)
}
rule pocket weight 4 * size(q) {
  for each q in regions(uncertain, vonneumann, max 40)
  when size(q) <= 10 and some(v in lines(3..k + 1, horizontal): fused(first(v)) is empty)
  then all(n in rect(3, 1) at (-1, 0) around here: true) and count(n in border(q): cell(n) is fixed) == 0
}
rule run weight 1 {
  for some v in lines(3, vertical)
  then all(n in moore(1) around last(v): true) or false
}
rule lean hard {
  at any
  when belief(here, empty) > 0.7 and plausibility(here, occupied) < 75% and mass(here, empty) != r
  then cell(here) is fixed
}
`;

/** Each line of the sample that is checked, with tokens of it and a scope (a prefix) each must have. */
const SAMPLE_SCOPES = [
  ['# A sample of every construct.', [
    ['#', 'punctuation.definition.comment.gridlore-rules'],
    [' A sample of every construct.', 'comment.line.number-sign.gridlore-rules'],
  ]],
  ['include office', [
    ['include', 'keyword.declaration.include'], ['office', 'entity.name.namespace.module'],
  ]],
  ['include "walls.rules"', [
    ['walls.rules', 'string.quoted.double.path'], ['"', 'punctuation.definition.string.begin'],
  ]],
  ['override param wall_len = 7 in 3..40', [
    ['override', 'keyword.declaration.override'], ['param', 'keyword.declaration.param'],
    ['wall_len', 'variable.other.parameter'], ['=', 'keyword.operator.assignment'],
    ['in', 'keyword.other.in'], ['..', 'keyword.operator.range'], ['40', 'constant.numeric.integer'],
  ]],
  ['param unit: weight = 10 in 1..1000  # the unit', [
    ['unit', 'entity.name.variable.parameter'], [':', 'punctuation.separator.type'],
    ['weight', 'storage.type.parameter'], [' the unit', 'comment.line.number-sign'],
  ]],
  ['param r: ratio = 37.5%', [
    ['ratio', 'storage.type.parameter'], ['37.5%', 'constant.numeric.percent'],
  ]],
  ['stencil chair {', [
    ['stencil', 'keyword.declaration.stencil'], ['chair', 'entity.name.type.stencil'],
    ['{', 'punctuation.section.block.begin'],
  ]],
  ['  "LfL"', [
    ['L', 'constant.character.group'], ['f', 'constant.character.group'],
  ]],
  ['  ".f."', [
    ['.', 'constant.character.blank'], ['"', 'string.quoted.double.stencil-row'],
  ]],
  ['revise occupied weight 20 * mass(here, occupied) @ 1', [
    ['revise', 'keyword.declaration.revise'], ['occupied', 'constant.language.state'],
    ['weight', 'keyword.other.weight'], ['*', 'keyword.operator.arithmetic'],
    ['mass', 'support.function.mass'], ['here', 'variable.language.here'],
    ['@', 'keyword.operator.priority'],
  ]],
  ['rule seat weight unit * 2 - 1 @ k {', [
    ['rule', 'keyword.declaration.rule'], ['seat', 'entity.name.function.rule'],
    ['unit', 'variable.other.gridlore-rules'], ['-', 'keyword.operator.arithmetic'],
    ['{', 'punctuation.section.block.begin'],
  ]],
  ['  at {unknown, conflict}', [
    ['at', 'keyword.control.clause'], ['{', 'punctuation.section.braces.begin'],
    ['unknown', 'constant.language.state'], [',', 'punctuation.separator.comma'],
    ['}', 'punctuation.section.braces.end'],
  ]],
  ['  for some p in placements(chair on L, rotations)', [
    ['for', 'keyword.control.clause'], ['some', 'keyword.control.quantifier'],
    ['p', 'variable.parameter.binder'], ['placements', 'support.function.pattern'],
    ['chair', 'variable.other.gridlore-rules'], ['on', 'keyword.other.on'],
    ['L', 'variable.other.member.group'], ['rotations', 'support.constant.orientation'],
  ]],
  ['  when all(n in p.L: fused(n) is occupied) and not any(n in p.f: fused(n) is not empty)', [
    ['when', 'keyword.control.clause'], ['all', 'keyword.control.quantifier'],
    ['n', 'variable.parameter.binder'], ['.', 'punctuation.accessor'],
    ['L', 'variable.other.member.group'], [':', 'punctuation.separator.colon'],
    ['fused', 'support.function.view'], ['is', 'keyword.operator.is'],
    ['and', 'keyword.operator.logical'], ['not', 'keyword.operator.logical'],
    ['any', 'keyword.control.quantifier'], ['empty', 'constant.language.state'],
  ]],
  ['  then count(n in moore(1) except here: cell(n) is empty) >= 3/8', [
    ['then', 'keyword.control.clause'], ['count', 'keyword.control.quantifier'],
    ['moore', 'support.function.pattern'], ['except', 'keyword.operator.except'],
    ['cell', 'support.function.view'], ['>=', 'keyword.operator.comparison'],
    ['3/8', 'constant.numeric.fraction'],
  ]],
  ['    or cell(here + (1, -1)) is fused(here)', [
    ['or', 'keyword.operator.logical'], ['+', 'keyword.operator.arithmetic'],
    ['(', 'punctuation.section.parens.begin'], [')', 'punctuation.section.parens.end'],
  ]],
  ['rule pocket weight 4 * size(q) {', [
    ['size', 'support.function.size'], ['q', 'variable.other.gridlore-rules'],
  ]],
  ['  for each q in regions(uncertain, vonneumann, max 40)', [
    ['each', 'keyword.control.quantifier'], ['q', 'variable.parameter.binder'],
    ['regions', 'support.function.pattern'], ['uncertain', 'constant.language.state'],
    ['vonneumann', 'support.constant.connectivity'], ['max', 'keyword.other.max'],
  ]],
  ['  when size(q) <= 10 and some(v in lines(3..k + 1, horizontal): fused(first(v)) is empty)', [
    ['<=', 'keyword.operator.comparison'], ['some', 'keyword.control.quantifier'],
    ['v', 'variable.parameter.binder'], ['lines', 'support.function.pattern'],
    ['..', 'keyword.operator.range'], ['horizontal', 'support.constant.direction'],
    ['first', 'support.function.window-end'],
  ]],
  ['  then all(n in rect(3, 1) at (-1, 0) around here: true) and count(n in border(q): cell(n) is fixed) == 0', [
    ['rect', 'support.function.pattern'], ['at', 'keyword.other.at'], ['around', 'keyword.other.around'],
    ['true', 'constant.language.boolean'], ['border', 'support.function.pattern'],
    ['fixed', 'constant.language.state'], ['==', 'keyword.operator.comparison'],
  ]],
  ['  for some v in lines(3, vertical)', [
    ['v', 'variable.parameter.binder'], ['vertical', 'support.constant.direction'],
  ]],
  ['  then all(n in moore(1) around last(v): true) or false', [
    ['around', 'keyword.other.around'], ['last', 'support.function.window-end'],
    ['false', 'constant.language.boolean'],
  ]],
  ['rule lean hard {', [
    ['hard', 'keyword.other.hard'],
  ]],
  ['  at any', [
    ['any', 'constant.language.state'],
  ]],
  ['  when belief(here, empty) > 0.7 and plausibility(here, occupied) < 75% and mass(here, empty) != r', [
    ['belief', 'support.function.mass'], ['0.7', 'constant.numeric.decimal'],
    ['plausibility', 'support.function.mass'], ['<', 'keyword.operator.comparison'],
    ['!=', 'keyword.operator.comparison'],
  ]],
  ['  then cell(here) is fixed', [
    ['fixed', 'constant.language.state'],
  ]],
  ['}', [
    ['}', 'punctuation.section.block.end'],
  ]],
];

/**
 * Programs with characters the language does not allow, and the illegal runs each must
 * produce: [line, column, text]. (`@@` is no such case: `@` is a token of the language,
 * so two of them are a syntax error, found by the parser, not an unknown character.)
 */
const NEGATIVE = [
  ['rule a weight 1 { then cell(here) is $empty }', [[1, 38, '$']]],
  ['param n: int = 5; # no semicolons', [[1, 17, ';']]],
  ['rule a weight 1 { then fused(here) is empty && true }', [[1, 45, '&&']]],
  ['rule caf\u00e9 weight 1 { then true }', [[1, 9, '\u00e9']]],
  ['param n: int = 5x', [[1, 16, '5x']]],
  ['param q: ratio = 5 %', [[1, 20, '%']]],
  ['rule a weight 1 { then "x" }', [[1, 24, '"'], [1, 26, '"']]],
  ['stencil s { "ab" x }', [[1, 18, 'x']]],
  ['stencil s {\n  "ab\n}', [[2, 3, '"']]],
  ['rule a weight 1 {\n  at {unknown; conflict}\n  then true\n}', [[2, 14, ';']]],
  ['rule a weight 1 { then cell(here) is `empty` }', [[1, 38, '`'], [1, 44, '`']]],
  ['param w: weight = 1\u00a0# a no-break space is no blank', [[1, 20, '\u00a0']]],
  ['rule a weight 1 { then true }\n}', [[2, 1, '}']]],
];

// ──────────────────────────────── the run ─────────────────────────────────

const failures = [];
let checks = 0;
function check(ok, message) {
  checks += 1;
  if (!ok) failures.push(message);
}

const grammar = await loadGrammar();

// 1. Every shipped .rules file.
const files = findRulesFiles();
check(files.includes('rules/office.rules'), `the walk over ${repo} did not find rules/office.rules`);
const tracked = gitRulesFiles();
if (tracked) {
  for (const f of tracked) check(files.includes(f), `${f}: tracked by git but not found by the walk`);
}
let tokenCount = 0;
for (const file of files) {
  const bytes = fs.readFileSync(path.join(repo, file));
  const { tokens, openAtEnd } = tokenize(grammar, new TextDecoder('utf-8').decode(bytes));
  tokenCount += tokens.length;
  const expected = EXPECTED_ILLEGAL[file] ?? [];
  const runs = illegalRuns(tokens);
  for (const [line, column, text] of runs) {
    const wanted = expected.some(([l, c, t]) => l === line && c === column && t === text);
    check(wanted, `${file}:${line}:${column}: illegal ${show(text)}`);
  }
  for (const [line, column, text] of expected) {
    const seen = runs.some(([l, c, t]) => l === line && c === column && t === text);
    check(seen, `${file}:${line}:${column}: ${show(text)} should be marked invalid.illegal and is not`);
  }
  for (const t of tokens) {
    if (!isBlank(t.text) && !meaningful(t)) {
      check(false, `${file}:${t.line}:${t.column}: ${show(t.text)} has no scope but ${t.scopes.join(' ')}`);
    }
  }
  check(openAtEnd === 0, `${file}: the file ends inside ${openAtEnd} region(s) of the grammar`);
}
for (const file of Object.keys(EXPECTED_ILLEGAL)) {
  check(files.includes(file), `${file}: listed in EXPECTED_ILLEGAL but not found`);
}

// 2. The sample's scopes.
{
  const { tokens, openAtEnd } = tokenize(grammar, SAMPLE);
  const lines = SAMPLE.split('\n');
  check(openAtEnd === 0, `sample: ends inside ${openAtEnd} region(s)`);
  for (const [line, column, text] of illegalRuns(tokens)) {
    check(false, `sample:${line}:${column}: illegal ${show(text)}`);
  }
  for (const [lineText, expected] of SAMPLE_SCOPES) {
    const lineNo = lines.indexOf(lineText) + 1;
    check(lineNo > 0, `sample: no line ${show(lineText)}`);
    const lineTokens = tokens.filter((t) => t.line === lineNo);
    for (const [tokenText, scope] of expected) {
      const found = lineTokens.find((t) => t.text === tokenText);
      check(
        found !== undefined && found.scopes.some((s) => s.startsWith(scope)),
        found === undefined
          ? `sample:${lineNo}: no token ${show(tokenText)}; the line's tokens: ${lineTokens.map((t) => show(t.text)).join(' ')}`
          : `sample:${lineNo}:${found.column}: ${show(tokenText)} has ${found.scopes.join(' ')}, expected ${scope}`,
      );
    }
  }
}

// 3. Illegal characters are marked.
for (const [source, expected] of NEGATIVE) {
  const runs = illegalRuns(tokenize(grammar, source).tokens);
  check(
    JSON.stringify(runs) === JSON.stringify(expected),
    `${show(source)}: illegal runs ${JSON.stringify(runs)}, expected ${JSON.stringify(expected)}`,
  );
}

for (const f of failures) console.error(`FAIL ${f}`);
const sampleChecks = SAMPLE_SCOPES.reduce((n, [, expected]) => n + expected.length, 0);
console.log(`tokenized ${files.length} .rules files (${tokenCount} tokens), checked ${sampleChecks} scopes of a sample and ${NEGATIVE.length} illegal programs`);
console.log(`grammar: ${checks - failures.length} passed, ${failures.length} failed`);
process.exit(failures.length === 0 ? 0 : 1);
