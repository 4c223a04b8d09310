#!/usr/bin/env bash
# Headless Neovim's built-in LSP client drives `missionc lsp` (check.lua says what passes).
# Needs $MISSIONC (the binary) and `nvim` (0.7 or later) on PATH.
set -euo pipefail
cd "$(dirname "$0")"
: "${MISSIONC:?the missionc binary}"

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
# What the formatting edit must give: `missionc fmt` on a copy.
cp unit-mismatch.mission "$out/formatted.mission"
"$MISSIONC" fmt "$out/formatted.mission"
MISSION="$PWD/unit-mismatch.mission" FORMATTED="$out/formatted.mission" MISSIONC="$MISSIONC" \
  timeout 60 nvim --headless --clean -n -i NONE -c "luafile check.lua"
