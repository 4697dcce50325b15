// Shared by the tests and the benchmark: the skelsim binary, Debian's Chromium driven by
// playwright-core (never a downloaded browser), and a small PNG reader for screenshots.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const SKELSIM = process.env.SKELSIM || join(ROOT, 'target/debug/skelsim');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** Runs skelsim with arguments; throws with its stderr on failure. */
export function skelsim(...args) {
  if (!existsSync(SKELSIM)) throw new Error(`no skelsim at ${SKELSIM}: run cargo build --bin skelsim (or set SKELSIM)`);
  return execFileSync(SKELSIM, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 30 });
}

/** A fresh temporary folder, removed by the returned function. */
export function tempDir(prefix = 'skel-player-') {
  const dir = mkdtempSync(join(tmpdir(), prefix));
  return { dir, remove: () => rmSync(dir, { recursive: true, force: true }) };
}

/** Frames of a script on a figure, then the player page for them; returns its file URL. */
export function makePlayer(dir, figure, script, name = 'player') {
  const frames = join(dir, `${name}.json`), page = join(dir, `${name}.html`);
  skelsim('run', figure, script, '-o', frames);
  skelsim('play', frames, '-o', page, '--open-browser', 'no');
  return pathToFileURL(page).href;
}

/** The player page for a frames file that is already written. */
export function playerFor(dir, frames, name = 'player') {
  const page = join(dir, `${name}.html`);
  skelsim('play', frames, '-o', page, '--open-browser', 'no');
  return pathToFileURL(page).href;
}

/** Headless Chromium with a fresh profile, no network chatter of its own. */
export async function launch() {
  const profile = tempDir('skel-chromium-');
  const context = await chromium.launchPersistentContext(profile.dir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1000, height: 760 },
    deviceScaleFactor: 1,
  });
  return {
    context,
    async close() { await context.close(); profile.remove(); },
  };
}

/** Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what Chromium's screenshots are). */
export function decodePng(buf) {
  const sig = [137, 80, 78, 71, 13, 10, 26, 10];
  for (let i = 0; i < 8; i++) if (buf[i] !== sig[i]) throw new Error('not a PNG');
  let pos = 8, width = 0, height = 0, depth = 0, colour = 0, interlace = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('latin1', pos + 4, pos + 8), data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4); depth = data[8]; colour = data[9]; interlace = data[12];
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    pos += 12 + len;
  }
  if (depth !== 8 || (colour !== 2 && colour !== 6) || interlace !== 0) {
    throw new Error(`unsupported PNG: depth ${depth}, colour type ${colour}, interlace ${interlace}`);
  }
  const bpp = colour === 6 ? 4 : 3, stride = width * bpp, raw = inflateSync(Buffer.concat(idat));
  const out = Buffer.alloc(width * height * 4), prev = Buffer.alloc(stride), line = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? line[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
      let v = src[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      line[x] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      const o = (y * width + x) * 4;
      out[o] = line[x * bpp]; out[o + 1] = line[x * bpp + 1]; out[o + 2] = line[x * bpp + 2];
      out[o + 3] = bpp === 4 ? line[x * bpp + 3] : 255;
    }
    line.copy(prev);
  }
  return { width, height, data: out };
}

/** How many pixels of a decoded image, inside a rectangle, are within `tol` of a colour. */
export function countColour(img, rect, [r, g, b], tol = 40) {
  let n = 0;
  const x0 = Math.max(0, Math.floor(rect.x)), y0 = Math.max(0, Math.floor(rect.y));
  const x1 = Math.min(img.width, Math.ceil(rect.x + rect.w)), y1 = Math.min(img.height, Math.ceil(rect.y + rect.h));
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const o = (y * img.width + x) * 4;
      if (Math.abs(img.data[o] - r) + Math.abs(img.data[o + 1] - g) + Math.abs(img.data[o + 2] - b) <= tol) n++;
    }
  }
  return n;
}

/**
 * How many pixels inside a rectangle are `fg` drawn over `bg` at an opacity of at least
 * `minAlpha` (antialiased or faded lines): on the line from bg to fg, within `tol`.
 */
export function countBlend(img, rect, bg, fg, minAlpha = 0.3, tol = 18) {
  const d = [fg[0] - bg[0], fg[1] - bg[1], fg[2] - bg[2]], dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  let n = 0;
  const x0 = Math.max(0, Math.floor(rect.x)), y0 = Math.max(0, Math.floor(rect.y));
  const x1 = Math.min(img.width, Math.ceil(rect.x + rect.w)), y1 = Math.min(img.height, Math.ceil(rect.y + rect.h));
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const o = (y * img.width + x) * 4, p = [img.data[o] - bg[0], img.data[o + 1] - bg[1], img.data[o + 2] - bg[2]];
      const t = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]) / dd;
      if (t < minAlpha || t > 1.1) continue;
      const e = Math.hypot(p[0] - t * d[0], p[1] - t * d[1], p[2] - t * d[2]);
      if (e <= tol) n++;
    }
  }
  return n;
}
