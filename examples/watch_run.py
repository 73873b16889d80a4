#!/usr/bin/python3
"""A run watched from Python: start a small coarsening run, advance it in stretches of t~,
look at the froth between them, and draw the mean area and mu2 against t~ with matplotlib.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/watch_run.py [OUTDIR]

Writes OUTDIR (default runs/watch) as froth run does, and OUTDIR/watch.png.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import froth  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "runs/watch"
here = os.path.dirname(os.path.abspath(__file__))
scene = os.path.join(here, "..", "data", "scenes", "demo.ini")

run = froth.Run(scene, output=out, force=True,
                sets={"froth.bubbles": 300, "froth.mean-area": 10, "stop.bubbles": 0,
                      "integrator.method": "multirate", "integrator.dt": 0.2})
for t in (2, 5, 10, 20, 40):
    run.advance(t_tilde=t)
    f = run.froth
    b = f.bubbles()
    print("t~ %5.1f: %4d bubbles, mean area %8.1f, largest %8.1f, valid %s"
          % (t, f.num_bubbles, b["area"].mean(), b["area"].max(), f.validate()["valid"]))

s = run.series()
fig, ax = plt.subplots(1, 2, figsize=(8, 3.2))
ax[0].plot(s["t_tilde"], s["mean_area"], "o-", ms=3)
ax[0].set_xlabel("t~ = t D sigma")
ax[0].set_ylabel("<A>")
ax[1].plot(s["t_tilde"], s["mu2"], "o-", ms=3)
ax[1].set_xlabel("t~")
ax[1].set_ylabel("mu2 = <(n-6)^2>")
fig.suptitle("%s: %d -> %d bubbles" % (out, s["bubbles"][0], s["bubbles"][-1]))
fig.tight_layout()
fig.savefig(os.path.join(out, "watch.png"), dpi=100)
print("wrote", os.path.join(out, "watch.png"))
