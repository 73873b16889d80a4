"""The figures of froth analyze (scripts/plots/figures.py), read back from their SVGs (text kept
as text): every figure says its error bars are standard errors of the ensemble mean, every
axis is labelled with one quantity, a point from fewer samples than the ensemble's carries
its count [k], and logarithmic axes are labelled with plain numbers.

Run by ctest (Python.pytest) with FROTH_EXE set."""
import csv
import os
import re
import subprocess

import pytest
from svg_text import texts

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.environ.get("FROTH_EXE", os.path.join(SOURCE, "build", "release", "app", "froth"))
FIGURES = ["mean_area", "bubbles", "energy_mu2", "events", "dtheta5", "dtheta_scaled", "structure", "von_neumann"]

# Three samples of 100 bubbles down to 30: each ends at its own t~ (2579, 2624 and 2783), so
# that in fine bins (50 per decade, 4.7% wide) the last bins of the time series hold fewer
# samples than the ensemble (one, at the very end).
SCENE = """[froth]
bubbles = 100
[model]
D = 1
[integrator]
threads = 1
method = multirate
dt = 0.2
[stop]
t_tilde = 0
bubbles = 30
[output]
series_per_decade = 20
checkpoint_seconds = 0
"""


@pytest.fixture(scope="module")
def analysis(tmp_path_factory):
    d = tmp_path_factory.mktemp("figures")
    (d / "e.ini").write_text(SCENE)
    subprocess.run([EXE, "ensemble", str(d / "e.ini"), "--samples", "3", "--jobs", "2", "-o", str(d / "ens")],
                   check=True, capture_output=True, timeout=600)
    r = subprocess.run([EXE, "analyze", str(d / "ens"), "--bins-per-decade", "50", "-o", str(d / "an")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "not made" not in r.stdout and "failed" not in r.stdout, r.stdout
    return d / "an"


def test_every_figure_says_what_its_error_bars_are_and_labels_its_axes(analysis):
    for name in FIGURES:
        assert (analysis / f"{name}.png").stat().st_size > 10000, name
        t = texts(analysis / f"{name}.svg")
        assert any("standard error of the ensemble mean" in x for x in t), name
        assert any(x.startswith("t~") or x.startswith("n (sides)") for x in t), (name, t)
    # One quantity per axis: energy and mu2 apart, gas and area rates apart, each named.
    t = texts(analysis / "energy_mu2.svg")
    assert any(x.startswith("E / E_hex") for x in t) and any(x.startswith("mu2") for x in t), t
    t = texts(analysis / "von_neumann.svg")
    assert any(x.startswith("<dN/dt>_n") for x in t) and any(x.startswith("<dA/dt>_n") for x in t), t


def test_a_point_from_fewer_samples_carries_its_count(analysis):
    with open(analysis / "bins.csv") as f:
        counts = [int(r["samples"]) for r in csv.DictReader(f) if r["mean_area"] not in ("", "null")]
    assert counts[0] == 3 and 1 in counts, counts  # the samples end at their own times
    t = texts(analysis / "mean_area.svg")
    marks = [int(m.group(1)) for x in t for m in [re.fullmatch(r"\[(\d+)\]", x)] if m]
    assert sorted(marks) == sorted(k for k in counts if k < 3), (marks, counts)
    with open(analysis / "classes.csv") as f:
        rows = list(csv.DictReader(f))
    assert all(0 <= int(r["samples"]) <= 3 for r in rows)
    rare = [r for r in rows if 0 < int(r["samples"]) < 3]
    drawn = sum(r[k] not in ("", "null") for r in rare for k in ("area_ratio", "aboav_m"))  # Lewis, Aboav panels
    marks = [x for x in texts(analysis / "structure.svg") if re.fullmatch(r"\[\d\]", x)]
    assert len(marks) == drawn, (marks, [r["n"] for r in rare])


def test_log_axes_are_labelled_with_plain_numbers(analysis):
    # N from 100 to 30 over the log y axis, less than a decade: ticks at 1, 2, 5 per decade as
    # plain numbers. 50 is one of them (the x axis, t~ over five decades, has ticks only at the
    # decades); matplotlib's own log labels would be 10^1 and 10^2 with none between.
    t = texts(analysis / "bubbles.svg")
    numbers = {float(x) for x in t if re.fullmatch(r"[0-9.]+", x)}
    assert 50.0 in numbers and 100.0 in numbers, t
    assert {1.0, 10.0, 1000.0} <= numbers, t  # the t~ decades, as plain numbers too
