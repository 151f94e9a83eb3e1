#!/usr/bin/env python3
"""Compares localization_bench (Ceres) with scipy_solve.py (SciPy TRF) solutions and per-solve times.

usage: compare.py CERES.csv SCIPY.csv  -> a Markdown table on stdout; exit 1 if a solution differs by > 1e-6 m.
"""
import csv
import sys
from collections import defaultdict

import numpy as np


def main():
    ceres = {}
    with open(sys.argv[1], newline="") as f:
        for r in csv.DictReader(f):
            ceres.setdefault(r["backend"], {})[(int(r["problem_id"]), r["method"])] = r
    scipy = defaultdict(dict)
    with open(sys.argv[2], newline="") as f:
        for r in csv.DictReader(f):
            scipy[r["jac"]][(int(r["problem_id"]), r["method"])] = r
    tiny, solve = ceres["tiny"], ceres["solve"]
    groups = sorted({(int(r["n_anchors"]), m) for (pid, m), r in tiny.items()}, key=lambda g: (g[1], g[0]))
    print("| objective | anchors | problems | ok (tiny/solve/SciPy) | max dist to SciPy (m) "
          "| Ceres TinySolver median / p95 (us) | ceres::Solve median (us) | SciPy TRF median (us) "
          "| SciPy TRF defaults median (us) | speed-up TinySolver | speed-up ceres::Solve | speed-up TinySolver vs defaults |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for n, method in groups:
        keys = sorted(k for k, r in tiny.items() if k[1] == method and int(r["n_anchors"]) == n)
        ok_t = [k for k in keys if tiny[k]["status"] == "ok"]
        ok_s = [k for k in keys if solve[k]["status"] == "ok"]
        ok_p = [k for k in keys if int(scipy["analytic"][k]["status"]) > 0 and int(scipy["2-point"][k]["status"]) > 0]
        diffs = []
        for side, ok in ((tiny, ok_t), (solve, ok_s)):
            for k in ok:
                for jac in ("2-point", "analytic"):
                    s = scipy[jac][k]
                    diffs.append(np.hypot(float(side[k]["x"]) - float(s["x"]), float(side[k]["y"]) - float(s["y"])))
        max_diff = max(diffs) if diffs else float("nan")
        worst = max(worst, max_diff)
        t_t = np.array([float(tiny[k]["time_us"]) for k in keys])
        t_s = np.array([float(solve[k]["time_us"]) for k in keys])
        t_p = np.array([float(scipy["2-point"][k]["time_us"]) for k in keys])
        t_d = np.array([float(scipy["2-point-default-tol"][k]["time_us"]) for k in keys])
        print("| %s | %d | %d | %d/%d/%d | %.1e | %.2f / %.2f | %.1f | %.0f | %.0f | %.0fx | %.0fx | %.0fx |" % (
            method, n, len(keys), len(ok_t), len(ok_s), len(ok_p), max_diff, np.median(t_t), np.percentile(t_t, 95),
            np.median(t_s), np.median(t_p), np.median(t_d), np.median(t_p) / np.median(t_t),
            np.median(t_p) / np.median(t_s), np.median(t_d) / np.median(t_t)))
    bad = [(k, b) for b, side in (("tiny", tiny), ("solve", solve)) for k, r in side.items() if r["status"] != "ok"]
    if bad:
        print()
        print("Ceres epochs without status ok: %d (%s)" % (len(bad), ", ".join(
            "%s/%s #%d: %s" % (b, k[1], k[0], ceres[b][k]["status"]) for k, b in bad[:8])))
    print()
    print("worst solution difference: %.3e m (target 1e-6 m): %s" % (worst, "PASS" if worst <= 1e-6 else "FAIL"))
    return 0 if worst <= 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
