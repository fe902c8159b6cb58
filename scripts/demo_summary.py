#!/usr/bin/python3
"""The demo's summary of its decision ticks (one tick = one SpeedLimits message received).

Per mode, the share of the ticks whose limit was
  verified               source SIMULATION and verified (confirmed by simulating the actual preview)
  simulation_unverified  source SIMULATION, not verified
  database               source DATABASE
  fallback               source FALLBACK
(the four add up to the mode's ticks), and per tick the share of each status (OK, DEGRADED, FAILSAFE):
the status is one per SpeedLimits message, for all its modes together (SpeedLimit has no status of its
own).

scripts/print_limits.py builds the summary from the messages and writes it as JSON; run as a program,
this prints the table of such a JSON file:
    /usr/bin/python3 scripts/demo_summary.py .build/demo/demo_summary.json
No ROS import: the unit test (test/scripts/demo_summary_test.py) runs it without a ROS graph.
"""
import json
import sys

# The values of SpeedLimit.SOURCE_* and SpeedLimits.STATUS_* (msg/SpeedLimit.msg, msg/SpeedLimits.msg).
SOURCE_DATABASE, SOURCE_SIMULATION, SOURCE_FALLBACK = 0, 1, 2
STATUS_NAMES = {0: "ok", 1: "degraded", 2: "failsafe"}

# Per-mode categories, in the table's order, with their column titles.
CATEGORIES = [("verified", "sim verified"), ("simulation_unverified", "sim unverified"),
              ("database", "database"), ("fallback", "fallback")]


def tick_record(msg):
    """One tick of a terrain_speed_arbiter/SpeedLimits message: {"status", "limits": [{"mode",
    "source", "verified"}]}, the input of summarize()."""
    return {"status": int(msg.status),
            "limits": [{"mode": limit.mode, "source": int(limit.source), "verified": bool(limit.verified)}
                       for limit in msg.limits]}


def category(source, verified):
    """The per-mode category of one limit (None for a source the message does not define)."""
    if source == SOURCE_SIMULATION:
        return "verified" if verified else "simulation_unverified"
    if source == SOURCE_DATABASE:
        return "database"
    if source == SOURCE_FALLBACK:
        return "fallback"
    return None


def _share(count, total):
    return count / total if total else 0.0


def summarize(ticks):
    """Counts and shares of a list of tick records (see tick_record):
    {"ticks": N,
     "status": {"counts": {"ok", "degraded", "failsafe"}, "shares": {same keys}},
     "modes": {mode: {"ticks": n, "counts": {category: n}, "shares": {category: n / mode's ticks}}}}
    Modes in the order they first appear. Shares are fractions in [0, 1]; 0 when there is no tick."""
    status_counts = {name: 0 for name in STATUS_NAMES.values()}
    modes = {}
    for tick in ticks:
        name = STATUS_NAMES.get(tick["status"])
        if name is not None:
            status_counts[name] += 1
        for limit in tick["limits"]:
            entry = modes.setdefault(limit["mode"], {"ticks": 0, "counts": {key: 0 for key, _ in CATEGORIES}})
            entry["ticks"] += 1
            key = category(limit["source"], limit["verified"])
            if key is not None:
                entry["counts"][key] += 1
    for entry in modes.values():
        entry["shares"] = {key: _share(count, entry["ticks"]) for key, count in entry["counts"].items()}
    total = len(ticks)
    return {"ticks": total,
            "status": {"counts": status_counts,
                       "shares": {key: _share(count, total) for key, count in status_counts.items()}},
            "modes": modes}


def format_table(summary):
    """The summary as plain text (no colour codes): one row per mode, then the status of the ticks."""
    lines = ["demo summary: %d decision ticks (SpeedLimits messages received); each mode's ticks by the source"
             " of its limit:" % summary["ticks"]]
    width = max([len("mode")] + [len(mode) for mode in summary["modes"]])
    columns = [(key, title, max(len(title), 8)) for key, title in CATEGORIES]
    lines.append("  %-*s  %5s  " % (width, "mode", "ticks") + "  ".join("%*s" % (w, t) for _, t, w in columns))
    for mode, entry in summary["modes"].items():
        cells = "  ".join("%*.1f %%" % (w - 2, 100.0 * entry["shares"][key]) for key, _, w in columns)
        lines.append("  %-*s  %5d  %s" % (width, mode, entry["ticks"], cells))
    shares = summary["status"]["shares"]
    counts = summary["status"]["counts"]
    lines.append("  status of the ticks (one per message, all modes): "
                 + ", ".join("%s %.1f %% (%d)" % (name.upper(), 100.0 * shares[name], counts[name])
                             for name in STATUS_NAMES.values()))
    return "\n".join(lines)


def write_json(summary, path):
    with open(path, "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")


def main(argv):
    if len(argv) != 2:
        print("usage: demo_summary.py SUMMARY_JSON", file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        print(format_table(json.load(f)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
