// The player page (skelsim play) in a real headless Chromium: playing forward and in
// reverse moves the frame counter the right way, pausing and stepping, the keyboard, the
// four-view layout drawing the figure in every cell (read back from a screenshot), hover
// showing a joint's name and angles, orbiting, trace, and no network use.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { launch, makePlayer, playerFor, tempDir, decodePng, countColour, countBlend } from '../lib.mjs';

const BONE = [28, 48, 74]; // the segments' colour (the renderer's Style::default().bone)
const BG = [250, 250, 247]; // the background
// Bone-coloured at any opacity from 0.3 (perspective fades far segments).
const bone = (img, rect) => countBlend(img, rect, BG, BONE, 0.3);
let browser, tmp, url;

before(async () => {
  tmp = tempDir();
  url = makePlayer(tmp.dir, 'human', 'skeletons/human-kneebend.moves', 'kneebend');
  browser = await launch();
});
after(async () => {
  await browser?.close();
  tmp?.remove();
});

/** A page on the player, with every request and error it makes recorded. */
async function open(pageUrl = url) {
  const page = await browser.context.newPage();
  const requests = [], errors = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(pageUrl);
  await page.waitForFunction(() => window.__skel && window.__skel.stats().draws > 0);
  return { page, requests, errors };
}
const frame = (page) => page.$eval('#frame', (el) => Number(el.textContent));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

test('play and reverse move the frame counter the right way; pause and step', async () => {
  const { page, requests, errors } = await open();
  const info = await page.evaluate(() => window.__skel.state());
  assert.ok(info.frames > 40, `the kneebend has frames: ${info.frames}`);
  assert.equal(info.fps, 30);
  assert.equal(await frame(page), 0);
  assert.equal(await page.$eval('#last-frame', (el) => Number(el.textContent)), info.frames - 1);

  await page.click('#play');
  await sleep(600);
  const forward = await frame(page);
  assert.ok(forward >= 5, `playing forward for 0.6 s at 30 fps reaches frame ~18, got ${forward}`);
  await page.click('#pause');
  const paused = await frame(page);
  await sleep(300);
  assert.equal(await frame(page), paused, 'paused: the counter stands still');

  await page.click('#reverse');
  await sleep(300);
  const back = await frame(page);
  assert.ok(back < paused, `reverse counts down: ${paused} → ${back}`);
  await page.click('#pause');

  const here = await frame(page);
  await page.click('#step-forward');
  assert.equal(await frame(page), here + 1);
  await page.click('#step-forward');
  await page.click('#step-back');
  assert.equal(await frame(page), here + 1);
  // The slider follows, and moves the counter.
  assert.equal(await page.$eval('#scrub', (el) => Number(el.value)), here + 1);
  await page.$eval('#scrub', (el) => { el.value = '7'; el.dispatchEvent(new Event('input', { bubbles: true })); });
  assert.equal(await frame(page), 7);

  // Not looping, playing stops at the last frame.
  await page.click('#loop');
  assert.equal(await page.$eval('#loop', (el) => el.getAttribute('aria-pressed')), 'false');
  await page.selectOption('#speed', '4');
  await page.click('#play');
  await page.waitForFunction(() => !window.__skel.state().playing, null, { timeout: 5000 });
  assert.equal(await frame(page), info.frames - 1, 'stopped at the end');

  assert.deepEqual(errors, []);
  assert.deepEqual(requests.filter((u) => !u.startsWith('file://')), [], 'no network requests');
  await page.close();
});

test('keyboard: space plays and pauses, arrows step, r reverses', async () => {
  const { page, errors } = await open();
  await page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.equal(await frame(page), 2);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await frame(page), 1);
  await page.keyboard.press(' ');
  await sleep(400);
  assert.equal((await page.evaluate(() => window.__skel.state())).playing, true);
  await page.keyboard.press(' ');
  const f = await frame(page);
  assert.ok(f > 1, `space played forward: ${f}`);
  await page.keyboard.press('r');
  await sleep(250);
  const s = await page.evaluate(() => window.__skel.state());
  assert.equal(s.dir, -1);
  assert.ok(s.frame < f, `r plays in reverse: ${f} → ${s.frame}`);
  await page.keyboard.press(' ');
  // Space on a focused button toggles once, not twice (the button's own click is held back).
  await page.focus('#step-forward');
  await page.keyboard.press(' ');
  assert.equal((await page.evaluate(() => window.__skel.state())).playing, true);
  await page.keyboard.press(' ');
  assert.equal((await page.evaluate(() => window.__skel.state())).playing, false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('four views: a screenshot shows the figure in every cell', async () => {
  const { page, errors } = await open();
  await page.$eval('#scrub', (el) => { el.value = '25'; el.dispatchEvent(new Event('input', { bubbles: true })); });
  await page.selectOption('#view', 'four');
  const s = await page.evaluate(() => window.__skel.state());
  assert.deepEqual(s.cells.map((c) => c.view), ['front', 'side', 'top', 'perspective']);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const box = await page.locator('#canvas').boundingBox();
  const img = decodePng(await page.screenshot());
  const counts = s.cells.map((c) => bone(img, { x: box.x + c.x + 2, y: box.y + c.y + 2, w: c.w - 4, h: c.h - 4 }));
  // The orthographic views draw at full opacity: the exact colour is there too.
  for (let i = 0; i < 3; i++) {
    const c = s.cells[i], exact = countColour(img, { x: box.x + c.x, y: box.y + c.y, w: c.w, h: c.h }, BONE, 12);
    assert.ok(exact > 100, `${c.view}: ${exact} pixels of the bone colour itself`);
  }
  for (let i = 0; i < 4; i++) {
    assert.ok(counts[i] > 150, `the figure is drawn in the ${s.cells[i].view} view: ${counts[i]} bone-coloured pixels`);
  }
  // The background is the background: the figure is not everywhere.
  const total = s.cells.reduce((a, c) => a + c.w * c.h, 0);
  assert.ok(counts.reduce((a, b) => a + b, 0) < total * 0.2);
  // Every single view draws it too.
  for (const view of ['front', 'side', 'top', 'perspective']) {
    await page.selectOption('#view', view);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const one = decodePng(await page.screenshot());
    const n = bone(one, { x: box.x, y: box.y, w: box.width, h: box.height });
    assert.ok(n > 300, `${view}: ${n} bone-coloured pixels`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('hover shows the joint name and its angles with their axes', async () => {
  const { page, errors } = await open();
  await page.$eval('#scrub', (el) => { el.value = '30'; el.dispatchEvent(new Event('input', { bubbles: true })); });
  await page.selectOption('#view', 'front'); // the knees are apart from the front
  const at = await page.evaluate(() => window.__skel.jointScreenPosition('l_knee', 0));
  assert.ok(at && Number.isFinite(at.x) && Number.isFinite(at.y), JSON.stringify(at));
  await page.mouse.move(at.x, at.y);
  const tip = page.locator('#tooltip');
  await tip.waitFor({ state: 'visible' });
  const text = await tip.innerText();
  assert.match(text, /l_knee/);
  // The knee is a hinge about x, bent in the kneebend: "x 23.4°".
  const m = text.match(/x (-?\d+\.\d)°/);
  assert.ok(m, `the knee's angle about x: ${text}`);
  assert.ok(Math.abs(Number(m[1])) > 1, `bent at frame 30: ${text}`);
  // A joint with three axes shows all three.
  const neckAt = await page.evaluate(() => window.__skel.jointScreenPosition('l_hip', 0));
  await page.mouse.move(neckAt.x, neckAt.y);
  await page.waitForFunction(() => document.getElementById('tooltip').dataset.joint === 'l_hip');
  const neck = await tip.innerText();
  assert.ok(neck.includes('l_hip') && /x -?\d/.test(neck) && /y -?\d/.test(neck) && /z -?\d/.test(neck), neck);
  // Away from the figure: no tooltip.
  await page.mouse.move(3, (await page.locator('#canvas').boundingBox()).y + 3);
  await tip.waitFor({ state: 'hidden' });
  assert.deepEqual(errors, []);
  await page.close();
});

test('orbit and zoom turn the perspective camera; trace overlays earlier frames', async () => {
  const { page, errors } = await open();
  await page.selectOption('#view', 'perspective');
  const box = await page.locator('#canvas').boundingBox();
  const before = await page.evaluate(() => window.__skel.jointScreenPosition('l_wrist', 0));
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2 + 20, { steps: 5 });
  await page.mouse.up();
  const turned = await page.evaluate(() => window.__skel.jointScreenPosition('l_wrist', 0));
  assert.ok(Math.hypot(turned.x - before.x, turned.y - before.y) > 5, 'dragging turned the camera');
  await page.mouse.wheel(0, -400);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  const zoomed = await page.evaluate(() => window.__skel.jointScreenPosition('l_wrist', 0));
  assert.ok(Math.hypot(zoomed.x - turned.x, zoomed.y - turned.y) > 2, 'the wheel zoomed');

  // Trace: at frame 40 with trace on, many more bone-ish pixels than without.
  await page.selectOption('#view', 'side');
  await page.$eval('#scrub', (el) => { el.value = '40'; el.dispatchEvent(new Event('input', { bubbles: true })); });
  const shot = async () => {
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    // Ghosts are drawn at low opacity: count bone colour from 8 % up.
    const img = decodePng(await page.screenshot({ clip: box }));
    return countBlend(img, { x: 0, y: 0, w: img.width, h: img.height }, BG, BONE, 0.08);
  };
  const plain = await shot();
  await page.click('#trace');
  assert.equal(await page.$eval('#trace', (el) => el.getAttribute('aria-pressed')), 'true');
  const traced = await shot();
  assert.ok(traced > plain * 1.3, `trace draws earlier frames: ${plain} → ${traced} pixels`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a hostile joint name stays text', async () => {
  const frames = join(tmp.dir, 'evil.json');
  writeFileSync(frames, JSON.stringify({
    format: 'skel-frames', version: 1, fps: 30,
    joints: [
      { name: 'body', parent: null, axes: ['x', 'y', 'z'] },
      { name: 'hip', parent: 0, axes: ['x'] },
      { name: '</script><img src=x onerror=alert(1)><!--', parent: 1, axes: ['x'] },
    ],
    frames: [0, 1, 2].map((f) => ({
      positions: [[0, 1, 0], [0, 1, 0], [0.1 * f, 0, 0.2]],
      orientations: [[0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]],
      angles: [[0, 0, 0], [f], [2 * f]],
    })),
  }));
  const { page, errors, requests } = await open(playerFor(tmp.dir, frames, 'evil'));
  assert.equal((await page.evaluate(() => window.__skel.state())).joints, 3);
  assert.equal(await page.locator('img').count(), 0);
  const at = await page.evaluate(() => window.__skel.jointScreenPosition('</script><img src=x onerror=alert(1)><!--', 0));
  await page.mouse.move(at.x, at.y);
  await page.locator('#tooltip').waitFor({ state: 'visible' });
  assert.match(await page.locator('#tooltip').innerText(), /<\/script><img src=x/);
  assert.deepEqual(errors, []);
  assert.deepEqual(requests.filter((u) => !u.startsWith('file://')), []);
  await page.close();
});
