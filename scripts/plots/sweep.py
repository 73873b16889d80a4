#!/usr/bin/python3
"""Figures of a froth sweep (the table `froth sweep` writes), as PNG and SVG in the sweep
directory. Called by `froth sweep`; by hand:

  scripts/plots/sweep.py SWEEP_DIR

- sweep_KEY.png for every varied key: each scaling value of sweep.csv against the key, the
  points along that key (the other keys at the reference's values; all points where the grid
  has no such line), with the reference point's value and standard error as a grey band;
- sweep_dtheta5.png: |<Delta theta_5>| gamma / D against t~ for every point (from each
  point's analysis/bins.csv), the paper's scaling of the angle deviations, on one figure.

Needs Debian's python3-matplotlib for /usr/bin/python3. Error bars are standard errors of the
ensemble mean; a value from fewer samples than its point's is drawn hollow with [k].
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figures import errorbar, log_axis, plt, save, some, table  # noqa: E402  (exits 3 without matplotlib)
from sweep_data import number, read_sweep  # noqa: E402

# The scaling values drawn (sweep.csv's columns, each with NAME_err and NAME_samples), with
# their axis labels; the per-n ones for the side numbers the froth is made of.
VALUES = [
    ("growth_amplitude", "<A> / (t~ - t~0)"),
    ("energy_ratio", "E / E_hex"),
    ("mu2", "mu2"),
    ("p_5", "p(5)"),
    ("p_6", "p(6)"),
    ("p_7", "p(7)"),
    ("lewis_slope", "Lewis slope"),
    ("aboav_a", "Aboav-Weaire a"),
    ("t2_fraction_3", "T2_3 share"),
    ("t2_fraction_4", "T2_4 share"),
    ("t2_fraction_5", "T2_5 share"),
    ("t1_t2_ratio", "R_T1 / R_T2"),
    ("dtheta_scaled_4", "<Dtheta_4> / |<Dtheta_5>|"),
    ("dtheta_scaled_7", "<Dtheta_7> / |<Dtheta_5>|"),
    ("dtheta5_exponent", "exponent of |<Dtheta_5>|(t~)"),
]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    record, rows = read_sweep(out)
    points = [r["point"] for r in rows]
    t = {k: [number(r[k]) for r in rows] for k in rows[0] if k != "point"} if rows else {}
    keys = [v["key"] for v in record["vary"]]
    raw = {k: [r[k] for r in rows] for k in keys}
    refs = {v["key"]: v.get("reference", "") for v in record["vary"]}
    # A key whose values are not all numbers (model.t1 = all, microscopic) is drawn by
    # category: at 0, 1, 2, ... in the order of its --vary list, labelled with its values.
    numeric = {k: all(not math.isnan(number(x)) for x in raw[k] + [refs[k]]) for k in keys}
    order = {v["key"]: v["values"] for v in record["vary"]}

    def at_reference(k, i):
        return number(raw[k][i]) == number(refs[k]) if numeric[k] else raw[k][i] == refs[k]

    def position(k, i):
        if numeric[k]:
            return t[k][i]
        return float(order[k].index(raw[k][i])) if raw[k][i] in order[k] else float(len(order[k]))

    ref_row = points.index(record["reference"]) if record.get("reference") in points else None
    design = record.get("design", "grid")
    made = []

    for key in keys:
        others = [k for k in keys if k != key]
        line = [i for i in range(len(points)) if all(at_reference(k, i) for k in others)]
        note = ""
        if len(line) < 2:
            line = list(range(len(points)))
            note = "; every point (no line through the reference)"
        line.sort(key=lambda i: position(key, i))
        x = [position(key, i) for i in line]
        names = {position(key, i): raw[key][i] for i in line}
        drawn = [(name, label) for name, label in VALUES if name in t and some([t[name][i] for i in line])]
        if not drawn:
            continue
        cols = 3
        rows = (len(drawn) + cols - 1) // cols
        fig, axs = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.6 * rows + 0.4), squeeze=False)
        for ax, (name, label) in zip(axs.flat, drawn):
            y = [t[name][i] for i in line]
            e = [t[name + "_err"][i] for i in line]
            k = [t[name + "_samples"][i] for i in line]
            full = [t["samples"][i] for i in line]
            if ref_row is not None and not math.isnan(t[name][ref_row]):
                v, dv = t[name][ref_row], t[name + "_err"][ref_row]
                if not math.isnan(dv):
                    ax.axhspan(v - dv, v + dv, color="0.85", lw=0)
                ax.axhline(v, color="0.55", lw=0.8)
            errorbar(ax, x, y, e, counts=k, full=max(full))
            ax.set_xlabel(key)
            ax.set_ylabel(label)
            if numeric[key] and all(v > 0 for v in x) and max(x) >= 4 * min(x):
                ax.set_xscale("log")
                ax.set_xlim(min(x) / 1.5, max(x) * 1.5)
            else:
                pad = 0.1 * (max(x) - min(x)) if max(x) > min(x) else 0.5 * abs(x[0]) or 1.0
                ax.set_xlim(min(x) - pad, max(x) + pad)
            ax.set_xticks(sorted(set(x)))  # the sweep's own values, as plain numbers or as given
            ax.set_xticklabels([f"{v:g}" if numeric[key] else names[v] for v in sorted(set(x))])
            ax.minorticks_off()
        for ax in list(axs.flat)[len(drawn):]:
            ax.remove()
        band = "reference point's value +- its error: grey band" if ref_row is not None else "no reference point"
        fig.suptitle(f"froth sweep ({design}): {int(max(t['samples']))} samples a point; {band}{note}", fontsize=9)
        made.append(save(fig, out, "sweep_" + key.replace(".", "_")))

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    drew = False
    for i, p in enumerate(points):
        bins = os.path.join(out, p, "analysis", "bins.csv")
        meta = os.path.join(out, p, "analysis", "analysis.json")
        if not (os.path.exists(bins) and os.path.exists(meta)):
            continue
        b = table(bins)
        with open(meta) as f:
            model = json.load(f)["model"]
        gamma, D = model.get("gamma"), model.get("D")
        if not (gamma and D) or "dtheta5" not in b or not some(b["dtheta5"]):
            continue
        scale = gamma / D
        tt = [math.sqrt(lo * hi) for lo, hi in zip(b["t_lo"], b["t_hi"])]
        keep = [j for j, v in enumerate(b["dtheta5"]) if not math.isnan(v) and v != 0]
        differs = [f"{k}={raw[k][i]}" for k in keys if not at_reference(k, i)]
        label = ", ".join(differs) if differs else "reference"
        counts = b.get("dtheta5_samples", b["samples"])
        errorbar(ax, [tt[j] for j in keep], [abs(b["dtheta5"][j]) * scale for j in keep],
                 [b["dtheta5_err"][j] * scale for j in keep], counts=[counts[j] for j in keep],
                 full=t["samples"][i], fmt="o-", label=label)
        drew = True
    if drew:
        ax.set_xlabel("t~")
        ax.set_ylabel("|<Delta theta_5>| gamma / D (radians)")
        log_axis(ax, "x")
        log_axis(ax, "y")
        ax.legend(fontsize=7)
        ax.set_title("every point of the sweep: the angle deviation of 5-sided bubbles, scaled", fontsize=9)
        made.append(save(fig, out, "sweep_dtheta5"))
    else:
        plt.close(fig)
    print("sweep figures: " + ", ".join(os.path.join(out, m + ".png") for m in made))


if __name__ == "__main__":
    main()
