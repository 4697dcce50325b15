#!/usr/bin/env bash
# Tests the VS Code extension in real VS Code: code-server (VS Code 1.139 for the browser, from
# npm), with the linux-x64 .vsix installed, carrying the debug skel-lsp that the rest of the
# suite builds (no skel.server.path: the one-step install), driven from Debian's headless
# Chromium by playwright-core (tests/vscode). It covers activation, a diagnostic with its code
# in Problems, hover, Format Document, saving an untouched canonical file, rename across .skel
# and .coords, a script's diagnostics, the live preview, E0015's squiggle and quick fix, the
# trace channel and the one notification for a missing server
# (tests/vscode/test/vscode.test.mjs says how each is checked).
#
# Installs what it needs: Debian's chromium, libkrb5-dev, make, g++ and python3 (as root with
# apt-get), and code-server with the Node 24 it needs, from npm, cached under ~/.cache/skel
# (tests/vscode/install-code-server.sh: minutes and 1.4 GB the first time). Exits non-zero if
# anything fails, after printing the extension's and the server's logs.
#
# Usage: bash scripts/test-vscode.sh       (from anywhere; needs cargo, node >= 20, npm)
#        SKEL_LSP=/path/to/skel-lsp bash scripts/test-vscode.sh
#        SKEL_VSCODE_KEEP=1 ...            keeps the scratch folder (workspace, logs, screenshots)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

# shellcheck source=lib/apt.sh
source scripts/lib/apt.sh

printf '\n== building skel-lsp and skelfmt\n'
# The debug builds, which the rest of the suite uses too: no second (release) build.
cargo build --bin skel-lsp --bin skelfmt
target="${CARGO_TARGET_DIR:-$root/target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac
export SKEL_LSP="${SKEL_LSP:-$target/debug/skel-lsp}" SKELFMT="$target/debug/skelfmt"

printf '\n== Debian packages, code-server\n'
started=$SECONDS
if ! apt_install chromium libkrb5-dev make g++ python3; then
  echo "FAILED: the VS Code end-to-end tests need those packages" >&2
  exit 1
fi
export CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
cs_root=$(bash tests/vscode/install-code-server.sh)
node24="$cs_root/node/bin/node"
# code-server writes a default configuration file where this says, not in ~/.config.
export CODE_SERVER_CONFIG="$cs_root/config.yaml"
code_server_js="$cs_root/cs/node_modules/code-server/out/node/entry.js"
"$node24" "$code_server_js" --version | head -1
echo "code-server ready: $((SECONDS - started)) s"

printf '\n== the extension (.vsix) and the workspace\n'
scratch=$(mktemp -d "${TMPDIR:-/tmp}/skel-vscode-XXXXXX")
server_pid=
stop_code_server() {
  # code-server runs in a process group of its own (setsid): its extension hosts and the
  # language servers they started go with it.
  if [ -n "$server_pid" ]; then
    kill -- "-$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
    server_pid=
  fi
}
finish() {
  local status=$?
  stop_code_server
  if [ "$status" != 0 ]; then
    echo "FAILED: the VS Code end-to-end tests; the logs:" >&2
    find "$scratch/data/logs" -path '*exthost*' -name '*.log' 2>/dev/null | sort | while IFS= read -r log; do
      printf '\n--- %s\n' "${log#"$scratch/"}" >&2
      tail -n 200 "$log" >&2
    done
    printf '\n--- code-server\n' >&2
    tail -n 50 "$scratch/code-server.log" >&2 2>/dev/null || true
  fi
  if [ "$status" = 0 ] && [ -z "${SKEL_VSCODE_KEEP:-}" ]; then
    rm -rf "$scratch"
  else
    echo "scratch folder kept: $scratch (screenshots in $scratch/screenshots)" >&2
  fi
  exit "$status"
}
trap finish EXIT
trap 'exit 130' INT TERM

# The one-step install a user gets: the linux-x64 .vsix carrying the server (here the debug
# build, in place of the release one `npm run package` builds), and no skel.server.path.
(cd editors/vscode && npm ci --no-audit --no-fund >/dev/null &&
  SKEL_LSP="$SKEL_LSP" bash scripts/package.sh --target linux-x64 --out "$scratch/skel.vsix" >/dev/null)
"$node24" "$code_server_js" --user-data-dir "$scratch/data" --extensions-dir "$scratch/extensions" \
  --install-extension "$scratch/skel.vsix"

# The workspace: the bundled human (canonical files, and a script that moves it) and the
# fixtures in tests/vscode/workspace. The user settings: a trace, and nothing that
# VS Code for the web does unlike the desktop (it saves after a delay by default).
mkdir -p "$scratch/workspace" "$scratch/data/User" "$scratch/screenshots"
cp skeletons/human.skel skeletons/human.coords skeletons/human-kneebend.moves tests/vscode/workspace/* \
  "$scratch/workspace/"
cat >"$scratch/data/User/settings.json" <<JSON
{
  "skel.trace.server": "messages",
  "security.workspace.trust.enabled": false,
  "workbench.startupEditor": "none",
  "workbench.tips.enabled": false,
  "telemetry.telemetryLevel": "off",
  "update.mode": "none",
  "files.autoSave": "off",
  "extensions.autoUpdate": false,
  "extensions.autoCheckUpdates": false
}
JSON

printf '\n== VS Code end-to-end tests (tests/vscode)\n'
(cd tests/vscode && npm ci --no-audit --no-fund >/dev/null)
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
setsid "$node24" "$code_server_js" --bind-addr "127.0.0.1:$port" --auth none \
  --user-data-dir "$scratch/data" --extensions-dir "$scratch/extensions" \
  --disable-telemetry --disable-update-check --disable-workspace-trust \
  --reconnection-grace-time 30 "$scratch/workspace" >"$scratch/code-server.log" 2>&1 &
server_pid=$!
export SKEL_VSCODE_URL="http://127.0.0.1:$port" SKEL_VSCODE_SCRATCH="$scratch"
started=$SECONDS
(cd tests/vscode && npm test)
echo "VS Code end-to-end tests: $((SECONDS - started)) s"
