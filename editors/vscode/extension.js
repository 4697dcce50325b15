// @ts-check
// The skel extension's client: starts `skel-lsp` over stdio for skeleton (.skel),
// coordinate (.coords) and movement script (.moves) files. Plain JavaScript with JSDoc types, checked by `npm run
// typecheck` (tsc --checkJs): the file that is tested is the file that is shipped, with no
// build step between them.
'use strict';

const fs = require('fs');
const os = require('os');
const path = require('path');
const vscode = require('vscode');
const { LanguageClient, TransportKind } = require('vscode-languageclient/node');
const { Previews } = require('./preview');

/** The client's id: vscode-languageclient reads the `skel.trace.server` setting from it. */
const CLIENT_ID = 'skel';
const CLIENT_NAME = 'Skel Language Server';
const LANGUAGES = ['skel', 'skel-coords', 'skel-moves'];
const WATCHED = ['**/*.skel', '**/*.coords', '**/*.moves'];

/** @type {LanguageClient | undefined} */
let client;
/** @type {vscode.LogOutputChannel | undefined} */
let outputChannel;
/** @type {vscode.LogOutputChannel | undefined} */
let traceOutputChannel;
/** Serialises start, stop and restart, so that a restart during a start waits for it. */
let pending = Promise.resolve();

/** Where a platform-specific .vsix carries its server (scripts/package.sh --target). */
const BUNDLED_SERVER = path.join('server', process.platform === 'win32' ? 'skel-lsp.exe' : 'skel-lsp');
/** The extension's folder, once activated. */
let extensionPath = '';

/**
 * The command that starts the server: the `skel.server.path` setting; when it is empty, the
 * server inside the extension (`bundled`, a platform-specific .vsix carries one), else
 * `skel-lsp` found on PATH. `~` is the home folder; a relative path with a folder in it is
 * taken from the first workspace folder.
 * @param {string | undefined} configured
 * @param {string | undefined} workspaceFolder
 * @param {string | undefined} [bundled]
 * @returns {string}
 */
function serverCommand(configured, workspaceFolder, bundled) {
  const value = (configured || '').trim();
  if (!value) {
    return bundled || 'skel-lsp';
  }
  if (value === '~' || value.startsWith('~/')) {
    return path.join(os.homedir(), value.slice(1));
  }
  if (!path.isAbsolute(value) && value.includes('/') && workspaceFolder) {
    return path.resolve(workspaceFolder, value);
  }
  return value;
}

/**
 * The executable file a command names (a path, or a name looked up on PATH), or undefined.
 * Checked before starting so that a missing server gets one notification, ours, with the way
 * to the setting (vscode-languageclient adds its own when its start fails).
 * @param {string} command
 * @returns {string | undefined}
 */
function findExecutable(command) {
  const candidates = command.includes('/')
    ? [command]
    : (process.env.PATH || '').split(path.delimiter).filter(Boolean).map((dir) => path.join(dir, command));
  return candidates.find((file) => {
    try {
      fs.accessSync(file, fs.constants.X_OK);
      return fs.statSync(file).isFile();
    } catch {
      return false;
    }
  });
}

/** @returns {string} */
function configuredCommand() {
  const configured = vscode.workspace.getConfiguration('skel').get('server.path', '');
  const folder = vscode.workspace.workspaceFolders?.[0]?.uri.fsPath;
  const bundled = extensionPath ? path.join(extensionPath, BUNDLED_SERVER) : '';
  return serverCommand(configured, folder, bundled && findExecutable(bundled) ? bundled : undefined);
}

/**
 * @param {string} command
 * @returns {LanguageClient}
 */
function createClient(command) {
  /** @type {import('vscode-languageclient/node').ServerOptions} */
  const serverOptions = {
    command,
    args: [],
    transport: TransportKind.stdio,
  };
  /** @type {import('vscode-languageclient/node').LanguageClientOptions} */
  const clientOptions = {
    documentSelector: LANGUAGES.flatMap((language) => [
      { scheme: 'file', language },
      { scheme: 'untitled', language },
    ]),
    synchronize: {
      // The server re-reads a figure's other file (foo.coords beside foo.skel) when it
      // changes on disk, and re-checks the open scripts that move the figure.
      fileEvents: WATCHED.map((glob) => vscode.workspace.createFileSystemWatcher(glob)),
    },
    // The server's standard error and the client's log.
    outputChannel,
    // `skel.trace.server` writes here, its own channel so that its log level can be Trace
    // without flooding the log above (see traceHint).
    traceOutputChannel,
  };
  return new LanguageClient(CLIENT_ID, CLIENT_NAME, serverOptions, clientOptions);
}

/**
 * Starts a client for the configured server. A server that cannot be started is reported once,
 * with a way to the setting; the extension stays active so that a restart can try again.
 * @returns {Promise<void>}
 */
async function start() {
  const command = configuredCommand();
  if (!findExecutable(command)) {
    outputChannel?.error(`skel-lsp could not be started: ${command} is not an executable file (nor found on PATH)`);
    // Not awaited: the notification may stay open indefinitely, and restarts must not wait.
    void reportStartFailure(command);
    return;
  }
  traceHint();
  const next = createClient(command);
  client = next;
  try {
    await next.start();
  } catch (error) {
    // vscode-languageclient has shown its own notification and logged the cause.
    if (client === next) {
      client = undefined;
    }
    await next.dispose().catch(() => undefined);
    const message = error instanceof Error ? error.message : String(error);
    outputChannel?.error(`skel-lsp could not be started (${command}): ${message}`);
  }
}

/**
 * vscode-languageclient sends the trace only while the trace channel's log level is Trace,
 * whatever `skel.trace.server` says, and no API can set that level: say so in the log when
 * the setting asks for a trace that would not come.
 */
function traceHint() {
  const trace = vscode.workspace.getConfiguration('skel').get('trace.server', 'off');
  const traceLevel = vscode.LogLevel ? vscode.LogLevel.Trace : 1;
  if (trace !== 'off' && traceOutputChannel?.logLevel !== traceLevel) {
    outputChannel?.info(
      `skel.trace.server is "${trace}": the trace appears in the "${CLIENT_NAME} Trace" output ` +
        'channel once its log level is Trace (the gear icon of that channel, or Developer: Set Log Level...)',
    );
  }
}

/**
 * Tells the user that the server did not start, with a way to the setting.
 * @param {string} command
 * @returns {Promise<void>}
 */
async function reportStartFailure(command) {
  // Notifications show text as it is: no Markdown, so no backticks.
  const choice = await vscode.window.showErrorMessage(
    `Skel: the language server could not be started ("${command}" was not found). Install it ` +
      'with "cargo install --path ." in the skel repository, or set the skel.server.path setting.',
    'Open Settings',
  );
  if (choice === 'Open Settings') {
    // skel.server.path is machine-overridable: in a remote window the User tab does not show
    // it, the Remote tab does. The query goes in an object: openRemoteSettings drops a string
    // argument (it opened on an empty search), and openSettings takes either.
    const remote = vscode.env.remoteName !== undefined;
    await vscode.commands.executeCommand(
      remote ? 'workbench.action.openRemoteSettings' : 'workbench.action.openSettings',
      { query: 'skel.server.path' },
    );
  }
}

/** @returns {Promise<void>} */
async function stop() {
  const current = client;
  client = undefined;
  if (!current) {
    return;
  }
  try {
    if (current.isRunning()) {
      await current.stop();
    }
  } finally {
    await current.dispose().catch(() => undefined);
  }
}

/**
 * Runs `task` after every earlier start, stop or restart has finished.
 * @param {() => Promise<void>} task
 * @returns {Promise<void>}
 */
function serialised(task) {
  pending = pending.then(task, task);
  return pending;
}

/** Stops the server and starts it again (with the current `skel.server.path`). */
function restart() {
  return serialised(async () => {
    await stop().catch((error) => outputChannel?.warn(`skel-lsp did not stop cleanly: ${error}`));
    await start();
  });
}

/**
 * @param {vscode.ExtensionContext} context
 * @returns {Promise<void>}
 */
async function activate(context) {
  extensionPath = context.extensionPath || '';
  outputChannel = vscode.window.createOutputChannel(CLIENT_NAME, { log: true });
  traceOutputChannel = vscode.window.createOutputChannel(`${CLIENT_NAME} Trace`, { log: true });
  context.subscriptions.push(
    outputChannel,
    traceOutputChannel,
    vscode.commands.registerCommand('skel.restartServer', restart),
    ...new Previews(vscode, () => client).register(),
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration('skel.server.path')) {
        void restart();
      }
    }),
  );
  await serialised(start);
}

/** @returns {Promise<void>} */
function deactivate() {
  return serialised(stop);
}

module.exports = { activate, deactivate, serverCommand, findExecutable };
