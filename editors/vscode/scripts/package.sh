#!/usr/bin/env bash
# Builds the extension's .vsix in editors/vscode with @vscode/vsce (a devDependency), without
# prompts: the extension has no public repository URL yet, so vsce is told not to ask for one.
#
#   bash scripts/package.sh --target linux-x64   skel-linux-x64.vsix, carrying the release
#                                                skel-lsp (built here, or $SKEL_LSP): the
#                                                whole editor setup (`npm run package`)
#   bash scripts/package.sh                      skel-<version>.vsix, with no server: skel-lsp
#                                                from PATH or skel.server.path
#
# Extra arguments go to vsce. The server is copied into server/ for vsce and removed after.
set -euo pipefail
cd "$(dirname "$0")/.."
target=
if [ "${1:-}" = "--target" ]; then
  target="${2:?--target needs a platform}"
  shift 2
fi
if [ ! -d node_modules/@vscode/vsce ]; then
  npm ci
fi
rm -rf server
if [ -z "$target" ]; then
  version=$(node -p 'require("./package.json").version')
  out="skel-${version}.vsix"
  # --no: never download vsce; the local devDependency is used.
  npx --no @vscode/vsce package --allow-missing-repository --out "$out" "$@" </dev/null
  echo "built editors/vscode/$out"
  exit 0
fi
case "$target" in
  linux-x64) ;;
  *) echo "scripts/package.sh: only linux-x64 is built here (the server is built for this machine), not $target" >&2; exit 2 ;;
esac
server="${SKEL_LSP:-}"
if [ -z "$server" ]; then
  (cd ../.. && cargo build --release --bin skel-lsp)
  server="$(cd ../.. && pwd)/${CARGO_TARGET_DIR:-target}/release/skel-lsp"
fi
trap 'rm -rf server' EXIT
mkdir server
cp "$server" server/skel-lsp
chmod 755 server/skel-lsp
out="skel-${target}.vsix"
npx --no @vscode/vsce package --allow-missing-repository --target "$target" --out "$out" "$@" </dev/null
echo "built editors/vscode/$out (with $("$server" --version 2>/dev/null || echo skel-lsp))"
