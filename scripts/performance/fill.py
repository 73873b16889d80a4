#!/usr/bin/python3
"""Fills the measured blocks of docs/performance.md from the results performance_report.sh
left in a directory: every block <!-- measured: NAME --> ... <!-- /measured --> whose results
are there is replaced (the others stay as they were, each saying the commit it was measured
on), and the machine block is rewritten.

  fill.py RESULTS_DIR docs/performance.md
"""
import json
import os
import re
import sys

R, OUT = sys.argv[1], sys.argv[2]


def text(name):
    with open(os.path.join(R, name)) as f:
        return f.read().strip()


COMMIT, DATE = text("commit"), text("date")
STAMP = f"(commit {COMMIT}, {DATE})"


def have(name):
    return os.path.exists(os.path.join(R, name))


def benchmarks(name):
    with open(os.path.join(R, name + ".json")) as f:
        bs = [b for b in json.load(f)["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    for b in bs:
        if b.get("error_occurred"):
            sys.exit(f"fill.py: {name}: {b['name']} failed: {b.get('error_message', '')}")
    return bs


def arg(b, key):
    m = re.search(key + r":(\d+)", b["name"])
    return int(m.group(1)) if m else None


def size(n):
    return {1000: "1e3", 10000: "1e4", 100000: "1e5", 1000000: "1e6"}.get(n, str(n))


def timing(name):
    """wall s, CPU s (user + system), peak resident GB of a /usr/bin/time line."""
    wall, user, sys_, kb = text(name + ".time").split()[-4:]
    return float(wall), float(user) + float(sys_), float(kb) / 1e6


def summary(run):
    with open(os.path.join(R, run, "summary.json")) as f:
        return json.load(f)


def block_step_sizes():
    rows = []
    for b in benchmarks("step_sizes"):
        t = arg(b, "threads")
        ns = [b[f"ns_{s}"] for s in ("1e3", "1e4", "1e5", "1e6")]
        rows.append(f"| {'1' if t == 1 else 'all (' + str(int(b.get('threads', 0))) + ')'} | " + " | ".join(f"{v:.1f}" for v in ns) +
                    f" | {ns[3] / ns[0]:.2f}x |")
    return ["    build/release/tests/froth_bench_step --benchmark_filter=BM_SizeScaling", "",
            f"| threads {STAMP} | 1e3 bubbles | 1e4 | 1e5 | 1e6 | 1e6 / 1e3 |", "|---|---|---|---|---|---|"] + rows


def by_size(name, command, label, rows):
    """A table of one benchmark over its sizes (the bubbles argument), a column each: the
    header names the sizes by `label`, then a row per (title, value of a benchmark)."""
    bs = sorted(benchmarks(name), key=lambda b: arg(b, "bubbles"))
    return [f"    build/release/tests/froth_bench_step --benchmark_filter={command}", "",
            f"| bubbles {STAMP} | " + " | ".join(label(arg(b, "bubbles")) for b in bs) + " |",
            "|---|" + "---|" * len(bs)] + [
        f"| {title(bs) if callable(title) else title} | " + " | ".join(value(b) for b in bs) + " |"
        for title, value in rows]


def block_thread_scaling():
    return by_size("thread_scaling", "BM_ThreadScaling", str, [
        (lambda bs: f"{int(bs[0].get('threads', 2))} threads' speed over one", lambda b: f"{b['speedup']:.2f}x"),
        ("one thread, ns per bubble-step", lambda b: f"{b['one_thread_ns']:.1f}")])


def block_contact_overhead():
    return by_size("contact_overhead", "BM_ContactOverhead", size, [
        ("the screen's cost, % of a plain step", lambda b: f"{b['overhead_percent']:.1f}")])


def block_shear_overhead():
    return by_size("shear_overhead", "BM_ShearOverhead", size, [
        ("a sheared step's cost over an unsheared one, % (evaluate, contacts, processes, step)",
         lambda b: f"{b['step_overhead_percent']:+.1f}"),
        ("the same with the outputs (validation every 1000 steps)", lambda b: f"{b['total_overhead_percent']:+.1f}")])


def block_processes():
    bs = sorted(benchmarks("processes"), key=lambda b: arg(b, "bubbles"))
    head = f"| {STAMP} | " + " | ".join(size(arg(b, "bubbles")) + (" bubbles" if i == 0 else "")
                                        for i, b in enumerate(bs)) + " |"
    return ["    build/release/tests/froth_bench_process --benchmark_filter=indexed:1", "", head,
            "|---|" + "---|" * len(bs),
            "| a T1 with its local exact check (median) | " + " | ".join(f"{b['t1_median_us']:.1f} us" for b in bs) + " |",
            "| the local re-evaluation after it (median) | " + " | ".join(f"{b['update_median_us']:.1f} us" for b in bs) + " |",
            "| building the local-check grid | " + " | ".join(f"{b['index_build_us'] / 1e3:.2f} ms" for b in bs) + " |",
            "| one full rate evaluation, for comparison | " + " | ".join(f"{b['evaluate_us'] / 1e3:.2f} ms" for b in bs) + " |"]


def block_generate_validate():
    bs = sorted(benchmarks("generate_validate"), key=lambda b: int(b["name"].split("/")[1]))
    unit = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}

    def secs(b):
        s = b["real_time"] * unit[b["time_unit"]]
        return f"{s * 1e3:.0f} ms" if s < 1 else f"{s:.2f} s"

    return ["    build/release/tests/froth_bench --benchmark_filter=GenerateAndValidate", "",
            f"| {STAMP} | " + " | ".join(size(int(b["name"].split("/")[1])) + " bubbles" for b in bs) + " |",
            "|---|" + "---|" * len(bs),
            "| generate a random Voronoi froth (no Lloyd iterations) and fully validate it | " + " | ".join(secs(b) for b in bs) + " |"]


def run_row(run, what, cmd):
    wall, cpu, gb = timing(run)
    s = summary(run)
    return (f"| {what} | `{cmd}` | {s['step']:.3g} | {wall:.0f} s, {cpu:.0f} s | {gb * 1e3:.0f} MB | {STAMP} |",
            cpu)


HEAD = ["| run | command | steps | wall, CPU | peak memory | measured |", "|---|---|---|---|---|---|"]


def block_runs():
    row, _ = run_row("long_1000", "`N0 = 1000` to 50 bubbles, reference setting, seed 1, one thread",
                     "froth run data/scenes/long.ini --set froth.seed=1 --set integrator.threads=1")
    return HEAD + [row]


def block_runs_1e4():
    row, cpu = run_row("long_1e4", "`N0 = 10^4` to 50 bubbles, reference setting, seed 1, one thread",
                       "froth run data/scenes/long.ini --set froth.bubbles=10000 --set integrator.threads=1")
    return HEAD + [row, "",
                   "The paper's full study, `froth ensemble data/scenes/reference.ini --samples 50 --jobs 2` (50",
                   f"samples of 10^4 bubbles to 50), is then about {50 * cpu / 3600:.0f} CPU-hours, "
                   f"{50 * cpu / 7200:.0f} hours on two cores."]


def block_big():
    rows = []
    for name, what in (("generate_1e7", "`froth generate --bubbles 10000000 --seed 7 -o F`"),
                       ("validate_1e7", "`froth validate F` of that snapshot"),
                       ("validate_1e6", "`froth validate` of the 1e6 run's `final.h5` at `t~ = 30`")):
        wall, cpu, gb = timing(name)
        rows.append(f"| {what} | {wall:.1f} s | {gb:.2f} GB |")
    return [f"`/usr/bin/time`, wall and peak resident memory {STAMP}:", "", "| | wall | peak memory |",
            "|---|---|---|"] + rows


def block_run_1e6():
    wall, cpu, gb = timing("run_1e6")
    s = summary("run_1e6")
    st = s["stage_seconds"]
    ns = wall * 1e9 / (s["step"] * 1e6)
    return ["    froth run data/scenes/reference.ini --set froth.bubbles=1000000 --set stop.bubbles=0 --set stop.t_tilde=30", "",
            f"| {STAMP} | |", "|---|---|",
            f"| steps, bubbles left | {s['step']}, {s['bubbles']} |",
            f"| T1s, T2s | {s['t1_total']}, {s['t2_3'] + s['t2_4'] + s['t2_5'] + s['t2_other']} |",
            f"| wall, CPU | {wall:.0f} s, {cpu:.0f} s |",
            f"| wall per bubble-step | {ns:.1f} ns |",
            "| stages (wall s): " + ", ".join(st.keys()) + " | " + ", ".join(f"{v:.1f}" for v in st.values()) + " |",
            f"| peak resident memory | {gb:.2f} GB |"]


def block_exports():
    rows = []
    for f, opt in (("svg", ""), ("vtp", ""), ("fe", ""), ("arr", " --tolerance 0.3")):
        wall, cpu, gb = timing("export_" + f)
        mb = int(text(f"export_{f}.size")) / 1e6
        rows.append(f"| `{f}{opt}` | {mb:.0f} MB | {wall:.0f} s | {gb * 1e3:.0f} MB |")
    return [f"`/usr/bin/time froth export FILE --format F -o OUT` of the 1e6 run's `final.h5` {STAMP}:", "",
            "| format | file | wall | peak memory |", "|---|---|---|---|"] + rows


def block_snapshot():
    b = benchmarks("snapshot")[0]
    names = ["snapshot_ns", "renumbered_ns", "generated_ns"]
    return ["    FROTH_BENCH_SNAPSHOT=runs/performance/run_1e6/final.h5 build/release/tests/froth_bench_step "
            "--benchmark_filter=BM_SnapshotAgainstGenerated/threads:0", "",
            f"| {STAMP} | the run's froth | the same, renumbered | a generated froth | run's over generated | "
            "renumbered over generated |", "|---|---|---|---|---|---|",
            "| ns per bubble-step | " + " | ".join(f"{b[k]:.1f}" for k in names) +
            f" | {b['snapshot_over_generated']:.2f}x | {b['renumbered_over_generated']:.2f}x |"]


BLOCKS = {
    "step_sizes": ("step_sizes.json", block_step_sizes),
    "thread_scaling": ("thread_scaling.json", block_thread_scaling),
    "contact_overhead": ("contact_overhead.json", block_contact_overhead),
    "shear_overhead": ("shear_overhead.json", block_shear_overhead),
    "processes": ("processes.json", block_processes),
    "generate_validate": ("generate_validate.json", block_generate_validate),
    "runs": ("long_1000.time", block_runs),
    "runs_1e4": ("long_1e4.time", block_runs_1e4),
    "big": ("validate_1e7.time", block_big),
    "run_1e6": ("run_1e6.time", block_run_1e6),
    "exports": ("export_arr.time", block_exports),
    "snapshot": ("snapshot.json", block_snapshot),
}


def machine():
    lines = text("machine").splitlines()
    model, cores, gb = (["an unnamed CPU"] + lines)[-3:]
    return [f"| machine | {model}, {cores} cores, {gb} GiB of memory (`lscpu`, `free -g`; {DATE}) |"]


def main():
    with open(OUT) as f:
        doc = f.read()
    filled = []

    def replace(m):
        name = m.group(1)
        if name == "machine":
            lines = machine()
        elif name in BLOCKS and have(BLOCKS[name][0]):
            lines = BLOCKS[name][1]()
            filled.append(name)
        else:
            return m.group(0)
        return f"<!-- measured: {name} -->\n" + "\n".join(lines) + "\n<!-- /measured -->"

    doc, n = re.subn(r"<!-- measured: (\w+) -->\n.*?<!-- /measured -->", replace, doc, flags=re.S)
    if n == 0:
        sys.exit(f"fill.py: {OUT} has no <!-- measured: NAME --> blocks")
    with open(OUT, "w") as f:
        f.write(doc)
    print("fill.py: filled " + ", ".join(filled))


if __name__ == "__main__":
    main()
