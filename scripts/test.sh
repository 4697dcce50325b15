#!/usr/bin/env bash
# The whole test suite: every Rust test, then the editor integrations (the VS Code extension's
# grammar, client and end-to-end tests against the real skel-lsp, the Neovim recipe, the Helix
# configuration). It installs what those need (npm packages; Neovim from apt) itself.
set -euo pipefail
cd "$(dirname "$0")/.."
# The property tests run from their fixed seed (skel_testkit::property_config, docs/testing.md);
# the variables scripts/soak.sh sets to explore would make this another run each time.
unset PROPTEST_RNG_SEED PROPTEST_CASES
cargo test --workspace
bash scripts/test-editors.sh
bash scripts/test-player.sh
bash scripts/test-gltf.sh
