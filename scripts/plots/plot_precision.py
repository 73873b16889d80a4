#!/usr/bin/python3
"""The work-precision chart of `froth bench precision`: error at the end of the interval
against CPU seconds, log-log, one line per method and model level; runs that failed or met a
topological process are marked on the axis floor.

usage: scripts/plots/plot_precision.py precision.csv precision.png
Needs Debian's python3-matplotlib for /usr/bin/python3 (exit status 3 without it)."""
import math
import sys

from froth_pyplot import method_style, pyplot, table_rows

plt = pyplot("plot_precision.py")


def main():
    rows = table_rows(__doc__)
    ref = [r for r in rows if r["status"] == "reference"]
    rows = [r for r in rows if r["status"] != "reference"]
    series = {}
    for r in rows:
        series.setdefault((r["method"], r["level"]), []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), dpi=90)
    for k, (name, label) in enumerate([("position_error", "largest vertex position error"),
                                       ("area_error", "largest relative bubble area error")]):
        ax = axes[k]
        good = [float(r[name]) for r in rows if r["status"] == "ok" and float(r[name]) > 0]
        floor = min(good) / 10 if good else 1e-12
        for (method, level), rs in series.items():
            ok = [r for r in rs if r["status"] == "ok" and float(r[name]) > 0]
            bad = [r for r in rs if r["status"] != "ok"]
            style, tag = method_style(method, level)
            line = None
            if ok:
                line, = ax.plot([float(r["cpu_s"]) for r in ok], [float(r[name]) for r in ok], style,
                                label=tag, markersize=5)
            if bad:
                color = line.get_color() if line else None
                ax.plot([max(float(r["cpu_s"]), 1e-3) for r in bad], [floor] * len(bad), "x", color=color,
                        markersize=9, label=None if ok else tag + " (failed)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU seconds (one thread)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        if ref:
            ax.set_title(f"reference: heun, dt = {ref[0]['setting']} ({float(ref[0]['cpu_s']):.1f} s); x: failed or met a process",
                         fontsize=9)
    axes[1].legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(sys.argv[2])


if __name__ == "__main__":
    main()
