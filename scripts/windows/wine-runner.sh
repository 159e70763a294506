#!/usr/bin/env bash
# cargo's runner for the x86_64-pc-windows-gnu target (.cargo/config.toml):
# runs a Windows executable under Wine, with the bcryptprimitives.dll
# stand-in on its DLL path (scripts/windows/bcryptprimitives.c; built by
# scripts/windows/build-shim.sh) and Wine's own chatter silenced.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
shim="${CRASH_WINE_SHIM:-$here/../../target/wine-shim}"
if [ ! -f "$shim/bcryptprimitives.dll" ]; then
  "$here/build-shim.sh" "$shim" >&2
fi
export WINEPREFIX="${WINEPREFIX:-$here/../../target/wine-prefix}"
export WINEDEBUG="${WINEDEBUG:--all}"
export WINEPATH="$(winepath -w "$shim" 2>/dev/null)"
# insta finds the workspace with `cargo metadata`, a Linux program that a
# Windows test cannot start: tell it where the workspace is.
export INSTA_WORKSPACE_ROOT="$(winepath -w "$here/../.." 2>/dev/null)"
exec wine "$@"
