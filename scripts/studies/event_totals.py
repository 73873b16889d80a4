#!/usr/bin/python3
"""Per-run and ensemble totals of a set of froth run directories.

usage: scripts/studies/event_totals.py RUNDIR [RUNDIR ...]

For each run: how it ended (summary.json), steps, t~ and bubbles at the end, wall time (and
CPU time, summed over resumed stretches, when scripts/studies/long_runs.sh left a RUNDIR.time beside
it), and the event counts from
events.csv: T1 (macroscopic ones: every bubble above ell^2), T1_reverted, T2_n with n the
bubble's sides when its area first fell below ell^2 (MODEL.md §5), repairs (processes that
needed a documented repair rule). Then the sums over all runs, the ratio of macroscopic T1s
to T2s, and the sides the vanishing bubbles had at the moment they vanished.
Only the standard library is needed.
"""
import collections
import csv
import json
import os
import sys


def run_totals(d):
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    kinds = collections.Counter()
    vanish_sides = collections.Counter()
    at_ell = collections.Counter()
    repairs = collections.Counter()
    macro = 0
    with open(os.path.join(d, "events.csv"), newline="") as f:
        for row in csv.DictReader(f):
            kinds[row["kind"]] += 1
            if row["kind"] == "T1" and row["macroscopic"] == "1":
                macro += 1
            if row["kind"] == "T2":
                n = int(row["sides_at_ell"])
                at_ell[n if n in (3, 4, 5) else "other"] += 1
                vanish_sides[int(row["sides"])] += 1
            if row.get("repair"):
                repairs[row["repair"]] += 1
    cpu = ""
    tf = d.rstrip("/") + ".time"
    if os.path.exists(tf):
        with open(tf) as f:
            lines = [l for l in f if l.startswith("cpu")]
        if lines:  # one line per stretch of a resumed run: their sum
            cpu = sum(float(l.split()[1]) + float(l.split()[4]) for l in lines)  # user + sys
    return summary, kinds, macro, vanish_sides, at_ell, repairs, cpu


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    cols = ["run", "status", "steps", "t~", "bubbles", "wall_s", "cpu_s", "T1", "T1_macro",
            "T1_rev", "T2_3", "T2_4", "T2_5", "T2_other", "repairs"]
    print(" | ".join(cols))
    tot = collections.Counter()
    tot_vanish = collections.Counter()
    tot_rep = collections.Counter()
    walls = []
    for d in dirs:
        try:
            s, k, macro, vanish, ell, rep, cpu = run_totals(d)
        except (OSError, KeyError, ValueError) as e:
            print(f"{d}: cannot read ({e})", file=sys.stderr)
            sys.exit(1)
        walls.append(s["wall_s"])
        row = [os.path.basename(d.rstrip("/")), s["status"], s["step"], f"{s['t_tilde']:.0f}",
               s["bubbles"], f"{s['wall_s']:.0f}", f"{cpu:.0f}" if cpu != "" else "",
               k["T1"], macro, k["T1_reverted"], ell[3], ell[4], ell[5], ell["other"],
               sum(rep.values())]
        print(" | ".join(str(x) for x in row))
        tot.update({"T1": k["T1"], "T1_macro": macro, "T1_rev": k["T1_reverted"],
                    "T2_3": ell[3], "T2_4": ell[4], "T2_5": ell[5], "T2_oth": ell["other"],
                    "runs": 1, "finished": s["status"] == "finished"})
        tot_vanish.update(vanish)
        tot_rep.update(rep)
    t2 = tot["T2_3"] + tot["T2_4"] + tot["T2_5"] + tot["T2_oth"]
    print(f"\n{tot['runs']} runs ({tot['finished']} finished), wall {min(walls):.0f}-{max(walls):.0f} s")
    print(f"T1 {tot['T1']} (macroscopic {tot['T1_macro']}), T1_reverted {tot['T1_rev']}")
    if t2:
        print(f"T2 {t2} by sides at ell^2: " +
              ", ".join(f"T2_{n} {tot[k]} ({100 * tot[k] / t2:.1f}%)"
                        for n, k in ((3, "T2_3"), (4, "T2_4"), (5, "T2_5"), ("other", "T2_oth"))))
        print(f"macroscopic T1 / T2 = {tot['T1_macro'] / t2:.3f}")
        print("sides when vanishing: " +
              ", ".join(f"{n}: {c} ({100 * c / t2:.1f}%)" for n, c in sorted(tot_vanish.items())))
    print("repairs: " + (", ".join(f"{k} {v}" for k, v in tot_rep.items()) or "none"))


if __name__ == "__main__":
    main(sys.argv[1:])
