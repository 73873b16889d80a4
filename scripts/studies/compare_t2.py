#!/usr/bin/python3
"""The vanishing bubbles (T2s) of two runs of the same initial froth, matched by bubble id:
how many vanish in both with the same side number at ell^2 (MODEL.md §5), how many change
class and which way, and how much later the second run vanishes them.

    scripts/studies/compare_t2.py RUN_A RUN_B [T_TILDE_MAX]

RUN_A and RUN_B are run directories (or their events.csv). Prints a small table; with two
different methods from the same froth an unbiased method changes as many classes one way as
the other, within the square root of their number (docs/methods.md)."""
import csv
import math
import os
import sys


def t2s(path):
    if os.path.isdir(path):
        path = os.path.join(path, "events.csv")
    out = {}
    with open(path) as fh:
        for r in csv.DictReader(fh):
            if not r["kind"].startswith("T2"):
                continue
            out[int(r["bubbles"].split(";")[0])] = (float(r["t_tilde"]), int(r["sides_at_ell"]))
    return out


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    a, b = t2s(argv[1]), t2s(argv[2])
    tmax = float(argv[3]) if len(argv) > 3 else math.inf
    a = {k: v for k, v in a.items() if v[0] < tmax}
    b = {k: v for k, v in b.items() if v[0] < tmax}
    common = sorted(k for k in a if k in b)
    changes = {}
    for k in common:
        if a[k][1] != b[k][1]:
            changes[(a[k][1], b[k][1])] = changes.get((a[k][1], b[k][1]), 0) + 1
    print(f"T2s below t~ = {tmax}: A {len(a)}, B {len(b)}, in both {len(common)}")
    print("| sides at ell^2 in A | in B | bubbles |")
    print("|---|---|---|")
    for (sa, sb), n in sorted(changes.items()):
        print(f"| {sa} | {sb} | {n} |")
    down, up = changes.get((4, 3), 0), changes.get((3, 4), 0)
    if down + up:
        print(f"4 -> 3: {down}, 3 -> 4: {up}: {(down - up) / math.sqrt(down + up):+.1f} standard deviations")
    for s in (3, 4, 5):
        print(f"T2_{s}: A {sum(1 for v in a.values() if v[1] == s)}, B {sum(1 for v in b.values() if v[1] == s)}")
    late = sorted(b[k][0] - a[k][0] for k in common)
    if late:
        print(f"B - A time of vanishing (t~): median {late[len(late) // 2]:.4f}, "
              f"10% {late[len(late) // 10]:.4f}, 90% {late[9 * len(late) // 10]:.4f}")


if __name__ == "__main__":
    main(sys.argv)
