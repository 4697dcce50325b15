// TextMate grammar tests: the fixtures under test/grammar/ are vscode-tmgrammar-test unit
// tests (header `/* SYNTAX TEST "source.skel"`: the comment token is `/*`, so assertion lines
// start with `/*` and are not part of the tokenised source), run with the tool's own command
// line against the grammars that package.json contributes. The bundled skeletons must also
// tokenise without a single `invalid.*` scope, since they check clean.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const { spawnSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { loadRegistry, tokenize } = require('./textmate');

const ROOT = path.join(__dirname, '..');
const FIXTURES = path.join(__dirname, 'grammar');
const SKELETONS = path.join(ROOT, '..', '..', 'skeletons');

const toolPackage = require.resolve('vscode-tmgrammar-test/package.json');
const toolBin = path.join(path.dirname(toolPackage), require(toolPackage).bin['vscode-tmgrammar-test']);

/** Runs vscode-tmgrammar-test on some fixtures with package.json's grammars. */
function runTool(...files) {
  return spawnSync(process.execPath, [toolBin, '--config', path.join(ROOT, 'package.json'), ...files], {
    cwd: ROOT,
    encoding: 'utf8',
  });
}

const fixtures = fs
  .readdirSync(FIXTURES)
  .filter((f) => /\.(skel|coords|moves)$/.test(f))
  .sort();

test('there are grammar fixtures for every language', () => {
  assert.ok(fixtures.some((f) => f.endsWith('.skel')));
  assert.ok(fixtures.some((f) => f.endsWith('.coords')));
  assert.ok(fixtures.some((f) => f.endsWith('.moves')));
});

/** The grammar's scope for a file, by extension. */
function scopeOf(file) {
  if (file.endsWith('.coords')) return 'source.skel-coords';
  if (file.endsWith('.moves')) return 'source.skel-moves';
  return 'source.skel';
}

for (const fixture of fixtures) {
  test(`grammar fixture ${fixture}`, () => {
    const file = path.join('test', 'grammar', fixture);
    const text = fs.readFileSync(path.join(ROOT, file), 'utf8');
    const scope = scopeOf(fixture);
    assert.match(text.split('\n')[0], new RegExp(`^/\\* SYNTAX TEST "${scope.replace('.', '\\.')}"`));
    const assertions = text.split('\n').filter((l) => /^\/\*\s*(\^|<~*-)/.test(l)).length;
    assert.ok(assertions >= 10, `${fixture} has only ${assertions} assertions`);
    const run = runTool(file);
    assert.equal(run.status, 0, `vscode-tmgrammar-test failed on ${fixture}:\n${run.stdout}${run.stderr}`);
    assert.match(run.stdout, /run successfuly/);
  });
}

test('a wrong scope assertion fails (the runner is not vacuous)', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'skel-grammar-'));
  try {
    const file = path.join(dir, 'wrong.skel');
    fs.writeFileSync(file, '/* SYNTAX TEST "source.skel" "wrong on purpose"\nbegin body end\n/* <----- comment.block.skel\n');
    const run = runTool(file);
    assert.notEqual(run.status, 0, run.stdout);
    assert.match(run.stdout, /missing required scopes: comment\.block\.skel/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test('the bundled skeletons, coordinate files and scripts tokenise without invalid scopes', async () => {
  const registry = loadRegistry();
  const files = fs.readdirSync(SKELETONS).filter((f) => /\.(skel|coords|moves)$/.test(f));
  assert.ok(files.length >= 2);
  assert.ok(files.some((f) => f.endsWith('.moves')));
  const seenInScripts = new Set();
  for (const file of files) {
    const scope = scopeOf(file);
    const lines = await tokenize(registry, scope, fs.readFileSync(path.join(SKELETONS, file), 'utf8'));
    const seen = new Set();
    for (const { line, text, tokens } of lines) {
      for (const t of tokens) {
        const bad = t.scopes.find((s) => s.startsWith('invalid.'));
        assert.equal(bad, undefined, `${file}:${line + 1}: "${text.slice(t.startIndex, t.endIndex)}" is ${bad}`);
        t.scopes.forEach((s) => seen.add(s));
      }
    }
    if (scope === 'source.skel') {
      for (const s of [
        'comment.block.skel',
        'keyword.control.begin.skel',
        'keyword.control.end.skel',
        'entity.name.function.joint.skel',
        'entity.name.section.compound.skel',
        'constant.language.axis.skel',
        'constant.numeric.skel',
        'variable.other.joint.skel',
        'meta.limb.skel',
      ]) {
        assert.ok(seen.has(s), `${file}: no ${s}`);
      }
    } else if (scope === 'source.skel-moves') {
      seen.forEach((s) => seenInScripts.add(s));
      for (const s of ['comment.block.skel-moves', 'constant.numeric.skel-moves']) {
        assert.ok(seen.has(s), `${file}: no ${s}`);
      }
    } else {
      for (const s of ['entity.name.function.joint.skel-coords', 'constant.numeric.skel-coords']) {
        assert.ok(seen.has(s), `${file}: no ${s}`);
      }
    }
  }
  // The scripts together use every kind of word.
  for (const s of [
    'keyword.other.statement.skel-moves',
    'keyword.control.block.skel-moves',
    'keyword.operator.word.skel-moves',
    'entity.name.function.program.skel-moves',
    'constant.language.axis.skel-moves',
    'variable.other.joint.skel-moves',
  ]) {
    assert.ok(seenInScripts.has(s), `the bundled scripts: no ${s}`);
  }
});
