#!/usr/bin/env python3
"""The markdown table of closed-loop course runs: one row per `tsa drive-course --json` output, course by
mode, with the length, time, mean speed, exceedances per km, worst peak acceleration over the limit, the
share of time at the fallback, our time over the oracle's and the run's status. A run without usable JSON
(tsa refused it or died) is a row with tsa's error from its stderr file (RESULT.err beside RESULT.json)
as its status. scripts/drive_courses.sh calls it.

usage: /usr/bin/python3 scripts/course_table.py --out TABLE.md --run COURSE MODE RESULT.json [--run ...]
Prints the table and writes it to TABLE.md (whole: written beside it, then renamed). Exit status 0.
"""
import argparse
import json
import math
import os
import sys

HEADER = ("course", "mode", "length km", "time s", "mean speed m/s", "exceedances per km", "worst a/limit",
          "fallback %", "time/oracle", "status")
PREFIX = "tsa drive-course: "


def number(value, digits, scale=1.0):
    """value * scale with `digits` decimals; "-" for null, missing or non-finite."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return "-"
    return "%.*f" % (digits, value * scale)


def error_line(path):
    """What tsa said went wrong, from its stderr file: the first line "tsa drive-course: ..." without that
    prefix (the usage text tsa adds after it left out), else the last non-empty line, else ""."""
    try:
        with open(path, errors="replace") as handle:
            lines = [line.strip() for line in handle if line.strip()]
    except OSError:
        return ""
    for line in lines:
        if line.startswith(PREFIX):
            return line[len(PREFIX):]
    return lines[-1] if lines else ""


def load(path):
    """The run's JSON object, or None when the file is missing, empty or not a JSON object."""
    try:
        with open(path) as handle:
            data = json.load(handle)
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def oracle_ratio(data):
    """Our time over the oracle's; "-" without an oracle, "impassable" when a stretch of it is."""
    oracle = data.get("oracle")
    if not isinstance(oracle, dict):
        return "-"
    ratio = number(oracle.get("ratio"), 3)
    stretches = oracle.get("stretches") or []
    if ratio == "-" and any(isinstance(s, dict) and s.get("impassable") for s in stretches):
        return "impassable"
    return ratio


def row(course, mode, path):
    """The table's cells for one run."""
    data = load(path)
    if data is None:
        stem = path[:-len(".json")] if path.endswith(".json") else path
        status = error_line(stem + ".err") or "no output"
        return [course, mode] + ["-"] * 7 + [status]
    exceedances = data.get("exceedances") if isinstance(data.get("exceedances"), dict) else {}
    status = data.get("status")
    return [course, mode,
            number(data.get("length_m"), 3, 1e-3),
            number(data.get("time_s"), 1),
            number(data.get("mean_speed_mps"), 2),
            number(exceedances.get("per_km"), 2),
            number(data.get("worst_ratio"), 3),
            number(data.get("fallback_share"), 1, 100.0),
            oracle_ratio(data),
            status if isinstance(status, str) and status else "no status"]


def markdown(rows):
    """A markdown table of the rows under HEADER ('|' in a cell escaped)."""
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for cells in rows:
        lines.append("| " + " | ".join(str(cell).replace("|", "\\|") for cell in cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(prog="course_table.py", description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="the markdown file to write")
    parser.add_argument("--run", nargs=3, action="append", default=[], metavar=("COURSE", "MODE", "JSON"),
                        help="one run: its course, its mode and the file of its JSON output")
    args = parser.parse_args(argv[1:])
    table = markdown([row(course, mode, path) for course, mode, path in args.run])
    partial = args.out + ".partial"
    with open(partial, "w") as handle:
        handle.write(table)
    os.replace(partial, args.out)
    sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
