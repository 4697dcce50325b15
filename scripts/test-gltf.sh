#!/usr/bin/env bash
# Validates the glTF and GLB files `skelsim export` writes with the Khronos glTF validator
# (npm gltf-validator, pinned in tests/gltf/package-lock.json): builds skelsim, installs the
# validator with `npm ci`, and runs tests/gltf/validate.test.mjs under node's test runner.
# Exits non-zero if any file has an error or a warning.
#
# Usage: bash scripts/test-gltf.sh     (from anywhere; needs cargo, node >= 20, npm)
#        SKELSIM=/path/to/skelsim bash scripts/test-gltf.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

# shellcheck source=lib/skelsim.sh
source scripts/lib/skelsim.sh

printf '\n== glTF validation (tests/gltf)\n'
cd tests/gltf
npm ci --no-audit --no-fund
npm test
