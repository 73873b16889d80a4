#!/usr/bin/python3
"""A froth's statistics from Python: generate a random froth, check it, and print what a froth
physicist looks at first (p(n), mu2, Lewis's law, the energy), from the numpy arrays.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/froth_stats.py [BUBBLES] [SEED]
"""
import sys

import numpy as np

import froth

bubbles = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1

f = froth.generate(bubbles, seed=seed)
report = f.validate()
if not report["valid"]:
    sys.exit("invalid froth: %s" % report["problems"][0]["message"])
s = f.stats()
b = f.bubbles()
n, area = b["sides"], b["area"]

print("%d bubbles, %d films, box %g x %g" % (f.num_bubbles, f.num_films, *f.box[:2]))
print("mean sides %.4f (6 for any periodic froth), mu2 = <(n-6)^2> = %.4f" % (n.mean(), ((n - 6.0) ** 2).mean()))
print("E/E_hex = %.4f (the film length against hexagons of the same mean area)" % s["energy_ratio"])
print(" n   p(n)    <A_n>/<A>")
for k in range(n.min(), n.max() + 1):
    sel = n == k
    if sel.any():
        print("%2d  %.4f  %.3f" % (k, sel.mean(), area[sel].mean() / area.mean()))
# Lewis's law: <A_n>/<A> linear in n; its slope by least squares over the classes, weighted by count.
ks = np.unique(n)
mean_a = np.array([area[n == k].mean() for k in ks]) / area.mean()
w = np.array([(n == k).sum() for k in ks])
slope = np.polyfit(ks, mean_a, 1, w=np.sqrt(w))[0]
print("Lewis slope d(<A_n>/<A>)/dn = %.3f" % slope)
# The numbers froth validate --json prints agree with the arrays.
assert abs(s["mu2"] - ((n - 6.0) ** 2).mean()) < 1e-12
