#!/usr/bin/env bash
# Tests the player page (`skelsim play`) in a real headless Chromium: tests/player drives
# Debian's /usr/bin/chromium with playwright-core (which downloads no browser). Builds skelsim
# first; installs the chromium package if it is missing and this is root with apt-get.
# Exits non-zero if anything fails. Without chromium and no way to install it, prints a loud
# SKIPPED and exits 0 (CI runs as root with apt-get, so there it always runs).
#
# Usage: bash scripts/test-player.sh     (from anywhere; needs cargo, node >= 20, npm)
#        SKELSIM=/path/to/skelsim CHROMIUM=/path/to/chromium bash scripts/test-player.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

# shellcheck source=lib/apt.sh
source scripts/lib/apt.sh
# shellcheck source=lib/skelsim.sh
source scripts/lib/skelsim.sh

printf '\n== Chromium\n'
chromium_bin="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium_bin" ]; then
  apt_install chromium || true
fi
if [ ! -x "$chromium_bin" ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "FAILED: chromium could not be installed, so the player was not tested" >&2
    exit 1
  fi
  echo "************************************************************************"
  echo "SKIPPED: the player tests in headless Chromium: $chromium_bin is missing"
  echo "and cannot be installed here (apt-get needs root). Install chromium and"
  echo "run this script again."
  echo "************************************************************************"
  exit 0
fi
export CHROMIUM="$chromium_bin"
"$CHROMIUM" --version 2>/dev/null || true

printf '\n== player tests (tests/player)\n'
cd tests/player
npm ci --no-audit --no-fund
npm test
