#!/usr/bin/env bash
# Build the bcryptprimitives.dll stand-in that Rust executables need under
# Debian's Wine 8 (see bcryptprimitives.c) into the folder given (default
# target/wine-shim).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here/../../target/wine-shim}"
mkdir -p "$out"
x86_64-w64-mingw32-gcc -O2 -shared -o "$out/bcryptprimitives.dll" \
  "$here/bcryptprimitives.c" "$here/bcryptprimitives.def" -ladvapi32
echo "built $out/bcryptprimitives.dll"
