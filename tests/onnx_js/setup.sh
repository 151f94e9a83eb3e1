#!/bin/sh
# setup.sh DIR: installs ONNX Runtime's Node.js binding (onnxruntime-node, the exact version of
# package-lock.json) and run_onnx.mjs into DIR (created if missing), leaving the source tree clean:
# tests/testing/npm_ci.sh copies them there and runs `npm ci --ignore-scripts`. The package's install script
# would download files from a host this machine cannot reach; the package itself ships the Linux x64
# runtime (bin/napi-v*/linux/x64: onnxruntime_binding.node, libonnxruntime.so.1), checked here. Exits 1 with
# one line when node, npm or the registry cannot be reached, or the runtime is not in the package: the test
# that needs it fails then, it is never skipped silently.
set -eu
[ $# -eq 1 ] || { echo "usage: setup.sh DIR" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
sh "$here/../testing/npm_ci.sh" onnx_js "the ONNX Runtime test needs it" "$here" "$1"
if ! ls "$1"/node_modules/onnxruntime-node/bin/napi-v*/linux/x64/onnxruntime_binding.node > /dev/null 2>&1; then
  echo "onnx_js: onnxruntime-node has no Linux x64 runtime in $1 (bin/napi-v*/linux/x64): the ONNX Runtime test needs it" >&2
  exit 1
fi
