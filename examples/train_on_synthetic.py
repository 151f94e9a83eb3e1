"""Train NLOS classifiers on synthetic uwbsim data and test them on real eWINE rows.

  1. generates a small training set in memory: the built-in office, lobby and apartment scenes, their
     `train_los`, `train_nlos` and `test` trajectories (uwbsim.Scene.generate),
  2. trains scikit-learn's MLPClassifier on the raw powers (fp, rx, rssd), and uwbsim's own MLP on the
     features the README recommends for synthetic data (fp_rel, rx_rel, rssd, with --balance classes),
  3. scores both on every row of the real eWINE data (../shared/data/ewine_features.csv), never seen in
     training, and plots their ROC curves with matplotlib.

Run from the repository (Debian packages: python3-sklearn, python3-matplotlib, python3-pandas):
  PYTHONPATH=build/python /usr/bin/python3 examples/train_on_synthetic.py --out roc.png
"""
import argparse
import os
import time

import numpy as np

import uwbsim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = [(scene, trajectory) for scene in ("office", "lobby", "apartment")
        for trajectory in ("train_los", "train_nlos", "test")]


def roc(p_los, los):
    """False and true positive rates (LOS positive) at every threshold, and the area under the curve."""
    order = np.argsort(-p_los, kind="stable")
    hits = los[order].astype(float)
    tpr = np.concatenate([[0.0], np.cumsum(hits) / hits.sum()])
    fpr = np.concatenate([[0.0], np.cumsum(1.0 - hits) / (1.0 - hits).sum()])
    return fpr, tpr, float(np.trapz(tpr, fpr))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="roc.png", help="ROC plot to write (PNG)")
    p.add_argument("--duration", type=float, default=120.0, help="simulated seconds per run (default 120)")
    p.add_argument("--epochs", type=int, default=10, help="training epochs of both models (default 10)")
    p.add_argument("--ewine", default=os.path.join(ROOT, "..", "shared", "data", "ewine_features.csv"))
    p.add_argument("--seed", type=int, default=31)
    a = p.parse_args()

    import warnings
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPClassifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    tables = []
    for scene, trajectory in RUNS:
        tables.append(uwbsim.Scene.load(scene).generate(trajectory=trajectory, duration_s=a.duration, seed=a.seed))
        print(f"generated {scene:9s} {trajectory:10s} {tables[-1].rows:7d} rows")
    rows = sum(t.rows for t in tables)
    los = np.concatenate([t["los"] for t in tables])
    print(f"training set: {rows} rows, {los.mean():.1%} LOS ({time.perf_counter() - start:.1f} s)")

    ewine = uwbsim.read_csv(a.ewine)
    truth = ewine["los"]

    raw = ["fp_rssi_dbm", "rx_rssi_dbm", "rssd_db"]
    x_train = np.column_stack([np.concatenate([t[c] for t in tables]) for c in raw])
    sk = make_pipeline(StandardScaler(), MLPClassifier(hidden_layer_sizes=(64, 64), max_iter=a.epochs,
                                                       random_state=a.seed))
    with warnings.catch_warnings():
        # Both models get the same number of epochs on purpose; scikit-learn warns that it would go on.
        warnings.simplefilter("ignore", ConvergenceWarning)
        sk.fit(x_train, los)
    p_sk = sk.predict_proba(np.column_stack([ewine[c] for c in raw]))[:, 1]

    ours = uwbsim.train(tables, features=["fp_rel", "rx_rel", "rssd"], hidden="3x100", epochs=a.epochs,
                        seed=a.seed, balance="classes")
    p_ours = ours.predict_proba(ewine)[:, 1]

    plt.figure(figsize=(6, 5.5))
    for name, p_los in ((f"uwbsim MLP {ours.hidden} on fp_rel, rx_rel, rssd", p_ours),
                        ("scikit-learn MLP (64, 64) on fp, rx, rssd", p_sk)):
        fpr, tpr, auc = roc(p_los, truth)
        accuracy = float(np.mean((p_los >= 0.5) == (truth == 1)))
        print(f"{name}: eWINE accuracy {accuracy:.3f}, ROC AUC {auc:.3f}")
        plt.plot(fpr, tpr, label=f"{name}\naccuracy {accuracy:.3f}, AUC {auc:.3f}")
    plt.plot([0, 1], [0, 1], color="grey", linestyle=":", linewidth=1)
    plt.xlabel("false LOS rate (NLOS rows called LOS)")
    plt.ylabel("true LOS rate")
    plt.title(f"Trained on {rows:,} synthetic rows, tested on {len(truth):,} real eWINE rows", fontsize=10)
    plt.legend(loc="lower right", fontsize=8)
    plt.grid(alpha=0.3)
    plt.tight_layout()
    tmp = a.out + ".tmp.png"
    plt.savefig(tmp, dpi=110)
    os.replace(tmp, a.out)  # never a half-written plot under its final name
    print(f"wrote {a.out} ({time.perf_counter() - start:.1f} s in all)")


if __name__ == "__main__":
    main()
