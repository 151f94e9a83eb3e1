#!/usr/bin/python3
"""check_onnx.py DIR: an exported model checked by ONNX's own Python package (Debian's python3-onnx).

DIR is the fixture of fixture.sh: model.onnx (from `uwbsim export`) and classified.csv (from `uwbsim
classify --with-features` with the same model file). Checks:
  1. onnx.checker.check_model(full_check=True) passes (structure, opset, types, shape inference);
  2. the metadata names the features in the order the CSV has their columns, with the expected keys;
  3. the graph evaluated with numpy, node by node, from its OWN initializers (read with python3-onnx,
     never with uwbsim's model loader) on the CSV's feature columns gives the CSV's p_los within 1e-5;
and that these checks can fail: the checker refuses the graph with a Gemm reading an undefined tensor,
and the features in reverse order give other P(LOS). Prints one line per check; exits 1 with one
`check_onnx: FAIL ...` line on the first failure.
"""
import csv
import sys

import numpy as np
import onnx
from onnx import checker, numpy_helper

TOLERANCE = 1e-5


def fail(message):
    print(f"check_onnx: FAIL {message}", file=sys.stderr)
    sys.exit(1)


def one_line(error):
    """An exception's text on one line (the checker's messages span several)."""
    return " ".join(str(error).split())[:300]


def evaluate(graph, x):
    """P(LOS) of rows x (float32 [N, F]) by the graph's own nodes and initializers."""
    values = {t.name: numpy_helper.to_array(t) for t in graph.initializer}
    values[graph.input[0].name] = x
    for node in graph.node:
        ins = [values[name] for name in node.input]
        attrs = {a.name: onnx.helper.get_attribute_value(a) for a in node.attribute}
        if node.op_type == "Sub":
            y = ins[0] - ins[1]
        elif node.op_type == "Div":
            y = ins[0] / ins[1]
        elif node.op_type == "Mul":
            y = ins[0] * ins[1]
        elif node.op_type == "Gemm":
            a = ins[0].T if attrs.get("transA", 0) else ins[0]
            b = ins[1].T if attrs.get("transB", 0) else ins[1]
            y = attrs.get("alpha", 1.0) * (a @ b)
            if len(ins) > 2:
                y = y + attrs.get("beta", 1.0) * ins[2]
        elif node.op_type == "MatMul":
            y = ins[0] @ ins[1]
        elif node.op_type == "Add":
            y = ins[0] + ins[1]
        elif node.op_type == "Relu":
            y = np.maximum(ins[0], np.float32(0))
        elif node.op_type == "Sigmoid":
            y = np.float32(1) / (np.float32(1) + np.exp(-ins[0]))
        else:
            fail(f"unexpected op {node.op_type} (node {node.name})")
        values[node.output[0]] = y.astype(np.float32)
    return values[graph.output[0].name]


def main():
    if len(sys.argv) != 2:
        fail("usage: check_onnx.py DIR")
    folder = sys.argv[1]
    model = onnx.load(f"{folder}/model.onnx")
    try:
        checker.check_model(model, full_check=True)
    except Exception as e:  # onnx.checker.ValidationError, or shape inference's own error
        fail(f"onnx.checker.check_model: {one_line(e)}")
    print(f"check_onnx: onnx {onnx.__version__} check_model(full_check=True) passed: ir_version {model.ir_version}, "
          f"opset {model.opset_import[0].version}, ops {','.join(n.op_type for n in model.graph.node)}")

    # The checker can fail: a Gemm reading a tensor nothing defines.
    broken = onnx.ModelProto()
    broken.CopyFrom(model)
    gemm = next(n for n in broken.graph.node if n.op_type == "Gemm")
    gemm.input[0] = "undefined_tensor"
    try:
        checker.check_model(broken, full_check=True)
        fail("check_model accepted a Gemm reading an undefined tensor")
    except checker.ValidationError as e:
        print(f"check_onnx: a Gemm reading an undefined tensor is refused: {one_line(e)}")

    meta = {p.key: p.value for p in model.metadata_props}
    for key in ("feature_names", "feature_spec", "uwbsim_version", "train_options", "source_model_sha256",
                "uwbsim_model.training_data", "uwbsim_model.norm_mean"):
        if not meta.get(key):
            fail(f"metadata_props has no {key}: {sorted(meta)}")
    names = meta["feature_names"].split(",")
    if not meta["feature_spec"].startswith(meta["feature_names"]):
        fail(f"feature_spec '{meta['feature_spec']}' does not start with feature_names '{meta['feature_names']}'")

    with open(f"{folder}/classified.csv", newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    columns = [c for c in header if c.startswith("feature_")]
    if columns != [f"feature_{n}" for n in names]:
        fail(f"metadata feature_names {names}, but classify --with-features wrote {columns}")
    data = np.array(rows[1:])
    x = data[:, [header.index(c) for c in columns]].astype(np.float32)
    p_expected = data[:, header.index("p_los")].astype(np.float64)
    p = evaluate(model.graph, x)
    if p.shape != (len(x), 1):
        fail(f"p_los has shape {p.shape}, expected ({len(x)}, 1)")
    diff = float(np.max(np.abs(p[:, 0].astype(np.float64) - p_expected)))
    if not diff <= TOLERANCE:
        fail(f"numpy evaluation of the graph vs uwbsim classify on {len(x)} rows: max abs diff {diff:.3e} > {TOLERANCE}")
    reversed_diff = float(np.max(np.abs(evaluate(model.graph, x[:, ::-1].copy())[:, 0] - p_expected)))
    if not reversed_diff > 100 * TOLERANCE:
        fail(f"the features in reverse order give the same P(LOS) (max abs diff {reversed_diff}): the check cannot see the order")
    print(f"check_onnx: numpy evaluation of the graph's own initializers on {len(x)} rows x {len(names)} features "
          f"({meta['feature_names']}) = uwbsim classify within {diff:.3e} (<= {TOLERANCE}); "
          f"reversed feature order: {reversed_diff:.3f}")
    print("check_onnx: OK")


if __name__ == "__main__":
    main()
