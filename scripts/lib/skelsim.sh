# Sourced by the scripts that test skelsim's outputs outside Rust (the player in Chromium, glTF
# in the Khronos validator): builds skelsim and exports SKELSIM, its absolute path, unless the
# caller already gave one. Expects $root, the repository, as the sourcing script's folder.
printf '\n== building skelsim\n'
cargo build --bin skelsim
export SKELSIM="${SKELSIM:-${CARGO_TARGET_DIR:-$root/target}/debug/skelsim}"
case "$SKELSIM" in /*) ;; *) SKELSIM="$root/$SKELSIM" ;; esac
