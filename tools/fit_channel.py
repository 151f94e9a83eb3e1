#!/usr/bin/python3
"""Fits the uwbsim channel model (sim/channel_model.{h,cc}) to the real data in ../shared/data.

Reproducible: fixed seed, Debian's python3-numpy and python3-scipy only.
    /usr/bin/python3 tools/fit_channel.py [--data ../shared/data] [--seed 1]

Three fits:
  1. Powers (reported domain) against ewine_features.csv (DWM1000, ch 2, PRF 64, 7 indoor sites), per
     class (LOS / NLOS) and per distance bin: the means and standard deviations of fp, rx and rssd. The
     model is simulated here with a numpy replica of ChannelModel's power path (same formulas, same
     order); tests/sim/channel_calibration_test.cc checks the C++ model itself against eWINE, so a
     replica that drifted from the C++ code would be caught there.
     eWINE has no ground-truth distance: its measured range_m is used as the path length (under NLOS
     it contains the NLOS bias, a few decimetres on metres, which we neglect).
     The NLOS class is reproduced with the calibration geometry of sim/ewine_calibration.h: one
     crossing of an "eWINE obstruction" whose full first-path loss and the distance over which it
     ramps up (lighter, partial obstructions at short range) are fitted here together with the model's
     per-metre NLOS first-path loss.
  2. LOS range noise against hanyang_los_trajA_case1.csv (DWM1001, ch 5, 10 Hz, LOS, RTK ground
     truth): white + AR(1) split and correlation time from the robust variogram of the range error at
     short lags (0.1 .. 0.8 s, where the slow ground-truth errors barely contribute), and the growth
     of sigma with distance from the lag-1 variogram per distance bin.
  3. The rest of the Hanyang LOS error (issue 10, fit_los_error): per-anchor bias, a slow per-anchor AR(1)
     and gross short bursts (numpy only: --range-only runs just the Hanyang fits).
  The NLOS range bias cannot be fitted: neither file has ground truth under NLOS. Those defaults are
  assumptions (see sim/README.md).
Prints the fitted values, the C++ defaults to paste into sim/channel_model.h, and a replica table.
"""
import argparse
import os
import sys

import numpy as np

# Distance bins (m) used for the per-bin fit and the side-by-side tables (also in bench/calibration).
BINS = [0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0]
MIN_BIN_ROWS = 50

# Fixed by the model / data, not fitted (see sim/README.md for the sources).
FIXED = dict(
    min_distance_m=0.1,       # assumption: near field, eWINE has ranges down to 0 m
    fp_floor_dbm=-118.5,      # lowest fp in eWINE (-118.50 dBm)
    power_quantum_db=0.5,     # LinkTrack reports 0.5 dB steps
)

# name, initial value, lower bound, upper bound
POWER_PARAMS = [
    ("fp_ref_dbm", -80.0, -100.0, -60.0),
    ("fp_slope", 1.2, 0.0, 4.0),
    ("mp_ref_dbm", -79.0, -100.0, -60.0),
    ("mp_slope", 1.0, 0.0, 4.0),
    ("fp_sigma_los_db", 3.0, 0.0, 15.0),
    ("mp_sigma_los_db", 2.0, 0.0, 15.0),
    ("fp_ceiling_dbm", -80.0, -90.0, -70.0),
    ("fp_saturation_db", 2.0, 0.05, 10.0),
    ("rx_ceiling_dbm", -77.5, -90.0, -70.0),
    ("rx_saturation_db", 1.5, 0.05, 10.0),
    ("ewine_obstruction_loss_db", 5.0, 0.0, 40.0),
    ("ewine_obstruction_ramp_m", 2.0, 0.1, 10.0),
    ("nlos_fp_loss_db_per_m", 1.0, 0.0, 10.0),
    ("mp_loss_fraction", 0.4, 0.0, 1.0),
    ("fp_sigma_nlos_db", 6.0, 0.0, 20.0),
    ("mp_sigma_nlos_db", 4.0, 0.0, 20.0),
]
NAMES = [p[0] for p in POWER_PARAMS]


def softplus(u):
    return np.logaddexp(0.0, u)


def saturate(x, ceiling, softness):
    """The module's compressing estimate: ~x well below the ceiling, -> ceiling above it."""
    return ceiling - softness * softplus((ceiling - x) / softness)


def simulate(p, d, nlos, z_fp, z_mp):
    """numpy replica of ChannelModel's power path. Returns fp, rx (reported) and a detected mask."""
    log_d = 10.0 * np.log10(np.maximum(d, FIXED["min_distance_m"]))
    # Calibration geometry (sim/ewine_calibration.h): the obstruction's crossing, and so its loss, ramps
    # up linearly with distance until ewine_obstruction_ramp_m.
    material = np.where(nlos, p["ewine_obstruction_loss_db"] *
                        np.minimum(1.0, d / p["ewine_obstruction_ramp_m"]), 0.0)
    per_m = np.where(nlos, p["nlos_fp_loss_db_per_m"] * d, 0.0)  # first path only
    fp = p["fp_ref_dbm"] - p["fp_slope"] * log_d - material - per_m + np.where(
        nlos, p["fp_sigma_nlos_db"], p["fp_sigma_los_db"]) * z_fp
    mp = p["mp_ref_dbm"] - p["mp_slope"] * log_d - p["mp_loss_fraction"] * material + np.where(
        nlos, p["mp_sigma_nlos_db"], p["mp_sigma_los_db"]) * z_mp
    detected = fp >= FIXED["fp_floor_dbm"]
    rx = 10.0 * np.logaddexp(fp * np.log(10) / 10, mp * np.log(10) / 10) / np.log(10)
    q = FIXED["power_quantum_db"]
    fp_r = np.round(np.maximum(saturate(fp, p["fp_ceiling_dbm"], p["fp_saturation_db"]),
                               FIXED["fp_floor_dbm"]) / q) * q
    rx_r = np.round(np.maximum(saturate(rx, p["rx_ceiling_dbm"], p["rx_saturation_db"]),
                               FIXED["fp_floor_dbm"]) / q) * q
    return fp_r, rx_r, detected


def moments(d, fp, rx):
    """Per bin: n, then (mean, std) of fp, rx, rssd."""
    rssd = rx - fp
    out = []
    for lo, hi in zip(BINS[:-1], BINS[1:]):
        s = (d >= lo) & (d < hi)
        n = int(s.sum())
        if n < MIN_BIN_ROWS:
            out.append(None)
            continue
        out.append((n, [(v[s].mean(), v[s].std()) for v in (fp, rx, rssd)]))
    overall = (len(d), [(v.mean(), v.std()) for v in (fp, rx, rssd)])
    return out, overall


def fit_powers(ewine, seed):
    from scipy.optimize import least_squares  # only the power fit needs scipy
    rng = np.random.default_rng(seed)
    reps = 2  # common random numbers: the same normals at every evaluation, 2 draws per real row
    d_all = np.concatenate([ewine["range_m"]] * reps)
    nlos_all = np.concatenate([ewine["nlos"] == 1] * reps)
    z_fp = rng.standard_normal(len(d_all))
    z_mp = rng.standard_normal(len(d_all))
    real = {}
    for c in (0, 1):
        m = ewine["nlos"] == c
        real[c] = moments(ewine["range_m"][m], ewine["fp_rssi_dbm"][m], ewine["rx_rssi_dbm"][m])

    def residuals(x):
        p = dict(zip(NAMES, x))
        fp, rx, ok = simulate(p, d_all, nlos_all, z_fp, z_mp)
        res = []
        for c in (0, 1):
            m = (nlos_all == (c == 1)) & ok
            syn_bins, syn_all = moments(d_all[m], fp[m], rx[m])
            n_class = real[c][1][0]
            for rb, sb in zip(real[c][0], syn_bins):
                if rb is None:
                    continue
                w = np.sqrt(rb[0] / n_class)
                for (rm, rs), (sm, ss) in zip(rb[1], sb[1] if sb else [(0, 0)] * 3):
                    res += [w * (sm - rm), w * (ss - rs)]
            for (rm, rs), (sm, ss) in zip(real[c][1][1], syn_all[1]):
                res += [2.0 * (sm - rm), 2.0 * (ss - rs)]
            # Keep the lost share small: eWINE rows are all detections.
            res.append(10.0 * (1.0 - m.sum() / (nlos_all == (c == 1)).sum()))
        return np.array(res)

    x0 = np.array([p[1] for p in POWER_PARAMS])
    lb = np.array([p[2] for p in POWER_PARAMS])
    ub = np.array([p[3] for p in POWER_PARAMS])
    result = least_squares(residuals, x0, bounds=(lb, ub), diff_step=1e-3, x_scale="jac", max_nfev=400)
    p = dict(zip(NAMES, result.x))
    fp, rx, ok = simulate(p, d_all, nlos_all, z_fp, z_mp)
    syn = {}
    for c in (0, 1):
        m = (nlos_all == (c == 1)) & ok
        syn[c] = moments(d_all[m], fp[m], rx[m])
    return p, real, syn, result


def robust_var(x):
    x = x[np.isfinite(x)]
    return (1.4826 * np.median(np.abs(x - np.median(x)))) ** 2


def fit_range_noise(han):
    """White + AR(1) LOS range noise from the robust variogram of the Hanyang range error."""
    lags = np.arange(1, 9)
    dt_nominal = 0.1
    gamma = np.zeros(len(lags))
    per_bin = []
    diffs_by_lag = {k: [] for k in lags}
    lag1_by_range = []
    for a in np.unique(han["anchor_id"]):
        m = han[han["anchor_id"] == a]
        t, e, r = m["t_s"], m["range_err_m"], m["gt_range_m"]
        for k in lags:
            dt = t[k:] - t[:-k]
            ok = np.abs(dt - k * dt_nominal) < 0.3 * dt_nominal  # regular sampling only
            diffs_by_lag[k].append((e[k:] - e[:-k])[ok])
            if k == 1:
                lag1_by_range.append(np.stack([r[1:][ok], (e[1:] - e[:-1])[ok]], axis=1))
    for i, k in enumerate(lags):
        gamma[i] = robust_var(np.concatenate(diffs_by_lag[k])) / 2.0
    # gamma(k) = s_w^2 + s_a^2 (1 - exp(-k dt / tau)) for k >= 1.

    def res(x):
        sw2, sa2, tau = x
        return gamma - (sw2 + sa2 * (1.0 - np.exp(-lags * dt_nominal / tau)))

    from scipy.optimize import least_squares
    sol = least_squares(res, [gamma[0] / 2, gamma[-1], 0.3], bounds=([0, 0, 0.01], [1, 1, 10]))
    sw2, sa2, tau = sol.x
    sigma_total = np.sqrt(sw2 + sa2)
    # Growth of sigma with distance: lag-1 variogram per range bin, scaled to the total sigma.
    lr = np.concatenate(lag1_by_range)
    edges = [0, 10, 20, 30, 40, 60]
    centers, sig = [], []
    scale = np.sqrt((sw2 + sa2) / gamma[0])
    for lo, hi in zip(edges[:-1], edges[1:]):
        s = (lr[:, 0] >= lo) & (lr[:, 0] < hi)
        if s.sum() < 100:
            continue
        centers.append(np.median(lr[s, 0]))
        sig.append(np.sqrt(robust_var(lr[s, 1]) / 2.0) * scale)
    slope, intercept = np.polyfit(centers, sig, 1)
    return dict(sigma_total_m=sigma_total, ar1_variance_fraction=sa2 / (sw2 + sa2), ar1_tau_s=tau,
                sigma_per_m=max(0.0, slope), sigma_at_0_m=max(0.0, intercept), gamma=gamma,
                bins=list(zip(centers, sig)))


def fit_los_error(han, sigma_fast_m):
    """The rest of the Hanyang LOS error beyond the fast white + AR(1) noise (issue 10): per-anchor bias,
    a slow per-anchor AR(1) (the range-dependent bias the fast noise does not show), and gross bursts.

    - Per-anchor bias: the median error of each anchor; their mean (common offset) and SD (module to
      module).
    - Slow AR(1): total robust SD of each anchor's error about its median (gross rows removed) minus the
      fast sigma in quadrature; its time constant from the robust variogram at lags 1..60 s (grid
      search, the fast part held fixed).
    - Gross errors: rows with |error| > 1 m. They come in bursts of consecutive reports on one anchor
      (a new burst when the previous gross row of that anchor is > 0.5 s before), all shorter than the
      truth, by a fraction of the true range: onset rate per anchor-second, burst duration, fraction range.
    """
    out = {}
    medians, robust_sd, t_span = [], [], 0.0
    lag_s = np.array([1, 2, 3, 5, 8, 12, 20, 30, 45, 60], dtype=float)
    gam_sum = np.zeros(len(lag_s))
    gam_n = np.zeros(len(lag_s))
    bursts, burst_len, fractions, gross_rows = 0, [], [], 0
    for a in np.unique(han["anchor_id"]):
        m = han[han["anchor_id"] == a]
        t, e, r = m["t_s"], m["range_err_m"], m["gt_range_m"]
        t_span += t[-1] - t[0]
        gross = np.abs(e) > 1.0
        gross_rows += gross.sum()
        last_t, start_t = -1e9, 0.0
        for ti, ei, ri in zip(t[gross], e[gross], r[gross]):
            if ti - last_t > 0.5:
                if bursts and last_t > 0:
                    burst_len.append(last_t - start_t + 0.1)
                bursts += 1
                start_t = ti
            last_t = ti
            fractions.append(-ei / ri)
        if last_t > 0:
            burst_len.append(last_t - start_t + 0.1)
        ok = ~gross
        t, e = t[ok], e[ok]
        medians.append(np.median(e))
        robust_sd.append(np.sqrt(robust_var(e)))
        for i, L in enumerate(lag_s):
            j = np.searchsorted(t, t + L)
            valid = j < len(t)
            d = e[j[valid]] - e[valid]
            gam_sum[i] += robust_var(d) / 2.0 * valid.sum()
            gam_n[i] += valid.sum()
    gamma = gam_sum / gam_n
    medians = np.array(medians)
    out["range_bias_m"] = float(medians.mean())
    out["anchor_bias_sd_m"] = float(medians.std(ddof=1))
    total_sd = float(np.median(robust_sd))
    slow2 = max(0.0, total_sd ** 2 - sigma_fast_m ** 2)
    out["slow_sigma_m"] = float(np.sqrt(slow2))
    taus = np.linspace(1.0, 120.0, 239)
    cost = [np.sum((gamma - (sigma_fast_m ** 2 + slow2 * (1 - np.exp(-lag_s / tau)))) ** 2) for tau in taus]
    out["slow_tau_s"] = float(taus[int(np.argmin(cost))])
    out["gamma_long"] = list(zip(lag_s, np.sqrt(gamma)))
    out["gross_row_fraction"] = gross_rows / len(han)
    out["gross_error_rate_hz"] = bursts / t_span
    out["gross_error_duration_s"] = float(np.median(burst_len))
    out["gross_error_min_fraction"] = float(np.min(fractions))
    out["gross_error_max_fraction"] = float(np.max(fractions))
    out["gross_bursts"] = bursts
    spans = []
    for a in np.unique(han["anchor_id"]):
        e = han[han["anchor_id"] == a]["range_err_m"]
        p10, p90 = np.percentile(e, [10, 90])
        spans.append(p90 - p10)
    out["span_10_90_m"] = spans
    return out


def window_std_check(han, noise, seed):
    """The 0.5 s STD feature: real Hanyang range errors vs the fitted white + AR(1) noise at 10 Hz."""
    real = []
    for a in np.unique(han["anchor_id"]):
        m = han[han["anchor_id"] == a]
        t, e = m["t_s"], m["range_err_m"]
        j = 0
        for i in range(len(t)):
            while t[i] - t[j] > 0.5:
                j += 1
            if i - j + 1 >= 4:
                real.append(e[j:i + 1].std())
    rng = np.random.default_rng(seed)
    n, f, tau, sigma = 200000, noise["ar1_variance_fraction"], noise["ar1_tau_s"], noise["sigma_at_0_m"]
    a = np.exp(-0.1 / tau)
    z = np.empty(n)
    z[0] = rng.standard_normal()
    innov = rng.standard_normal(n) * np.sqrt(1 - a * a)
    for i in range(1, n):
        z[i] = a * z[i - 1] + innov[i]
    x = sigma * (np.sqrt(f) * z + np.sqrt(1 - f) * rng.standard_normal(n))
    x = np.round(x * 1000) / 1000  # 1 mm reports
    syn = np.lib.stride_tricks.sliding_window_view(x, 6).std(axis=1)  # 6 reports = 0.5 s at 10 Hz
    return np.percentile(real, [50, 75, 90]), np.percentile(syn, [50, 75, 90])


def print_table(real, syn, title):
    print(f"\n{title}")
    print("| class | bin (m) | n real | fp real | fp syn | rx real | rx syn | rssd real | rssd syn |")
    print("|---|---|---|---|---|---|---|---|---|")
    for c in (0, 1):
        name = "NLOS" if c else "LOS"
        rows = list(zip(BINS[:-1], BINS[1:], real[c][0], syn[c][0])) + [("all", "", real[c][1], syn[c][1])]
        for lo, hi, rb, sb in rows:
            if rb is None or sb is None:
                continue
            cells = []
            for (rm, rs), (sm, ss) in zip(rb[1], sb[1]):
                cells += [f"{rm:.1f} ± {rs:.1f}", f"{sm:.1f} ± {ss:.1f}"]
            label = f"{lo}–{hi}" if hi != "" else "all"
            print(f"| {name} | {label} | {rb[0]} | " + " | ".join(cells) + " |")


def print_los_error(los):
    print("LOS error beyond the fast noise (Hanyang, gross rows |e| > 1 m removed where noted):")
    print("  10-90 % span per anchor (m): " + " ".join(f"{v:.3f}" for v in los["span_10_90_m"]))
    print("  sqrt variogram at long lags (s: m): " + " ".join(f"{L:.0f}: {g:.3f}" for L, g in los["gamma_long"]))
    print(f"  gross rows {100 * los['gross_row_fraction']:.2f} %, {los['gross_bursts']} bursts")
    for k in ("range_bias_m", "anchor_bias_sd_m", "slow_sigma_m", "slow_tau_s", "gross_error_rate_hz",
              "gross_error_duration_s", "gross_error_min_fraction", "gross_error_max_fraction"):
        print(f"  double {k} = {los[k]:.4f};")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--range-only", action="store_true",
                    help="only the Hanyang range-error fits (numpy only; the power fit needs scipy)")
    args = ap.parse_args()
    ewine_path = os.path.join(args.data, "ewine_features.csv")
    han_path = os.path.join(args.data, "hanyang_los_trajA_case1.csv")
    for path in (ewine_path, han_path):
        if not os.path.exists(path):
            sys.exit(f"fit_channel.py: {path}: not found (pass --data DIR)")
    ewine = np.genfromtxt(ewine_path, delimiter=",", names=True)
    han = np.genfromtxt(han_path, delimiter=",", names=True)

    if args.range_only:
        print_los_error(fit_los_error(han, 0.034))
        return
    p, real, syn, result = fit_powers(ewine, args.seed)
    noise = fit_range_noise(han)
    print_los_error(fit_los_error(han, noise["sigma_at_0_m"]))

    print(f"power fit: cost {result.cost:.3f}, {result.nfev} evaluations, status {result.status}")
    for k in NAMES:
        print(f"  {k:28s} {p[k]:9.3f}")
    print("range noise fit (Hanyang LOS):")
    print("  variogram (m^2) lags 1..8:", " ".join(f"{g:.5f}" for g in noise["gamma"]))
    for c, s in noise["bins"]:
        print(f"  sigma at {c:5.1f} m: {s:.4f} m")
    for k in ("sigma_total_m", "sigma_at_0_m", "sigma_per_m", "ar1_variance_fraction", "ar1_tau_s"):
        print(f"  {k:28s} {noise[k]:9.4f}")
    real_w, syn_w = window_std_check(han, noise, args.seed)
    print("0.5 s STD of the LOS range error at 10 Hz, median / p75 / p90 (m):")
    print("  Hanyang real: " + " / ".join(f"{v:.4f}" for v in real_w))
    print("  fitted model: " + " / ".join(f"{v:.4f}" for v in syn_w))
    print("\nC++ defaults (sim/channel_model.h):")
    for k in NAMES:
        if k.startswith("ewine_obstruction"):
            print(f"  // calibration geometry (sim/ewine_calibration.h): {k} = {p[k]:.2f}")
        else:
            print(f"  double {k} = {p[k]:.2f};")
    # Issue 10: a crossing's loss spreads per report (ChannelOptions::material_loss_cv) and, with it, a
    # crossed path's fp shadowing is the LOS one. The replica above keeps the earlier form (the whole NLOS
    # spread in fp_sigma_nlos_db); the spread is the NLOS excess of that fit on the full eWINE obstruction.
    # tests/sim/channel_calibration_test.cc checks the C++ model with the split against eWINE.
    cv = np.sqrt(max(0.0, p["fp_sigma_nlos_db"] ** 2 - p["fp_sigma_los_db"] ** 2)) / p["ewine_obstruction_loss_db"]
    print(f"  double material_loss_cv = {cv:.2f};")
    print(f"  double sigma_los_m = {noise['sigma_at_0_m']:.3f};")
    print(f"  double sigma_per_m = {noise['sigma_per_m']:.4f};")
    print(f"  double ar1_variance_fraction = {noise['ar1_variance_fraction']:.2f};")
    print(f"  double ar1_tau_s = {noise['ar1_tau_s']:.2f};")
    print_table(real, syn, "Replica (numpy) vs eWINE, mean ± std, dBm / dB:")


if __name__ == "__main__":
    main()
