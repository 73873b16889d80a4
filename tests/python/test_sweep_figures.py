"""The figures of froth sweep (scripts/plots/sweep.py) on a sweep directory written here: a
one-at-a-time sweep of gamma (0.25, 1, 4), D (0.2, 1) and the T1 rule (all, microscopic: a key
that is not a number, drawn by category) from the reference gamma = 1, D = 0.2, all. Read back from their SVGs (text kept as text): a figure per key, each value's axis
named, the sweep's own values as the key's ticks, the reference band said, the error bars
said to be standard errors; the dtheta5 figure holds every point, labelled by what it varies,
scaled by its own gamma / D.

Run by ctest (Python.pytest)."""
import csv
import json
import os
import subprocess

import pytest
from svg_text import texts

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(SOURCE, "scripts", "plots", "sweep.py")

POINTS = [  # gamma, D, T1 rule, mu2 (err), dtheta5 at the two bins
    (1.0, 0.2, "all", 1.24, 0.02, [0.004, 0.002]),
    (0.25, 0.2, "all", 1.20, 0.03, [0.016, 0.008]),
    (4.0, 0.2, "all", 1.30, 0.02, [0.001, 0.0005]),
    (1.0, 1.0, "all", 1.26, 0.02, [0.02, 0.01]),
    (1.0, 0.2, "microscopic", 1.10, 0.02, [0.004, 0.002]),
]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    pytest.importorskip("matplotlib")
    d = tmp_path_factory.mktemp("sweep")
    record = {"design": "one-at-a-time", "reference": "point_000",
              "vary": [{"key": "model.gamma", "values": ["0.25", "1", "4"], "reference": "1"},
                       {"key": "model.D", "values": ["0.2", "1"], "reference": "0.2"},
                       {"key": "model.t1", "values": ["all", "microscopic"], "reference": "all"}]}
    (d / "sweep.json").write_text(json.dumps(record))
    with open(d / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "model.gamma", "model.D", "model.t1", "window_from", "window_to", "samples",
                    "mu2", "mu2_err", "mu2_samples", "energy_ratio", "energy_ratio_err", "energy_ratio_samples"])
        for k, (g, D, rule, mu2, err, d5) in enumerate(POINTS):
            w.writerow([f"point_{k:03d}", f"{g:g}", f"{D:g}", rule, 100, 1000, 6, mu2, err, 6, 0.94, 0.001, 6])
            an = d / f"point_{k:03d}" / "analysis"
            an.mkdir(parents=True)
            (an / "analysis.json").write_text(json.dumps({"model": {"gamma": g, "D": D}, "samples": 6}))
            with open(an / "bins.csv", "w", newline="") as b:
                bw = csv.writer(b)
                bw.writerow(["t_lo", "t_hi", "samples", "dtheta5", "dtheta5_err", "dtheta5_samples"])
                bw.writerow([100, 200, 6, d5[0], d5[0] / 10, 6])
                bw.writerow([400, 800, 6, d5[1], d5[1] / 10, 6])
    r = subprocess.run(["/usr/bin/python3", SCRIPT, str(d)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return d


def test_a_figure_per_key_with_its_values_the_reference_band_and_error_bars(sweep):
    for key, ticks in (("model_gamma", ["0.25", "1", "4"]), ("model_D", ["0.2", "1"]),
                       ("model_t1", ["all", "microscopic"])):
        assert (sweep / f"sweep_{key}.png").stat().st_size > 10000, key
        t = texts(sweep / f"sweep_{key}.svg")
        assert any("standard error of the ensemble mean" in x for x in t), t
        assert any("grey band" in x for x in t), t
        assert "mu2" in t and "E / E_hex" in t, t
        assert t.count(key.replace("model_", "model.")) == 2, t  # the x label of both panels
        for tick in ticks:
            assert tick in t, (key, tick, t)


def test_the_dtheta5_figure_holds_every_point_scaled_by_its_own_gamma_over_D(sweep):
    t = texts(sweep / "sweep_dtheta5.svg")
    for label in ("reference", "model.gamma=0.25", "model.gamma=4", "model.D=1", "model.t1=microscopic"):
        assert label in t, (label, t)
    assert any(x.startswith("|<Delta theta_5>| gamma / D") for x in t), t
    # The values above collapse under gamma / D onto 0.02 and 0.01 (0.001 * 4 / 0.2 = 0.02): the
    # log axis spans 0.01 to 0.02. Unscaled they would reach down to 0.0005, past a tick at 0.001.
    assert "0.01" in t and "0.02" in t, t
    assert "0.001" not in t and "0.005" not in t, t
