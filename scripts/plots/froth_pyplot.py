"""matplotlib's pyplot with the Agg backend, for the chart scripts of `froth bench`. Without
matplotlib for /usr/bin/python3 it says which package to install and exits with status 3,
which the froth command that ran the script reports as a chart not made."""
import csv
import sys


def pyplot(script):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"{script} needs matplotlib for /usr/bin/python3: apt-get install python3-matplotlib",
              file=sys.stderr)
        sys.exit(3)
    return plt


STYLES = {"euler": "o-", "heun": "s-", "adaptive": "^-", "multirate": "D-"}


def method_style(method, level):
    """The line style and legend label of a method at a model level: one marker per method,
    dashed for a level other than the full (dynamic) model."""
    style = STYLES.get(method, "o-")
    if level != "dynamic":
        style = style[0] + "--"
    return style, (method if level == "dynamic" else f"{method}, {level}")


def table_rows(doc):
    """The rows of the table a chart script is given, as dicts by column: the script is called
    as SCRIPT TABLE.csv CHART.png; anything else prints its usage (doc) and exits."""
    if len(sys.argv) != 3:
        sys.exit(doc)
    with open(sys.argv[1]) as f:
        return list(csv.DictReader(f))
