#!/usr/bin/env bash
# Prints the path of the pinned tree-sitter CLI, installing it first if it is not there.
#
# The CLI comes from crates.io (`cargo install --locked tree-sitter-cli`), built from source:
# npm's `tree-sitter-cli` package is only a downloader, whose install script fetches a binary
# from GitHub releases, which this project does not download from. It is installed under
# ~/.cache/skel (or $XDG_CACHE_HOME/skel), in a folder of its version, so it never replaces a
# tree-sitter of the user's own and a second run finds it at once.
#
# Usage: ts=$(bash editors/tree-sitter/tree-sitter-cli.sh)
set -euo pipefail
version=0.27.1
root="${XDG_CACHE_HOME:-$HOME/.cache}/skel/tree-sitter-cli-$version"
cli="$root/bin/tree-sitter"
if ! "$cli" --version 2>/dev/null | grep -qF "tree-sitter $version"; then
  echo "installing tree-sitter-cli $version from crates.io into $root (a few minutes, once)" >&2
  cargo install --locked --quiet tree-sitter-cli --version "$version" --root "$root" >&2
fi
echo "$cli"
