// Packaging: `vsce package` runs without prompts and the .vsix holds the client, the grammars,
// the configurations and the client library, and none of the tests or scripts.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const { spawnSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

const ROOT = path.join(__dirname, '..');
const pkg = require('../package.json');
const vsce = path.join(ROOT, 'node_modules', '@vscode', 'vsce', 'vsce');

function run(args) {
  // No standard input: a prompt would fail instead of waiting.
  const r = spawnSync(process.execPath, [vsce, ...args], { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  assert.equal(r.status, 0, `vsce ${args.join(' ')}:\n${r.stdout}${r.stderr}`);
  return r.stdout;
}

test('vsce packages the extension non-interactively', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'skel-vsix-'));
  try {
    const out = path.join(dir, `skel-${pkg.version}.vsix`);
    const script = fs.readFileSync(path.join(ROOT, 'scripts', 'package.sh'), 'utf8');
    const flags = ['--allow-missing-repository'].filter((f) => script.includes(f));
    const log = run(['package', ...flags, '--out', out]);
    assert.match(log, /Packaged:/);
    assert.ok(fs.statSync(out).size > 10_000, 'the .vsix is suspiciously small');
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test('the .vsix holds what the extension needs and no tests', () => {
  const files = run(['ls']).split('\n').filter(Boolean);
  for (const f of [
    'package.json',
    'extension.js',
    'README.md',
    'LICENSE',
    'language-configuration.json',
    'coords-language-configuration.json',
    'syntaxes/skel.tmLanguage.json',
    'syntaxes/coords.tmLanguage.json',
    'moves-language-configuration.json',
    'syntaxes/moves.tmLanguage.json',
    'node_modules/vscode-languageclient/lib/node/main.js',
  ]) {
    assert.ok(files.includes(f), `${f} is not packaged`);
  }
  for (const f of files) {
    assert.ok(!/^(test|scripts)\//.test(f), `${f} is packaged`);
    assert.ok(!/node_modules\/(@vscode\/vsce|typescript|vscode-tmgrammar-test)\//.test(f), `dev dependency ${f} is packaged`);
  }
});
