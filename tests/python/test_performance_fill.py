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
