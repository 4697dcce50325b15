#!/usr/bin/env bash
# Runs every cargo-fuzz target in fuzz/ for SECONDS each (default 60), one after the other, on
# one core (docs/testing.md, "Fuzzing"). Not part of scripts/test.sh: the suite is
# deterministic; a crash found here becomes a regression test in it.
#
# Needs the nightly toolchain (installed with rustup if missing) and cargo-fuzz (used from
# PATH, else installed from crates.io under ~/.cache/skel, or $XDG_CACHE_HOME/skel, in a folder
# of its version, never replacing a cargo-fuzz of the user's). Each run starts from the
# corpus in fuzz/corpus/TARGET: the repository's fixtures (copied in as seeds at every run)
# and what earlier runs found. Crashes go to fuzz/artifacts/TARGET; the script prints each
# target's executions (libFuzzer's final stats) and the load, and exits 1 if any target
# failed.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     # targets: check fmt moves import lsp
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds="${1:-60}"
case "$seconds" in '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS] [TARGET...]" >&2; exit 2 ;; esac
shift $(($# > 0 ? 1 : 0))

# Every target with the longest input it is given (bytes; longer seeds are cut): a few
# kilobytes, where a run takes a fraction of a millisecond, except for the importer's ASF
# files with the first frames of their motion and the language server's whole sessions.
# tests/suite_rules.rs fails when a target in fuzz/fuzz_targets is missing here.
declare -A max_len=([check]=4096 [fmt]=4096 [moves]=4096 [import]=16384 [lsp]=8192)
declare -A dict=([check]=skel [fmt]=skel [moves]=moves [import]=import [lsp]=lsp)
targets=("$@")
((${#targets[@]})) || targets=(check fmt moves import lsp)
for t in "${targets[@]}"; do
  [ -n "${max_len[$t]:-}" ] || { echo "unknown target: $t" >&2; exit 2; }
done

cargo_fuzz_version=0.13.2
if ! rustup toolchain list | grep -q '^nightly'; then
  rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  cache="${XDG_CACHE_HOME:-$HOME/.cache}/skel/cargo-fuzz-$cargo_fuzz_version"
  if ! "$cache/bin/cargo-fuzz" --version 2>/dev/null | grep -qF "$cargo_fuzz_version"; then
    echo "installing cargo-fuzz $cargo_fuzz_version from crates.io into $cache (once)" >&2
    cargo +nightly install --locked --quiet cargo-fuzz --version "$cargo_fuzz_version" --root "$cache"
  fi
  export PATH="$cache/bin:$PATH"
fi

# ---- Seeds: the repository's own files, copied into each corpus (named seed-*, so a second
# run replaces them rather than adding copies). The split targets take their files joined by
# the marker of fuzz/src/lib.rs (MARKER); a leading byte is a target's choices.
marker=$'\n@@@@\n'
fixtures=(skeletons tests/fixtures crates/*/tests/fixtures)
sources() { # extension...: the repository's files of those extensions, sorted
  local args=() e
  for e in "$@"; do args+=(-o -name "*.$e"); done
  find "${fixtures[@]}" tests/data/mocap -type f \( "${args[@]:1}" \) | sort
}
seed_name() { printf '%s/seed-%s' "$1" "$(printf '%s' "${2#./}" | tr '/' '_')"; }
# The header and first ten frames of an AMC file (whole captures are too long to fuzz).
amc_head() { awk '/^11\r?$/ { exit } { print }' "$1"; }

seed_check() {
  mkdir -p "$1"
  local f c
  while IFS= read -r f; do
    c="${f%.skel}.coords"
    if [ -f "$c" ]; then
      { cat "$f"; printf '%s' "$marker"; cat "$c"; } >"$(seed_name "$1" "$f")"
    else
      cp "$f" "$(seed_name "$1" "$f")"
    fi
  done < <(sources skel)
}

seed_fmt() {
  mkdir -p "$1"
  local f s
  while IFS= read -r f; do
    case "$f" in
      *.skel) { printf '\0'; cat "$f"; } >"$(seed_name "$1" "$f")" ;;
      *.coords)
        s="${f%.coords}.skel"
        { printf '\1'; [ -f "$s" ] && cat "$s"; printf '%s' "$marker"; cat "$f"; } >"$(seed_name "$1" "$f")"
        ;;
    esac
  done < <(sources skel coords)
}

seed_moves() {
  mkdir -p "$1"
  local f
  # Scripts on the human (choice 0), and the leg with its script inside the input (choice 3).
  while IFS= read -r f; do
    { printf '\0'; cat "$f"; } >"$(seed_name "$1" "$f")"
  done < <(sources moves)
  local d=tests/fixtures/diagnostics
  { printf '\3'; cat "$d/clean-leg.skel"; printf '%s' "$marker"; cat "$d/clean-leg.coords"
    printf '%s' "$marker"; printf 'bend l_knee x 30 over 10\nframe 2\n'; } >"$1/seed-leg-in-input"
}

seed_import() {
  mkdir -p "$1"
  local f d=tests/fixtures/diagnostics
  while IFS= read -r f; do
    { printf '\0'; cat "$f"; } >"$(seed_name "$1" "$f")"
  done < <(sources bvh)
  # Every ASF with the small clean motion, every AMC with the small clean skeleton, and CMU's
  # subject 11 with its first frames.
  while IFS= read -r f; do
    { printf '\1'; cat "$f"; printf '%s' "$marker"; cat "$d/clean-small.amc"; } >"$(seed_name "$1" "$f")"
  done < <(sources asf)
  while IFS= read -r f; do
    { printf '\1'; cat "$d/clean-small.asf"; printf '%s' "$marker"
      if [ "$(basename "$f")" = 11_01.amc ]; then amc_head "$f"; else cat "$f"; fi
    } >"$(seed_name "$1" "$f")"
  done < <(sources amc)
  { printf '\1'; cat tests/data/mocap/11.asf; printf '%s' "$marker"; amc_head tests/data/mocap/11_01.amc; } \
    >"$1/seed-cmu-11"
}

# Sessions of an editor's habits on each bundled figure and script: open, hover, complete,
# navigate, rename, format, edit, close, shut down (without `exit`, so that the harness's final
# request is still answered); with the harness's handshake (choice 1) and with the session's
# own `initialize` (choice 0).
seed_lsp() {
  mkdir -p "$1"
  python3 - "$1" skeletons/*.skel skeletons/*.coords skeletons/*.moves <<'PY'
import json, os, sys
out, files = sys.argv[1], sys.argv[2:]
def frame(m):
    b = json.dumps(m).encode()
    return b"Content-Length: %d\r\n\r\n" % len(b) + b
for path in files:
    name = os.path.basename(path)
    uri = "file:///skel-fuzz/" + name
    text = open(path, encoding="utf-8").read()
    doc = {"textDocument": {"uri": uri}}
    at = lambda line, ch: dict(doc, position={"line": line, "character": ch})
    rng = {"start": {"line": 1, "character": 0}, "end": {"line": 3, "character": 4}}
    body = [
        {"method": "textDocument/didOpen", "params": {"textDocument": {
            "uri": uri, "languageId": "skel", "version": 1, "text": text}}},
        {"id": 2, "method": "textDocument/hover", "params": at(2, 3)},
        {"id": 3, "method": "textDocument/completion", "params": at(4, 1)},
        {"id": 4, "method": "textDocument/definition", "params": at(6, 5)},
        {"id": 5, "method": "textDocument/references", "params": dict(at(6, 5), context={"includeDeclaration": True})},
        {"id": 6, "method": "textDocument/rename", "params": dict(at(6, 5), newName="renamed")},
        {"id": 7, "method": "textDocument/formatting", "params": dict(doc, options={"tabSize": 2, "insertSpaces": True})},
        {"id": 8, "method": "textDocument/semanticTokens/full", "params": doc},
        {"id": 9, "method": "textDocument/codeAction", "params": dict(doc, range=rng, context={"diagnostics": []})},
        {"method": "textDocument/didChange", "params": {"textDocument": {"uri": uri, "version": 2},
            "contentChanges": [{"range": rng, "text": "( a b \u00e9 )\n"}]}},
        {"id": 10, "method": "textDocument/foldingRange", "params": doc},
        {"id": 11, "method": "workspace/symbol", "params": {"query": "kn"}},
        {"method": "textDocument/didClose", "params": doc},
        {"id": 12, "method": "shutdown"},
    ]
    init = {"id": 1, "method": "initialize", "params": {"processId": None, "rootUri": None,
            "capabilities": {"general": {"positionEncodings": ["utf-8", "utf-16"]}}}}
    for choice, session in ((0, [init, {"method": "initialized", "params": {}}] + body), (1, body)):
        data = bytes([choice]) + b"".join(frame(dict(m, jsonrpc="2.0")) for m in session)
        with open(os.path.join(out, "seed-%s-%d" % (name, choice)), "wb") as f:
            f.write(data)
PY
}
for t in "${targets[@]}"; do
  seed_"$t" "fuzz/corpus/$t"
done

# No sanitizer: the code is safe Rust, where AddressSanitizer finds nothing a panic does not,
# at half the speed. Debug assertions and overflow checks are on (cargo fuzz's default).
build=(--sanitizer none)
cargo +nightly fuzz build "${build[@]}"

failed=()
declare -A runs
for t in "${targets[@]}"; do
  printf '\n== fuzzing %s for %ss (load %s)\n' "$t" "$seconds" "$(cut -d' ' -f1-3 /proc/loadavg)"
  mkdir -p "fuzz/artifacts/$t" fuzz/logs
  log="fuzz/logs/$t.log"
  # One process (libFuzzer's default: no -jobs/-workers); standard output closed, and the
  # language server's log on standard error too (libFuzzer keeps its own, and a panic's
  # message shows when the input is run again); a hang after 30 s and 2 GB of memory are
  # crashes too.
  mask=1
  [ "$t" = lsp ] && mask=3
  set +e
  cargo +nightly fuzz run "${build[@]}" "$t" "fuzz/corpus/$t" -- \
    -max_total_time="$seconds" -max_len="${max_len[$t]}" -dict="fuzz/dicts/${dict[$t]}.dict" \
    -timeout=30 -rss_limit_mb=2048 -close_fd_mask=$mask -print_final_stats=1 \
    -artifact_prefix="$root/fuzz/artifacts/$t/" 2>&1 | tee "$log" |
    grep -E '^(#[0-9]+[[:space:]]+(INITED|DONE)|==[0-9]+==|SUMMARY|stat::|thread .* panicked|Failing input)'
  status=${PIPESTATUS[0]}
  set -e
  ((status == 0)) || failed+=("$t")
  runs[$t]="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
done

printf '\n== executions per target (%ss each; load now %s; %s)\n' "$seconds" \
  "$(cut -d' ' -f1-3 /proc/loadavg)" "$(lscpu | sed -n 's/^Model name: *//p')"
total=0
for t in "${targets[@]}"; do
  printf '%-8s %s\n' "$t" "${runs[$t]}"
  case "${runs[$t]}" in '' | *[!0-9]*) ;; *) total=$((total + runs[$t])) ;; esac
done
printf '%-8s %s\n' all "$total"
if ((${#failed[@]})); then
  printf 'FAILED: %s (inputs in fuzz/artifacts/TARGET, logs in fuzz/logs)\n' "${failed[@]}" >&2
  exit 1
fi
