#!/usr/bin/env bash
# Long randomised runs of every property test in the workspace (docs/testing.md), for
# SECONDS (default 600): round after round, each from a new random seed with many more cases
# than the suite's. Not part of scripts/test.sh: the suite runs the same cases from a fixed
# seed every time (skel_testkit::property_config), so it cannot fail by chance.
#
# A failure is shrunk and persisted by proptest to the test's `*.proptest-regressions` file
# beside it; commit that file (and fix the bug): every later run replays it first. The seed
# of each failing round is printed, and the script exits 1.
#
#   bash scripts/soak.sh [SECONDS]     # SOAK_CASES=N sets the cases per test (default 4096)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
cases="${SOAK_CASES:-4096}"
case "$seconds" in '' | *[!0-9]*) echo "usage: scripts/soak.sh [SECONDS]" >&2; exit 2 ;; esac

# Every test target holding property tests (a `proptest!` block or a proptest TestRunner),
# as `package --test NAME` or `package --lib`; tests/suite_rules.rs fails when one is missing.
targets=(
  "skel-fmt --test properties"
  "skel-import --test robustness"
  "skel-model --test orientation"
  "skel-model --test robustness"
  "skel-sim --test fk"
  "skel-sim --test robustness"
  "skel-syntax --test robustness"
  "skel-syntax --lib"
  "skel-tree-sitter --test agreement"
)

run() { # package target... [cargo test arguments]
  cargo test --quiet --package "$@"
}

printf '== building the property tests\n'
for t in "${targets[@]}"; do
  # shellcheck disable=SC2086
  run $t --no-run
done

failed=()
rounds=0
deadline=$((SECONDS + seconds))
while ((SECONDS < deadline)); do
  seed="$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')"
  rounds=$((rounds + 1))
  printf '\n== round %d: seed %s, %s cases per test (%ds left)\n' \
    "$rounds" "$seed" "$cases" $((deadline - SECONDS))
  for t in "${targets[@]}"; do
    # shellcheck disable=SC2086
    if ! PROPTEST_RNG_SEED="$seed" PROPTEST_CASES="$cases" run $t; then
      failed+=("$t (PROPTEST_RNG_SEED=$seed PROPTEST_CASES=$cases)")
    fi
    ((SECONDS < deadline)) || break
  done
done

printf '\n== %d round(s) in %ds\n' "$rounds" "$seconds"
if ((${#failed[@]})); then
  printf 'failed: %s\n' "${failed[@]}"
  git status --short -- '*.proptest-regressions'
  exit 1
fi
echo "no failures"
