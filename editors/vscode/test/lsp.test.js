// End to end: the real skel-lsp binary, driven over stdio with vscode-jsonrpc and
// vscode-languageserver-protocol, the protocol libraries vscode-languageclient is built on
// (the same versions: package.json pins them to the client's).
//
// The server is $SKEL_LSP, or ../../target/debug/skel-lsp (scripts/test-editors.sh builds it
// with `cargo build --bin skel-lsp` first). Without it the test fails: it is not skipped.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const { spawn } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { pathToFileURL } = require('node:url');
const rpc = require('vscode-jsonrpc/node');
const lsp = require('vscode-languageserver-protocol');
const { webviewHtml, statementOfFrame, frameOfPosition } = require('../preview');

const REPO = path.join(__dirname, '..', '..', '..');
const SERVER = process.env.SKEL_LSP || path.join(REPO, 'target', 'debug', 'skel-lsp');
const TIMEOUT = 20_000;

/** Position of the `nth` (0-based) occurrence of `needle` in `text`, in UTF-16 units. */
function positionOf(text, needle, nth = 0, from = 0) {
  let at = from - 1;
  for (let i = 0; i <= nth; i++) {
    at = text.indexOf(needle, at + 1);
    assert.notEqual(at, -1, `"${needle}" #${nth} not found`);
  }
  return offsetToPosition(text, at);
}

function offsetToPosition(text, offset) {
  const before = text.slice(0, offset);
  const line = before.split('\n').length - 1;
  return { line, character: offset - (before.lastIndexOf('\n') + 1) };
}

function positionToOffset(text, { line, character }) {
  let offset = 0;
  for (let l = 0; l < line; l++) {
    offset = text.indexOf('\n', offset) + 1;
    assert.notEqual(offset, 0, `line ${line} is past the end`);
  }
  return offset + character;
}

function textOf(text, range) {
  return text.slice(positionToOffset(text, range.start), positionToOffset(text, range.end));
}

/** Applies LSP text edits (non-overlapping) to a text. */
function applyEdits(text, edits) {
  const sorted = edits
    .map((e) => ({ start: positionToOffset(text, e.range.start), end: positionToOffset(text, e.range.end), newText: e.newText }))
    .sort((a, b) => b.start - a.start);
  for (const e of sorted) {
    text = text.slice(0, e.start) + e.newText + text.slice(e.end);
  }
  return text;
}

/** Rejects after `ms` with `what` in the message. */
function within(promise, what, ms = TIMEOUT) {
  let timer;
  return Promise.race([
    promise.finally(() => clearTimeout(timer)),
    new Promise((_, reject) => {
      timer = setTimeout(() => reject(new Error(`timed out after ${ms} ms waiting for ${what}`)), ms);
    }),
  ]);
}

/** Collects publishDiagnostics notifications and lets a test wait for one that matches. */
class Diagnostics {
  constructor(connection) {
    this.received = [];
    this.waiters = [];
    connection.onNotification(lsp.PublishDiagnosticsNotification.type, (params) => {
      this.received.push(params);
      this.waiters = this.waiters.filter((w) => {
        if (w.match(params)) {
          w.resolve(params);
          return false;
        }
        return true;
      });
    });
  }

  /** The first notification (already received or to come) that satisfies `match`. */
  next(what, match) {
    const seen = this.received.find(match);
    if (seen) {
      return Promise.resolve(seen);
    }
    return within(new Promise((resolve) => this.waiters.push({ match, resolve })), what);
  }
}

test('skel-lsp end to end: diagnostics, hover, formatting, rename, a script, shutdown', async (t) => {
  assert.ok(
    fs.existsSync(SERVER),
    `${SERVER} does not exist: run \`cargo build --bin skel-lsp\` in ${REPO} or set SKEL_LSP`,
  );

  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'skel-lsp-e2e-'));
  t.after(() => fs.rmSync(dir, { recursive: true, force: true }));
  for (const f of ['human.skel', 'human.coords']) {
    fs.copyFileSync(path.join(REPO, 'skeletons', f), path.join(dir, f));
  }
  const skelPath = path.join(dir, 'human.skel');
  const coordsPath = path.join(dir, 'human.coords');
  const skelUri = pathToFileURL(skelPath).href;
  const coordsUri = pathToFileURL(coordsPath).href;
  const coordsText = fs.readFileSync(coordsPath, 'utf8');
  let text = fs.readFileSync(skelPath, 'utf8');

  const server = spawn(SERVER, [], { cwd: dir, stdio: ['pipe', 'pipe', 'pipe'] });
  let stderr = '';
  server.stderr.on('data', (d) => (stderr += d));
  const exited = new Promise((resolve) => server.on('exit', (code, signal) => resolve({ code, signal })));
  t.after(() => {
    if (server.exitCode === null && server.signalCode === null) {
      server.kill('SIGKILL');
    }
  });

  const connection = rpc.createMessageConnection(
    new rpc.StreamMessageReader(server.stdout),
    new rpc.StreamMessageWriter(server.stdin),
  );
  const registrations = [];
  connection.onRequest(lsp.RegistrationRequest.type, (params) => {
    registrations.push(...params.registrations);
    return null;
  });
  const diagnostics = new Diagnostics(connection);
  connection.listen();
  t.after(() => connection.dispose());

  // initialize: UTF-16 positions, as VS Code.
  const init = await within(
    connection.sendRequest(lsp.InitializeRequest.type, {
      processId: process.pid,
      clientInfo: { name: 'skel-e2e-test' },
      rootUri: pathToFileURL(dir).href,
      workspaceFolders: [{ uri: pathToFileURL(dir).href, name: 'e2e' }],
      capabilities: {
        general: { positionEncodings: ['utf-16'] },
        textDocument: {
          synchronization: { dynamicRegistration: false, didSave: true },
          publishDiagnostics: { relatedInformation: true, codeDescriptionSupport: true, versionSupport: true },
          hover: { contentFormat: ['markdown', 'plaintext'] },
          rename: { prepareSupport: true },
        },
        workspace: { didChangeWatchedFiles: { dynamicRegistration: true }, workspaceFolders: true },
      },
    }),
    'initialize',
  );
  assert.equal(init.serverInfo?.name, 'skel-lsp');
  const caps = init.capabilities;
  assert.equal(caps.positionEncoding ?? 'utf-16', 'utf-16');
  const sync = caps.textDocumentSync;
  assert.equal(typeof sync === 'object' ? sync.change : sync, lsp.TextDocumentSyncKind.Incremental);
  assert.ok(caps.hoverProvider);
  assert.ok(caps.documentFormattingProvider);
  assert.ok(caps.renameProvider);
  await connection.sendNotification(lsp.InitializedNotification.type, {});

  // didOpen: the bundled human figure checks clean.
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri: skelUri, languageId: 'skel', version: 1, text },
  });
  const clean = await diagnostics.next('diagnostics of the opened skeleton', (p) => p.uri === skelUri && p.version === 1);
  assert.deepEqual(clean.diagnostics, [], `human.skel: ${JSON.stringify(clean.diagnostics)}`);
  const cleanCoords = await diagnostics.next('diagnostics of the coordinate file', (p) => p.uri === coordsUri);
  assert.deepEqual(cleanCoords.diagnostics, []);

  // The server asks to watch the figures' files that are not open.
  const watch = registrations.find((r) => r.method === 'workspace/didChangeWatchedFiles');
  assert.ok(watch, `no file watcher registered: ${JSON.stringify(registrations)}`);
  assert.deepEqual(watch.registerOptions.watchers.map((w) => w.globPattern).sort(), ['**/*.coords', '**/*.moves', '**/*.skel']);

  // An incremental change: place `jaw` a second time, in the head's limb.
  const limb = '(skull jaw)';
  const insertAt = text.indexOf(limb) + '(skull jaw'.length;
  const at = offsetToPosition(text, insertAt);
  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri: skelUri, version: 2 },
    contentChanges: [{ range: { start: at, end: at }, text: ' jaw' }],
  });
  text = text.slice(0, insertAt) + ' jaw' + text.slice(insertAt);
  const broken = await diagnostics.next('the diagnostic of the duplicated joint', (p) => p.uri === skelUri && p.version === 2);
  const duplicate = broken.diagnostics.find((d) => d.code === 'E0204');
  assert.ok(duplicate, `no E0204 in ${JSON.stringify(broken.diagnostics)}`);
  assert.equal(duplicate.severity, lsp.DiagnosticSeverity.Error);
  assert.equal(textOf(text, duplicate.range), 'jaw');
  assert.match(duplicate.message, /jaw/);
  assert.equal(duplicate.source, 'skel');
  // The second placement, the one just typed, with the first as related information.
  assert.deepEqual(duplicate.range.start, { line: at.line, character: at.character + 1 });
  assert.equal(duplicate.relatedInformation?.[0]?.location.uri, skelUri);
  assert.equal(textOf(text, duplicate.relatedInformation[0].location.range), 'jaw');
  assert.ok(positionToOffset(text, duplicate.relatedInformation[0].location.range.start) < insertAt);

  // Hover a joint of the description: its declaration's axes and ranges.
  const elbow = positionOf(text, 'l_elbow', 0, text.indexOf('begin body'));
  const hover = await within(
    connection.sendRequest(lsp.HoverRequest.type, { textDocument: { uri: skelUri }, position: elbow }),
    'hover',
  );
  assert.ok(hover, 'no hover on l_elbow');
  assert.equal(hover.contents.kind, lsp.MarkupKind.Markdown);
  const markdown = hover.contents.value;
  assert.match(markdown, /l_elbow/);
  // `l_elbow: x -150 0 y -80 80;`: both axes with their ranges, and no z.
  assert.match(markdown, /`x`[^\n]*-150/, markdown);
  assert.match(markdown, /`y`[^\n]*-80[^\n]*80/, markdown);
  assert.doesNotMatch(markdown, /`z`/, `l_elbow has no z axis:\n${markdown}`);
  assert.equal(textOf(text, hover.range), 'l_elbow');

  // Undo the duplicate and untidy a line, in one incremental change; then format.
  const messy = '(skull    jaw jaw)';
  const start = offsetToPosition(text, text.indexOf('(skull jaw jaw)'));
  const end = offsetToPosition(text, text.indexOf('(skull jaw jaw)') + '(skull jaw jaw)'.length);
  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri: skelUri, version: 3 },
    contentChanges: [{ range: { start, end }, text: '(skull    jaw)' }],
  });
  text = text.replace('(skull jaw jaw)', '(skull    jaw)');
  assert.ok(!text.includes(messy));
  const fixed = await diagnostics.next('diagnostics after the fix', (p) => p.uri === skelUri && p.version === 3);
  assert.deepEqual(fixed.diagnostics, []);

  const options = { tabSize: 2, insertSpaces: true };
  const edits = await within(
    connection.sendRequest(lsp.DocumentFormattingRequest.type, { textDocument: { uri: skelUri }, options }),
    'formatting',
  );
  assert.ok(Array.isArray(edits) && edits.length > 0, 'formatting returned no edit');
  const formatted = applyEdits(text, edits);
  assert.ok(!formatted.includes('(skull    jaw)'), 'the untidy limb is still there');
  assert.match(formatted, /^\s*\(skull jaw\)/m);
  // Only layout changes: the same words in the same order.
  const words = (s) => s.replace(/\/\*[\s\S]*?\*\//g, ' ').split(/[\s()]+/).filter(Boolean);
  assert.deepEqual(words(formatted), words(text));
  // Formatting is idempotent: the formatted text needs no further edit.
  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri: skelUri, version: 4 },
    contentChanges: [{ text: formatted }],
  });
  text = formatted;
  const again = await within(
    connection.sendRequest(lsp.DocumentFormattingRequest.type, { textDocument: { uri: skelUri }, options }),
    'formatting again',
  );
  assert.ok(again === null || again.length === 0, `second formatting changed: ${JSON.stringify(again)}`);
  const afterFormat = await diagnostics.next('diagnostics of the formatted text', (p) => p.uri === skelUri && p.version === 4);
  assert.deepEqual(afterFormat.diagnostics, []);

  // Rename a joint: its declaration and placement in the skeleton, its line in the
  // coordinate file (which is not open: the server reads it from disk).
  const knee = positionOf(text, 'l_knee', 0, text.indexOf('begin body'));
  const prepared = await within(
    connection.sendRequest(lsp.PrepareRenameRequest.type, { textDocument: { uri: skelUri }, position: knee }),
    'prepareRename',
  );
  assert.ok(prepared, 'l_knee cannot be renamed');
  assert.equal(textOf(text, 'range' in prepared ? prepared.range : prepared), 'l_knee');
  const rename = await within(
    connection.sendRequest(lsp.RenameRequest.type, { textDocument: { uri: skelUri }, position: knee, newName: 'l_knee_joint' }),
    'rename',
  );
  assert.ok(rename?.changes, `rename: ${JSON.stringify(rename)}`);
  const byFile = new Map(Object.entries(rename.changes).map(([uri, e]) => [decodeURIComponent(uri), e]));
  const skelEdits = byFile.get(decodeURIComponent(skelUri));
  const coordsEdits = byFile.get(decodeURIComponent(coordsUri));
  assert.ok(skelEdits, `no edit in human.skel: ${JSON.stringify([...byFile.keys()])}`);
  assert.ok(coordsEdits, `no edit in human.coords: ${JSON.stringify([...byFile.keys()])}`);
  assert.equal(skelEdits.length, 2, 'the declaration and the placement');
  assert.equal(coordsEdits.length, 1, 'the coordinate line');
  for (const e of skelEdits) {
    assert.equal(textOf(text, e.range), 'l_knee');
    assert.equal(e.newText, 'l_knee_joint');
  }
  assert.equal(textOf(coordsText, coordsEdits[0].range), 'l_knee');
  const renamedSkel = applyEdits(text, skelEdits);
  const renamedCoords = applyEdits(coordsText, coordsEdits);
  assert.match(renamedSkel, /^l_knee_joint:\s+x 0 135;/m);
  assert.match(renamedSkel, /\(l_hip l_knee_joint begin l_ankle/);
  assert.match(renamedCoords, /^l_knee_joint:/m);
  assert.doesNotMatch(renamedSkel, /(?<![\w])l_knee(?![\w])/);
  assert.doesNotMatch(renamedCoords, /(?<![\w])l_knee(?![\w])/);

  // A movement script named after the figure is checked against the open skeleton: a
  // misspelt joint gets E0402 with a did-you-mean; fixing it clears the diagnostics.
  const scriptUri = pathToFileURL(path.join(dir, 'human-wave.moves')).href;
  let script = 'bend r_shoulder z -90 over 10\nrepeat 3\n  bend r_elbo x -30 over 5\nend\n';
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri: scriptUri, languageId: 'skel-moves', version: 1, text: script },
  });
  const scriptDiagnostics = await diagnostics.next('diagnostics of the script', (p) => p.uri === scriptUri && p.version === 1);
  assert.equal(scriptDiagnostics.diagnostics.length, 1, JSON.stringify(scriptDiagnostics.diagnostics));
  const unknown = scriptDiagnostics.diagnostics[0];
  assert.equal(unknown.code, 'E0402');
  assert.equal(textOf(script, unknown.range), 'r_elbo');
  assert.match(unknown.message, /did you mean `r_elbow`\?/);
  script = script.replace('r_elbo ', 'r_elbow ');
  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri: scriptUri, version: 2 },
    contentChanges: [{ text: script }],
  });
  const scriptFixed = await diagnostics.next('diagnostics of the fixed script', (p) => p.uri === scriptUri && p.version === 2);
  assert.deepEqual(scriptFixed.diagnostics, []);

  // The preview's requests, as preview.js sends them: the fixed script's frames (1 + 10 +
  // 3 × 5) with its statements, against the human beside it, whose joints have declarations.
  const shown = await within(connection.sendRequest('skel/preview', { textDocument: { uri: scriptUri } }), 'skel/preview');
  assert.equal(shown.version, 2);
  assert.equal(shown.frames.format, 'skel-frames');
  assert.equal(shown.frames.frames.length, 26);
  assert.deepEqual(shown.statements.map((s) => [s.first, s.count, s.range.start.line]), [[1, 10, 0], [11, 5, 2], [16, 5, 2], [21, 5, 2]]);
  assert.equal(statementOfFrame(shown.statements, 18).first, 16);
  assert.equal(frameOfPosition(shown.statements, { line: 2, character: 3 }), 11);
  const shownElbow = shown.frames.joints.findIndex((j) => j.name === 'r_elbow');
  assert.equal(shown.joints[shownElbow].uri, skelUri);
  assert.equal(textOf(text, shown.joints[shownElbow].range), 'r_elbow');
  const player = await within(connection.sendRequest('skel/player'), 'skel/player');
  const page = webviewHtml(player.html, 'TESTNONCE');
  assert.ok(!page.includes('unsafe-inline'), 'the webview policy allows no inline code without the nonce');
  const scripts = page.match(/<script[^>]*>/g);
  assert.deepEqual(scripts, ['<script type="application/json" id="frames">', '<script nonce="TESTNONCE">']);

  // A clean shutdown: the response, then exit with status 0.
  const shut = await within(connection.sendRequest(lsp.ShutdownRequest.type), 'shutdown');
  assert.equal(shut ?? null, null);
  await connection.sendNotification(lsp.ExitNotification.type);
  const { code, signal } = await within(exited, 'the server to exit');
  assert.equal(signal, null, `killed by ${signal}; stderr:\n${stderr}`);
  assert.equal(code, 0, `exit status ${code}; stderr:\n${stderr}`);
});
