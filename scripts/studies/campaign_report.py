#!/usr/bin/python3
"""Lines and tables of scripts/studies/campaign.sh (Debian's python3; standard library only).

  campaign_report.py --line SEED RUNDIR     one line for a finished (or failed) run
  campaign_report.py RESULTS PARTDIR        the table of a part: endings, events, CPU time
"""
import collections
import csv
import json
import os
import sys

REPAIR_RULES = ("other_split", "short_film", "triangle_first", "triangle_pair", "at_vertex")


def run_events(rundir):
    kinds = collections.Counter()
    repairs = collections.Counter()
    walls = collections.Counter()
    path = os.path.join(rundir, "events.csv")
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.DictReader(f):
                kind = row["kind"]
                if kind == "T2":
                    kind = "T2_%s" % row["sides_at_ell"]
                kinds[kind] += 1
                for part in filter(None, row["repair"].split("+")):
                    if part.startswith(REPAIR_RULES):
                        repairs[part] += 1
                    else:
                        walls[kind + ":" + part] += 1
    return kinds, repairs, walls


def cpu_seconds(rundir):
    total = 0.0
    try:
        with open(rundir + ".cpu") as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2:
                    try:
                        total += float(parts[0]) + float(parts[1])
                    except ValueError:
                        pass
    except OSError:
        pass
    return total


def line(seed, rundir):
    try:
        with open(os.path.join(rundir, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = {"status": "no_summary", "reason": "no summary.json (see %s.log)" % rundir}
    kinds, repairs, _ = run_events(rundir)
    t2 = sum(v for k, v in kinds.items() if k.startswith("T2"))
    reason = " ".join(str(s.get("reason", "")).split())
    return "%s %s %s %s %s %d %d %d %d %d %d %.1f %s" % (
        seed, s.get("status"), s.get("step", "-"), s.get("t_tilde", "-"), s.get("bubbles", "-"),
        kinds["T1"] + kinds["contact"], kinds["contact"], kinds["flatten"], kinds["T1_reverted"],
        t2, sum(repairs.values()), cpu_seconds(rundir), reason)


LINE_COUNTS = ("T1 (all)", "contact T1", "flatten", "T1_reverted", "T2", "repairs")


def report(results, partdir):
    """The table of a part from its lines; the finer counts (T2 by side number, which repair
    rule, which flattening) come from the run directories that are still there."""
    status = collections.Counter()
    totals = collections.Counter()
    reasons = collections.Counter()
    kinds = collections.Counter()
    repairs = collections.Counter()
    walls = collections.Counter()
    binaries = []
    bad = []
    cpu = 0.0
    n = 0
    with_dir = 0
    with open(results) as f:
        for text in f:
            if text.startswith("# binary: "):
                binaries.append(text[len("# binary: "):].strip())
                continue
            cols = text.split(None, 12)
            if len(cols) < 12 or text.startswith("#"):
                continue
            n += 1
            seed, st = cols[0], cols[1]
            status[st] += 1
            reasons[cols[12].strip() if len(cols) > 12 else ""] += 1
            cpu += float(cols[11])
            for name, value in zip(LINE_COUNTS, cols[5:11]):
                totals[name] += int(value)
            rundir = os.path.join(partdir, "s" + seed)
            if os.path.exists(os.path.join(rundir, "events.csv")):
                with_dir += 1
                k, r, w = run_events(rundir)
                kinds.update(k)
                repairs.update(r)
                walls.update(w)
            if st != "finished" or int(cols[10]) > 0:
                bad.append(text.rstrip())
    print("## %s: %d runs" % (os.path.basename(results), n))
    print("binaries: " + ("; ".join(binaries) or "not recorded"))
    print("endings: " + ", ".join("%s %d" % kv for kv in sorted(status.items())))
    print("reasons: " + ", ".join("%s %d" % kv for kv in sorted(reasons.items())))
    print("events: " + ", ".join("%s %d" % (k, totals[k]) for k in LINE_COUNTS))
    print("from the %d run directories present:" % with_dir)
    print("  events: " + (", ".join("%s %d" % kv for kv in sorted(kinds.items())) or "none"))
    print("  repair rules used: " + (", ".join("%s %d" % kv for kv in sorted(repairs.items())) or "none"))
    print("  wall and film flattenings in contact processes: " +
          (", ".join("%s %d" % kv for kv in sorted(walls.items())) or "none"))
    print("CPU time: %.0f s in all, %.1f s per run" % (cpu, cpu / max(n, 1)))
    for b in bad:
        print("  not clean: " + b)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--line":
        print(line(sys.argv[2], sys.argv[3]))
    elif len(sys.argv) == 3:
        report(sys.argv[1], sys.argv[2])
    else:
        sys.exit(__doc__)
