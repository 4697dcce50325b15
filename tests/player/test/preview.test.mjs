// The player as the editor's live preview (docs/lsp.md, "Preview"), in a real headless
// Chromium: inside a host (VS Code's webview API, acquireVsCodeApi, stood in for here as the
// webview gives it) the page is fed frames by message, again after every edit, keeping the
// frame it shows; it reports the frame it shows and the joint clicked, seeks on request,
// follows the editor's dark theme, and frames the figure so that it reads at a glance.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, skelsim, tempDir, decodePng, countBlend } from '../lib.mjs';

const BONE = [28, 48, 74], BG = [250, 250, 247];
let browser, tmp, empty, kneebend, walk;

before(async () => {
  tmp = tempDir();
  // The page as the server's skel/player gives it: no frames of its own.
  const none = join(tmp.dir, 'none.json');
  writeFileSync(none, '{"format":"skel-frames","version":1,"fps":30,"joints":[],"frames":[]}');
  skelsim('play', none, '-o', join(tmp.dir, 'preview.html'), '--open-browser', 'no');
  empty = pathToFileURL(join(tmp.dir, 'preview.html')).href;
  skelsim('run', 'human', 'skeletons/human-kneebend.moves', '-o', join(tmp.dir, 'kneebend.json'));
  skelsim('walk', 'human', '-o', join(tmp.dir, 'walk.json'));
  kneebend = JSON.parse(readFileSync(join(tmp.dir, 'kneebend.json'), 'utf8'));
  walk = JSON.parse(readFileSync(join(tmp.dir, 'walk.json'), 'utf8'));
  browser = await launch();
});
after(async () => {
  await browser?.close();
  tmp?.remove();
});

/** The page in a host: every message it posts is kept in window.__posted. */
async function hosted() {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.addInitScript(() => {
    window.__posted = [];
    window.acquireVsCodeApi = () => ({ postMessage: (m) => window.__posted.push(m) });
  });
  await page.goto(empty);
  await page.waitForFunction(() => window.__posted.some((m) => m.type === 'ready'));
  return { page, errors };
}
const send = (page, message) => page.evaluate((m) => window.postMessage(m, '*'), message);
const posted = (page, type) => page.evaluate((t) => window.__posted.filter((m) => m.type === t), type);
async function loaded(page, frames, extra = {}) {
  const before = (await posted(page, 'loaded')).length;
  await send(page, { type: 'frames', frames, ...extra });
  await page.waitForFunction((n) => window.__posted.filter((m) => m.type === 'loaded').length > n, before);
  return (await posted(page, 'loaded')).at(-1);
}
async function screenshot(page, name) {
  await page.evaluate(() => window.__skel.drawNow());
  const png = await page.screenshot();
  writeFileSync(join(process.env.SKEL_PREVIEW_SHOTS || tmp.dir, `${name}.png`), png);
  return decodePng(png);
}
async function stage(page) {
  return page.$eval('#canvas', (el) => { const r = el.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; });
}

test('frames come by message, again after an edit, and the frame shown is kept', async () => {
  const { page, errors } = await hosted();
  const first = await loaded(page, kneebend, { title: 'human-kneebend.moves' });
  assert.deepEqual([first.frames, first.joints, first.error], [kneebend.frames.length, kneebend.joints.length, null]);
  assert.equal(await page.$eval('#title', (el) => el.textContent), 'human-kneebend.moves');
  const img = await screenshot(page, 'preview-kneebend');
  assert.ok(countBlend(img, await stage(page), BG, BONE, 0.3) > 1500, 'the figure is drawn');

  await send(page, { type: 'seek', frame: 30 });
  await page.waitForFunction(() => window.__skel.state().frame === 30);
  // An edit that makes the script shorter: the frame shown stays where it can.
  const shorter = { ...kneebend, frames: kneebend.frames.slice(0, 20) };
  assert.equal((await loaded(page, shorter)).frames, 20);
  assert.equal((await page.evaluate(() => window.__skel.state())).frame, 19);
  assert.equal(await page.$eval('#last-frame', (el) => el.textContent), '19');
  await loaded(page, kneebend, { notice: 'the script has errors: this is its last version without them' });
  assert.equal((await page.evaluate(() => window.__skel.state())).frame, 19);
  assert.match(await page.$eval('#notice', (el) => el.textContent), /last version without them/);
  assert.ok(await page.$eval('#notice', (el) => el.offsetHeight > 0));

  // Something that is not frames is refused, and the page keeps what it had.
  const bad = await loaded(page, { joints: [{ name: 'a', parent: null, axes: [] }], frames: [{ positions: [] }] });
  assert.match(bad.error, /does not have every joint/);
  assert.equal((await page.evaluate(() => window.__skel.state())).frames, kneebend.frames.length);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the page says which frame it shows and which joint was clicked', async () => {
  const { page } = await hosted();
  await loaded(page, kneebend);
  await page.evaluate(() => { window.__posted.length = 0; window.__skel.setFrame(12); });
  assert.deepEqual(await posted(page, 'frame'), [{ type: 'frame', frame: 12 }]);
  await page.click('#step-forward');
  assert.deepEqual((await posted(page, 'frame')).at(-1), { type: 'frame', frame: 13 });

  const at = await page.evaluate(() => window.__skel.jointScreenPosition('l_knee', 0));
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.up();
  const clicks = await posted(page, 'joint');
  assert.equal(clicks.length, 1);
  assert.equal(clicks[0].name, 'l_knee');
  assert.equal(kneebend.joints[clicks[0].joint].name, 'l_knee');
  // A drag orbits the camera and is no click.
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.move(at.x + 60, at.y + 10, { steps: 4 });
  await page.mouse.up();
  assert.equal((await posted(page, 'joint')).length, 1);
  await page.close();
});

test("the editor's dark theme: a dark background and light bones", async () => {
  const { page } = await hosted();
  await page.evaluate(() => {
    document.documentElement.style.setProperty('--vscode-editor-background', '#1e1e1e');
    document.body.className = 'vscode-dark';
  });
  await loaded(page, kneebend);
  const img = await screenshot(page, 'preview-dark');
  const r = await stage(page);
  const o = ((Math.floor(r.y) + 5) * img.width + Math.floor(r.x) + 5) * 4;
  assert.deepEqual([...img.data.subarray(o, o + 3)], [30, 30, 30], 'the background is the theme\'s');
  assert.ok(countBlend(img, r, [30, 30, 30], [220, 230, 242], 0.3) > 1500, 'light bones on it');
  await page.close();
});

/** The figure's box on the screen, from every joint's drawn position, in CSS pixels. */
async function figureBox(page) {
  return page.evaluate((names) => {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const n of names) {
      const p = window.__skel.jointScreenPosition(n, 0);
      if (!p || !isFinite(p.x)) continue;
      x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y);
    }
    return { w: x1 - x0, h: y1 - y0, cx: (x0 + x1) / 2, cy: (y0 + y1) / 2 };
  }, walk.joints.map((j) => j.name));
}

test('a walk reads at a glance: the camera frames the figure and follows it', async () => {
  const { page } = await hosted();
  await loaded(page, walk);
  const r = await stage(page);
  const boxes = [];
  for (const f of [0, Math.floor(walk.frames.length / 2), walk.frames.length - 1]) {
    await page.evaluate((n) => window.__skel.setFrame(n), f);
    boxes.push(await figureBox(page));
    await screenshot(page, `preview-walk-${f}`);
  }
  for (const b of boxes) {
    // The figure fills most of the picture's height (it filled about a fifth before).
    assert.ok(b.h > 0.5 * r.h, `figure ${b.h.toFixed(0)} px high in ${r.h} px`);
    // And stays near the middle while it walks across the ground.
    assert.ok(Math.abs(b.cx - (r.x + r.w / 2)) < 0.25 * r.w, `centre ${b.cx} in ${r.x}..${r.x + r.w}`);
  }
  // Not following, the whole walk is framed: the figure is much smaller.
  await page.click('#follow');
  assert.equal((await page.evaluate(() => window.__skel.state())).follow, false);
  const whole = await figureBox(page);
  await screenshot(page, 'preview-walk-whole');
  assert.ok(whole.h < 0.8 * boxes[2].h, `${whole.h} against ${boxes[2].h}`);
  await page.close();
});
