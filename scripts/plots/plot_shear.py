#!/usr/bin/python3
"""The stress chart of a sheared froth. Of `froth shear`'s shear.csv: shear stress sigma_xy, the
first normal-stress difference N1 and the energy E/E_0 against the strain, each at mechanical
equilibrium, with the increments that had T1s marked; with --hexagonal, the exact laws of a
hexagonal froth (MODEL.md §8) over it, period by period. Of a sheared run's timeseries.csv
(steady or oscillatory shear): sigma_xy and N1 against time, with the strain, and the rows
after which T1s came marked.

usage: plot_shear.py SHEAR.csv|timeseries.csv CHART.png [--hexagonal MEAN_AREA] [--title TEXT]"""
import csv
import math
import sys

from froth_pyplot import pyplot


def column(rows, name, cast=float):
    return [cast(r[name]) for r in rows]


def main():
    args = sys.argv[1:]
    hexagonal, title = None, None
    if "--hexagonal" in args:
        i = args.index("--hexagonal")
        hexagonal = float(args[i + 1])
        del args[i:i + 2]
    if "--title" in args:
        i = args.index("--title")
        title = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    with open(args[0]) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{args[0]}: no rows")
    plt = pyplot("plot_shear.py")
    if "t_tilde" in rows[0]:
        run_chart(plt, rows, args[1], title)
        return
    strain, sxy, n1, ratio = (column(rows, k) for k in ("strain", "stress_xy", "n1", "energy_ratio"))
    t1 = column(rows, "t1", int)
    marks = [k for k in range(1, len(rows)) if t1[k] > t1[k - 1]]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    top.plot(strain, sxy, "-", color="C0", label="sigma_xy")
    top.plot(strain, n1, "-", color="C1", label="N1 = sigma_xx - sigma_yy")
    top.plot([strain[k] for k in marks], [sxy[k] for k in marks], "v", color="C3", ms=5,
             label="increments with T1s")
    bottom.plot(strain, ratio, "-", color="C2", label="E / E_0")
    if hexagonal:
        L = math.sqrt(2 * hexagonal / (3 * math.sqrt(3)))
        G0, period = 1 / (2 * math.sqrt(3) * L), 2 / math.sqrt(3)
        # Each period's law from the strain of its round of T1s.
        starts = [0.0] + [strain[k] for k in marks]
        xs, ys, es = [], [], []
        for x in strain:
            k = sum(1 for s in starts[1:] if x >= s)
            s = x - k * period
            law = math.sqrt(1 + s * s / 4)
            xs.append(x)
            ys.append(G0 * s / law)
            es.append(law)
        top.plot(xs, ys, ":", color="k", lw=1.2, label="hexagonal froth, exact")
        bottom.plot(xs, es, ":", color="k", lw=1.2, label="sqrt(1 + s^2/4), exact")
    top.set_ylabel("stress (sigma = 1)")
    bottom.set_ylabel("E / E_0")
    bottom.set_xlabel("strain")
    top.axhline(0, color="0.7", lw=0.8)
    top.legend(fontsize=8)
    bottom.legend(fontsize=8)
    top.set_title(title or "quasi-static shear")
    fig.tight_layout()
    fig.savefig(args[1], dpi=120)



def run_chart(plt, rows, out, title):
    """A run's rows: stress against time, the strain on a second axis, T1s marked."""
    t, sxy, n1, strain = (column(rows, k) for k in ("t", "stress_xy", "n1", "strain"))
    t1 = column(rows, "t1_total", int)
    marks = [k for k in range(1, len(rows)) if t1[k] > t1[k - 1]]
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.plot(t, sxy, "-", color="C0", label="sigma_xy")
    ax.plot(t, n1, "-", color="C1", label="N1")
    ax.plot([t[k] for k in marks], [sxy[k] for k in marks], "v", color="C3", ms=4,
            label="rows after T1s")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_xlabel("model time t")
    ax.set_ylabel("stress (sigma = 1)")
    other = ax.twinx()
    other.plot(t, strain, ":", color="k", lw=1, label="strain")
    other.set_ylabel("strain")
    lines = ax.get_legend_handles_labels()
    more = other.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=8)
    ax.set_title(title or "sheared run")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


main()
