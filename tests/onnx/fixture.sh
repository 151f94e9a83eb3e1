#!/bin/sh
# fixture.sh UWBSIM DIR: the CTest fixture `onnx_fixture` of the ONNX tests (check_onnx.py here, and
# tests/onnx_js/ort_test.sh): in a fresh DIR, a model trained by uwbsim on a synthetic office run, exported to
# ONNX, and a second run classified by uwbsim with the model's features written beside p_los:
#   train.csv       `generate --scene office --duration 20 --seed 1` (about 4,900 rows)
#   m.uwbmodel      `train --features rx,fp_rel,rssd,std_dt --hidden 2x16 --epochs 3`: fp_rel is derived
#                   (first-path power minus the model's LOS law) and std_dt windowed, so the feature order
#                   and the model's own laws matter
#   model.onnx      `export --format onnx`
#   test.csv        `generate --scene office --duration 45 --seed 2` (about 11,100 rows: >= 10,000)
#   classified.csv  `classify --with-features`: test.csv's rows + p_los + feature_rx, feature_fp_rel, ...
# Exits 1 with one line naming the step that failed.
set -eu
[ $# -eq 2 ] || { echo "usage: fixture.sh UWBSIM DIR" >&2; exit 2; }
uwbsim=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
run() {
  "$@" > step.log 2>&1 || {
    echo "onnx_fixture: $* failed (exit $?): $(tail -n 1 step.log)" >&2
    exit 1
  }
}
run "$uwbsim" generate --scene office --duration 20 --seed 1 --quiet --out train.csv
run "$uwbsim" generate --scene office --duration 45 --seed 2 --quiet --out test.csv
run "$uwbsim" train --data train.csv --features rx,fp_rel,rssd,std_dt --hidden 2x16 --epochs 3 --out m.uwbmodel
run "$uwbsim" export --model m.uwbmodel --format onnx --out model.onnx
cat step.log
run "$uwbsim" classify --model m.uwbmodel --data test.csv --with-features --out classified.csv
echo "onnx_fixture: $(($(wc -l < classified.csv) - 1)) rows classified with their features in $dir"
