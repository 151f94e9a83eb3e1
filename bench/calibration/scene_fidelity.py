#!/usr/bin/python3
"""Scene runs against the real logs (issue 10), numpy only.

Per true-range bin: LOS / NLOS RSSD mean and SD beside eWINE's (binned by its measured range); NLOS rows
under 2 m; the LOS range error's 10-90 % span per anchor and its gross share (|error| > 1 m) beside the
Hanyang LOS log; the hard-NLOS range error median / p90.
    /usr/bin/python3 bench/calibration/scene_fidelity.py [--data ../shared/data] RUN.csv...
"""
import argparse
import csv
import os

import numpy as np

BINS = [0, 2, 4, 6, 8, 10, 14, 20, 30, 60]


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def col(rows, key, cast=float):
    return np.array([cast(r[key]) for r in rows])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "..", "shared", "data"))
    ap.add_argument("runs", nargs="+")
    args = ap.parse_args()
    rows = []
    for p in args.runs:
        for r in load(p):
            r["run"] = os.path.basename(p)
            rows.append(r)
    cond = np.array([r["condition"] for r in rows])
    rng = col(rows, "range_m")
    true = col(rows, "true_range_m")
    rssd = col(rows, "rssd_db")
    anchor = np.array([r["run"] + ":" + r["anchor_id"] for r in rows])
    ew = load(os.path.join(args.data, "ewine_features.csv"))
    ew_nlos = col(ew, "nlos", int)
    ew_r = col(ew, "range_m")
    ew_rssd = col(ew, "rssd_db")
    print(f"rows: {len(rows)} (los {np.sum(cond == 'los')}, nlos_soft {np.sum(cond == 'nlos_soft')}, "
          f"nlos_hard {np.sum(cond == 'nlos_hard')})")
    print("| bin (m) | LOS n | LOS rssd scene | LOS rssd eWINE | NLOS n | NLOS rssd scene | NLOS rssd eWINE |")
    print("|---|---|---|---|---|---|---|")
    los = cond == "los"
    for lo, hi in zip(BINS[:-1], BINS[1:]):
        cells = [f"{lo}–{hi}"]
        for sel, esel in ((los, ew_nlos == 0), (~los, ew_nlos == 1)):
            s = sel & (true >= lo) & (true < hi)
            e = esel & (ew_r >= lo) & (ew_r < hi)
            cells.append(str(s.sum()))
            cells.append(f"{rssd[s].mean():.1f} ± {rssd[s].std():.1f}" if s.sum() >= 20 else "–")
            cells.append(f"{ew_rssd[e].mean():.1f} ± {ew_rssd[e].std():.1f}" if e.sum() >= 20 else "–")
        print("| " + " | ".join(cells[:1] + cells[1:4] + cells[4:]) + " |")
    short = (~los) & (rng < 2.0)
    print(f"NLOS rows with range < 2 m: {short.sum()} (eWINE: {np.sum((ew_nlos == 1) & (ew_r < 2.0))}); "
          f"their fp {col([r for r, k in zip(rows, short) if k], 'fp_rssi_dbm').mean() if short.sum() else float('nan'):.1f} dBm")
    err = rng - true
    spans = []
    for a in np.unique(anchor[los]):
        e = err[los & (anchor == a)]
        if len(e) < 200:
            continue
        p10, p90 = np.percentile(e, [10, 90])
        spans.append(p90 - p10)
    spans = np.array(spans)
    print(f"LOS range error: SD {err[los].std():.3f} m; 10-90 % span per anchor-run median {np.median(spans):.3f} m "
          f"(range {spans.min():.3f}-{spans.max():.3f}; Hanyang 0.240-0.285); |error| > 1 m: "
          f"{100 * np.mean(np.abs(err[los]) > 1):.2f} % (Hanyang 0.38 %)")
    hard = cond == "nlos_hard"
    if hard.sum():
        e = err[hard]
        print(f"hard-NLOS range error: median {np.median(e):.2f} m, p90 {np.percentile(e, 90):.2f} m ({hard.sum()} rows)")
    soft = cond == "nlos_soft"
    if soft.sum():
        print(f"soft-NLOS range error: median {np.median(err[soft]):.2f} m, p90 {np.percentile(err[soft], 90):.2f} m")


if __name__ == "__main__":
    main()
