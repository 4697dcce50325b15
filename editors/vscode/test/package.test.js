// package.json's contributions are consistent with the files they name: languages and their
// configurations, grammars and their scope names, settings, commands, activation, packaging.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const oniguruma = require('vscode-oniguruma');
const { onigLib } = require('./textmate');

const ROOT = path.join(__dirname, '..');
const pkg = JSON.parse(fs.readFileSync(path.join(ROOT, 'package.json'), 'utf8'));
const { contributes } = pkg;
const readJson = (file) => JSON.parse(fs.readFileSync(path.join(ROOT, file), 'utf8'));

/** Every value of `key` anywhere inside `value`, with its path. */
function* walk(value, key, at = '') {
  if (Array.isArray(value)) {
    for (const [i, v] of value.entries()) yield* walk(v, key, `${at}[${i}]`);
  } else if (value && typeof value === 'object') {
    for (const [k, v] of Object.entries(value)) {
      if (k === key) yield [`${at}.${k}`, v];
      yield* walk(v, key, `${at}.${k}`);
    }
  }
}

test('the languages: skel for .skel, skel-coords for .coords, skel-moves for .moves, each with a configuration', () => {
  const byId = Object.fromEntries(contributes.languages.map((l) => [l.id, l]));
  assert.deepEqual(Object.keys(byId).sort(), ['skel', 'skel-coords', 'skel-moves']);
  assert.deepEqual(byId.skel.extensions, ['.skel']);
  assert.deepEqual(byId['skel-coords'].extensions, ['.coords']);
  assert.deepEqual(byId['skel-moves'].extensions, ['.moves']);
  for (const language of contributes.languages) {
    assert.ok(language.aliases?.length, `${language.id} has no display name`);
    assert.ok(fs.existsSync(path.join(ROOT, language.configuration)), language.configuration);
    const config = readJson(language.configuration);
    assert.deepEqual(config.comments.blockComment, ['/*', '*/']);
    assert.equal(config.comments.lineComment, undefined, 'skel has no line comments');
    assert.ok(config.autoClosingPairs.some((p) => p.open === '/*' && p.close.trim() === '*/'));
  }
});

test('the skeleton language configuration: brackets, indentation on begin/end, folding', () => {
  const config = readJson(contributes.languages.find((l) => l.id === 'skel').configuration);
  assert.deepEqual(config.brackets, [['(', ')']]);
  assert.ok(config.autoClosingPairs.some((p) => p.open === '(' && p.close === ')'));
  const increase = new RegExp(config.indentationRules.increaseIndentPattern);
  const decrease = new RegExp(config.indentationRules.decreaseIndentPattern);
  for (const line of ['begin body', 'begin body /* top */', '  (l_hip l_knee begin l_ankle', '(l_thumb1']) {
    assert.ok(increase.test(line), `indent after ${JSON.stringify(line)}`);
  }
  for (const line of ['(l_balloffoot l_toe)', 'begin a b end', '/* begin */', 'beginner', 'l_knee: x 0 135;']) {
    assert.ok(!increase.test(line), `no indent after ${JSON.stringify(line)}`);
  }
  for (const line of ['end', '  end /* l_wrist */)', '  )']) {
    assert.ok(decrease.test(line), `outdent ${JSON.stringify(line)}`);
  }
  for (const line of ['  endless', '  end_effector', '  spine']) {
    assert.ok(!decrease.test(line), `no outdent of ${JSON.stringify(line)}`);
  }
  // Compounds fold by the server's folding ranges (and by indentation without it): a `begin`
  // marker would make every compound a minimap section header (`pelvis /*…`).
  const start = new RegExp(config.folding.markers.start);
  const end = new RegExp(config.folding.markers.end);
  assert.ok(!start.test('  begin spine') && !end.test('  end /* spine */'));
  assert.ok(start.test('/* #region arms */') && end.test('/* #endregion */'));
  const word = new RegExp(config.wordPattern, 'g');
  assert.deepEqual('l_elbow: x -150 0 épaule'.match(word), ['l_elbow', 'x', '-150', '0', 'épaule']);
});

test('the grammars: files exist, scope names match, every scope ends in its language', async () => {
  const languages = new Set(contributes.languages.map((l) => l.id));
  assert.equal(contributes.grammars.length, 3);
  await onigLib();
  for (const g of contributes.grammars) {
    assert.ok(languages.has(g.language), `grammar for unknown language ${g.language}`);
    assert.ok(fs.existsSync(path.join(ROOT, g.path)), g.path);
    const grammar = readJson(g.path);
    assert.equal(grammar.scopeName, g.scopeName);
    assert.equal(g.scopeName, `source.${g.language}`);
    const language = contributes.languages.find((l) => l.id === g.language);
    assert.deepEqual(grammar.fileTypes, language.extensions.map((e) => e.slice(1)));
    // Scope names: each dotted name ends in the language (source.skel's in .skel).
    for (const [where, names] of walk(grammar, 'name')) {
      if (where === '.name') continue; // the grammar's display name
      for (const scope of names.split(/\s+/)) {
        assert.ok(scope.endsWith(`.${g.language}`), `${g.path}${where}: ${scope}`);
      }
    }
    // Includes point into the repository, and every repository rule is used.
    const used = new Set();
    for (const [where, include] of walk(grammar, 'include')) {
      assert.match(include, /^#/, `${g.path}${where}`);
      assert.ok(include.slice(1) in grammar.repository, `${g.path}${where}: ${include}`);
      used.add(include.slice(1));
    }
    for (const rule of Object.keys(grammar.repository)) {
      assert.ok(used.has(rule), `${g.path}: repository rule ${rule} is never included`);
    }
    // Every regular expression compiles in Oniguruma.
    for (const key of ['match', 'begin', 'end']) {
      for (const [where, source] of walk(grammar, key)) {
        if (typeof source !== 'string') continue;
        assert.doesNotThrow(() => new oniguruma.OnigScanner([source]).dispose(), `${g.path}${where}: ${source}`);
      }
    }
  }
});

test('semantic token scopes name contributed languages and scopes the grammars use', () => {
  const used = new Set();
  for (const g of contributes.grammars) {
    for (const [, names] of walk(readJson(g.path), 'name')) names.split(/\s+/).forEach((s) => used.add(s));
  }
  used.add('variable.other.constant.joint.skel'); // rigid joints: semantic tokens only
  for (const entry of contributes.semanticTokenScopes) {
    assert.ok(contributes.languages.some((l) => l.id === entry.language), entry.language);
    for (const scopes of Object.values(entry.scopes)) {
      for (const scope of scopes) assert.ok(used.has(scope), `${entry.language}: ${scope}`);
    }
  }
});

test('the settings: skel.server.path and skel.trace.server', () => {
  const props = contributes.configuration.properties;
  assert.deepEqual(Object.keys(props).sort(), ['skel.server.path', 'skel.trace.server']);
  assert.equal(props['skel.server.path'].type, 'string');
  assert.equal(props['skel.server.path'].default, '');
  assert.match(props['skel.server.path'].markdownDescription, /PATH/);
  assert.deepEqual(props['skel.trace.server'].enum, ['off', 'messages', 'verbose']);
  assert.equal(props['skel.trace.server'].default, 'off');
  assert.equal(props['skel.trace.server'].enumDescriptions.length, 3);
});

test('the commands (restart, preview), the preview in the editor title of every language, and activation', () => {
  assert.deepEqual(contributes.commands, [
    { command: 'skel.restartServer', title: 'Restart Language Server', category: 'Skel' },
    { command: 'skel.openPreview', title: 'Open Preview', category: 'Skel', icon: '$(open-preview)' },
  ]);
  const shown = contributes.commands.map((c) => `${c.category}: ${c.title}`);
  assert.deepEqual(shown, ['Skel: Restart Language Server', 'Skel: Open Preview']);
  const title = contributes.menus['editor/title'];
  assert.equal(title.length, 1);
  assert.equal(title[0].command, 'skel.openPreview');
  assert.equal(title[0].group, 'navigation');
  for (const language of contributes.languages) {
    assert.ok(pkg.activationEvents.includes(`onLanguage:${language.id}`), language.id);
    assert.ok(title[0].when.includes(`editorLangId == ${language.id}`), `no preview button for ${language.id}`);
  }
  assert.ok(fs.existsSync(path.join(ROOT, pkg.main)), pkg.main);
  // Each command is registered by the client or the preview (extension.test.js runs them).
  const source = ['extension.js', 'preview.js'].map((f) => fs.readFileSync(path.join(ROOT, f), 'utf8')).join('\n');
  for (const c of contributes.commands) assert.ok(source.includes(`'${c.command}'`), c.command);
});

test('configuration defaults: format on save and semantic highlighting for skeletons and coordinates; a fixed indentation for all three', () => {
  for (const language of contributes.languages) {
    const defaults = contributes.configurationDefaults[`[${language.id}]`];
    assert.ok(defaults, language.id);
    // VS Code's indentation guess ("Spaces: 3" from block comments) must not re-indent.
    assert.equal(defaults['editor.detectIndentation'], false, language.id);
    assert.equal(defaults['editor.tabSize'], 2, language.id);
    assert.equal(defaults['editor.insertSpaces'], true, language.id);
    // Scripts are neither formatted (skelfmt does not format them) nor semantically coloured.
    const formatted = language.id !== 'skel-moves';
    assert.equal(defaults['editor.formatOnSave'], formatted ? true : undefined, language.id);
    assert.equal(defaults['editor.semanticHighlighting.enabled'], formatted ? true : undefined, language.id);
  }
});

test('packaging: engine, license, client library and its protocol libraries agree', () => {
  const client = readJson('node_modules/vscode-languageclient/package.json');
  const minimum = (range) => range.replace(/^[\^~>=\s]+/, '').split('.').map(Number);
  const [major, minor] = minimum(pkg.engines.vscode);
  const [cmajor, cminor] = minimum(client.engines.vscode);
  assert.ok(major > cmajor || (major === cmajor && minor >= cminor), `engines.vscode ${pkg.engines.vscode} < the client's ${client.engines.vscode}`);
  const [tmajor, tminor] = minimum(pkg.devDependencies['@types/vscode']);
  assert.ok(tmajor < major || (tmajor === major && tminor <= minor), '@types/vscode must not be newer than engines.vscode (vsce refuses)');
  assert.ok(fs.existsSync(path.join(ROOT, 'LICENSE')));
  assert.ok(fs.existsSync(path.join(ROOT, 'README.md')));
  assert.ok(fs.existsSync(path.join(ROOT, 'package-lock.json')), 'package-lock.json is committed');
  // The end-to-end test talks to the server with the libraries the client itself uses.
  assert.equal(pkg.devDependencies['vscode-languageserver-protocol'], client.dependencies['vscode-languageserver-protocol']);
  const protocol = readJson('node_modules/vscode-languageserver-protocol/package.json');
  assert.equal(protocol.version, client.dependencies['vscode-languageserver-protocol']);
  assert.equal(pkg.devDependencies['vscode-jsonrpc'], protocol.dependencies['vscode-jsonrpc']);
  const ignore = fs.readFileSync(path.join(ROOT, '.vscodeignore'), 'utf8').split('\n');
  for (const entry of ['test/**', 'scripts/**', 'jsconfig.json']) assert.ok(ignore.includes(entry), `.vscodeignore: ${entry}`);
});

test('the script language configuration: indentation and folding on repeat/together ... end', () => {
  const config = readJson(contributes.languages.find((l) => l.id === 'skel-moves').configuration);
  const increase = new RegExp(config.indentationRules.increaseIndentPattern);
  const decrease = new RegExp(config.indentationRules.decreaseIndentPattern);
  for (const line of ['repeat 3', '  together over 12', 'together', 'repeat 2 /* twice */']) {
    assert.ok(increase.test(line), `indent after ${JSON.stringify(line)}`);
  }
  for (const line of ['repeat 2; bend l_knee x 5; end', 'repeater 3', 'bend l_knee x 40', '/* repeat */', 'together_joint x 1']) {
    assert.ok(!increase.test(line), `no indent after ${JSON.stringify(line)}`);
  }
  for (const line of ['end', '  end /* wave */']) {
    assert.ok(decrease.test(line), `outdent ${JSON.stringify(line)}`);
  }
  for (const line of ['  endless x 5', '  end_effector', '  bend end_joint x 1']) {
    assert.ok(!decrease.test(line), `no outdent of ${JSON.stringify(line)}`);
  }
  const start = new RegExp(config.folding.markers.start);
  const end = new RegExp(config.folding.markers.end);
  // Blocks fold by the server's folding ranges: no markers, so no minimap section headers.
  assert.ok(!start.test('  repeat 3') && !start.test('together over 4') && !end.test('  end'));
  assert.ok(start.test('/* #region wave */') && end.test('/* #endregion */'));
});
