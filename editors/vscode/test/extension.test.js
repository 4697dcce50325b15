// The client (extension.js) without VS Code: `vscode` and `vscode-languageclient/node` are
// replaced by recording fakes, so these tests check what the extension asks of them (the
// server command, stdio, the document selector, file watching, the output channel, restart).
// That the real libraries accept those calls is checked by `npm run typecheck` against their
// type declarations, and the server end by lsp.test.js.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const Module = require('node:module');
const os = require('node:os');
const path = require('node:path');

const pkg = require('../package.json');

// The PATH the extension searches: nothing is really installed there, the fake fs decides.
// (Each test file runs in its own process.)
const FAKE_PATH = '/fake/bin';
process.env.PATH = FAKE_PATH;
const EXTENSION = require.resolve('../extension.js');

/** vscode.Uri, as much of it as the extension uses. */
class FakeUri {
  constructor(text) { this.text = text; this.path = text.replace(/^file:\/\//, ''); }
  static parse(text) { return new FakeUri(text); }
  toString() { return this.text; }
}

/** A fresh fake VS Code and language client library, and the extension loaded against them. */
function load({ settings = {}, failing = new Set(), crashing = new Set(), choice, remoteName } = {}) {
  const world = {
    settings: { 'server.path': '', ...settings },
    commands: new Map(),
    executed: [],
    errors: [],
    configListeners: [],
    channels: [],
    clients: [],
    // The preview's world: webview panels, the script's editor, shown documents.
    panels: [],
    editors: [],
    shown: [],
    infos: [],
    listeners: { change: [], save: [], selection: [] },
    requests: [],
    answers: {},
  };

  const disposable = () => ({ dispose() {} });
  const vscode = {
    workspace: {
      workspaceFolders: [{ uri: { fsPath: '/ws' } }],
      getConfiguration(section) {
        assert.equal(section, 'skel');
        return { get: (key, fallback) => (key in world.settings ? world.settings[key] : fallback) };
      },
      createFileSystemWatcher(glob) {
        return { glob, dispose() {} };
      },
      onDidChangeConfiguration(listener) {
        world.configListeners.push(listener);
        return disposable();
      },
      onDidChangeTextDocument(listener) {
        world.listeners.change.push(listener);
        return disposable();
      },
      onDidSaveTextDocument(listener) {
        world.listeners.save.push(listener);
        return disposable();
      },
    },
    Uri: FakeUri,
    ViewColumn: { One: 1, Two: 2, Beside: -2 },
    ThemeColor: class { constructor(id) { this.id = id; } },
    Range: class { constructor(a, b, c, d) { Object.assign(this, { start: { line: a, character: b }, end: { line: c, character: d } }); } },
    TextEditorRevealType: { InCenterIfOutsideViewport: 2 },
    TextEditorSelectionChangeKind: { Keyboard: 1, Mouse: 2, Command: 3 },
    env: { remoteName },
    window: {
      createOutputChannel(name, options) {
        const channel = { name, options, lines: [], dispose() {} };
        for (const level of ['appendLine', 'info', 'warn', 'error', 'trace', 'debug']) {
          channel[level] = (line) => channel.lines.push(`${level}: ${line}`);
        }
        world.channels.push(channel);
        return channel;
      },
      get activeTextEditor() { return world.editors[0]; },
      get visibleTextEditors() { return world.editors; },
      createTextEditorDecorationType(options) { return { options, dispose() {} }; },
      onDidChangeTextEditorSelection(listener) {
        world.listeners.selection.push(listener);
        return disposable();
      },
      showInformationMessage(message) { world.infos.push(message); return Promise.resolve(undefined); },
      async showTextDocument(uri, options) { world.shown.push({ uri: uri.toString(), options }); },
      createWebviewPanel(viewType, title, column, options) {
        const panel = {
          viewType, title, column, options, html: '', posted: [], revealed: 0, onDispose: [], onMessage: [],
          webview: {
            set html(v) { panel.html = v; }, get html() { return panel.html; },
            postMessage: async (m) => { panel.posted.push(m); return true; },
            onDidReceiveMessage: (l) => { panel.onMessage.push(l); return disposable(); },
          },
          onDidDispose: (l) => { panel.onDispose.push(l); return disposable(); },
          reveal() { panel.revealed++; },
          dispose() { panel.onDispose.forEach((l) => l()); },
          receive(m) { panel.onMessage.forEach((l) => l(m)); },
        };
        world.panels.push(panel);
        return panel;
      },
      showErrorMessage(message, ...items) {
        world.errors.push({ message, items });
        // 'never': the notification stays open.
        return choice === 'never' ? new Promise(() => {}) : Promise.resolve(choice);
      },
    },
    commands: {
      registerCommand(id, handler) {
        assert.ok(!world.commands.has(id), `${id} registered twice`);
        world.commands.set(id, handler);
        return disposable();
      },
      async executeCommand(...args) {
        world.executed.push(args);
      },
    },
  };

  class LanguageClient {
    constructor(id, name, serverOptions, clientOptions) {
      Object.assign(this, { id, name, serverOptions, clientOptions, running: false, stopped: 0, disposed: 0 });
      world.clients.push(this);
    }
    async start() {
      if (crashing.has(this.serverOptions.command)) {
        throw new Error(`spawn ${this.serverOptions.command} ENOENT`);
      }
      this.running = true;
    }
    isRunning() {
      return this.running;
    }
    async stop() {
      assert.ok(this.running, 'stop() on a client that is not running');
      this.running = false;
      this.stopped++;
    }
    async dispose() {
      this.running = false;
      this.disposed++;
    }
    async sendRequest(method, params) {
      world.requests.push({ method, params });
      const answer = world.answers[method];
      return typeof answer === 'function' ? answer(params) : answer;
    }
  }
  const languageclient = { LanguageClient, TransportKind: { stdio: 0, ipc: 1, pipe: 2, socket: 3 } };
  // `failing` commands are not installed: no file for them, on PATH or at their path.
  const fakeFs = {
    constants: { X_OK: 1 },
    accessSync(file) {
      // A bare name is missing from PATH (here FAKE_PATH), not from every folder.
      if (failing.has(file) || (path.dirname(file) === FAKE_PATH && failing.has(path.basename(file)))) {
        throw new Error(`ENOENT: ${file}`);
      }
    },
    statSync: () => ({ isFile: () => true }),
  };

  const originalLoad = Module._load;
  Module._load = function (request, parent, isMain) {
    if (request === 'vscode') return vscode;
    if (request === 'vscode-languageclient/node') return languageclient;
    if (request === 'fs' && parent?.filename === EXTENSION) return fakeFs;
    return originalLoad.call(this, request, parent, isMain);
  };
  try {
    delete require.cache[EXTENSION];
    world.extension = require(EXTENSION);
  } finally {
    Module._load = originalLoad;
  }
  world.context = { subscriptions: [] };
  world.running = () => world.clients.filter((c) => c.running);
  world.changeSetting = (key, value) => {
    world.settings[key] = value;
    const event = { affectsConfiguration: (section) => section === `skel.${key}` || `skel.${key}`.startsWith(`${section}.`) };
    world.configListeners.forEach((l) => l(event));
  };
  return world;
}

/** Waits until `condition()` holds (restarts triggered by events are not awaited by anyone). */
async function until(condition, what) {
  for (let i = 0; i < 200; i++) {
    if (condition()) return;
    await new Promise((r) => setTimeout(r, 5));
  }
  assert.fail(`timed out waiting for ${what}`);
}

test('activation starts skel-lsp over stdio for every language, watching every kind of file', async () => {
  const w = load();
  await w.extension.activate(w.context);
  assert.equal(w.clients.length, 1);
  const [client] = w.clients;
  assert.ok(client.running);
  assert.equal(client.id, 'skel', 'the id makes vscode-languageclient read skel.trace.server');
  assert.equal(client.serverOptions.command, 'skel-lsp');
  assert.equal(client.serverOptions.transport, 0, 'TransportKind.stdio');
  const languages = new Set(client.clientOptions.documentSelector.map((s) => s.language));
  assert.deepEqual([...languages].sort(), pkg.contributes.languages.map((l) => l.id).sort());
  assert.ok(client.clientOptions.documentSelector.some((s) => s.scheme === 'file' && s.language === 'skel'));
  assert.ok(client.clientOptions.documentSelector.some((s) => s.scheme === 'file' && s.language === 'skel-coords'));
  assert.ok(client.clientOptions.documentSelector.some((s) => s.scheme === 'file' && s.language === 'skel-moves'));
  assert.deepEqual(client.clientOptions.synchronize.fileEvents.map((f) => f.glob), ['**/*.skel', '**/*.coords', '**/*.moves']);
  assert.equal(w.channels.length, 2);
  assert.equal(client.clientOptions.outputChannel, w.channels[0]);
  assert.deepEqual(w.channels[0].options, { log: true });
  // The trace has its own log channel (whose level must be Trace for the trace to come).
  assert.equal(client.clientOptions.traceOutputChannel, w.channels[1]);
  assert.deepEqual(w.channels[1].options, { log: true });
  assert.equal(w.channels[1].name, 'Skel Language Server Trace');
  assert.ok(w.context.subscriptions.includes(w.channels[0]));
  assert.ok(w.context.subscriptions.includes(w.channels[1]));
});

test('every contributed command is registered, and only those', async () => {
  const w = load();
  await w.extension.activate(w.context);
  assert.deepEqual([...w.commands.keys()].sort(), pkg.contributes.commands.map((c) => c.command).sort());
});

test('Skel: Restart Language Server stops the client and starts a new one', async () => {
  const w = load();
  await w.extension.activate(w.context);
  await w.commands.get('skel.restartServer')();
  assert.equal(w.clients.length, 2);
  assert.equal(w.clients[0].stopped, 1);
  assert.equal(w.clients[0].disposed, 1);
  assert.deepEqual(w.running(), [w.clients[1]]);
  // Restarts in a row are serialised: never two servers at once.
  await Promise.all([w.commands.get('skel.restartServer')(), w.commands.get('skel.restartServer')()]);
  assert.equal(w.clients.length, 4);
  assert.deepEqual(w.running(), [w.clients[3]]);
});

test('skel.server.path is used, and changing it restarts the server', async () => {
  const w = load({ settings: { 'server.path': '/opt/skel/bin/skel-lsp' } });
  await w.extension.activate(w.context);
  assert.equal(w.clients[0].serverOptions.command, '/opt/skel/bin/skel-lsp');
  w.changeSetting('server.path', '~/.cargo/bin/skel-lsp');
  await until(() => w.clients.length === 2 && w.clients[1].running, 'the restart');
  assert.equal(w.clients[1].serverOptions.command, path.join(os.homedir(), '.cargo/bin/skel-lsp'));
  assert.ok(!w.clients[0].running);
  // Another setting (the trace is the client library's business) restarts nothing.
  w.changeSetting('trace.server', 'verbose');
  await new Promise((r) => setTimeout(r, 30));
  assert.equal(w.clients.length, 2);
});

test('a server that is not installed is reported once, and a restart can try again', async () => {
  const w = load({ failing: new Set(['skel-lsp']), choice: 'Open Settings' });
  await w.extension.activate(w.context); // does not throw
  assert.equal(w.running().length, 0);
  assert.equal(w.clients.length, 0, 'no client is started, so it adds no notification of its own');
  assert.equal(w.errors.length, 1);
  assert.match(w.errors[0].message, /cargo install --path \./);
  assert.match(w.errors[0].message, /skel\.server\.path/);
  assert.doesNotMatch(w.errors[0].message, /`/, 'notifications show backticks as they are');
  assert.deepEqual(w.errors[0].items, ['Open Settings']);
  await until(() => w.executed.length > 0, 'Open Settings');
  assert.deepEqual(w.executed, [['workbench.action.openSettings', { query: 'skel.server.path' }]]);
  assert.ok(w.channels[0].lines.some((l) => l.startsWith('error:') && l.includes('not an executable')));
  // The user points the setting at a server; the restart that follows starts it.
  w.changeSetting('server.path', '/usr/local/bin/skel-lsp');
  await until(() => w.running().length === 1, 'the restart');
  assert.equal(w.running()[0].serverOptions.command, '/usr/local/bin/skel-lsp');
});

test('a trace asked for but not visible is explained in the log', async () => {
  const w = load({ settings: { 'trace.server': 'verbose' } });
  await w.extension.activate(w.context);
  assert.ok(w.channels[0].lines.some((l) => l.startsWith('info:') && l.includes('log level is Trace')));
  const quiet = load();
  await quiet.extension.activate(quiet.context);
  assert.ok(!quiet.channels[0].lines.some((l) => l.includes('log level is Trace')));
});

test('in a remote window, Open Settings goes to the Remote tab (the setting is machine-overridable)', async () => {
  const w = load({ failing: new Set(['skel-lsp']), choice: 'Open Settings', remoteName: 'ssh-remote' });
  await w.extension.activate(w.context);
  await until(() => w.executed.length > 0, 'Open Settings');
  assert.deepEqual(w.executed, [['workbench.action.openRemoteSettings', { query: 'skel.server.path' }]]);
});

test('a server that fails as it starts adds no notification to the client library\'s', async () => {
  const w = load({ crashing: new Set(['skel-lsp']) });
  await w.extension.activate(w.context);
  assert.equal(w.running().length, 0);
  assert.equal(w.clients[0].disposed, 1);
  assert.equal(w.errors.length, 0);
  assert.ok(w.channels[0].lines.some((l) => l.startsWith('error:') && l.includes('ENOENT')));
});

test('an error notification left open does not hold up a restart', async () => {
  const failing = new Set(['skel-lsp']);
  const w = load({ failing, choice: 'never' });
  await w.extension.activate(w.context);
  assert.equal(w.errors.length, 1);
  failing.clear(); // skel-lsp installed meanwhile
  await w.commands.get('skel.restartServer')();
  assert.equal(w.running().length, 1);
});

test('deactivation stops the server', async () => {
  const w = load();
  await w.extension.activate(w.context);
  await w.extension.deactivate();
  assert.equal(w.running().length, 0);
  assert.equal(w.clients[0].stopped, 1);
});

test('serverCommand: empty means skel-lsp on PATH; ~ and workspace-relative paths', () => {
  const w = load();
  const { serverCommand } = w.extension;
  assert.equal(serverCommand('', '/ws'), 'skel-lsp');
  assert.equal(serverCommand('   ', '/ws'), 'skel-lsp');
  assert.equal(serverCommand(undefined, undefined), 'skel-lsp');
  assert.equal(serverCommand('/abs/skel-lsp', '/ws'), '/abs/skel-lsp');
  assert.equal(serverCommand('~/bin/skel-lsp', '/ws'), path.join(os.homedir(), 'bin/skel-lsp'));
  assert.equal(serverCommand('target/debug/skel-lsp', '/ws'), '/ws/target/debug/skel-lsp');
  assert.equal(serverCommand('target/debug/skel-lsp', undefined), 'target/debug/skel-lsp');
  assert.equal(serverCommand('skel-lsp-dev', '/ws'), 'skel-lsp-dev', 'a bare name is looked up on PATH');
});

// ---- The live preview (preview.js), against the fakes above -----------------------------

const SCRIPT = 'file:///ws/human-wave.moves';
const range = (l0, c0, l1, c1) => ({ start: { line: l0, character: c0 }, end: { line: l1, character: c1 } });
const PREVIEW = {
  uri: SCRIPT,
  version: 4,
  frames: { format: 'skel-frames', version: 1, fps: 30, joints: [], frames: [] },
  reason: null,
  statements: [
    { first: 1, count: 10, range: range(0, 0, 0, 26) },
    { first: 11, count: 5, range: range(1, 0, 1, 7) },
  ],
  joints: [null, { uri: 'file:///ws/human.skel', range: range(3, 0, 3, 6) }],
  total: 16,
  cutShort: null,
};
const PLAYER = '<!doctype html><meta http-equiv="Content-Security-Policy" content="default-src \'none\'; script-src \'unsafe-inline\'; style-src \'unsafe-inline\'"><style>a{}</style><script>1</script><script type="application/json" id="frames">{}</script>';

async function previewWorld() {
  const w = load();
  w.answers['skel/player'] = { html: PLAYER };
  w.answers['skel/preview'] = PREVIEW;
  const decorations = [];
  w.editors.push({
    document: { uri: FakeUri.parse(SCRIPT), languageId: 'skel-moves' },
    viewColumn: 1,
    setDecorations: (type, ranges) => decorations.push(ranges),
    revealRange() {},
  });
  w.decorations = decorations;
  await w.extension.activate(w.context);
  return w;
}

test('Open Preview: a webview beside the script, with the server\'s player under a strict policy', async () => {
  const w = await previewWorld();
  await w.commands.get('skel.openPreview')();
  assert.equal(w.panels.length, 1);
  const [panel] = w.panels;
  assert.equal(panel.title, 'Preview human-wave.moves');
  assert.deepEqual(panel.column, { viewColumn: -2, preserveFocus: true });
  assert.equal(panel.options.enableScripts, true);
  assert.deepEqual(panel.options.localResourceRoots, []);
  assert.deepEqual(w.requests.map((r) => r.method), ['skel/player']);
  // No 'unsafe-inline': the page's own script and style run by a nonce, nothing loads.
  const policy = panel.html.match(/content="([^"]*)"/)[1];
  const nonce = policy.match(/'nonce-([^']+)'/)[1];
  assert.equal(policy, `default-src 'none'; script-src 'nonce-${nonce}'; style-src 'nonce-${nonce}'; img-src data: blob:`);
  assert.equal((panel.html.match(new RegExp(`<script nonce="${nonce.replace(/[+/=]/g, '\\$&')}"`, 'g')) || []).length, 1);
  assert.ok(panel.html.includes(`<style nonce="${nonce}">`));
  // The same document again: the panel is shown, not made twice.
  await w.commands.get('skel.openPreview')(FakeUri.parse(SCRIPT));
  assert.equal(w.panels.length, 1);
  assert.equal(panel.revealed, 1);
});

test('the preview asks for frames when the page is ready and after each pause in typing', async () => {
  const w = await previewWorld();
  await w.commands.get('skel.openPreview')(SCRIPT);
  const [panel] = w.panels;
  panel.receive({ type: 'ready' });
  await until(() => panel.posted.length === 1, 'the frames');
  assert.deepEqual(w.requests.at(-1), { method: 'skel/preview', params: { textDocument: { uri: SCRIPT } } });
  assert.deepEqual(panel.posted[0], { type: 'frames', frames: PREVIEW.frames, title: 'human-wave.moves', notice: '' });
  // Typing: one request after the pause, not one per keystroke.
  const event = { document: { languageId: 'skel-moves' } };
  for (let i = 0; i < 5; i++) w.listeners.change.forEach((l) => l(event));
  await until(() => panel.posted.length === 2, 'the refreshed frames');
  await new Promise((r) => setTimeout(r, 300));
  assert.equal(w.requests.filter((r) => r.method === 'skel/preview').length, 2);
  // A script with errors: the picture stays, and says why.
  w.answers['skel/preview'] = { ...PREVIEW, frames: null, reason: 'the script or its figure has errors' };
  w.listeners.change.forEach((l) => l(event));
  await until(() => panel.posted.length === 3, 'the notice');
  assert.deepEqual(panel.posted[2], { type: 'notice', text: 'the script or its figure has errors: showing the last version without them' });
});

test('frame to statement, cursor to frame, joint to declaration', async () => {
  const w = await previewWorld();
  await w.commands.get('skel.openPreview')(SCRIPT);
  const [panel] = w.panels;
  panel.receive({ type: 'ready' });
  await until(() => panel.posted.length === 1, 'the frames');
  panel.receive({ type: 'frame', frame: 12 });
  assert.deepEqual(JSON.parse(JSON.stringify(w.decorations.at(-1))), [range(1, 0, 1, 7)]);
  panel.receive({ type: 'frame', frame: 0 });
  assert.deepEqual(w.decorations.at(-1), [], 'the initial pose: no statement');
  // The cursor on the first line's statement shows its first frame, however it got there: by
  // a command too (kind 3, as Go to Line moves it, which the real-VS-Code test found).
  const editor = w.editors[0];
  w.listeners.selection.forEach((l) => l({ textEditor: editor, kind: 3, selections: [{ active: { line: 0, character: 5 } }] }));
  assert.deepEqual(panel.posted.at(-1), { type: 'seek', frame: 1 });
  panel.receive({ type: 'joint', joint: 1, name: 'l_knee' });
  await until(() => w.shown.length === 1, 'the declaration');
  assert.equal(w.shown[0].uri, 'file:///ws/human.skel');
  assert.deepEqual(JSON.parse(JSON.stringify(w.shown[0].options.selection)), range(3, 0, 3, 6));
  panel.receive({ type: 'joint', joint: 0, name: 'body' });
  await until(() => w.infos.length === 1, 'the message');
  assert.match(w.infos[0], /body belongs to a bundled figure/);
});

test('a platform-specific .vsix starts the server it carries, unless skel.server.path names another', async () => {
  const bundled = path.join('/ext', 'server', 'skel-lsp');
  const w = load();
  w.context.extensionPath = '/ext';
  await w.extension.activate(w.context);
  assert.equal(w.clients[0].serverOptions.command, bundled);
  w.changeSetting('server.path', '/opt/skel-lsp');
  await until(() => w.clients.length === 2 && w.clients[1].running, 'the restart');
  assert.equal(w.clients[1].serverOptions.command, '/opt/skel-lsp');
  // A .vsix without a server (the universal one): skel-lsp from PATH.
  const plain = load({ failing: new Set([bundled]) });
  plain.context.extensionPath = '/ext';
  await plain.extension.activate(plain.context);
  assert.equal(plain.clients[0].serverOptions.command, 'skel-lsp');
});
