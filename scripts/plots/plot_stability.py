#!/usr/bin/python3
"""The stability map of `froth bench stability`: per method the largest step (adaptive: the
loosest tolerance) that ran every hard froth through, against rc, log-log. A method whose
edge is the top of the grid is marked with an arrow (no failure found).

usage: scripts/plots/plot_stability.py stability.csv stability.png
Needs Debian's python3-matplotlib for /usr/bin/python3 (exit status 3 without it)."""
import math
import sys

from froth_pyplot import STYLES, pyplot, table_rows

plt = pyplot("plot_stability.py")


def main():
    rows = table_rows(__doc__)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), dpi=90)
    for method in ["euler", "heun", "multirate", "adaptive"]:
        rs = [r for r in rows if r["method"] == method]
        ax = axes[1] if method == "adaptive" else axes[0]
        pts = [(float(r["rc"]), float(r["edge"]), r["first_failure"]) for r in rs
               if r["edge"] not in ("nan", "") and not math.isnan(float(r["edge"]))]
        if not pts:
            continue
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], STYLES[method], label=method)
        ax.set_ylim(top=max(ax.get_ylim()[1], 3 * max(p[1] for p in pts)))
        for rc, edge, fail in pts:
            if fail in ("nan", "") or math.isnan(float(fail)):
                ax.annotate("", xy=(rc, edge * 1.8), xytext=(rc, edge),
                            arrowprops=dict(arrowstyle="->", color=line.get_color()))
    rcs = sorted({float(r["rc"]) for r in rows})
    axes[0].plot(rcs, rcs, ":", color="gray", label="dt = rc / (gamma sigma)")
    for ax, ylabel in [(axes[0], "largest step that ran (dt)"), (axes[1], "loosest tolerance that ran")]:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("rc")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("fixed steps: 2 fresh random froths, 200 bubbles of area 10, D = 1, to t~ = 20", fontsize=9)
    axes[1].set_title("adaptive (arrow: no failure up to the grid's top)", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2])


if __name__ == "__main__":
    main()
