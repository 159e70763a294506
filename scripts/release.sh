#!/usr/bin/env bash
# Build the release archives (issue 16): crash.exe for Windows (x86_64,
# cross-built with mingw-w64) and crash for Linux (x86_64), each in a zip
# with the examples, the docs and the README, into target/dist/.
#
# Each archive holds the program twice (issue 10): `crash`, for any x86-64,
# and `crash-x86-64-v3`, the same source built for AVX2 and FMA, which
# `crash` hands its command line to at start on a processor that has both
# (crates/crash-cli/src/build.rs; same results, faster Monte Carlo).
#
#   scripts/release.sh            # both
#   scripts/release.sh linux      # one of them
#
# Needs: rustup target x86_64-pc-windows-gnu and Debian's
# gcc-mingw-w64-x86-64 for the Windows one (.ci/run installs both).
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)
dist=target/dist
mkdir -p "$dist"

package() { # name, binary, its x86-64-v3 build, strip command
  local name=$1 binary=$2 v3=$3 strip=$4
  local stage="$dist/$name"
  local base; base=$(basename "$binary")
  rm -rf "$stage" "$stage.zip"
  mkdir -p "$stage"
  cp "$binary" "$stage/"
  cp "$v3" "$stage/${base/crash/crash-x86-64-v3}"
  # The release profile keeps debug info for profiling; users get it stripped.
  "$strip" "$stage/$base" "$stage/${base/crash/crash-x86-64-v3}"
  cp -r README.md examples docs "$stage/"
  (cd "$dist" && python3 -m zipfile -c "$name.zip" "$name")
  rm -rf "$stage"
  echo "wrote $dist/$name.zip ($(du -h "$dist/$name.zip" | cut -f1))"
}

# The x86-64-v3 build of a target, in a target directory of its own (with
# --target, RUSTFLAGS reach only the program, not the build scripts).
v3() { # rust target triple
  RUSTFLAGS="-C target-cpu=x86-64-v3" cargo build --release --locked -p crash --target "$1" --target-dir target/x86-64-v3
}

targets=${1:-all}
if [ "$targets" = all ] || [ "$targets" = linux ]; then
  cargo build --release --locked -p crash
  v3 x86_64-unknown-linux-gnu
  package "crash-$version-x86_64-linux" target/release/crash \
    target/x86-64-v3/x86_64-unknown-linux-gnu/release/crash strip
fi
if [ "$targets" = all ] || [ "$targets" = windows ]; then
  cargo build --release --locked -p crash --target x86_64-pc-windows-gnu
  v3 x86_64-pc-windows-gnu
  package "crash-$version-x86_64-windows" target/x86_64-pc-windows-gnu/release/crash.exe \
    target/x86-64-v3/x86_64-pc-windows-gnu/release/crash.exe x86_64-w64-mingw32-strip
fi
