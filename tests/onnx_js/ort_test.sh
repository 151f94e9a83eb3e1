#!/bin/sh
# ort_test.sh NODE_DIR FIXTURE_DIR: the CTest onnx_js_runtime. Installs onnxruntime-node into NODE_DIR
# (setup.sh), reads the feature order from the exported model's metadata (feature_names, with Debian's
# python3-onnx), and runs run_onnx.mjs: FIXTURE_DIR/model.onnx under ONNX Runtime on the >= 10,000 rows of
# FIXTURE_DIR/classified.csv must give uwbsim classify's p_los within 1e-5 (max abs difference), and the
# features in reverse order must not. Exits 1 with one line on the first failure.
set -eu
[ $# -eq 2 ] || { echo "usage: ort_test.sh NODE_DIR FIXTURE_DIR" >&2; exit 2; }
node_dir=$1
fixture=$2
sh "$(cd "$(dirname "$0")" && pwd)/setup.sh" "$node_dir"
names=$(/usr/bin/python3 -c '
import sys, onnx
meta = {p.key: p.value for p in onnx.load(sys.argv[1]).metadata_props}
print(meta["feature_names"])' "$fixture/model.onnx" 2>&1) || {
  echo "onnx_js: cannot read feature_names from $fixture/model.onnx with python3-onnx: $names" >&2
  exit 1
}
node "$node_dir/run_onnx.mjs" "$fixture/model.onnx" "$fixture/classified.csv" "$names" --min-rows 10000 --tolerance 1e-5
