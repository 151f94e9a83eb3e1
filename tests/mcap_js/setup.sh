#!/bin/sh
# setup.sh DIR: installs the real-client bag tools into DIR (created if missing), leaving the source tree
# clean: copies package.json, package-lock.json and the scripts there and runs `npm ci` (exact versions
# from the lock, no install scripts). Then run them as `node DIR/check_bag.mjs ...`. An install whose lock
# matches is kept. Exits 1 with one line when npm or the registry cannot be reached: the tests that need
# these tools fail then, they are never skipped silently.
set -eu
if [ $# -ne 1 ]; then
  echo "usage: setup.sh DIR" >&2
  exit 2
fi
src=$(cd "$(dirname "$0")" && pwd)
dir=$1
mkdir -p "$dir"
cp "$src"/package.json "$src"/*.mjs "$dir"/
if [ -d "$dir/node_modules" ] && cmp -s "$src/package-lock.json" "$dir/package-lock.json"; then
  exit 0
fi
cp "$src/package-lock.json" "$dir/"
for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "mcap_js: $tool is not installed (Node.js 20 and npm): the real-client bag tests need it" >&2
    exit 1
  fi
done
registry=$(npm config get registry 2>/dev/null || echo "the npm registry")
if ! log=$(cd "$dir" && npm ci --ignore-scripts --no-audit --no-fund 2>&1); then
  rm -rf "$dir/node_modules"
  reason=$(printf '%s\n' "$log" | grep -m1 -E 'ERR!|ENOTFOUND|ECONNREFUSED|ETIMEDOUT|EAI_AGAIN' | sed 's/^npm ERR! *//; s/^npm error *//')
  echo "mcap_js: cannot reach the npm registry ($registry: ${reason:-npm ci failed}): the real-client bag tests need it" >&2
  exit 1
fi
