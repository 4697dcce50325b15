// The skel extension in real VS Code (code-server 4.139 = VS Code 1.139), installed from its
// .vsix, with the real skel-lsp: what a user does, checked where the user sees it (the status
// bar, the Problems panel, the hover, the notifications) and on disk (the bytes of the saved
// files, against what the skelfmt CLI writes). Run by scripts/test-vscode.sh, which starts
// code-server and stops it; the tests run in order in one window.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import {
  SCRATCH, WORKSPACE, TIMEOUT, until, onDisk, mtime, extensionLog, openWorkbench, command, pick,
  openFile, goTo, position, statusText, problemCounts, problemRows, isDirty, skelfmt,
} from '../lib.mjs';

const ROOT = join(import.meta.dirname ?? new URL('.', import.meta.url).pathname, '..', '..', '..');
const HUMAN = readFileSync(join(ROOT, 'skeletons', 'human.skel'), 'utf8');
const HUMAN_COORDS = readFileSync(join(ROOT, 'skeletons', 'human.coords'), 'utf8');
const CLIENT_LOG = 'Skel Language Server';
const TRACE_LOG = 'Skel Language Server Trace';
let vscode;

/** A test that leaves a screenshot in the scratch folder when it fails. */
function step(name, body) {
  test(name, async () => {
    try {
      await body(vscode.page);
    } catch (error) {
      const file = join(SCRATCH, 'screenshots', `${name.replace(/[^A-Za-z0-9]+/g, '-')}.png`);
      await vscode.page.screenshot({ path: file }).catch(() => undefined);
      throw error;
    }
  });
}

/** Waits for a Problems row that matches every pattern, and returns it. */
async function problemRow(page, ...patterns) {
  await command(page, 'View: Focus Problems (Errors, Warnings, Infos)');
  return until(`a Problems row matching ${patterns.join(' and ')}`, async () =>
    (await problemRows(page)).find((row) => patterns.every((p) => p.test(row))));
}

/** Saves the active editor and waits for the file on disk to be written. */
async function saveAndWait(page, name, how = () => page.keyboard.press('Control+S')) {
  const before = mtime(name);
  await how();
  // VS Code writes in place (truncate, then write): wait for the save to finish (the tab is
  // clean) and for the file to stay as it is for a moment before reading it.
  await until(`${name} to be written on disk`, async () => mtime(name) !== before && !(await isDirty(page, name)));
  let last = '';
  await until(`${name} to stay as it is on disk`, async () => {
    const now = `${mtime(name)} ${onDisk(name).length}`;
    const stable = now === last;
    last = now;
    if (!stable) await new Promise((resolve) => setTimeout(resolve, 250));
    return stable;
  });
}

before(async () => {
  vscode = await openWorkbench();
});
after(async () => {
  await vscode?.browser.close();
});

step('the extension activates on a .skel file; at log level Trace, skel.trace.server traces', async (page) => {
  await openFile(page, 'human.skel');
  await until('the language mode "Skel"', async () => (await statusText(page, 'status.editor.mode')).includes('Skel'));
  // skel.trace.server is "messages" in the user settings: the trace channel's log level is not
  // Trace yet, so the client's log says where the trace will appear (issue 14 item 9).
  await until('the trace hint in the client log', () =>
    /skel\.trace\.server is "messages".*log level is Trace/.test(extensionLog(CLIENT_LOG)));
  // What the hint says to do (here for every log, the first choice of VS Code 1.139's
  // command), then a restart: the trace shows the server's handshake.
  await command(page, 'Developer: Set Log Level...');
  await pick(page, 'Trace');
  await command(page, 'Skel: Restart Language Server');
  await until('the trace of the initialize request and its answer', () =>
    /Sending request 'initialize[\s\S]*Received response 'initialize/.test(extensionLog(TRACE_LOG)));
  // The extension's language defaults: no indentation guess ("Spaces: 3" from the comments).
  await until('"Spaces: 2" in the status bar', async () =>
    /Spaces: 2/.test(await statusText(page, 'status.editor.indentation')));
});

step('Format Document (Ctrl+Shift+I) writes skelfmt\'s layout', async (page) => {
  const name = 'untidy.skel';
  const text = onDisk(name);
  assert.notEqual(skelfmt(text, name), text, 'the fixture must need formatting');
  await openFile(page, name);
  // For some seconds after the client starts, VS Code 1.139 sends no formatting request for
  // Format Document (nor on save): pressing the key again until the editor is modified is
  // also what gets the later tests a formatter that answers (docs/testing.md).
  await until(`${name} to be modified by Format Document`, async () => {
    await page.keyboard.press('Control+Shift+I');
    return until('the edit', () => isDirty(page, name), 3000).catch(() => false);
  });
  // Saved without format-on-save: what is written is Format Document's work alone.
  await saveAndWait(page, name, () => command(page, 'File: Save without Formatting'));
  assert.equal(onDisk(name), skelfmt(text, name));
});

/** How many formatting requests the trace shows (the trace is on from the first test). */
const formattings = () => (extensionLog(TRACE_LOG).match(/Sending request 'textDocument\/formatting/g) || []).length;

/**
 * Makes the active editor dirty with its text unchanged (a space typed and deleted on the line
 * of `body`: an edit, not an undo, so VS Code keeps the file modified), then saves it, until
 * the save formats it: for a while after a file is opened or the client restarts, VS Code 1.139
 * saves without asking the formatter (docs/testing.md). Every save is checked by the caller's
 * `check`, so each one, formatted or not, must leave the canonical file as it was.
 */
async function touchAndSave(page, name, check) {
  let broken;
  await until(`a save of ${name} that asks skel-lsp to format it`, async () => {
    const at = position(onDisk(name), 'body');
    await goTo(page, at.line, at.column);
    await page.keyboard.type(' ');
    await page.keyboard.press('Backspace');
    await until(`${name} to be modified`, () => isDirty(page, name));
    const asked = formattings();
    await saveAndWait(page, name);
    try {
      check();
    } catch (error) {
      broken = error; // ends the wait, and the test
      return true;
    }
    return until('the formatting request in the trace', () => formattings() > asked, 3000).catch(() => false);
  });
  if (broken) throw broken;
}

step('saving a canonical human.skel changes nothing on disk, whatever the editor indents with', async (page) => {
  await openFile(page, 'human.skel');
  // Untouched: VS Code 1.139 writes the file and runs no save participant (no formatting).
  await saveAndWait(page, 'human.skel');
  assert.equal(onDisk('human.skel'), HUMAN, 'saving the untouched human.skel changed it');
  // Modified and modified back: format-on-save asks the server, with the editor's tabSize 2.
  await touchAndSave(page, 'human.skel', () =>
    assert.equal(onDisk('human.skel'), HUMAN, 'format-on-save changed the canonical human.skel'));
  // VS Code's old guess for this file, "Spaces: 3", sent as the formatting request's tabSize:
  // the server formats with skelfmt's options, never the editor's (issue 14 item 8).
  await command(page, 'Indent Using Spaces');
  await pick(page, '3');
  await until('"Spaces: 3" in the status bar', async () =>
    /Spaces: 3/.test(await statusText(page, 'status.editor.indentation')));
  await touchAndSave(page, 'human.skel', () =>
    assert.equal(onDisk('human.skel'), HUMAN, 'format-on-save with tabSize 3 re-indented the canonical human.skel'));
});

step('a diagnostic shows in Problems with its code; E0015 covers the last token and its quick fix inserts ;', async (page) => {
  const name = 'semicolon.skel';
  const text = onDisk(name);
  await openFile(page, name);
  await until('one error in the status bar', async () => (await problemCounts(page)).errors === 1);
  const at = position(text, '150');
  const row = await problemRow(page, /E0015/, /not ended by `?;/, new RegExp(`${at.line}.*${at.column}`));
  assert.match(row, /skel/, `the row names its source: ${row}`);
  // The squiggle covers `150`, the declaration's last token, not a zero-width spot after it.
  await openFile(page, name);
  await goTo(page, at.line, at.column);
  const squiggle = await until('the error squiggle', async () => {
    const boxes = await page.locator('.editor-group-container.active .squiggly-error').evaluateAll((els) =>
      els.map((el) => el.getBoundingClientRect().width));
    return boxes.length > 0 && boxes;
  });
  const charWidth = await page.locator('.editor-group-container.active .view-line').first().evaluate((line) => {
    const span = line.querySelector('span span');
    return span.getBoundingClientRect().width / span.textContent.length;
  });
  const chars = Math.max(...squiggle) / charWidth;
  assert.ok(chars > 2.5 && chars < 3.5, `the squiggle spans ${chars.toFixed(1)} characters, not the 3 of "150"`);
  await page.keyboard.press('Control+.');
  const fix = page.locator('.action-widget .monaco-list-row', { hasText: 'Insert `;`' });
  await fix.waitFor({ timeout: TIMEOUT }).catch(() => {
    throw new Error('no "Insert `;`" quick fix on the E0015 squiggle');
  });
  await fix.click();
  await until('no problems in the status bar', async () => (await problemCounts(page)).errors === 0);
  await saveAndWait(page, name);
  const fixed = text.replace('elbow: x 0 150\n', 'elbow: x 0 150;\n');
  assert.equal(onDisk(name), skelfmt(fixed, name), 'the saved file is the fixed text in skelfmt\'s layout');
});

step('hover on a joint shows its axes, ranges and parent', async (page) => {
  await openFile(page, 'human.skel');
  const at = position(HUMAN, 'l_knee', 1); // in the description part
  await goTo(page, at.line, at.column + 2);
  await command(page, 'Show or Focus Hover');
  const hover = await until('the hover', async () => {
    const texts = await page.locator('.monaco-hover:visible .hover-contents').allInnerTexts();
    return texts.find((t) => /l_knee/.test(t));
  });
  assert.match(hover, /articulated joint, 1 degree of freedom/);
  assert.match(hover, /x: 0° to 135°/);
  assert.match(hover, /attached to l_hip/);
  await page.keyboard.press('Escape');
});

step('a .moves script gets diagnostics as it is typed', async (page) => {
  const name = 'human-kneebend.moves';
  await openFile(page, name);
  const before = await problemCounts(page);
  await page.keyboard.press('Control+End');
  await page.keyboard.type('\nbend l_nowhere x 10\n');
  await until('one more error in the status bar', async () => (await problemCounts(page)).errors === before.errors + 1);
  const row = await problemRow(page, /E0402/, /l_nowhere/);
  assert.match(row, /skel/);
  await openFile(page, name);
  await command(page, 'File: Revert File');
  await until('the error to go with the revert', async () => (await problemCounts(page)).errors === before.errors);
});

/** The preview's webview frame: the one with the player's page and its frames in it. */
async function previewFrame(page) {
  return until('the preview drawing its frames', async () => {
    for (const frame of page.frames()) {
      const frames = await frame.evaluate(() => window.__skel?.state().frames).catch(() => undefined);
      if (frames > 1) return frame;
    }
    return false;
  });
}

/** Pixels of the preview's canvas that are not its background. */
const drawn = (frame) => frame.evaluate(() => {
  const canvas = document.getElementById('canvas');
  const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
  let n = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - data[0]) + Math.abs(data[i + 1] - data[1]) + Math.abs(data[i + 2] - data[2]) > 60) n++;
  }
  return n;
});

step('the preview shows the script moving, follows the cursor and updates as it is typed', async (page) => {
  const name = 'human-kneebend.moves';
  const text = onDisk(name);
  await openFile(page, name);
  await command(page, 'Skel: Open Preview');
  const frame = await previewFrame(page);
  const state = () => frame.evaluate(() => window.__skel.state());
  // The kneebend: 1 + 10 + 30 + 15 + 30 frames, drawn.
  assert.equal((await state()).frames, 86);
  await frame.evaluate(() => window.__skel.drawNow());
  assert.ok((await drawn(frame)) > 1500, 'the figure is drawn in the webview');
  await page.screenshot({ path: join(SCRATCH, 'screenshots', 'preview.png') });
  // The cursor on the third statement (`frame 15`, frames 41-55) shows its first frame.
  await openFile(page, name);
  const at = position(text, 'frame', 1);
  await goTo(page, at.line, at.column + 1);
  await until('the preview at frame 41', async () => (await state()).frame === 41);
  // Typing a statement at the end: the preview gets its frames.
  await page.keyboard.press('Control+End');
  await page.keyboard.type('\nframe 30\n');
  await until('the preview with 30 more frames', async () => (await state()).frames === 116);
  await command(page, 'File: Revert File');
  await until('the preview back to 86 frames', async () => (await state()).frames === 86);
});

step('rename of a joint edits the .skel and its .coords, and both are saved', async (page) => {
  const old = 'l_knee', renamed = 'l_knee_joint';
  const whole = (text) => text.replace(new RegExp(`(?<![A-Za-z0-9_])${old}(?![A-Za-z0-9_])`, 'g'), renamed);
  await openFile(page, 'human.skel');
  const at = position(HUMAN, old);
  await goTo(page, at.line, at.column);
  await page.keyboard.press('F2');
  const input = page.locator('.rename-box input');
  await input.waitFor({ timeout: TIMEOUT });
  await input.fill(renamed);
  await page.keyboard.press('Enter');
  await until('human.skel to be modified by the rename', () => isDirty(page, 'human.skel'));
  await command(page, 'File: Save All Files');
  // The rename's edits, and the same laid out by skelfmt: format-on-save runs on a save unless
  // VS Code 1.139 skips its formatting request, which it sometimes does right after a file is
  // opened (docs/testing.md). Either is the rename done right; anything else is damage.
  const renamedSkel = whole(HUMAN), renamedCoords = whole(HUMAN_COORDS);
  const skel = [renamedSkel, skelfmt(renamedSkel, 'human.skel')];
  const coords = [renamedCoords, skelfmt(renamedCoords, 'human.coords')];
  assert.notEqual(renamedCoords, HUMAN_COORDS);
  const saved = () => skel.includes(onDisk('human.skel')) && coords.includes(onDisk('human.coords'));
  // Both files written (in place, so a read can catch one half-written: wait for the whole).
  await until('the renamed joint in both files on disk', saved).catch(() => undefined);
  assert.ok(skel.includes(onDisk('human.skel')), `human.skel on disk:\n${onDisk('human.skel')}`);
  assert.ok(coords.includes(onDisk('human.coords')), `human.coords on disk:\n${onDisk('human.coords')}`);
});

step('a missing server gets one notification, which opens the setting', async (page) => {
  // A workspace setting naming no file: the extension restarts the server and cannot.
  mkdirSync(join(WORKSPACE, '.vscode'), { recursive: true });
  writeFileSync(join(WORKSPACE, '.vscode', 'settings.json'), '{ "skel.server.path": "/nonexistent/skel-lsp" }\n');
  await until('the failure in the client log', () =>
    /could not be started: \/nonexistent\/skel-lsp/.test(extensionLog(CLIENT_LOG)));
  const toasts = page.locator('.notification-toast');
  await until('a notification', async () => (await toasts.count()) > 0);
  const texts = await toasts.allInnerTexts();
  assert.equal(texts.length, 1, `one notification, not ${texts.length}: ${JSON.stringify(texts)}`);
  assert.match(texts[0], /language server could not be started/);
  assert.ok(!texts[0].includes('`'), `no literal backticks: ${texts[0]}`);
  await toasts.locator('a.monaco-button, .monaco-button', { hasText: 'Open Settings' }).first().click();
  await until('the settings editor on skel.server.path', async () =>
    (await page.locator('.settings-editor .setting-item-contents:visible', { hasText: 'Server: Path' }).count()) > 0);
});
