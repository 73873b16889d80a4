"""scripts/performance/fill.py, the part of scripts/performance_report.sh that writes
docs/performance.md: a block whose results are there is replaced by its table with the
command, commit and date; a block without results stays as it was; the prose around the blocks
is kept. Synthetic results in Google Benchmark's JSON layout stand in for a measurement."""
import json
import os
import subprocess

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FILL = os.path.join(SOURCE, "scripts", "performance", "fill.py")

DOC = """# Performance

prose before
<!-- measured: machine -->
old machine
<!-- /measured -->

<!-- measured: step_sizes -->
old step table
<!-- /measured -->

prose between

<!-- measured: runs_1e4 -->
the 1e4 run, measured before
<!-- /measured -->
prose after
"""


def test_fill_replaces_the_blocks_it_has_results_for(tmp_path):
    r = tmp_path / "results"
    r.mkdir()
    (r / "commit").write_text("abc1234\n")
    (r / "date").write_text("2026-12-21\n")
    (r / "machine").write_text("Some CPU @ 2.60GHz\n2\n23\n")
    bench = {"benchmarks": [
        {"name": "BM_SizeScaling/threads:1/min_time:30.000/real_time", "run_type": "iteration",
         "ns_1e3": 40.0, "ns_1e4": 50.0, "ns_1e5": 70.0, "ns_1e6": 80.0, "threads": 1.0},
        {"name": "BM_SizeScaling/threads:0/min_time:30.000/real_time", "run_type": "iteration",
         "ns_1e3": 40.0, "ns_1e4": 30.0, "ns_1e5": 35.0, "ns_1e6": 40.0, "threads": 2.0}]}
    (r / "step_sizes.json").write_text(json.dumps(bench))
    doc = tmp_path / "performance.md"
    doc.write_text(DOC)
    out = subprocess.run(["/usr/bin/python3", FILL, str(r), str(doc)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    text = doc.read_text()
    assert "old step table" not in text and "old machine" not in text
    assert "| 1 | 40.0 | 50.0 | 70.0 | 80.0 | 2.00x |" in text
    assert "| all (2) | 40.0 | 30.0 | 35.0 | 40.0 | 1.00x |" in text
    assert "(commit abc1234, 2026-12-21)" in text
    assert "froth_bench_step --benchmark_filter=BM_SizeScaling" in text
    assert "Some CPU @ 2.60GHz, 2 cores, 23 GiB" in text
    # No results for the 1e4 run: its block and all the prose stay.
    assert "the 1e4 run, measured before" in text
    for prose in ("prose before", "prose between", "prose after"):
        assert prose in text
    # A document without blocks is refused.
    (tmp_path / "plain.md").write_text("# nothing to fill\n")
    bad = subprocess.run(["/usr/bin/python3", FILL, str(r), str(tmp_path / "plain.md")], capture_output=True, text=True)
    assert bad.returncode != 0 and "no <!-- measured" in bad.stderr


def test_fill_writes_the_full_reports_blocks(tmp_path):
    # The --full measurements, as performance_report.sh leaves them: /usr/bin/time lines
    # (wall, user, system seconds, peak kB), file sizes, summaries and the snapshot benchmark.
    r = tmp_path / "results"
    r.mkdir()
    (r / "commit").write_text("abc1234\n")
    (r / "date").write_text("2026-12-21\n")
    (r / "machine").write_text("2\n23\n")  # lscpu without a model name
    for name, line in (("generate_1e7", "97.0 90.0 5.0 6100000"), ("validate_1e7", "54.0 50.0 3.0 6100000"),
                       ("validate_1e6", "2.7 2.5 0.1 700000"), ("run_1e6", "1200 2300 20 1340000"),
                       ("long_1e4", "2100 2060 2 60000")):
        (r / f"{name}.time").write_text(line + "\n")
    for f, size, line in (("svg", 829e6, "27 26 1 616000"), ("vtp", 5.9e9, "135 130 5 616000"),
                          ("fe", 3.6e9, "52 50 2 616000"), ("arr", 1.3e9, "369 360 9 8500000")):
        (r / f"export_{f}.time").write_text(line + "\n")
        (r / f"export_{f}.size").write_text(f"{int(size)}\n")
    counters = {"t1_total": 9897, "t2_3": 100, "t2_4": 600, "t2_5": 100, "t2_other": 30}
    for run, steps, bubbles in (("run_1e6", 15000, 999170), ("long_1e4", 110000000, 50)):
        (r / run).mkdir()
        (r / run / "summary.json").write_text(json.dumps(
            {"step": steps, "bubbles": bubbles, "stage_seconds": {"evaluate": 900.0, "outputs": 100.0}, **counters}))
    (r / "snapshot.json").write_text(json.dumps({"benchmarks": [
        {"name": "BM_SnapshotAgainstGenerated/threads:0/min_time:20.000/real_time", "run_type": "iteration",
         "snapshot_ns": 61.1, "renumbered_ns": 56.5, "generated_ns": 50.7, "snapshot_over_generated": 1.205,
         "renumbered_over_generated": 1.114}]}))
    doc = tmp_path / "performance.md"
    doc.write_text("".join(f"<!-- measured: {b} -->\nold\n<!-- /measured -->\n"
                           for b in ("machine", "big", "run_1e6", "exports", "snapshot", "runs_1e4")))
    out = subprocess.run(["/usr/bin/python3", FILL, str(r), str(doc)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    text = doc.read_text()
    assert "old" not in text
    assert "| machine | an unnamed CPU, 2 cores, 23 GiB" in text
    assert "| `froth generate --bubbles 10000000 --seed 7 -o F` | 97.0 s | 6.10 GB |" in text
    assert "| steps, bubbles left | 15000, 999170 |" in text
    assert "| T1s, T2s | 9897, 830 |" in text
    assert "| wall per bubble-step | 80.0 ns |" in text  # 1200 s / (15000 x 1e6)
    assert "| `arr --tolerance 0.3` | 1300 MB | 369 s | 8500 MB |" in text
    assert "| ns per bubble-step | 61.1 | 56.5 | 50.7 | 1.21x | 1.11x |" in text
    assert "about 29 CPU-hours, 14 hours on two cores" in text  # 50 x 2062 s
