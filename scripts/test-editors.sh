#!/usr/bin/env bash
# Tests the editor support in editors/: the VS Code extension (grammars, client, packaging, an
# end-to-end session with skel-lsp), the tree-sitter grammars (generated parsers up to date,
# corpus and highlight tests, the editors' query copies), the Neovim recipe (headless,
# against skel-lsp, and its tree-sitter highlighting, folds and indentation) and the Helix
# configuration. Builds skel-lsp first. Exits non-zero if anything fails; a part that cannot
# run here (no nvim and no way to install it, no hx) is skipped with a message.
#
# Usage: bash scripts/test-editors.sh        (from anywhere; needs cargo, cc, node >= 20, npm)
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
failed=()

# shellcheck source=lib/apt.sh
source scripts/lib/apt.sh

section() { printf '\n== %s\n' "$*"; }

# Copies every skeleton and coordinate file of the repository that skelfmt formats into
# folder $1, formatted: files in skelfmt's canonical layout, with their comments. Left out:
# files with a syntax error (skelfmt refuses them), regions skelfmt leaves alone
# (`skelfmt: off`) and nesting past 40 levels, which skelfmt stops indenting.
canonical_files() {
  local out=$1 n=0 file name
  while IFS= read -r file; do
    grep -q "skelfmt: off" "$file" && continue
    name=$(printf '%s' "${file#./}" | tr '/' '_')
    if target/debug/skelfmt --stdin-filepath "$file" - <"$file" >"$out/$name" 2>/dev/null &&
      [ "$(grep -c '^ \{80\}' "$out/$name")" = 0 ]; then
      n=$((n + 1))
    else
      rm -f "$out/$name"
    fi
  done < <(find . \( -name target -o -name node_modules -o -name .git \) -prune -o \
    \( -name '*.skel' -o -name '*.coords' \) -type f -print | sort)
  echo "$n files in skelfmt's canonical layout"
}

section "building skel-lsp"
if ! cargo build --bin skel-lsp; then
  echo "FAILED: cargo build --bin skel-lsp" >&2
  exit 1
fi
export SKEL_LSP="$root/target/debug/skel-lsp"

section "VS Code extension (editors/vscode)"
if (cd editors/vscode && npm ci --no-audit --no-fund && npm test); then
  echo "vscode: passed"
else
  failed+=("vscode")
fi

section "tree-sitter grammars (editors/tree-sitter)"
started=$SECONDS
if ts=$(bash editors/tree-sitter/tree-sitter-cli.sh); then
  "$ts" --version
  # The CLI's configuration and compiled parsers in a scratch folder, never the user's.
  scratch=$(mktemp -d)
  export TREE_SITTER_DIR="$scratch/config" TREE_SITTER_LIBDIR="$scratch/lib"
  for grammar in skel coords moves; do
    # The committed parser is what grammar.js generates.
    mkdir -p "$scratch/$grammar"
    cp "editors/tree-sitter/$grammar/grammar.js" "editors/tree-sitter/$grammar/tree-sitter.json" "$scratch/$grammar/"
    if (cd "$scratch/$grammar" && "$ts" generate --abi 14 >/dev/null) &&
      diff -r -x scanner.c "$scratch/$grammar/src" "editors/tree-sitter/$grammar/src" >/dev/null; then
      echo "$grammar: the committed src/ is what grammar.js generates"
    else
      echo "FAILED: editors/tree-sitter/$grammar/src is not what its grammar.js generates:" \
        "run bash editors/tree-sitter/generate.sh" >&2
      failed+=("tree-sitter generate $grammar")
    fi
    # Corpus tests, the queries' validity, highlight tests.
    if ! (cd "editors/tree-sitter/$grammar" && "$ts" test); then
      failed+=("tree-sitter test $grammar")
    fi
  done
  rm -rf "$scratch"
  unset TREE_SITTER_DIR TREE_SITTER_LIBDIR
  if ! python3 editors/tree-sitter/sync-queries.py --check; then
    failed+=("editors' tree-sitter queries")
  fi
else
  echo "FAILED: could not install tree-sitter-cli" >&2
  failed+=("tree-sitter-cli")
fi
echo "tree-sitter grammars: $((SECONDS - started)) s"

section "Neovim recipe (editors/neovim)"
if ! command -v nvim >/dev/null 2>&1; then
  apt_install neovim || true
fi
if command -v nvim >/dev/null 2>&1; then
  nvim --version | head -1
  # -u NONE: no user configuration; the test loads skel.lua itself. stdin is closed so that
  # nothing can wait for a key.
  if timeout 120 nvim --headless -u NONE -c "luafile $root/editors/neovim/test.lua" </dev/null; then
    echo "neovim: passed"
  else
    failed+=("neovim")
  fi
  # Tree-sitter in Neovim: the parsers built as a user builds them, and every file in
  # skelfmt's canonical layout (the repository's, formatted) re-indented unchanged.
  canonical=$(mktemp -d)
  if sh editors/neovim/build-parsers.sh >/dev/null && cargo build --quiet --bin skelfmt; then
    canonical_files "$canonical"
    if SKEL_CANONICAL_DIR="$canonical" timeout 300 nvim --headless -u NONE \
      -c "luafile $root/editors/neovim/test_treesitter.lua" </dev/null; then
      echo "neovim tree-sitter: passed"
    else
      failed+=("neovim tree-sitter")
    fi
  else
    failed+=("neovim tree-sitter (building the parsers or skelfmt)")
  fi
  rm -rf "$canonical"
else
  echo "SKIPPED: Neovim recipe test: nvim is not installed and cannot be installed here" \
    "(apt-get needs root); install neovim and run this script again"
fi

section "Helix configuration (editors/helix)"
if python3 editors/helix/check_languages.py; then
  echo "helix languages.toml: passed"
else
  failed+=("helix languages.toml")
fi
if command -v hx >/dev/null 2>&1; then
  config=$(mktemp -d)
  mkdir -p "$config/helix"
  cp editors/helix/languages.toml "$config/helix/languages.toml"
  for lang in skel skel-coords skel-moves; do
    health=$(XDG_CONFIG_HOME="$config" PATH="$root/target/debug:$PATH" hx --health "$lang" 2>&1)
    echo "$health"
    # The server line names skel-lsp either way; a missing binary is "not found".
    if ! grep -q "skel-lsp" <<<"$health" || grep -qi "not found" <<<"$health"; then
      failed+=("hx --health $lang")
    fi
  done
  rm -rf "$config"
else
  echo "SKIPPED: hx --health: Helix is not installed (Debian has no helix package)"
fi

section "Zed extension (editors/zed)"
if python3 editors/zed/check_extension.py; then
  echo "zed extension: passed"
else
  failed+=("zed extension")
fi

section "editor tests"
if [ ${#failed[@]} -gt 0 ]; then
  echo "FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "all editor tests passed"
