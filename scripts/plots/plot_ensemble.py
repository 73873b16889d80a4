#!/usr/bin/python3
"""The ensemble chart of `froth bench ensemble`: per observable, the error of each case's
ensemble mean (its mean difference from the reference over the same seeds, with its standard
error as a bar) against CPU seconds per sample, log-log, one line per method and model level;
the dashed line is the noise floor, the standard error of the reference ensemble's mean, and
the star the reference's CPU time at its floor. Cases with failed samples are marked x at the top,
errors of exactly zero sit on the bottom edge.

usage: scripts/plots/plot_ensemble.py ensemble.csv ensemble.png
Needs Debian's python3-matplotlib for /usr/bin/python3 (exit status 3 without it)."""
import math
import sys

from froth_pyplot import method_style, pyplot, table_rows

plt = pyplot("plot_ensemble.py")
import matplotlib.ticker

LABELS = {"bubbles": "N", "mean_area": "mean area", "energy_ratio": "E / E_hex", "mu2": "mu2",
          "t2_triangle_share": "share of T2s that are triangles", "t2_4_share": "share of T2_4",
          "t2_5_share": "share of T2_5", "t1_macro": "macroscopic T1s", "t1_total": "all T1s",
          "p4": "p(4)", "p5": "p(5)", "p6": "p(6)", "p7": "p(7)", "p8": "p(8)", "dtheta5": "|<Delta_theta_5>|",
          "t_window_start": "t~ entering the window", "t_window_end": "t~ leaving the window"}


def num(s):
    try:
        return float(s)
    except ValueError:
        return math.nan


def main():
    rows = table_rows(__doc__)
    if not rows:
        sys.exit("no rows in " + sys.argv[1])
    ref_case = rows[0]["case"]
    observables = list(dict.fromkeys(r["observable"] for r in rows))
    # --converged: errors against the limit of a vanishing step, the reference among the cases
    # at its own error against it.
    limit = any(math.isfinite(num(r.get("limit_error", ""))) for r in rows)
    # --window: the state's observables over each sample's window, the counts over whole runs.
    window = rows[0].get("window") or "end"
    where = "at the end" if window == "end" else f"over the window {window} (process counts: whole runs)"
    err_key, se_key = ("limit_error", "limit_error_se") if limit else ("error", "error_se")
    cols = 4
    nrows = (len(observables) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(16, 4.0 * nrows), dpi=80, squeeze=False)
    samples = rows[0]["samples"]
    for k, obs in enumerate(observables):
        ax = axes[k // cols][k % cols]
        rs = [r for r in rows if r["observable"] == obs]
        ref = [r for r in rs if r["case"] == ref_case][0]
        floor = num(ref["floor"])
        ref_cpu = num(ref["cpu_s"])
        cases = [r for r in rs if r["case"] != ref_case or limit]
        errs = [abs(num(r[err_key])) for r in cases if math.isfinite(num(r[err_key]))]
        tops = [e for e in errs + [floor] if math.isfinite(e) and e > 0]
        top = max(tops) * 3 if tops else 1.0
        bottom = min(tops) / 10 if tops else 1e-3
        series = {}
        for r in cases:
            series.setdefault((r["method"], r["level"]), []).append(r)
        for (method, level), group in series.items():
            group.sort(key=lambda r: num(r["setting"]))
            ok = [r for r in group if r["finished"] == r["samples"] and math.isfinite(num(r[err_key]))]
            bad = [r for r in group if r not in ok]
            style, tag = method_style(method, level)
            line = None
            if ok:
                x = [num(r["cpu_s"]) for r in ok]
                y = [max(abs(num(r[err_key])), bottom) for r in ok]
                e = [num(r[se_key]) if math.isfinite(num(r[se_key])) else 0.0 for r in ok]
                lo = [min(ei, yi - bottom * 0.999) for ei, yi in zip(e, y)]
                line = ax.errorbar(x, y, yerr=[lo, e], fmt=style, label=tag, markersize=5, capsize=2)[0]
                for xi, yi, r in zip(x, y, ok):
                    ax.annotate(r["setting"], (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=7)
            if bad:
                color = line.get_color() if line else None
                ax.plot([num(r["cpu_s"]) if math.isfinite(num(r["cpu_s"])) else ref_cpu for r in bad],
                        [top] * len(bad), "x", color=color, markersize=9,
                        label=None if ok else tag + " (failed samples)")
        if math.isfinite(floor) and floor > 0:
            ax.axhline(floor, color="k", linestyle="--", linewidth=1, label="noise floor")
            if math.isfinite(ref_cpu) and not limit:
                ax.plot([ref_cpu], [floor], "k*", markersize=11, label=f"reference ({ref_case}) at its floor")
        cpus = [num(r["cpu_s"]) for r in rs if math.isfinite(num(r["cpu_s"])) and num(r["cpu_s"]) > 0]
        ax.set_xscale("log")
        ax.set_yscale("log")
        if cpus:
            ax.set_xlim(min(cpus) / 1.6, max(cpus) * 1.6)
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
            lambda v, _: f"{v:g}" if f"{v:g}"[0] in "25" else ""))
        ax.set_ylim(bottom, top * 1.5)
        ax.set_xlabel("CPU seconds per sample (one thread)")
        ax.set_ylabel("|error| of the ensemble mean")
        ax.set_title(LABELS.get(obs, obs), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    for k in range(len(observables), nrows * cols):
        axes[k // cols][k % cols].axis("off")
    spare = len(observables) < nrows * cols
    (axes[-1][-1] if spare else axes[0][0]).legend(handles, labels, fontsize=8 if spare else 7,
                                                   loc="center" if spare else "best")
    if limit:
        fig.suptitle(f"ensemble observables {where}, {samples} seeds, against the limit 2 x(dt/2) - x(dt) of "
                     f"the reference {ref_case} (dashed: its noise floor; on the bottom edge: no difference)\n"
                     "error bars: standard error of the paired difference from the limit", fontsize=11)
    else:
        fig.suptitle(f"ensemble observables {where}, {samples} seeds, against the reference {ref_case} "
                     "(dashed: its noise floor; on the bottom edge: no difference)\n"
                     "error bars: standard error of the paired difference from the reference", fontsize=11)
    fig.tight_layout()
    fig.savefig(sys.argv[2])


if __name__ == "__main__":
    main()
