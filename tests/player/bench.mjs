// Speed of the player (a measurement, not a test): a generated 10 000-joint figure moving
// for 90 frames, played in headless Chromium in each view, drawing on every animation
// frame. Reports animation frames per second, the script's time per draw, and the time per
// draw with the canvas flushed (a 1-pixel getImageData after each draw forces the
// rasterisation that otherwise happens after the script). Also the bundled human.
//
// Usage: npm run bench [-- JOINTS [FRAMES [SECONDS]]]
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { launch, makePlayer, playerFor, tempDir } from './lib.mjs';

const JOINTS = Number(process.argv[2] || 10000), FRAMES = Number(process.argv[3] || 90), SECONDS = Number(process.argv[4] || 4);

/** A branching figure of `n` joints (a reference top node, then a tree), swaying. */
function generated(n, frames) {
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) & 0x7fffffff) / 0x7fffffff);
  const joints = [{ name: 'body', parent: null, axes: ['x', 'y', 'z'] }, { name: 'root', parent: 0, axes: ['x', 'y', 'z'] }];
  const base = [[0, 0, 0], [0, 0, 0]], depth = [0, 0];
  for (let j = 2; j < n; j++) {
    // Mostly continue a recent branch, sometimes fork from anywhere: long chains and bushes.
    const p = rand() < 0.9 ? j - 1 - Math.floor(rand() * Math.min(3, j - 1)) : 1 + Math.floor(rand() * (j - 1));
    const q = base[p], a = rand() * Math.PI * 2, up = 0.3 + rand() * 0.7;
    base.push([q[0] + Math.cos(a) * 0.04, q[1] + up * 0.04, q[2] + Math.sin(a) * 0.04]);
    depth.push(depth[p] + 1);
    joints.push({ name: `j${j}`, parent: p, axes: ['x', 'z'] });
  }
  const out = [];
  for (let f = 0; f < frames; f++) {
    const t = (f / frames) * Math.PI * 2, positions = [], orientations = [], angles = [];
    for (let j = 0; j < n; j++) {
      const [x, y, z] = base[j], sway = 0.15 * Math.sin(t + y * 2) * y, turn = 0.3 * Math.sin(t);
      const c = Math.cos(turn), s = Math.sin(turn);
      positions.push([+(c * x + s * z + sway).toFixed(5), +y.toFixed(5), +(-s * x + c * z).toFixed(5)]);
      orientations.push([0, 0, 0, 1]);
      angles.push(j < 2 ? [0, 0, 0] : [+(10 * Math.sin(t + depth[j] * 0.1)).toFixed(3), 0]);
    }
    out.push({ positions, orientations, angles });
  }
  return { format: 'skel-frames', version: 1, fps: 30, joints, frames: out };
}

async function measure(browser, url, view, dots = null) {
  const page = await browser.context.newPage();
  await page.goto(url);
  await page.waitForFunction(() => window.__skel && window.__skel.stats().draws > 0, null, { timeout: 120000 });
  await page.selectOption('#view', view);
  if (dots !== null) await page.evaluate((on) => window.__skel.showJoints(on), dots);
  await page.click('#play');
  await page.evaluate(() => { window.__skel.alwaysDraw(true); window.__skel.resetStats(); });
  await new Promise((r) => setTimeout(r, SECONDS * 1000));
  const live = await page.evaluate(() => window.__skel.stats());
  await page.click('#pause');
  const flushed = await page.evaluate(() => {
    window.__skel.alwaysDraw(false);
    const ctx = document.getElementById('canvas').getContext('2d'), F = window.__skel.state().frames, n = 40;
    ctx.getImageData(0, 0, 1, 1);
    const t0 = performance.now();
    for (let i = 0; i < n; i++) { window.__skel.setFrame(i % F); window.__skel.drawNow(); ctx.getImageData(0, 0, 1, 1); }
    return (performance.now() - t0) / n;
  });
  await page.close();
  return { view: dots ? `${view}+dots` : view, rafsPerSecond: live.rafsPerSecond, drawsPerSecond: live.drawsPerSecond, msPerDraw: live.msPerDraw, maxMsPerDraw: live.maxMsPerDraw, msPerFlushedDraw: flushed, segments: live.segments };
}

const tmp = tempDir('skel-bench-');
const browser = await launch();
try {
  const big = join(tmp.dir, 'big.json');
  writeFileSync(big, JSON.stringify(generated(JOINTS, FRAMES)));
  const bigUrl = playerFor(tmp.dir, big, 'big');
  const humanUrl = makePlayer(tmp.dir, 'human', 'skeletons/human-kneebend.moves', 'human');
  const rows = [];
  for (const [label, url] of [[`${JOINTS} joints`, bigUrl], ['human (kneebend)', humanUrl]]) {
    for (const view of ['perspective', 'side', 'four']) rows.push({ figure: label, ...(await measure(browser, url, view)) });
    if (url === bigUrl) rows.push({ figure: label, ...(await measure(browser, url, 'perspective', true)) });
  }
  console.log(`player speed, headless Chromium (${process.arch}), viewport 1000×760, ${SECONDS} s of playback per row`);
  console.log('figure            view              rAF/s  draws/s  ms/draw (script)  max   ms/draw (flushed)');
  for (const r of rows) {
    console.log(`${r.figure.padEnd(17)} ${r.view.padEnd(17)} ${r.rafsPerSecond.toFixed(1).padStart(5)}  ${r.drawsPerSecond.toFixed(1).padStart(7)}  ${r.msPerDraw.toFixed(2).padStart(16)}  ${r.maxMsPerDraw.toFixed(1).padStart(4)}  ${r.msPerFlushedDraw.toFixed(2).padStart(17)}`);
  }
} finally {
  await browser.close();
  tmp.remove();
}
