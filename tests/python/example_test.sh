#!/bin/sh
# example_test.sh PYTHON SOURCE BUILD: runs examples/train_on_synthetic.py with short runs and few epochs;
# it must print both models' eWINE scores (accuracy above always-LOS, 0.52) and write a PNG.
set -eu
python=$1
src=$2
build=$3
work=$(mktemp -d "$build/example_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
out=$(PYTHONPATH="$build/python" "$python" "$src/examples/train_on_synthetic.py" --duration 20 --epochs 3 \
      --out "$work/roc.png" 2>&1) || { echo "$out" >&2; echo "example_test: the example failed" >&2; exit 1; }
echo "$out"
for model in "uwbsim MLP" "scikit-learn MLP"; do
  acc=$(printf '%s\n' "$out" | sed -n "s/^$model.*eWINE accuracy \([0-9.]*\),.*/\1/p")
  [ -n "$acc" ] || { echo "example_test: no eWINE accuracy printed for $model" >&2; exit 1; }
  awk -v a="$acc" 'BEGIN { exit !(a > 0.6) }' || { echo "example_test: $model eWINE accuracy $acc <= 0.6" >&2; exit 1; }
done
[ "$(head -c 8 "$work/roc.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || {
  echo "example_test: $work/roc.png is not a PNG" >&2; exit 1; }
[ ! -e "$work/roc.png.tmp.png" ] || { echo "example_test: the temporary plot was left behind" >&2; exit 1; }
