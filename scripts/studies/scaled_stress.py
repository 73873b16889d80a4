#!/usr/bin/python3
"""The shear stress of sheared ensembles in the froth's own units, over a window of t~.

A self-similar (scaling) sheared state has a stress that falls with the bubble size as
sigma / L, L = sqrt(<A>): this prints, per ensemble, the mean over each sample's rows in the
window of stress_xy sqrt(<A>) / sigma and of N1 sqrt(<A>) / sigma (sigma = 1 in froth's
stress columns), the ensemble mean with its standard error across samples, and the same for
the first and the second half of the window (in log t~) to show whether it is stationary.

usage: scaled_stress.py FROM TO ENSEMBLE_DIR [ENSEMBLE_DIR ...]"""
import csv
import math
import os
import statistics
import sys


def mean_se(xs):
    if not xs:
        return math.nan, math.nan
    if len(xs) == 1:
        return xs[0], math.nan
    return statistics.fmean(xs), statistics.stdev(xs) / math.sqrt(len(xs))


def sample_means(path, lo, hi):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if lo <= float(r["t_tilde"]) <= hi]
    if not rows:
        return None
    s = [float(r["stress_xy"]) * math.sqrt(float(r["mean_area"])) for r in rows]
    n = [float(r["n1"]) * math.sqrt(float(r["mean_area"])) for r in rows]
    return statistics.fmean(s), statistics.fmean(n)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    lo, hi = float(sys.argv[1]), float(sys.argv[2])
    mid = math.sqrt(lo * hi)
    print("ensemble, samples: stress_xy sqrt(<A>) [first half; second half], N1 sqrt(<A>)")
    for d in sys.argv[3:]:
        parts = {"all": (lo, hi), "first": (lo, mid), "second": (mid, hi)}
        out = {}
        for name, (a, b) in parts.items():
            vals = []
            for s in sorted(os.listdir(d)):
                p = os.path.join(d, s, "timeseries.csv")
                summary = os.path.join(d, s, "summary.json")
                if not s.startswith("sample_") or not os.path.exists(p) or not os.path.exists(summary):
                    continue
                if '"status": "finished"' not in open(summary).read():
                    continue
                m = sample_means(p, a, b)
                if m:
                    vals.append(m)
            out[name] = ([v[0] for v in vals], [v[1] for v in vals])
        s_all, n_all = out["all"]
        f = mean_se(out["first"][0])
        g = mean_se(out["second"][0])
        m, e = mean_se(s_all)
        mn, en = mean_se(n_all)
        print(f"{d}, {len(s_all)}: {m:.4f} +- {e:.4f} [{f[0]:.4f} +- {f[1]:.4f}; {g[0]:.4f} +- {g[1]:.4f}], "
              f"{mn:.4f} +- {en:.4f}")


if __name__ == "__main__":
    main()
