#!/usr/bin/env python3
"""Load a uwbsim NLOS model file (model/README.md) with numpy alone, and predict P(LOS).

Usage:
  load_model.py MODEL                         print the model's header summary
  load_model.py MODEL --features-csv F.csv    predict from raw feature columns named as in the model
                [--compare COLUMN --tol T]    ... and compare with a column of F.csv (exit 1 if any
                                              |difference| > T)

As a module:
  model = load_model("m.uwbmodel"); p = predict(model, X)   # X: (n, n_features) raw features
"""
import argparse
import sys
import zlib

import numpy as np

MAGIC = b"uwbsim-nlos-model"
VERSION = 1
TRAILER = 15  # b"crc32 xxxxxxxx\n"


class ModelError(Exception):
    pass


def load_model(path):
    data = open(path, "rb").read()
    if not data.startswith(MAGIC + b"\n"):
        raise ModelError(f"{path}: expected a uwbsim model file starting with 'uwbsim-nlos-model'")
    end = data.find(b"\nend_header\n")
    if end < 0:
        raise ModelError(f"{path}: truncated: the header has no 'end_header' line")
    header_bytes = data[: end + len(b"\nend_header\n")]
    fields, training_data = {}, []
    for line in header_bytes.decode("utf-8").split("\n")[1:-2]:
        key, sep, value = line.partition(": ")
        if not sep:
            raise ModelError(f"{path}: expected 'key: value', got {line!r}")
        if key == "training_data":
            training_data.append(value)
        else:
            fields[key] = value
    if int(fields["version"]) != VERSION:
        raise ModelError(f"{path}: unsupported model file version {fields['version']}, expected {VERSION}")
    count = int(fields["weights"])
    expected = len(header_bytes) + 4 * count + TRAILER
    if len(data) != expected:
        raise ModelError(f"{path}: truncated or padded: expected {expected} bytes, got {len(data)}")
    body, trailer = data[:-TRAILER], data[-TRAILER:]
    if not (trailer.startswith(b"crc32 ") and trailer.endswith(b"\n")):
        raise ModelError(f"{path}: corrupted: expected a final 'crc32 <8 hex digits>' line")
    if int(trailer[6:14], 16) != zlib.crc32(body):
        raise ModelError(f"{path}: corrupted: checksum mismatch")
    if fields["architecture"] != "mlp":
        raise ModelError(f"{path}: architecture {fields['architecture']!r}, expected 'mlp'")
    layers = [int(v) for v in fields["layers"].split(",")]
    features = fields["features"].split(",")
    if layers[0] != len(features) or layers[-1] != 1:
        raise ModelError(f"{path}: layers {layers} do not match features {features}")
    weights = np.frombuffer(data, dtype="<f4", count=count, offset=len(header_bytes))
    params, offset = [], 0
    for fan_in, fan_out in zip(layers[:-1], layers[1:]):
        w = weights[offset : offset + fan_out * fan_in].reshape(fan_out, fan_in)  # row-major
        offset += fan_out * fan_in
        b = weights[offset : offset + fan_out]
        offset += fan_out
        params.append((w, b))
    if offset != count:
        raise ModelError(f"{path}: layers need {offset} weights, the file has {count}")
    return {
        "version": VERSION,
        "layers": layers,
        "features": features,
        "std_window_s": float(fields["std_window_s"]),
        "mean": np.array([float(v) for v in fields["norm_mean"].split(",")], dtype=np.float32),
        "std": np.array([float(v) for v in fields["norm_std"].split(",")], dtype=np.float32),
        "params": params,
        "training_data": training_data,
        "fields": fields,
    }


def predict(model, x):
    """P(LOS) for raw features x of shape (n, n_features), columns in model['features'] order."""
    h = (np.asarray(x, dtype=np.float32) - model["mean"]) / model["std"]
    h = h.T  # (features, n): one column per sample, as in the C++ code
    last = len(model["params"]) - 1
    for l, (w, b) in enumerate(model["params"]):
        h = w @ h + b[:, None]
        if l < last:
            h = np.maximum(h, 0.0)
    z = h[0].astype(np.float64)
    return 1.0 / (1.0 + np.exp(-z))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("model")
    parser.add_argument("--features-csv", help="CSV with one column per model feature (by name)")
    parser.add_argument("--compare", help="column of --features-csv holding reference P(LOS)")
    parser.add_argument("--tol", type=float, default=1e-5)
    args = parser.parse_args()
    try:
        model = load_model(args.model)
    except (ModelError, KeyError, ValueError, OSError) as e:
        print(f"load_model: error: {e}", file=sys.stderr)
        return 2
    print(f"layers: {','.join(map(str, model['layers']))}")
    print(f"features: {','.join(model['features'])}")
    print(f"training_data: {';'.join(model['training_data'])}")
    if not args.features_csv:
        return 0
    with open(args.features_csv) as f:
        names = f.readline().strip().split(",")
    table = np.loadtxt(args.features_csv, delimiter=",", skiprows=1, ndmin=2)
    missing = [n for n in model["features"] if n not in names]
    if missing:
        print(f"load_model: error: {args.features_csv}: missing feature columns {missing}", file=sys.stderr)
        return 2
    x = table[:, [names.index(n) for n in model["features"]]]
    p = predict(model, x)
    print(f"predicted {len(p)} rows, mean P(LOS) {p.mean():.6f}")
    if args.compare:
        ref = table[:, names.index(args.compare)]
        diff = float(np.max(np.abs(p - ref)))
        verdict = "match" if diff <= args.tol else "MISMATCH"
        print(f"max |p - {args.compare}| = {diff:.3g} (tol {args.tol:g}): {verdict}")
        return 0 if diff <= args.tol else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
