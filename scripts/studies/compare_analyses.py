#!/usr/bin/python3
"""Two analyses side by side (the analysis.json files `froth analyze` writes), as a Markdown
table: each scaling value of A and of B with its standard error, their difference B - A with
the combined error sqrt(err_A^2 + err_B^2), and the difference in units of that error.

  scripts/studies/compare_analyses.py A_DIR B_DIR [--names A_NAME,B_NAME]

A_DIR and B_DIR are analysis directories (or their analysis.json). Used for the blocked-T1
study of docs/model.md §9 (A: every T1, B: macroscopic T1s blocked, the same seeds); the
samples of the two diverge within a few T1s, so the errors are combined as independent.
"""
import json
import math
import os
import sys

ROWS = [  # (label, path in analysis.json)
    ("growth amplitude <A>/(t~ - t~0)", ("growth_amplitude",)),
    ("E/E_hex", ("energy_ratio",)),
    ("mu2", ("mu2",)),
    ("p(4)", ("p", "4")),
    ("p(5)", ("p", "5")),
    ("p(6)", ("p", "6")),
    ("p(7)", ("p", "7")),
    ("p(8)", ("p", "8")),
    ("Lewis slope", ("lewis_slope",)),
    ("Aboav-Weaire a", ("aboav_a",)),
    ("T2_3 share", ("t2_fraction", "3")),
    ("T2_4 share", ("t2_fraction", "4")),
    ("T2_5 share", ("t2_fraction", "5")),
    ("<Dtheta_4> (rad)", ("dtheta", "4")),
    ("<Dtheta_5> (rad)", ("dtheta", "5")),
    ("<Dtheta_6> (rad)", ("dtheta", "6")),
    ("<Dtheta_7> (rad)", ("dtheta", "7")),
    ("<Dtheta_4>/|<Dtheta_5>|", ("dtheta_scaled", "4")),
    ("<Dtheta_7>/|<Dtheta_5>|", ("dtheta_scaled", "7")),
    ("exponent of |<Dtheta_5>|(t~)", ("dtheta5_exponent",)),
    ("R_T1/R_T2", ("t1_t2_ratio",)),
    ("macroscopic T1s /bubble/t~", ("t1_rate", "macroscopic")),
    ("microscopic T1s /bubble/t~", ("t1_rate", "microscopic")),
    ("blocked T1s /bubble/t~", ("t1_rate", "blocked")),
    ("held films /bubble", ("t1_rate", "held_per_bubble")),
]


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "analysis.json")
    with open(path) as f:
        return json.load(f)


def estimate(a, keys):
    x = a
    for k in keys:
        if not isinstance(x, dict) or k not in x:
            return None
        x = x[k]
    if not isinstance(x, dict) or x.get("value") is None:
        return None
    return x["value"], x.get("error"), x.get("samples")


def fmt(v, e):
    if v is None:
        return ""
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return f"{v:.4g}"
    return f"{v:.4g} +- {e:.2g}"


def main():
    args = sys.argv[1:]
    names = ["A", "B"]
    if "--names" in args:
        i = args.index("--names")
        names = args[i + 1].split(",")
        del args[i:i + 2]
    if len(args) != 2 or len(names) != 2:
        sys.exit(__doc__)
    a, b = load(args[0]), load(args[1])
    print(f"windows: {names[0]} t~ [{a['window']['from']:.4g}, {a['window']['to']:.4g}], {a['samples']} samples; "
          f"{names[1]} t~ [{b['window']['from']:.4g}, {b['window']['to']:.4g}], {b['samples']} samples")
    print()
    print(f"| value | {names[0]} | {names[1]} | {names[1]} - {names[0]} | in combined errors |")
    print("|---|---|---|---|---|")
    for label, keys in ROWS:
        ea, eb = estimate(a, keys), estimate(b, keys)
        if ea is None and eb is None:
            continue
        cells = [fmt(*ea[:2]) if ea else "", fmt(*eb[:2]) if eb else ""]
        if ea and eb:
            d = eb[0] - ea[0]
            errs = [e for e in (ea[1], eb[1]) if e is not None and not math.isnan(e)]
            ed = math.sqrt(sum(e * e for e in errs)) if len(errs) == 2 else None
            cells.append(fmt(d, ed))
            cells.append(f"{d / ed:+.1f}" if ed else "")
        else:
            cells += ["", ""]
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
