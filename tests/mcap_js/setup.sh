#!/bin/sh
# setup.sh DIR: installs the real-client bag tools into DIR (created if missing), leaving the source tree
# clean: copies package.json, package-lock.json and the scripts there and runs `npm ci` (exact versions
# from the lock, no install scripts; tests/testing/npm_ci.sh). Then run them as `node DIR/check_bag.mjs ...`.
# An install whose lock matches is kept. Exits 1 with one line when npm or the registry cannot be reached:
# the tests that need these tools fail then, they are never skipped silently.
set -eu
[ $# -eq 1 ] || { echo "usage: setup.sh DIR" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
exec sh "$here/../testing/npm_ci.sh" mcap_js "the real-client bag tests need it" "$here" "$1"
