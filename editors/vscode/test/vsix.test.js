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

test('npm run package: a linux-x64 .vsix carrying the server, executable (extension.test.js: the extension starts it)', () => {
  // The debug server the suite builds (scripts/test-editors.sh), standing in for the release
  // one that `npm run package` builds: the packaging is the same.
  const server = process.env.SKEL_LSP || path.join(ROOT, '..', '..', 'target', 'debug', 'skel-lsp');
  assert.ok(fs.existsSync(server), `${server} does not exist: cargo build --bin skel-lsp`);
  assert.equal(pkg.scripts.package, 'bash scripts/package.sh --target linux-x64');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'skel-vsix-'));
  try {
    const out = path.join(dir, 'skel-linux-x64.vsix');
    const r = spawnSync('bash', ['scripts/package.sh', '--target', 'linux-x64', '--out', out], {
      cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, SKEL_LSP: server },
    });
    assert.equal(r.status, 0, r.stdout + r.stderr);
    assert.ok(!fs.existsSync(path.join(ROOT, 'server')), 'the copy of the server is removed after packaging');
    // The zip's entries with their Unix modes (Python's zipfile: no zip library in Node).
    const list = spawnSync('python3', ['-c', [
      'import sys, zipfile',
      'for i in zipfile.ZipFile(sys.argv[1]).infolist(): print(oct(i.external_attr >> 16), i.file_size, i.filename)',
    ].join('\n'), out], { encoding: 'utf8' });
    assert.equal(list.status, 0, list.stderr);
    const entry = list.stdout.split('\n').find((l) => l.endsWith(' extension/server/skel-lsp'));
    assert.ok(entry, `no extension/server/skel-lsp in:\n${list.stdout}`);
    const [mode, size] = entry.split(' ');
    assert.ok((parseInt(mode.replace(/^0o/, ''), 8) & 0o111) !== 0, `the packaged server is not executable: ${mode}`);
    assert.equal(Number(size), fs.statSync(server).size);
    const manifest = spawnSync('python3', ['-c', 'import sys, zipfile; print(zipfile.ZipFile(sys.argv[1]).read("extension.vsixmanifest").decode())', out], { encoding: 'utf8' });
    assert.match(manifest.stdout, /TargetPlatform="linux-x64"/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
