#!/usr/bin/env bash
# Build the release archives (issue 16): crash.exe for Windows (x86_64,
# cross-built with mingw-w64) and crash for Linux (x86_64), each in a zip
# with the examples, the docs and the README, into target/dist/.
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

package() { # name, binary, strip command
  local name=$1 binary=$2 strip=$3
  local stage="$dist/$name"
  rm -rf "$stage" "$stage.zip"
  mkdir -p "$stage"
  cp "$binary" "$stage/"
  # The release profile keeps debug info for profiling; users get it stripped.
  "$strip" "$stage/$(basename "$binary")"
  cp -r README.md examples docs "$stage/"
  (cd "$dist" && python3 -m zipfile -c "$name.zip" "$name")
  rm -rf "$stage"
  echo "wrote $dist/$name.zip ($(du -h "$dist/$name.zip" | cut -f1))"
}

targets=${1:-all}
if [ "$targets" = all ] || [ "$targets" = linux ]; then
  cargo build --release --locked -p crash
  package "crash-$version-x86_64-linux" target/release/crash strip
fi
if [ "$targets" = all ] || [ "$targets" = windows ]; then
  cargo build --release --locked -p crash --target x86_64-pc-windows-gnu
  package "crash-$version-x86_64-windows" target/x86_64-pc-windows-gnu/release/crash.exe x86_64-w64-mingw32-strip
fi
