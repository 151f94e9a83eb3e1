#!/usr/bin/env python3
"""Solves bench problems with scipy.optimize.least_squares(method='trf'), the paper's solver.

Same problems, objectives and initial guesses as localization_bench (C++/Ceres):
  nwls       r_i = d_i - |x - X_i|
  wls-paper  r_i = beta_i d_i - |x - X_i|      (the paper's Section III-C equation)
with x = (x, y) and the tag height z known, |x - X_i| the 3-D distance.
Each problem is solved three ways: the default finite-difference Jacobian ('2-point', what a script calling
least_squares(fun, x0, method='trf') gets) and the analytic Jacobian, both with tolerances 1e-15; and
least_squares(fun, x0, method='trf') with every default (tolerances 1e-8), for its time only.

usage: scipy_solve.py PROBLEMS.csv SOLUTIONS.csv [REPEATS]
"""
import csv
import sys
import time

import numpy as np
from scipy.optimize import least_squares

# ftol = xtol = gtol. The wls-paper objective is a large-residual problem (beta_i d_i is far from |x - X_i|
# for NLOS ranges), where Gauss-Newton-type steps converge only linearly, so SciPy's defaults (1e-8) stop
# 1e-5..1e-4 m short of the minimum; 1e-15 (above machine epsilon) reaches it to ~1e-9 m.
TOL = 1e-15


def load(path):
    problems = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            pid = int(row["problem_id"])
            p = problems.setdefault(pid, {"anchors": [], "d": [], "beta": [], "n": int(row["n_anchors"]),
                                          "z": float(row["tag_z"]),
                                          "x0": np.array([float(row["x0"]), float(row["y0"])])})
            p["anchors"].append([float(row["anchor_x"]), float(row["anchor_y"]), float(row["anchor_z"])])
            p["d"].append(float(row["range_m"]))
            p["beta"].append(float(row["beta"]))
    for p in problems.values():
        p["anchors"] = np.array(p["anchors"])
        p["d"] = np.array(p["d"])
        p["beta"] = np.array(p["beta"])
    return problems


def make(p, method):
    a = p["anchors"]
    target = p["d"] * p["beta"] if method == "wls-paper" else p["d"]
    dz2 = (p["z"] - a[:, 2]) ** 2

    def fun(x):
        return target - np.sqrt((x[0] - a[:, 0]) ** 2 + (x[1] - a[:, 1]) ** 2 + dz2)

    def jac(x):
        dx = x[0] - a[:, 0]
        dy = x[1] - a[:, 1]
        rho = np.sqrt(dx * dx + dy * dy + dz2)
        return np.column_stack((-dx / rho, -dy / rho))

    return fun, jac


def main():
    problems = load(sys.argv[1])
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    rows = []
    for method in ("nwls", "wls-paper"):
        for jac_name in ("2-point", "analytic", "2-point-default-tol"):
            for pid in sorted(problems):
                p = problems[pid]
                fun, jac = make(p, method)
                best = float("inf")
                for _ in range(repeats):
                    t0 = time.perf_counter()
                    if jac_name == "2-point-default-tol":  # least_squares(fun, x0, method='trf') as is
                        res = least_squares(fun, p["x0"], method="trf")
                    else:
                        res = least_squares(fun, p["x0"], jac=jac if jac_name == "analytic" else "2-point",
                                            method="trf", ftol=TOL, xtol=TOL, gtol=TOL)
                    best = min(best, time.perf_counter() - t0)
                rows.append((pid, p["n"], method, jac_name, res.x[0], res.x[1], res.status, res.nfev, best * 1e6))
    with open(sys.argv[2], "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["problem_id", "n_anchors", "method", "jac", "x", "y", "status", "nfev", "time_us"])
        for r in rows:
            w.writerow([r[0], r[1], r[2], r[3], "%.12f" % r[4], "%.12f" % r[5], r[6], r[7], "%.3f" % r[8]])


if __name__ == "__main__":
    main()
