#!/usr/bin/python3
"""How far a run's small bubbles are from a reference run's at the same times: two runs from
the same froth with the same snapshot times (output.snapshot_every), their bubbles matched by
id in every pair of snapshots, and the median of the run's area over the reference's per band
of area / ell^2 (ell^2 = rc L, MODEL.md §5; rc from the snapshot's scene, else 0.01).

    scripts/studies/area_lag.py REFERENCE_RUN RUN [RUN ...]

Each RUN is a run directory with a snapshots/ folder. Needs the froth Python module
(build/release/python beside this tree, or on PYTHONPATH); docs/methods.md gives the numbers
it measured for the multirate rules."""
import glob
import math
import os
import sys

import numpy as np

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SOURCE, "build", "release", "python"))
try:
    import froth
    import h5py
except ImportError as e:
    sys.exit(f"area_lag.py: {e}: build the release preset (scripts/setup/setup.sh) and use /usr/bin/python3")

BANDS = [0.5, 1, 2, 4, 8, 16]


def snapshot(path):
    with h5py.File(path, "r") as h:
        box = float(h.attrs["Lx"]) * float(h.attrs["Ly"])
        rc = 0.01
        if "parameters" in h and "scene.model.rc" in h["parameters"].attrs:
            rc = float(h["parameters"].attrs["scene.model.rc"])
    b = froth.load(path).bubbles()
    ell2 = rc * math.sqrt(box / len(b["id"]))
    return {int(i): a for i, a in zip(b["id"], b["area"])}, ell2


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    ref = argv[1]
    names = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ref, "snapshots", "*.h5")))
    if not names:
        sys.exit(f"area_lag.py: no snapshots in {ref}/snapshots")
    print("| run | " + " | ".join(f"{lo}-{hi} ell^2" for lo, hi in zip(BANDS, BANDS[1:])) + " |")
    print("|---|" + "---|" * (len(BANDS) - 1))
    for run in argv[2:]:
        ratios = [[] for _ in BANDS[1:]]
        for name in names:
            other = os.path.join(run, "snapshots", name)
            if not os.path.exists(other):
                continue
            a, ell2 = snapshot(os.path.join(ref, "snapshots", name))
            b, _ = snapshot(other)
            for k, area in a.items():
                x = area / ell2
                if k not in b or not BANDS[0] <= x < BANDS[-1]:
                    continue
                ratios[int(np.searchsorted(BANDS, x, side="right")) - 1].append(b[k] / area)
        cells = [f"{100 * (np.median(r) - 1):+.2f}% ({len(r)})" if r else "-" for r in ratios]
        print(f"| {run} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv)
