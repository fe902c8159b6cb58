#!/usr/bin/env python3
"""Plots an acceleration database like the paper's Fig. 6: mean a_max against speed, one line per
roughness level of a class, with the operation modes' limits as horizontal lines.

usage: /usr/bin/python3 scripts/plot_database.py DATABASE.yaml [--modes config/modes.yaml]
                                                 [--class F] [--out FILE.png]
Writes DATABASE.png next to the database unless --out is given. Needs python3-matplotlib, python3-yaml.
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

G_MPS2 = 9.80665
# The paper's classes by S(Omega0) [1e-6 m^3]: A below 8, each class a factor 4 above the last, H open.
CLASS_LOWER_BOUNDS = [("A", 0.0), ("B", 8.0), ("C", 32.0), ("D", 128.0), ("E", 512.0), ("F", 2048.0),
                      ("G", 8192.0), ("H", 32768.0)]


def road_class(s0):
    name = "A"
    for candidate, lower in CLASS_LOWER_BOUNDS:
        if s0 >= lower:
            name = candidate
    return name


def load(path):
    with open(path) as handle:
        return yaml.safe_load(handle)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("database")
    parser.add_argument("--modes", default=os.path.join(os.path.dirname(__file__), "..", "config", "modes.yaml"))
    parser.add_argument("--class", dest="road_class", help="plot only this class (A..H)")
    parser.add_argument("--out", help="PNG path (default: next to the database)")
    args = parser.parse_args(argv[1:])

    database = load(args.database)
    if not isinstance(database, dict) or database.get("format") != "terrain_speed_arbiter/accel_database":
        print("plot_database: %s is not an acceleration database" % args.database, file=sys.stderr)
        return 1
    modes = load(args.modes).get("modes", [])
    levels_by_class = {}
    for level in database["levels"]:
        levels_by_class.setdefault(road_class(level["s0"]), []).append(level)
    classes = sorted(levels_by_class)
    if args.road_class:
        if args.road_class not in levels_by_class:
            print("plot_database: no level of class %s in the database (has %s)" % (args.road_class, ", ".join(classes)),
                  file=sys.stderr)
            return 1
        classes = [args.road_class]

    columns = min(4, len(classes))
    rows = int(math.ceil(len(classes) / columns))
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.6 * rows), squeeze=False)
    top = max(mode["accel_limit_g"] for mode in modes) * G_MPS2 * 1.15 if modes else None
    for index, name in enumerate(classes):
        axis = axes[index // columns][index % columns]
        for level in levels_by_class[name]:
            speeds = [cell["speed_mps"] for cell in level["cells"]]
            means = [cell["mean_mps2"] if cell["failed_runs"] == 0 else float("nan") for cell in level["cells"]]
            axis.plot(speeds, means, marker="o", markersize=3, label="S0 = %.0f" % level["s0"])
        for mode in modes:
            limit = mode["accel_limit_g"] * G_MPS2
            axis.axhline(limit, color="grey", linestyle="--", linewidth=0.8)
            axis.text(axis.get_xlim()[0], limit, " " + mode["name"], va="bottom", fontsize=7, color="grey")
        axis.set_title("class %s" % name)
        axis.set_xlabel("speed [m/s]")
        axis.set_ylabel("mean a_max [m/s^2]")
        if top:
            axis.set_ylim(0.0, max(top, axis.get_ylim()[1]))
        axis.legend(fontsize=6, loc="upper left")
        axis.grid(alpha=0.3)
    for index in range(len(classes), rows * columns):
        axes[index // columns][index % columns].axis("off")
    vehicle = database.get("vehicle", {}).get("name", "?")
    figure.suptitle("max vertical chassis acceleration, vehicle %s, %d roads per level" %
                    (vehicle, database.get("roads_per_level", 0)))
    figure.tight_layout()
    out = args.out or os.path.splitext(args.database)[0] + ".png"
    figure.savefig(out, dpi=110)
    print("plot_database: wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
