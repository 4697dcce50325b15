// Validates every glTF and GLB file that `skelsim export` writes here with the Khronos glTF
// validator (npm gltf-validator): the bundled figures in their initial pose and moved (the
// human's walk, a scripted wave, the dragon's tripod gait), as .gltf + .bin and as .glb.
// Every file must have no errors and no warnings, and no info or hint but those listed in
// EXPECTED_INFOS with the reason (none remain today; docs/interchange.md). A broken copy
// checks that the validator is really looking. Run by scripts/test-gltf.sh.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const SKELSIM = process.env.SKELSIM || join(ROOT, 'target/debug/skelsim');

// Infos and hints the validator may report, by code, with why they are expected. None are
// reported today: the validator says nothing at all about these files.
const EXPECTED_INFOS = {};

function skelsim(...args) {
  if (!existsSync(SKELSIM)) throw new Error(`no skelsim at ${SKELSIM}: run cargo build --bin skelsim (or set SKELSIM)`);
  return execFileSync(SKELSIM, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 30 });
}

const dir = mkdtempSync(join(tmpdir(), 'skel-gltf-'));
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));

async function validate(file) {
  const bytes = new Uint8Array(readFileSync(join(dir, file)));
  return validator.validateBytes(bytes, {
    uri: file,
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(readFileSync(join(dir, decodeURIComponent(uri))))),
  });
}

function check(report, file) {
  const issues = report.issues;
  const listed = issues.messages.map((m) => `${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  for (const line of listed) console.log(`${file}: ${line}`);
  assert.equal(issues.numErrors, 0, `${file} has errors:\n${listed.join('\n')}`);
  assert.equal(issues.numWarnings, 0, `${file} has warnings:\n${listed.join('\n')}`);
  for (const m of issues.messages.filter((m) => m.severity >= 2)) {
    assert.ok(m.code in EXPECTED_INFOS, `${file}: unexpected info ${m.code}: ${m.message}`);
  }
  return report.info;
}

const CASES = [
  // [name, figure, frames: null | ['walk', args...] | ['run', script]]
  ['human-rest', 'human', null],
  ['dragon-rest', 'dragon', null],
  ['hand-rest', 'hand', null],
  ['human-walk', 'human', ['walk', '--steps', '2']],
  ['human-wave', 'human', ['run', 'skeletons/human-wave.moves']],
  ['human-kneebend', 'human', ['run', 'skeletons/human-kneebend.moves']],
  ['dragon-tripod', 'dragon', ['walk', '--steps', '2']],
  // A figure with initial orientations: CMU subject 11 walking, imported from ASF/AMC.
  ['cmu-11-walk', join(dir, 'cmu', '11.skel'), ['import']],
];

// The CMU samples are in the repository (tests/data/mocap, with their terms).
const MOCAP = join(ROOT, 'tests', 'data', 'mocap');

for (const [name, figure, frames] of CASES) {
  for (const ext of ['gltf', 'glb']) {
    test(`${name}.${ext} validates with no errors and no warnings`, async () => {
      const args = ['export', figure, '-o', join(dir, `${name}.${ext}`)];
      let count = 0;
      if (frames) {
        const json = join(dir, `${name}.json`);
        if (!existsSync(json)) {
          if (frames[0] === 'walk') skelsim('walk', figure, '-o', json, ...frames.slice(1));
          else if (frames[0] === 'run') skelsim('run', figure, frames[1], '-o', json);
          else {
            skelsim('import', join(MOCAP, '11.asf'), '--motion', join(MOCAP, '11_01.amc'),
              '--scale', '0.056444', '-o', join(dir, 'cmu'));
            copyFileSync(join(dir, 'cmu', '11.frames.json'), json);
          }
        }
        count = JSON.parse(readFileSync(json, 'utf8')).frames.length;
        args.push('--frames', json);
      }
      skelsim(...args);
      const info = check(await validate(`${name}.${ext}`), `${name}.${ext}`);
      assert.equal(info.animationCount, frames ? 1 : 0);
      assert.equal(info.hasSkins, true);
      assert.ok(info.drawCallCount >= 1);
      if (frames) assert.ok(count > 1);
    });
  }
}

test('the validator rejects a copy whose positions lack the bounds the spec requires', async () => {
  skelsim('export', 'human', '-o', join(dir, 'broken.gltf'));
  const gltf = JSON.parse(readFileSync(join(dir, 'broken.gltf'), 'utf8'));
  const position = gltf.meshes[0].primitives[0].attributes.POSITION;
  delete gltf.accessors[position].min;
  writeFileSync(join(dir, 'broken.gltf'), JSON.stringify(gltf));
  const report = await validate('broken.gltf');
  assert.ok(report.issues.numErrors > 0, JSON.stringify(report.issues.messages));
});
