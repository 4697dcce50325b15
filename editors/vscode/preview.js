// @ts-check
// The live preview (docs/lsp.md, "Preview"): a webview beside a .moves, .skel or .coords file
// showing the player (the page of `skelsim play`, which the server sends: one drawing code)
// with the frames the server's `skel/preview` makes, asked again after each pause in typing.
// The two ways between picture and source: the statement that made the frame shown is
// highlighted in the script, moving the cursor onto a statement shows its first frame, and
// clicking a joint opens its declaration.
'use strict';

const path = require('path');
const crypto = require('crypto');

/** How long typing must pause before the preview asks again (the server debounces too). */
const REFRESH_MS = 150;
const LANGUAGES = ['skel', 'skel-coords', 'skel-moves'];

/**
 * @typedef {{ start: { line: number, character: number }, end: { line: number, character: number } }} LspRange
 * @typedef {{ first: number, count: number, range: LspRange }} Statement
 * @typedef {{ uri: string, range: LspRange }} LspLocation
 * @typedef {{ uri: string, version: number | null, frames: object | null, reason: string | null,
 *   statements: Statement[], joints: (LspLocation | null)[], total: number, cutShort: string | null }} PreviewResult
 */

/**
 * The player page made into a webview's: a content security policy that lets nothing load and
 * runs only the page's own script and style, by a nonce (no 'unsafe-inline').
 * @param {string} html
 * @param {string} nonce
 * @returns {string}
 */
function webviewHtml(html, nonce) {
  const policy = `default-src 'none'; script-src 'nonce-${nonce}'; style-src 'nonce-${nonce}'; img-src data: blob:`;
  return html
    .replace(/<meta http-equiv="Content-Security-Policy" content="[^"]*">/, `<meta http-equiv="Content-Security-Policy" content="${policy}">`)
    .replace(/<script>/g, `<script nonce="${nonce}">`)
    .replace(/<style>/g, `<style nonce="${nonce}">`);
}

/**
 * The statement that made a frame (statements are in frame order), or undefined.
 * @param {Statement[]} statements
 * @param {number} frame
 * @returns {Statement | undefined}
 */
function statementOfFrame(statements, frame) {
  let lo = 0;
  let hi = statements.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (statements[mid].first <= frame) lo = mid + 1;
    else hi = mid;
  }
  const s = statements[lo - 1];
  return s && frame < s.first + s.count ? s : undefined;
}

/**
 * @param {{ line: number, character: number }} a
 * @param {{ line: number, character: number }} b
 */
function before(a, b) {
  return a.line < b.line || (a.line === b.line && a.character <= b.character);
}

/**
 * The first frame of the innermost statement around a position, or undefined.
 * @param {Statement[]} statements
 * @param {{ line: number, character: number }} position
 * @returns {number | undefined}
 */
function frameOfPosition(statements, position) {
  /** @type {Statement | undefined} */
  let best;
  let bestSize = Infinity;
  for (const s of statements) {
    if (!before(s.range.start, position) || !before(position, s.range.end)) continue;
    const size = (s.range.end.line - s.range.start.line) * 1e6 + (s.range.end.character - s.range.start.character);
    if (size < bestSize) {
      best = s;
      bestSize = size;
    }
  }
  return best?.first;
}

/**
 * What the panel says above the picture for an answer.
 * @param {PreviewResult} result
 * @param {boolean} hasFrames whether the panel has frames from before
 * @returns {string}
 */
function noticeFor(result, hasFrames) {
  if (result.frames) return result.cutShort || '';
  const why = result.reason || 'nothing to show';
  return hasFrames ? `${why}: showing the last version without them` : `Nothing to show yet: ${why}.`;
}

/**
 * Opens previews and keeps them up to date. Needs the `vscode` module and a way to the
 * running language client (the extension restarts it).
 */
class Previews {
  /**
   * @param {typeof import('vscode')} vscode
   * @param {() => import('vscode-languageclient/node').LanguageClient | undefined} client
   */
  constructor(vscode, client) {
    this.vscode = vscode;
    this.client = client;
    /** @type {Map<string, Panel>} */
    this.panels = new Map();
    /** @type {ReturnType<typeof setTimeout> | undefined} */
    this.timer = undefined;
    this.highlight = vscode.window.createTextEditorDecorationType({
      backgroundColor: new vscode.ThemeColor('editor.rangeHighlightBackground'),
      borderColor: new vscode.ThemeColor('editor.findMatchHighlightBorder'),
      borderStyle: 'solid',
      borderWidth: '1px',
    });
  }

  /** @returns {import('vscode').Disposable[]} */
  register() {
    const { vscode } = this;
    return [
      this.highlight,
      vscode.commands.registerCommand('skel.openPreview', (/** @type {unknown} */ uri) => this.open(uri)),
      vscode.workspace.onDidChangeTextDocument((event) => {
        // A change to a figure changes every script that moves it: refresh them all.
        if (LANGUAGES.includes(event.document.languageId) && this.panels.size > 0) this.schedule();
      }),
      vscode.workspace.onDidSaveTextDocument(() => this.panels.size > 0 && this.schedule()),
      vscode.window.onDidChangeTextEditorSelection((event) => {
        // Every kind of move: the keyboard, the mouse, and commands such as Go to Line.
        const panel = this.panels.get(event.textEditor.document.uri.toString());
        if (panel) panel.seekTo(event.selections[0].active);
      }),
      { dispose: () => { for (const p of [...this.panels.values()]) p.dispose(); } },
    ];
  }

  /**
   * Opens (or shows) the preview of a document: the command's argument (from the editor
   * title or a code lens), else the active editor's.
   * @param {unknown} target
   */
  async open(target) {
    const { vscode } = this;
    const uri = target instanceof vscode.Uri ? target
      : typeof target === 'string' ? vscode.Uri.parse(target)
        : vscode.window.activeTextEditor?.document.uri;
    if (!uri) {
      void vscode.window.showInformationMessage('Skel: open a .moves, .skel or .coords file to preview it.');
      return;
    }
    const key = uri.toString();
    const existing = this.panels.get(key);
    if (existing) {
      existing.panel.reveal(vscode.ViewColumn.Beside, true);
      return;
    }
    const panel = new Panel(this, uri);
    this.panels.set(key, panel);
    await panel.start();
  }

  schedule() {
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = undefined;
      for (const p of this.panels.values()) void p.refresh();
    }, REFRESH_MS);
  }
}

class Panel {
  /**
   * @param {Previews} owner
   * @param {import('vscode').Uri} uri
   */
  constructor(owner, uri) {
    const { vscode } = owner;
    this.owner = owner;
    this.uri = uri;
    this.name = path.basename(uri.path);
    /** @type {Statement[]} */
    this.statements = [];
    /** @type {(LspLocation | null)[]} */
    this.joints = [];
    this.hasFrames = false;
    /** The newest request's number: an older answer arriving later is dropped. */
    this.asked = 0;
    this.ready = false;
    this.panel = vscode.window.createWebviewPanel(
      'skel.preview',
      `Preview ${this.name}`,
      { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
      { enableScripts: true, retainContextWhenHidden: true, localResourceRoots: [] },
    );
    this.panel.onDidDispose(() => {
      owner.panels.delete(uri.toString());
      this.clearHighlight();
    });
    this.panel.webview.onDidReceiveMessage((/** @type {any} */ message) => this.received(message));
  }

  async start() {
    const client = this.owner.client();
    if (!client) {
      this.panel.webview.html = '<p>The skel language server is not running: the preview needs it.</p>';
      return;
    }
    /** @type {{ html: string }} */
    const page = await client.sendRequest('skel/player');
    this.panel.webview.html = webviewHtml(page.html, crypto.randomBytes(16).toString('base64'));
  }

  async refresh() {
    const client = this.owner.client();
    if (!client || !this.ready) return;
    const asked = ++this.asked;
    /** @type {PreviewResult} */
    let result;
    try {
      result = await client.sendRequest('skel/preview', { textDocument: { uri: this.uri.toString() } });
    } catch (error) {
      void this.panel.webview.postMessage({ type: 'notice', text: `The preview failed: ${error}` });
      return;
    }
    if (asked !== this.asked) return;
    if (!result.frames) {
      void this.panel.webview.postMessage({ type: 'notice', text: noticeFor(result, this.hasFrames) });
      return;
    }
    this.statements = result.statements;
    this.joints = result.joints;
    this.hasFrames = true;
    void this.panel.webview.postMessage({ type: 'frames', frames: result.frames, title: this.name, notice: noticeFor(result, true) });
  }

  /** @param {any} message */
  received(message) {
    if (!message || typeof message !== 'object') return;
    if (message.type === 'ready') {
      this.ready = true;
      void this.refresh();
    } else if (message.type === 'frame' && typeof message.frame === 'number') {
      this.showStatement(message.frame);
    } else if (message.type === 'joint' && typeof message.joint === 'number') {
      void this.reveal(message.joint, String(message.name));
    }
  }

  /** The script's editors, where statements are highlighted and the cursor is followed. */
  editors() {
    return this.owner.vscode.window.visibleTextEditors.filter((e) => e.document.uri.toString() === this.uri.toString());
  }

  /** @param {number} frame */
  showStatement(frame) {
    const { vscode } = this.owner;
    const s = statementOfFrame(this.statements, frame);
    for (const editor of this.editors()) {
      if (!s) {
        editor.setDecorations(this.owner.highlight, []);
        continue;
      }
      const range = new vscode.Range(s.range.start.line, s.range.start.character, s.range.end.line, s.range.end.character);
      editor.setDecorations(this.owner.highlight, [range]);
      editor.revealRange(range, vscode.TextEditorRevealType.InCenterIfOutsideViewport);
    }
  }

  clearHighlight() {
    for (const editor of this.editors()) editor.setDecorations(this.owner.highlight, []);
  }

  /** @param {{ line: number, character: number }} position */
  seekTo(position) {
    const frame = frameOfPosition(this.statements, position);
    if (frame !== undefined) void this.panel.webview.postMessage({ type: 'seek', frame });
  }

  /**
   * Opens a joint's declaration beside the preview.
   * @param {number} joint
   * @param {string} name
   */
  async reveal(joint, name) {
    const { vscode } = this.owner;
    const at = this.joints[joint];
    if (!at) {
      void vscode.window.showInformationMessage(`Skel: ${name} belongs to a bundled figure, which has no file to open.`);
      return;
    }
    const range = new vscode.Range(at.range.start.line, at.range.start.character, at.range.end.line, at.range.end.character);
    const column = this.editors()[0]?.viewColumn ?? vscode.ViewColumn.One;
    await vscode.window.showTextDocument(vscode.Uri.parse(at.uri), { selection: range, viewColumn: column });
  }

  dispose() {
    this.panel.dispose();
  }
}

module.exports = { Previews, webviewHtml, statementOfFrame, frameOfPosition, noticeFor };
