#!/bin/sh
# npm_ci.sh NAME WHY SRC DIR: installs the npm packages pinned in SRC/package.json and
# SRC/package-lock.json into DIR (created if missing), leaving the source tree clean: copies them and
# SRC/*.mjs there and runs `npm ci --ignore-scripts --no-audit --no-fund` (exact versions from the lock, no
# install scripts). An install whose lock matches is kept. Exits 1 with one line, "NAME: ...: WHY" (WHY
# e.g. "the ONNX Runtime test needs it"), when node, npm or the registry cannot be reached: the tests that
# need the packages fail then, they are never skipped silently. The setup.sh of tests/mcap_js and
# tests/onnx_js call it.
set -eu
[ $# -eq 4 ] || { echo "usage: npm_ci.sh NAME WHY SRC DIR" >&2; exit 2; }
name=$1
why=$2
src=$3
dir=$4
mkdir -p "$dir"
cp "$src"/package.json "$src"/*.mjs "$dir"/
if [ -d "$dir/node_modules" ] && cmp -s "$src/package-lock.json" "$dir/package-lock.json"; then
  exit 0
fi
cp "$src/package-lock.json" "$dir/"
for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "$name: $tool is not installed (Node.js 20 and npm): $why" >&2
    exit 1
  fi
done
registry=$(npm config get registry 2>/dev/null || echo "the npm registry")
if ! log=$(cd "$dir" && npm ci --ignore-scripts --no-audit --no-fund 2>&1); then
  rm -rf "$dir/node_modules"
  reason=$(printf '%s\n' "$log" | grep -m1 -E 'ERR!|ENOTFOUND|ECONNREFUSED|ETIMEDOUT|EAI_AGAIN' | sed 's/^npm ERR! *//; s/^npm error *//')
  echo "$name: cannot reach the npm registry ($registry: ${reason:-npm ci failed}): $why" >&2
  exit 1
fi
