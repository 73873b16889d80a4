"""import froth, tested the way it is used: the arrays against the froth's own numbers, the
report of validate against the command's, runs advanced and taken up again, analysis of an
ensemble, errors as exceptions with froth's messages, and the two examples run as a user would.

Run by ctest (Python.pytest) with PYTHONPATH=<build>/python and FROTH_EXE set."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import froth

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.environ.get("FROTH_EXE", os.path.join(SOURCE, "build", "release", "app", "froth"))


@pytest.fixture(scope="module")
def small():
    return froth.generate(200, seed=4)


def test_generate_matches_the_command(small, tmp_path):
    # The same froth as froth generate makes: the same positions, byte for byte.
    path = tmp_path / "g.h5"
    subprocess.run([EXE, "generate", "--bubbles", "200", "--seed", "4", "-o", str(path)], check=True,
                   capture_output=True)
    g = froth.load(str(path))
    assert np.array_equal(g.x, small.x) and np.array_equal(g.y, small.y)
    assert g.num_bubbles == 200 and g.num_films == 600 and g.num_vertices == 400  # V - E + F = 0


def test_version_is_the_programs():
    out = subprocess.run([EXE, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    assert froth.version == out and out.startswith("froth " + froth.__version__ + " (commit ")


def test_views_are_the_froths_own_arrays_and_read_only(small):
    x = small.x
    assert x.base is not None  # a view, not a copy
    assert not x.flags.writeable
    with pytest.raises(ValueError):
        x[0] = 1.0
    del small  # the view keeps the froth alive
    assert np.isfinite(x).all()


def test_arrays_agree_with_the_froths_statistics(small):
    b, fl = small.bubbles(), small.films()
    Lx, Ly, tilt = small.box
    # Areas tile the box (round-off of a sum of 200 polygon areas of ~1e3 each).
    assert abs(b["area"].sum() - Lx * Ly) < 1e-9 * Lx * Ly
    # Every film has two sides: the sides sum to twice the films.
    assert b["sides"].sum() == 2 * small.num_films
    s = small.stats()
    assert abs(((b["sides"] - 6.0) ** 2).mean() - s["mu2"]) < 1e-12
    assert abs(b["area"].mean() - s["mean_area"]) < 1e-9 * s["mean_area"]
    # sigma = 1: the energy is the total arc length.
    assert abs(fl["length"].sum() - s["energy"]) < 1e-9 * s["energy"]
    # Fresh froths start straight at P0 = 1: arc = chord, pressure 1, gas = area.
    assert np.allclose(fl["length"], fl["chord"], rtol=0, atol=1e-12)
    assert np.allclose(b["pressure"], 1.0, rtol=0, atol=1e-12)
    nb = small.neighbours()
    assert [len(x) for x in nb] == list(b["sides"])
    # Neighbourhood is symmetric; a film's two bubbles are neighbours.
    for e in range(0, small.num_films, 37):
        assert fl["right"][e] in nb[fl["left"][e]]
    assert b["centroid"].shape == (200, 2) and small.vertices().shape == (400, 2)
    assert set(b["id"]) == set(range(200))


def test_validate_is_the_commands_report(small, tmp_path):
    path = tmp_path / "s.h5"
    small.save(str(path))
    out = subprocess.run([EXE, "validate", str(path), "--json"], capture_output=True, text=True, check=True)
    cmd = json.loads(out.stdout)
    mine = small.validate()
    cmd.pop("file"), mine.pop("file")
    assert mine == cmd
    assert mine["valid"] and mine["problems"] == []


def test_an_invalid_froth_reports_its_problems(tmp_path):
    # A snapshot whose vertex sits far outside the box loads (it is well formed) but is not a
    # valid froth: validate lists the problem, stats refuses with its message.
    import h5py
    f = froth.generate(50, seed=2)
    path = str(tmp_path / "bad.h5")
    f.save(path)
    with h5py.File(path, "r+") as h:
        h["vertices/x"][0] = 1e9
    g = froth.load(path)
    r = g.validate()
    assert not r["valid"] and r["problems_total"] >= 1
    assert r["problems"][0]["message"]
    with pytest.raises(froth.FrothError, match="not valid"):
        g.stats()


def test_errors_are_exceptions_with_froths_messages(tmp_path):
    with pytest.raises(froth.InputError, match="no such file|cannot|not"):
        froth.load(str(tmp_path / "missing.h5"))
    with pytest.raises(ValueError):  # InputError is a ValueError
        froth.generate(0)
    with pytest.raises(froth.InputError, match="lattice"):
        froth.generate(10, lattice="square")
    junk = tmp_path / "junk.h5"
    junk.write_bytes(b"not hdf5 at all")
    with pytest.raises(froth.InputError):
        froth.load(str(junk))
    with pytest.raises(froth.InputError, match="unknown command"):
        froth.command(["frobnicate"])
    with pytest.raises(froth.InputError):
        froth.command(["run", str(tmp_path / "none.ini")])
    with pytest.raises(TypeError):
        froth.generate("many")


SCENE = """[froth]
bubbles = 100
seed = 5
[integrator]
threads = 1
method = multirate
dt = 0.2
[stop]
t_tilde = 0
bubbles = 0
[output]
series_per_decade = 10
checkpoint_seconds = 0
"""


def test_a_run_advanced_in_stretches_is_the_run_in_one_go(tmp_path):
    # With a fixed step (forward Euler) every stop lies on the steps' grid, so the stretches
    # take the very steps of the run in one go. (A variable-step method lands a step on each
    # stop, so its stretches take other steps: the same physics, not the same bits.)
    scene = tmp_path / "s.ini"
    scene.write_text(SCENE.replace("method = multirate\ndt = 0.2", "method = euler\ndt = 0.01"))
    run = froth.Run(str(scene), output=str(tmp_path / "py"))
    with pytest.raises(froth.InputError):
        run.froth  # nothing yet
    run.advance(t_tilde=2)
    f2 = run.froth
    assert abs(f2.time * 0.2 - 2.0) < 1e-9  # t~ = t D sigma, D = 0.2
    run.advance(steps=5)
    assert run.step == run.summary()["step"]
    run.advance(t_tilde=6)
    s = run.series()
    assert s["t_tilde"][-1] == pytest.approx(6.0)
    assert np.all(np.diff(s["t_tilde"]) > 0)
    assert os.path.exists(run.checkpoint())
    # Taken up again from its directory (a new interpreter would do the same).
    again = froth.Run(output=str(tmp_path / "py"))
    again.advance(t_tilde=8)
    # The same run in one go: the same froth, bit for bit.
    subprocess.run([EXE, "run", str(scene), "-o", str(tmp_path / "cli"), "--set", "stop.t_tilde=8"],
                   check=True, capture_output=True)
    a, b = again.froth, froth.load(str(tmp_path / "cli" / "final.h5"))
    assert np.array_equal(a.x, b.x) and np.array_equal(a.kappa, b.kappa)
    assert np.array_equal(a.bubbles()["gas"], b.bubbles()["gas"])


def test_run_refusals(tmp_path):
    scene = tmp_path / "s.ini"
    scene.write_text(SCENE)
    with pytest.raises(froth.InputError, match="no checkpoint"):
        froth.Run(output=str(tmp_path / "nothing"))
    with pytest.raises(froth.InputError, match="no such file"):
        froth.Run(str(tmp_path / "none.ini"), output=str(tmp_path / "x"))
    run = froth.Run(str(scene), output=str(tmp_path / "r"))
    for bad in ({}, {"t_tilde": 1, "steps": 2}, {"t_tilde": -1}, {"steps": 0}, {"steps": 1.5}):
        with pytest.raises(froth.InputError):
            run.advance(**bad)
    run.advance(steps=2)
    with pytest.raises(froth.InputError, match="exists"):
        froth.Run(str(scene), output=str(tmp_path / "r"))
    bad = froth.Run(str(scene), output=str(tmp_path / "r2"), sets={"model.D": -1})
    with pytest.raises(froth.InputError, match="model.D|D"):
        bad.advance(steps=1)
    # Refused before it started: the same Run starts once the key is right.
    bad._sets = ["model.D=0.5"]
    bad.advance(steps=1)
    assert bad.step == 1


def test_analyze_returns_the_analysis(tmp_path):
    scene = tmp_path / "e.ini"
    scene.write_text(SCENE.replace("t_tilde = 0", "t_tilde = 10"))
    # The ensemble from Python too (it runs in the froth program, its samples copies of it).
    assert froth.command(["ensemble", str(scene), "--samples", "2", "--jobs", "2", "-o", str(tmp_path / "ens")]) == 0
    assert sorted(p.name for p in (tmp_path / "ens").glob("sample_00?")) == ["sample_000", "sample_001"]
    with pytest.raises(froth.InputError):
        froth.command(["ensemble", str(tmp_path / "none.ini"), "-o", str(tmp_path / "x")])
    a = froth.analyze(str(tmp_path / "ens"), window=(2, 10))
    assert a["window"] == {"from": 2.0, "to": 10.0}
    on_disk = tmp_path / "an"
    b = froth.analyze(str(tmp_path / "ens"), window=(2, 10), output=str(on_disk))
    with open(on_disk / "analysis.json") as f:
        assert json.load(f) == b
    assert a == b
    with pytest.raises(froth.InputError, match="empty"):
        froth.analyze(str(tmp_path / "ens"), window=(5, 2))


def run_example(name, *args, cwd):
    env = dict(os.environ)
    return subprocess.run([sys.executable, os.path.join(SOURCE, "examples", name), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def test_example_froth_stats(tmp_path):
    r = run_example("froth_stats.py", "500", "2", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Lewis slope" in r.stdout and "mu2" in r.stdout


def test_example_watch_run(tmp_path):
    r = run_example("watch_run.py", str(tmp_path / "watch"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "valid True" in r.stdout
    png = tmp_path / "watch" / "watch.png"
    assert png.exists() and png.stat().st_size > 10000
