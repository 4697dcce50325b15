#!/usr/bin/env sh
# Builds skel's three tree-sitter parsers for Neovim, from the committed sources in
# editors/tree-sitter, with the C compiler: parser/skel.so, parser/skel_coords.so and
# parser/skel_moves.so beside this script (or in the folder given), where Neovim looks for
# parsers when this folder is on 'runtimepath'.
#
# Usage: sh editors/neovim/build-parsers.sh [OUTPUT_FOLDER]      (needs cc; CC=... to choose)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
grammars="$here/../tree-sitter"
out=${1:-"$here/parser"}
mkdir -p "$out"
for pair in skel:skel coords:skel_coords moves:skel_moves; do
  folder=${pair%%:*}
  language=${pair#*:}
  src="$grammars/$folder/src"
  ${CC:-cc} -std=c11 -O2 -shared -fPIC -I "$src" -o "$out/$language.so" "$src/parser.c" "$src/scanner.c"
  echo "built $out/$language.so"
done
