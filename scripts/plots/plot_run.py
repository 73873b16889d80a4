#!/usr/bin/python3
"""Plots a froth run: mean area <A> against t~ (linear axes, where the scaling state shows as a
straight line), the number of bubbles, E/E_hex and mu2 (log t~), and the topological-event
counters. Also fits <A> = a (t~ - t0) over the last decades of the run (or --window T1 T2) and
prints the growth amplitude a with its standard error.

usage: scripts/plots/plot_run.py RUNDIR [RUNDIR ...] [-o out.png] [--window T1 T2]
Needs Debian's python3-matplotlib (installed by scripts/setup/setup.sh)."""
import argparse
import csv
import math
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot_run.py needs matplotlib for /usr/bin/python3: apt-get install python3-matplotlib")


def load(run):
    with open(f"{run}/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def fit(t, a):
    """Least squares a = s t + c; returns slope, its standard error, intercept."""
    n = len(t)
    mt, ma = sum(t) / n, sum(a) / n
    stt = sum((x - mt) ** 2 for x in t)
    s = sum((x - mt) * (y - ma) for x, y in zip(t, a)) / stt
    c = ma - s * mt
    res = sum((y - s * x - c) ** 2 for x, y in zip(t, a))
    se = math.sqrt(res / (n - 2) / stt) if n > 2 else float("nan")
    return s, se, c


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", default="run.png")
    ap.add_argument("--window", nargs=2, type=float, help="t~ window of the linear fit")
    args = ap.parse_args()
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for run in args.runs:
        d = load(run)
        t, A = d["t_tilde"], d["mean_area"]
        label = run.rstrip("/").split("/")[-1]
        ax[0][0].plot(t, A, ".-", ms=3, label=label)
        ax[0][1].loglog([x for x in t if x > 0], [n for x, n in zip(t, d["bubbles"]) if x > 0], label=label)
        ax[1][0].semilogx([x for x in t if x > 0], [e for x, e in zip(t, d["energy_ratio"]) if x > 0], label=f"{label} E/E_hex")
        ax[1][0].semilogx([x for x in t if x > 0], [m for x, m in zip(t, d["mu2"]) if x > 0], "--", label=f"{label} mu2")
        # One colour per counter, one line style per run, so the legend holds for every run.
        style = ("-", "--", ":", "-.")[args.runs.index(run) % 4]
        for key, colour in (("t1_total", "C0"), ("t1_macro", "C1"), ("t1_reverted", "C5"),
                            ("t2_3", "C2"), ("t2_4", "C3"), ("t2_5", "C4")):
            if key in d:
                ax[1][1].semilogx([x for x in t if x > 0], [v for x, v in zip(t, d[key]) if x > 0],
                                  style, color=colour, label=key if run == args.runs[0] else None)
        if args.window:
            lo, hi = args.window
        else:  # the last decade and a half of the run
            lo, hi = t[-1] / 30.0, t[-1]
        sel = [(x, y) for x, y in zip(t, A) if lo <= x <= hi]
        if len(sel) >= 3:
            s, se, c = fit([x for x, _ in sel], [y for _, y in sel])
            print(f"{run}: <A>/(t~ - t0) = {s:.4g} +- {se:.2g} over t~ in [{lo:.4g}, {hi:.4g}] "
                  f"({len(sel)} rows), t0 = {-c / s:.4g}")
            ax[0][0].plot([lo, hi], [s * lo + c, s * hi + c], "k--", lw=1)
    ax[0][0].set(xlabel="t~ = t D sigma", ylabel="<A>", title="mean area (linear: scaling state)")
    ax[0][1].set(xlabel="t~", ylabel="bubbles N")
    ax[1][0].set(xlabel="t~", ylabel="E/E_hex, mu2")
    if len(args.runs) > 1:  # the line style of each run, in black
        for i, r in enumerate(args.runs):
            ax[1][1].plot([], [], ("-", "--", ":", "-.")[i % 4], color="k",
                          label=r.rstrip("/").split("/")[-1])
    ax[1][1].set(xlabel="t~", ylabel="events so far", title="events (T2_n: n sides at ell^2)")
    for a in ax.flat:
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
