#!/usr/bin/python3
"""eWINE cross-check of the channel model (issue 3).

Trains a scikit-learn MLP on synthetic (rx, fp, rssd) from the channel model only (CSV written by
channel_dump) and tests it on the real eWINE rows. Also prints the side-by-side table synthetic vs real
per class and distance bin, and two reference figures on the real data: the "NLOS if rssd > 6 dB" rule
and an MLP trained on 30,000 real rows and tested on the rest.

    /usr/bin/python3 crosscheck.py --ewine ../shared/data/ewine_features.csv SYN.csv [SYN2.csv ...]
Needs Debian's python3-numpy and python3-sklearn.
"""
import argparse

import numpy as np
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

BINS = [0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0]
SEED = 1


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def features(data):
    return np.stack([data["rx_rssi_dbm"], data["fp_rssi_dbm"], data["rx_rssi_dbm"] - data["fp_rssi_dbm"]], axis=1)


def mlp():
    # A small MLP like the classifier issue's: 3 inputs, two ReLU hidden layers, logistic output.
    return make_pipeline(StandardScaler(), MLPClassifier(hidden_layer_sizes=(32, 16), activation="relu",
                                                         max_iter=300, early_stopping=True,
                                                         random_state=SEED))


def cell(values):
    return f"{values.mean():.1f} ± {values.std():.1f}" if len(values) else "–"


def side_by_side(real, syn, dist_col):
    print("| class | bin (m) | n real | n syn | fp real | fp syn | rx real | rx syn | rssd real | rssd syn |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for c, name in ((0, "LOS"), (1, "NLOS")):
        r = real[real["nlos"] == c]
        s = syn[syn["nlos"] == c]
        edges = list(zip(BINS[:-1], BINS[1:])) + [(None, None)]
        for lo, hi in edges:
            if lo is None:
                rb, sb, label = r, s, "all"
            else:
                rb = r[(r["range_m"] >= lo) & (r["range_m"] < hi)]
                sb = s[(s[dist_col] >= lo) & (s[dist_col] < hi)]
                label = f"{lo:g}–{hi:g}"
            if len(rb) < 50:
                continue
            cells = []
            for k in ("fp_rssi_dbm", "rx_rssi_dbm"):
                cells += [cell(rb[k]), cell(sb[k])]
            cells += [cell(rb["rx_rssi_dbm"] - rb["fp_rssi_dbm"]), cell(sb["rx_rssi_dbm"] - sb["fp_rssi_dbm"])]
            print(f"| {name} | {label} | {len(rb)} | {len(sb)} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ewine", required=True)
    ap.add_argument("--table", action="store_true", help="print the side-by-side table of the first file")
    ap.add_argument("synthetic", nargs="+")
    args = ap.parse_args()
    real = load(args.ewine)
    x_real, y_real = features(real), real["nlos"].astype(int)

    rule = ((real["rx_rssi_dbm"] - real["fp_rssi_dbm"]) > 6.0).astype(int)
    print(f"reference: rule 'NLOS if rssd > 6 dB' on all real rows: accuracy {np.mean(rule == y_real):.3f}")
    rng = np.random.default_rng(SEED)
    order = rng.permutation(len(real))
    train, test = order[:30000], order[30000:]
    model = mlp().fit(x_real[train], y_real[train])
    print(f"reference: MLP trained on 30,000 real rows, tested on the other {len(test)}: "
          f"accuracy {model.score(x_real[test], y_real[test]):.3f}")

    for i, path in enumerate(args.synthetic):
        syn = load(path)
        model = mlp().fit(features(syn), syn["nlos"].astype(int))
        acc = model.score(x_real, y_real)
        pred = model.predict(x_real)
        los_acc = np.mean(pred[y_real == 0] == 0)
        nlos_acc = np.mean(pred[y_real == 1] == 1)
        print(f"cross-check: MLP trained on {len(syn)} synthetic rows ({path}), tested on all {len(real)} real "
              f"eWINE rows: accuracy {acc:.3f} (LOS recall {los_acc:.3f}, NLOS recall {nlos_acc:.3f})")
        if args.table and i == 0:
            print(f"\nside by side, synthetic ({path}) vs real eWINE, mean ± std (dBm, dB):")
            side_by_side(real, syn, "distance_m")


if __name__ == "__main__":
    main()
