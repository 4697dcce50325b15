#!/usr/bin/env bash
# Regenerates the three parsers (src/parser.c, grammar.json, node-types.json and the headers
# in src/tree_sitter/) from their grammar.js, and every editor's copy of the queries. Run it
# after changing a grammar.js or a query, and commit what it writes.
#
# ABI 14: the newest that Neovim 0.7's tree-sitter library (0.20.7, Debian 12's) reads; every
# later tree-sitter reads it too.
#
# Usage: bash editors/tree-sitter/generate.sh        (needs cargo the first time, and node)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
ts=$(bash "$here/tree-sitter-cli.sh")
for grammar in skel coords moves; do
  (cd "$here/$grammar" && "$ts" generate --abi 14)
  echo "generated editors/tree-sitter/$grammar/src"
done
python3 "$here/sync-queries.py"
