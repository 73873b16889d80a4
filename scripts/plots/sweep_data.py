"""A froth sweep directory read back: its record (sweep.json) and its table (sweep.csv), for
scripts/plots/sweep.py and scripts/studies/sweep_table.py. Needs nothing but Python."""
import csv
import json
import os


def number(text):
    """A cell as a number; NaN for null, empty or text."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_sweep(out):
    """(record, rows): sweep.json as a dict, sweep.csv as a list of dicts by column."""
    with open(os.path.join(out, "sweep.json")) as f:
        record = json.load(f)
    with open(os.path.join(out, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    return record, rows
