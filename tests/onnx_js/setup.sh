#!/bin/sh
# setup.sh DIR: installs ONNX Runtime's Node.js binding (onnxruntime-node, exact version from
# package-lock.json) and run_onnx.mjs into DIR (created if missing), leaving the source tree clean:
# copies package.json, package-lock.json and the script there and runs `npm ci --ignore-scripts`. The
# package's install script would download files from a host this machine cannot reach; the package itself
# ships the Linux x64 runtime (bin/napi-v*/linux/x64: onnxruntime_binding.node, libonnxruntime.so.1),
# checked here. An install whose lock matches is kept. Exits 1 with one line when node, npm or the registry
# cannot be reached, or the runtime is not in the package: the test that needs it fails then, it is never
# skipped silently.
set -eu
if [ $# -ne 1 ]; then
  echo "usage: setup.sh DIR" >&2
  exit 2
fi
src=$(cd "$(dirname "$0")" && pwd)
dir=$1
mkdir -p "$dir"
cp "$src"/package.json "$src"/*.mjs "$dir"/
runtime_present() {
  ls "$dir"/node_modules/onnxruntime-node/bin/napi-v*/linux/x64/onnxruntime_binding.node > /dev/null 2>&1
}
if [ -d "$dir/node_modules" ] && cmp -s "$src/package-lock.json" "$dir/package-lock.json" && runtime_present; then
  exit 0
fi
cp "$src/package-lock.json" "$dir/"
for tool in node npm; do
  if ! command -v "$tool" > /dev/null 2>&1; then
    echo "onnx_js: $tool is not installed (Node.js 20 and npm): the ONNX Runtime test needs it" >&2
    exit 1
  fi
done
registry=$(npm config get registry 2> /dev/null || echo "the npm registry")
if ! log=$(cd "$dir" && npm ci --ignore-scripts --no-audit --no-fund 2>&1); then
  rm -rf "$dir/node_modules"
  reason=$(printf '%s\n' "$log" | grep -m1 -E 'ERR!|ENOTFOUND|ECONNREFUSED|ETIMEDOUT|EAI_AGAIN' | sed 's/^npm ERR! *//; s/^npm error *//')
  echo "onnx_js: cannot reach the npm registry ($registry: ${reason:-npm ci failed}): the ONNX Runtime test needs it" >&2
  exit 1
fi
if ! runtime_present; then
  echo "onnx_js: onnxruntime-node installed without its Linux x64 runtime (bin/napi-v*/linux/x64): the ONNX Runtime test needs it" >&2
  exit 1
fi
