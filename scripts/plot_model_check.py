#!/usr/bin/python3
"""Plots the model check along the driven path from `rostopic echo -p` CSVs of ~model_check, one per
arbiter (LABEL=FILE): above, each checked stretch's predicted and measured peak against the odometer; below,
the running estimate of measured / predicted with its interval and the scale in force.

usage: /usr/bin/python3 scripts/plot_model_check.py --out FILE.png LABEL=FILE.csv [LABEL=FILE.csv ...]

scripts/run_model_check.sh records the CSVs and calls this. Exit status 2 for a file that is not such a
CSV or has no checked stretch (with the reason). Needs python3-matplotlib.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ("stretch_start", "stretch_end", "checked", "predicted", "measured", "estimate", "estimate_lower",
          "estimate_upper", "scale")


class InputError(Exception):
    """A CSV that is not `rostopic echo -p` of ModelCheck (exit status 2)."""


def read_checks(path):
    """The stretches of one CSV: a list of {field: float}, checked ones only, by increasing stretch_start."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise InputError("%s: cannot read: %s" % (path, error))
    if not rows:
        raise InputError("%s: no rows" % path)
    missing = [name for name in FIELDS if "field." + name not in rows[0]]
    if missing:
        raise InputError("%s: not a ModelCheck CSV (missing field.%s)" % (path, ", field.".join(missing)))
    checks = []
    for line, row in enumerate(rows, 2):
        try:
            values = {name: float(row["field." + name]) for name in FIELDS}
        except (TypeError, ValueError):
            raise InputError("%s line %d: a field is not a number" % (path, line))
        if values["checked"]:
            checks.append(values)
    if not checks:
        raise InputError("%s: no checked stretch" % path)
    return sorted(checks, key=lambda c: c["stretch_start"])


def plot(series, out):
    """series: [(label, checks)]."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    colours = ["tab:red", "tab:blue", "tab:green", "tab:purple"]
    for (label, checks), colour in zip(series, colours):
        middle = [0.5 * (c["stretch_start"] + c["stretch_end"]) for c in checks]
        top.plot(middle, [c["measured"] for c in checks], "o-", color=colour, label="%s: measured" % label)
        top.plot(middle, [c["predicted"] for c in checks], "s--", color=colour, alpha=0.6, mfc="none",
                 label="%s: predicted" % label)
        ends = [c["stretch_end"] for c in checks]
        bottom.fill_between(ends, [c["estimate_lower"] for c in checks], [c["estimate_upper"] for c in checks],
                            color=colour, alpha=0.15, step="post")
        bottom.plot(ends, [c["estimate"] for c in checks], "-", color=colour, label="%s: estimate (interval)" % label)
        bottom.plot(ends, [c["scale"] for c in checks], ":", color=colour, label="%s: scale in force" % label)
    top.set_ylabel("peak vertical acceleration [m/s$^2$]")
    top.set_title("model check: the ride measured against the ride predicted, per 10 m stretch")
    top.legend(fontsize=8, ncol=2)
    top.grid(alpha=0.3)
    bottom.set_ylabel("measured / predicted")
    bottom.set_xlabel("odometer [m]")
    bottom.set_ylim(0.7, 1.7)
    bottom.legend(fontsize=8, ncol=2)
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("series", nargs="+", metavar="LABEL=FILE.csv")
    args = parser.parse_args(argv)
    series = []
    try:
        for item in args.series:
            label, sep, path = item.partition("=")
            if not sep or not label or not path:
                raise InputError("expected LABEL=FILE.csv, got '%s'" % item)
            series.append((label, read_checks(path)))
    except InputError as error:
        print("plot_model_check: %s" % error, file=sys.stderr)
        return 2
    plot(series, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
