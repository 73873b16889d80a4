#!/usr/bin/python3
"""Coarsening under steady shear at fixed Peclet numbers, ensemble against ensemble (docs/shear.md).

Of `froth analyze` directories, one per Pe (each with bins.csv, classes.csv and analysis.json):
the scaled mean area <A>/A0, mu2, E/E_hex and |<Delta_theta_5>| gamma / D against t~, each log bin
with its standard error across samples, one curve per Pe (the analysis window shaded), and by
side number the root-mean-square miss of von Neumann's law and of the angle-corrected law,
bubble by bubble, over the window.

usage: plot_pe_study.py CHART.png LABEL=ANALYSIS_DIR [LABEL=ANALYSIS_DIR ...]"""
import csv
import json
import math
import os
import sys

from froth_pyplot import pyplot


def number(x):
    return math.nan if x in ("", "null", "nan", None) else float(x)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    args = sys.argv[1:]
    if len(args) < 2 or any("=" not in a for a in args[1:]):
        sys.exit(__doc__)
    chart, points = args[0], [a.split("=", 1) for a in args[1:]]
    plt = pyplot("plot_pe_study.py")
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    panels = [("mean_area", "<A> / A0", True), ("mu2", "mu2", False), ("energy_ratio", "E / E_hex", False),
              ("dtheta5", "|<Delta_theta_5>| gamma / D", True)]
    colours = ["black", "tab:blue", "tab:red", "tab:green", "tab:purple"]
    for i, (label, folder) in enumerate(points):
        bins = read_csv(os.path.join(folder, "bins.csv"))
        info = json.load(open(os.path.join(folder, "analysis.json")))
        model = info.get("model") or {}
        a0 = number(bins[0]["mean_area"])
        gamma_over_d = number(model.get("gamma", 1.0)) / number(model.get("D", 0.2))
        t = [math.sqrt(number(b["t_lo"]) * number(b["t_hi"])) for b in bins]
        c = colours[i % len(colours)]
        for ax, (key, name, log) in zip(axes.flat[:4], panels):
            scale = 1.0 / a0 if key == "mean_area" else gamma_over_d if key == "dtheta5" else 1.0
            y = [abs(number(b[key])) * scale for b in bins]
            e = [number(b[key + "_err"]) * scale for b in bins]
            ax.errorbar(t, y, yerr=e, fmt="o-", ms=3, lw=1, color=c, capsize=2, label=label)
            ax.set_xscale("log")
            if log:
                ax.set_yscale("log")
            ax.set_xlabel("t~")
            ax.set_ylabel(name)
            w = info.get("window") or {}
            if i == 0 and "from" in w:
                ax.axvspan(w["from"], w["to"], color="0.92", zorder=0)
        classes = read_csv(os.path.join(folder, "classes.csv"))
        ns = [int(r["n"]) for r in classes if math.isfinite(number(r.get("dndt_angle_rms")))]
        rows = [r for r in classes if math.isfinite(number(r.get("dndt_angle_rms")))]
        ds = number(model.get("D", 0.2)) * number(model.get("sigma", 1.0))
        ax = axes.flat[4]
        ax.errorbar(ns, [number(r["dndt_von_neumann_rms"]) / ds for r in rows],
                    yerr=[number(r["dndt_von_neumann_rms_err"]) / ds for r in rows], fmt="s--", ms=4,
                    color=c, capsize=2, label=f"{label}: von Neumann")
        ax.errorbar(ns, [number(r["dndt_angle_rms"]) / ds for r in rows],
                    yerr=[number(r["dndt_angle_rms_err"]) / ds for r in rows], fmt="o-", ms=4, color=c,
                    capsize=2, label=f"{label}: angle-corrected")
    w = json.load(open(os.path.join(points[0][1], "analysis.json"))).get("window") or {}
    if "from" in w:
        window = (w["from"], w["to"])
        axes.flat[0].plot(*guide(axes.flat[0], window), color="0.4", lw=1.2, ls=":", label="slope 1")
        axes.flat[3].plot(*guide(axes.flat[3], window, -0.5), color="0.4", lw=1.2, ls=":", label="slope -1/2")
    ax = axes.flat[4]
    ax.set_yscale("log")
    ax.set_xlabel("sides n")
    ax.set_ylabel("rms over bubbles of dN_b/dt - law, / (D sigma)")
    ax.legend(fontsize=7)
    for ax in axes.flat[:4]:
        ax.legend(fontsize=8)
    axes.flat[5].axis("off")
    lines = ["over the window (analysis.json, mean +- standard error):", ""]
    for label, folder in points:
        info = json.load(open(os.path.join(folder, "analysis.json")))

        def val(key):
            v = info.get(key) or {}
            return "n/a" if v.get("value") is None else f"{v['value']:.3g} +- {v['error']:.2g}"
        lines.append(f"{label}: amplitude {val('growth_amplitude')}, mu2 {val('mu2')},")
        lines.append(f"   E/E_hex {val('energy_ratio')}, dtheta5 exponent {val('dtheta5_exponent')}")
    axes.flat[5].text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=8)
    fig.suptitle("coarsening under steady shear at fixed Pe = rate <A> / (D sigma); "
                 "error bars: standard error of the ensemble mean")
    fig.tight_layout()
    fig.savefig(chart, dpi=110)
    print(chart)


def guide(ax, window, slope=1.0):
    """A line of the given log-log slope over the analysis window, through the geometric mean of
    the data there."""
    lo, hi = window
    pts = [(x, y) for line in ax.get_lines() for x, y in zip(line.get_xdata(), line.get_ydata())
           if lo <= x <= hi and y > 0]
    if not pts:
        return [], []
    xm = math.sqrt(lo * hi)
    ym = math.exp(sum(math.log(y) for _, y in pts) / len(pts))
    return [lo, hi], [ym * (lo / xm) ** slope, ym * (hi / xm) ** slope]


if __name__ == "__main__":
    main()
