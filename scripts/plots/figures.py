#!/usr/bin/python3
"""Figures of a froth analysis (the tables `froth analyze` writes), as PNG and SVG in the
analysis directory. Called by `froth analyze`; by hand:

  scripts/plots/figures.py ANALYSIS_DIR

Needs Debian's python3-matplotlib for /usr/bin/python3. Every ensemble point carries its
standard error across samples as an error bar, and every figure says so. A point that fewer
samples than the ensemble's give (the last bins of a time series, rare side numbers) is drawn
hollow with its sample count beside it, [k]; one from a single sample has no error bar. Each
axis holds one quantity, named on it; logarithmic axes are labelled with plain numbers.
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker

    matplotlib.rcParams["svg.fonttype"] = "none"  # the SVGs keep their text as text
except ImportError:
    print("figures.py: matplotlib is missing for /usr/bin/python3 "
          "(apt-get install python3-matplotlib); the tables are written all the same", file=sys.stderr)
    sys.exit(3)  # froth analyze tells the user how to get the figures


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))

    def value(x):
        return float("nan") if x in ("", "null") else float(x)

    return {k: [value(r[k]) for r in rows] for k in (rows[0] if rows else [])}


CAPTION = "error bars: standard error of the ensemble mean; hollow: from [k] of the samples"


def errorbar(ax, x, y, e, counts=None, full=None, **kw):
    """Points with their standard errors. With counts (samples per point) and full (the
    ensemble's samples): the points from every sample filled, the others hollow with [k]
    beside them, without an error bar where k = 1."""
    n = getattr(ax, "_froth_series", 0)
    ax._froth_series = n + 1
    color = kw.pop("color", f"C{n % 10}")
    fmt = kw.pop("fmt", "o")
    label = kw.pop("label", None)
    counts = counts if counts is not None else [full] * len(x)
    whole = [i for i in range(len(x)) if full is None or counts[i] == full]
    few = [i for i in range(len(x)) if not (full is None or counts[i] == full) and not math.isnan(y[i])]

    def pick(idx, values):
        return [values[i] for i in idx]

    def bars(idx):
        return [0.0 if math.isnan(e[i]) or counts[i] == 1 else e[i] for i in idx]

    ax.errorbar(pick(whole, x), pick(whole, y), yerr=bars(whole), fmt=fmt, ms=4, capsize=2, color=color,
                label=label, **kw)
    if few:
        ax.errorbar(pick(few, x), pick(few, y), yerr=bars(few), fmt=fmt, ms=4, capsize=2, color=color,
                    mfc="none", **kw)
        for i in few:
            ax.annotate(f"[{int(counts[i])}]", (x[i], y[i]), xytext=(4, 3), textcoords="offset points",
                        fontsize=6, color=color)


def some(values):
    """Whether any value is a finite positive-or-negative number (a figure has data)."""
    return any(not math.isnan(v) for v in values)


def log_axis(ax, which):
    """A logarithmic axis labelled with plain numbers (0.1, 2, 500, 1000): at 1, 2, 5 per decade
    when it spans fewer than three decades, at the decades otherwise."""
    getattr(ax, f"set_{which}scale")("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    lo, hi = (ax.get_xlim() if which == "x" else ax.get_ylim())
    subs = (1.0, 2.0, 5.0) if lo > 0 and hi / lo < 1e3 else (1.0,)
    axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.NullFormatter())


def save(fig, out, name):
    for ax in fig.axes:  # one quantity per axis, named on it
        if not ax.get_xlabel() or not ax.get_ylabel():
            raise SystemExit(f"figures.py: {name}: an axis without its label")
    fig.text(0.5, 0.005, CAPTION, ha="center", va="bottom", fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=110)
    plt.close(fig)
    return name


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "analysis.json")) as f:
        a = json.load(f)
    b = table(os.path.join(out, "bins.csv"))
    c = table(os.path.join(out, "classes.csv"))
    t = [math.sqrt(lo * hi) for lo, hi in zip(b["t_lo"], b["t_hi"])]
    lo, hi = a["window"]["from"], a["window"]["to"]
    full = a["samples"]
    title = f"{full} samples; window t~ in [{lo:.3g}, {hi:.3g}]"
    made = []
    per_bin = dict(counts=b["samples"], full=full)
    # dtheta5 and the event columns come from the samples with n = 5 rows, with T2s, in a bin.
    per_bin_d5 = dict(counts=b["dtheta5_samples"], full=full) if "dtheta5_samples" in b else per_bin
    per_bin_t2 = dict(counts=b["t2_samples"], full=full) if "t2_samples" in b else per_bin

    def val(key):
        v = a.get(key, {})
        return v.get("value"), v.get("error")

    # <A> against t~ (linear axes: the scaling state is a straight line), with the fit.
    fig, ax = plt.subplots(figsize=(6, 4.4))
    errorbar(ax, t, b["mean_area"], b["mean_area_err"], label="ensemble, binned", **per_bin)
    g, ge = val("growth_amplitude")
    win = [(x, y) for x, y in zip(t, b["mean_area"]) if lo <= x <= hi and not math.isnan(y)]
    if g is not None and len(win) >= 2:
        mx = sum(x for x, _ in win) / len(win)
        my = sum(y for _, y in win) / len(win)
        xs = [lo, hi]
        ax.plot(xs, [my + g * (x - mx) for x in xs], "k-",
                label=f"slope {g:.4g} ± {ge if ge is not None else float('nan'):.2g}")
    ax.axvspan(lo, hi, color="0.9", zorder=0)
    ax.set_xlabel("t~ = t D sigma")
    ax.set_ylabel("<A> (mean bubble area)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    made.append(save(fig, out, "mean_area"))

    fig, ax = plt.subplots(figsize=(6, 4.4))
    errorbar(ax, t, b["bubbles"], b["bubbles_err"], **per_bin)
    ax.set_xlabel("t~")
    ax.set_ylabel("N (bubbles)")
    log_axis(ax, "x")
    log_axis(ax, "y")
    ax.set_title(title, fontsize=9)
    made.append(save(fig, out, "bubbles"))

    fig, axs = plt.subplots(1, 2, figsize=(11, 4.4))
    errorbar(axs[0], t, b["energy_ratio"], b["energy_ratio_err"], **per_bin)
    axs[0].set_ylabel("E / E_hex (film energy over the hexagonal froth's)")
    errorbar(axs[1], t, b["mu2"], b["mu2_err"], fmt="s", color="C1", **per_bin)
    axs[1].set_ylabel("mu2 (second moment of the side number)")
    for ax in axs:
        ax.axvspan(lo, hi, color="0.9", zorder=0)
        ax.set_xlabel("t~")
        log_axis(ax, "x")
    fig.suptitle(title, fontsize=9)
    made.append(save(fig, out, "energy_mu2"))

    fig, axs = plt.subplots(1, 2, figsize=(11, 4.4))
    for n, fmt in ((3, "o"), (4, "s"), (5, "^")):
        errorbar(axs[0], t, b[f"t2_{n}"], b[f"t2_{n}_err"], fmt=fmt, label=f"T2_{n}", **per_bin_t2)
    axs[0].set_ylim(-0.02, 1.02)
    axs[0].set_ylabel("fraction of T2s (sides at ell^2)")
    errorbar(axs[1], t, b["t1_t2_ratio"], b["t1_t2_ratio_err"], fmt="D", color="C3", **per_bin_t2)
    axs[1].set_ylabel("R_T1 / R_T2 (macroscopic T1s per T2)")
    for ax in axs:
        ax.set_xlabel("t~")
        ax.axvspan(lo, hi, color="0.9", zorder=0)
        log_axis(ax, "x")
    axs[0].legend(fontsize=8)
    fig.suptitle(title + " (bins without T2s left out)", fontsize=9)
    made.append(save(fig, out, "events"))

    gamma, D = a["model"].get("gamma"), a["model"].get("D")
    scale = gamma / D if gamma and D else 1.0
    n = c.get("n", [])
    if not some(b["dtheta5"]) or not n:
        # Runs made before structure.csv existed: no angle deviations or structure laws.
        print("figures: no structure by side number in these runs: only the time series drawn")
        print("figures: " + ", ".join(os.path.join(out, m + ".png") for m in made))
        return
    per_n = dict(counts=c["samples"], full=full) if "samples" in c else {}
    fig, ax = plt.subplots(figsize=(6, 4.4))
    y = [v * scale for v in b["dtheta5"]]
    e = [v * scale for v in b["dtheta5_err"]]
    errorbar(ax, t, y, e, label="ensemble, binned", **per_bin_d5)
    pts = [(x, v) for x, v in zip(t, y) if lo <= x <= hi and v > 0]
    if pts:
        x0, y0 = pts[len(pts) // 2]
        xs = [min(t), max(t)]
        ax.plot(xs, [y0 * (x / x0) ** -0.5 for x in xs], "k--", label="t~^(-1/2)")
    ax.set_xlabel("t~")
    ax.set_ylabel("|<Delta theta_5>| gamma / D (radians)")
    log_axis(ax, "x")
    log_axis(ax, "y")
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    made.append(save(fig, out, "dtheta5"))

    fig, ax = plt.subplots(figsize=(6, 4.4))
    errorbar(ax, n, c["dtheta_scaled"], c["dtheta_scaled_err"], **per_n)
    ax.axhline(0, color="0.6", lw=0.8)
    # Linear within +-1 (n = 5 sits at -1 by construction), logarithmic beyond: the few
    # triangles' large deviations would otherwise flatten every other class onto zero.
    ax.set_yscale("symlog", linthresh=1.0)
    ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("n (sides)")
    ax.set_ylabel("<Delta theta_n> / |<Delta theta_5>|")
    ax.set_title(title, fontsize=9)
    made.append(save(fig, out, "dtheta_scaled"))

    fig, axs = plt.subplots(1, 3, figsize=(12, 4.2))
    errorbar(axs[0], n, c["p"], c["p_err"])  # over every sample: where n is absent, p(n) = 0
    axs[0].set_ylabel("p(n)")
    errorbar(axs[1], n, c["area_ratio"], c["area_ratio_err"], **per_n)
    axs[1].set_ylabel("<A_n> / <A> (Lewis)")
    errorbar(axs[2], n, [k * m for k, m in zip(n, c["aboav_m"])],
             [k * m for k, m in zip(n, c["aboav_m_err"])], **per_n)
    aw, awe = val("aboav_a")
    axs[2].set_ylabel("n m(n) (Aboav-Weaire)")
    for ax in axs:
        ax.set_xlabel("n (sides)")
    if aw is not None:
        axs[2].set_title(f"a = {aw:.3g} ± {awe if awe is not None else float('nan'):.2g}", fontsize=9)
    fig.suptitle(title, fontsize=9)
    made.append(save(fig, out, "structure"))

    # The rates by side number: of the gas (against von Neumann's law and its angle-corrected
    # form) and of the area, each on its own axis; the area's both as the model's rate at the
    # rows and as the areas' change between rows (over the same untouched bubbles).
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.4))
    errorbar(axs[0], n, c["dndt"], c["dndt_err"], label="measured <dN/dt>_n", **per_n)
    axs[0].plot(n, c["dndt_von_neumann"], "k-", label="von Neumann D sigma (pi/3)(n-6)")
    errorbar(axs[0], n, c["dndt_angle"], c["dndt_angle_err"], fmt="x", label="angle-corrected", **per_n)
    axs[0].set_ylabel("<dN/dt>_n (gas per unit time)")
    axs[0].legend(fontsize=7)
    errorbar(axs[1], n, c["dadt"], c["dadt_err"], fmt="s", color="C2", label="instantaneous, at the rows", **per_n)
    if "dadt_track" in c:
        errorbar(axs[1], n, c["dadt_track"], c["dadt_track_err"], fmt="x", color="C3",
                 label="along the trajectory, between rows", **per_n)
        axs[1].legend(fontsize=7)
    axs[1].set_ylabel("<dA/dt>_n (area per unit time)")
    for ax in axs:
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("n (sides)")
    fig.suptitle(title, fontsize=9)
    made.append(save(fig, out, "von_neumann"))
    print("figures: " + ", ".join(os.path.join(out, m + ".png") for m in made))


if __name__ == "__main__":
    main()
