#!/usr/bin/python3
"""A froth sweep's values as a Markdown table: a row per scaling value, a column per point
(value +- standard error), and under each point that is not the reference its difference from
the reference in combined errors, (v - v_ref) / sqrt(e^2 + e_ref^2).

  scripts/studies/sweep_table.py SWEEP_DIR

Reads SWEEP_DIR/sweep.json and SWEEP_DIR/sweep.csv (froth sweep). The samples of two points
run the same seeds but diverge within a few T1s, so the errors are combined as independent.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "plots"))
from sweep_data import number, read_sweep  # noqa: E402

VALUES = [
    ("growth_amplitude", "growth amplitude"),
    ("energy_ratio", "E/E_hex"),
    ("mu2", "mu2"),
    ("p_4", "p(4)"),
    ("p_5", "p(5)"),
    ("p_6", "p(6)"),
    ("p_7", "p(7)"),
    ("p_8", "p(8)"),
    ("lewis_slope", "Lewis slope"),
    ("aboav_a", "Aboav-Weaire a"),
    ("t2_fraction_3", "T2_3 share"),
    ("t2_fraction_4", "T2_4 share"),
    ("t2_fraction_5", "T2_5 share"),
    ("t1_t2_ratio", "R_T1/R_T2"),
    ("dtheta_scaled_4", "<Dtheta_4>/|<Dtheta_5>|"),
    ("dtheta_scaled_7", "<Dtheta_7>/|<Dtheta_5>|"),
    ("dtheta_scaled_8", "<Dtheta_8>/|<Dtheta_5>|"),
    ("dtheta_5", "<Dtheta_5> (rad)"),
    ("dtheta5_exponent", "exponent of |<Dtheta_5>|(t~)"),
]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    record, rows = read_sweep(out)
    ref = next((r for r in rows if r["point"] == record.get("reference")), None)
    keys = [v["key"] for v in record["vary"]]
    refs = {v["key"]: v.get("reference") for v in record["vary"]}

    def label(r):
        if r is ref:
            return "reference"
        return ", ".join(f"{k} = {r[k]}" for k in keys if r[k] != refs[k] and number(r[k]) != number(refs[k]))

    print("| value | " + " | ".join(label(r) for r in rows) + " |")
    print("|---|" + "---|" * len(rows))
    for name, text in VALUES:
        if name not in rows[0]:
            continue
        cells = []
        for r in rows:
            v, e = number(r[name]), number(r[name + "_err"])
            if math.isnan(v):
                cells.append("")
                continue
            cell = f"{v:.4g} +- {e:.2g}" if not math.isnan(e) else f"{v:.4g}"
            if ref is not None and r is not ref:
                v0, e0 = number(ref[name]), number(ref[name + "_err"])
                if not any(math.isnan(x) for x in (v0, e0, e)) and (e * e + e0 * e0) > 0:
                    cell += f" ({(v - v0) / math.sqrt(e * e + e0 * e0):+.1f})"
            cells.append(cell)
        print(f"| {text} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
