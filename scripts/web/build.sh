#!/usr/bin/env bash
# Build the browser engine of `crash web` (docs/web.md): crash-wasm for
# wasm32-unknown-unknown, wasm-bindgen's glue (no-modules: a classic
# script, which a page opened from file:// can load), then wasm-opt.
#
#   scripts/web/build.sh [OUT]     (OUT defaults to target/web-engine)
#
# Needs: rustup's wasm32-unknown-unknown target, wasm-bindgen-cli of the
# wasm-bindgen version in Cargo.lock, and wasm-opt (binaryen). Writes
# OUT/crash_wasm.js and OUT/crash_wasm_bg.wasm, which `crash web` reads.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-target/web-engine}

# The CLI must match the library in Cargo.lock exactly (its schema check).
want=$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/[^0-9.]/, "", $0); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  echo "scripts/web/build.sh: wasm-bindgen-cli $want is needed (found: ${have:-none}):" >&2
  echo "  cargo install wasm-bindgen-cli --version $want" >&2
  exit 1
fi
command -v wasm-opt >/dev/null || { echo "scripts/web/build.sh: wasm-opt is needed (apt-get install binaryen, or npm's binaryen)" >&2; exit 1; }

# Its own target directory and release settings (no debug info, one
# codegen unit, link-time optimisation, abort on panic: the API answers
# errors as values and is not expected to panic), so that the native
# release build in target/ is left as it is.
export CARGO_PROFILE_RELEASE_DEBUG=0
export CARGO_PROFILE_RELEASE_LTO=fat
export CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1
export CARGO_PROFILE_RELEASE_PANIC=abort
cargo build --locked --release -p crash-wasm --target wasm32-unknown-unknown --target-dir target/wasm

mkdir -p "$out" target/wasm/opt
# wasm-opt before wasm-bindgen: Debian's binaryen 108 run on wasm-bindgen's
# output retypes its externref table, and the glue then fails in the
# browser ("WebAssembly.Table.set(): Argument 1 is invalid for table").
# The features named are those rustc's wasm32 target enables by default
# (binaryen 108 does not detect them all).
wasm-opt -O3 --enable-bulk-memory --enable-sign-ext --enable-mutable-globals \
  --enable-nontrapping-float-to-int --enable-reference-types --enable-multivalue \
  target/wasm/wasm32-unknown-unknown/release/crash_wasm.wasm -o target/wasm/opt/crash_wasm.wasm
wasm-bindgen --target no-modules --no-typescript --out-dir "$out" target/wasm/opt/crash_wasm.wasm
echo "built $out/crash_wasm.js and $out/crash_wasm_bg.wasm ($(wc -c < "$out/crash_wasm_bg.wasm") bytes after wasm-opt)"
