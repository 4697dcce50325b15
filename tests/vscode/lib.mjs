// Driving real VS Code (code-server, started by scripts/test-vscode.sh) from headless Chromium.
// Every step waits on a condition VS Code shows (a tab, a quick-pick row, the status bar's
// problem counts, a Problems row, a file's bytes on disk) with a bounded timeout and a message
// that says what did not happen; nothing sleeps to synchronise.
import { execFileSync } from 'node:child_process';
import { readFileSync, readdirSync, statSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

export const URL = process.env.SKEL_VSCODE_URL;
export const SCRATCH = process.env.SKEL_VSCODE_SCRATCH;
export const WORKSPACE = SCRATCH && join(SCRATCH, 'workspace');
export const SKELFMT = process.env.SKELFMT;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
/** Long enough for a debug skel-lsp on a loaded 2-core machine, short enough to fail clearly. */
export const TIMEOUT = 60_000;

/** `skelfmt`'s canonical layout of a text, as the CLI writes it. */
export function skelfmt(text, filepath) {
  return execFileSync(SKELFMT, ['--stdin-filepath', filepath, '-'], { input: text, encoding: 'utf8' });
}

/** Polls `probe` until it returns a truthy value, or fails with `what` and its last value. */
export async function until(what, probe, timeout = TIMEOUT) {
  const deadline = Date.now() + timeout;
  let last;
  for (;;) {
    try {
      last = await probe();
      if (last) return last;
    } catch (error) {
      last = error;
    }
    if (Date.now() > deadline) {
      throw new Error(`timed out after ${timeout / 1000} s waiting for ${what} (last: ${describe(last)})`);
    }
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
}
const describe = (value) => (value instanceof Error ? value.message : JSON.stringify(value)?.slice(0, 400));

/** A file of the workspace, as it is on disk. */
export const onDisk = (name) => readFileSync(join(WORKSPACE, name), 'utf8');
export const mtime = (name) => statSync(join(WORKSPACE, name)).mtimeMs;

/** The extension's log files (the client's and the trace channel's), newest session first. */
export function extensionLog(channel) {
  const logs = join(SCRATCH, 'data', 'logs');
  const found = [];
  const walk = (dir) => {
    for (const entry of readdirSync(dir, { withFileTypes: true })) {
      const path = join(dir, entry.name);
      if (entry.isDirectory()) walk(path);
      else if (entry.name.endsWith(`${channel}.log`)) found.push(path);
    }
  };
  if (existsSync(logs)) walk(logs);
  return found.map((path) => readFileSync(path, 'utf8')).join('\n');
}

/** Headless Chromium on the workbench, with the workspace open and the explorer shown. */
export async function openWorkbench() {
  await until('code-server to answer /healthz', async () => (await fetch(`${URL}/healthz`)).ok);
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(`${URL}/?folder=${encodeURIComponent(WORKSPACE)}`);
  await page.locator('.monaco-workbench').waitFor({ timeout: TIMEOUT });
  await page.locator('.explorer-folders-view').waitFor({ timeout: TIMEOUT });
  return { browser, page, errors };
}

/** Runs a command by its label from the command palette. */
export async function command(page, label) {
  await page.keyboard.press('Escape');
  await page.keyboard.press('F1');
  const input = page.locator('.quick-input-widget input');
  await input.waitFor({ timeout: TIMEOUT });
  await input.fill(`>${label}`);
  await pick(page, label);
}

/** Chooses the quick-pick row whose label is `label` (exactly). */
export async function pick(page, label) {
  const row = page.locator('.quick-input-list .monaco-list-row', {
    has: page.locator('.label-name', { hasText: new RegExp(`^${escape(label)}$`) }),
  }).first();
  await row.waitFor({ timeout: TIMEOUT }).catch(() => {
    throw new Error(`no quick-pick row "${label}"`);
  });
  await row.click();
}
const escape = (text) => text.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');

/** Opens a workspace file with Quick Open and waits for its editor to have focus. */
export async function openFile(page, name) {
  await page.keyboard.press('Escape');
  await page.keyboard.press('Control+P');
  const input = page.locator('.quick-input-widget input');
  await input.waitFor({ timeout: TIMEOUT });
  await input.fill(name);
  await pick(page, name);
  await page.locator(`.tab.active[data-resource-name="${name}"]`).waitFor({ timeout: TIMEOUT });
  await page.locator('.editor-group-container.active .monaco-editor.focused').waitFor({ timeout: TIMEOUT });
}

/** Puts the cursor at a 1-based line and column with Go to Line. */
export async function goTo(page, line, column) {
  await page.keyboard.press('Control+G');
  const input = page.locator('.quick-input-widget input');
  await input.waitFor({ timeout: TIMEOUT });
  await input.fill(`:${line}:${column}`);
  await page.keyboard.press('Enter');
  await until(`the cursor at ${line}:${column}`, async () =>
    (await statusText(page, 'status.editor.selection')).includes(`Ln ${line}, Col ${column}`));
}

/** The 1-based line and column of the `nth` whole-word occurrence of `word` in `text`. */
export function position(text, word, nth = 0) {
  const re = new RegExp(`(?<![A-Za-z0-9_])${escape(word)}(?![A-Za-z0-9_])`, 'g');
  let match;
  for (let i = 0; (match = re.exec(text)); i++) {
    if (i === nth) {
      const before = text.slice(0, match.index).split('\n');
      return { line: before.length, column: before[before.length - 1].length + 1 };
    }
  }
  throw new Error(`"${word}" occurs fewer than ${nth + 1} times`);
}

/**
 * The text of a status bar entry, by its id (`status.editor.selection`,
 * `status.editor.indentation`), as shown, or its label for screen readers.
 */
export async function statusText(page, id, attribute = undefined) {
  const entry = page.locator(`[id="${id}"]`).first();
  if ((await entry.count()) === 0) return '';
  return attribute ? (await entry.getAttribute(attribute)) || '' : entry.innerText();
}

/** The status bar's error and warning counts (its label reads "Errors: 1, Warnings: 0"). */
export async function problemCounts(page) {
  const label = await statusText(page, 'status.problems', 'aria-label');
  const count = (kind) => Number((label.match(new RegExp(`${kind}: (\\d+)`)) || [0, 0])[1]);
  return { errors: count('Errors'), warnings: count('Warnings'), label };
}

/** The Problems panel's rows, as text (message, source and code, position). */
export async function problemRows(page) {
  return page.locator('.markers-panel .monaco-list-row').evaluateAll((rows) =>
    rows.map((row) => row.innerText.replace(/\s+/g, ' ')));
}

/** Whether an editor tab has unsaved changes. */
export const isDirty = async (page, name) =>
  (await page.locator(`.tab.dirty[data-resource-name="${name}"]`).count()) > 0;
