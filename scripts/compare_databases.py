#!/usr/bin/env python3
"""How far the cells of one acceleration database moved against another built on the same grid.

Usage: /usr/bin/python3 scripts/compare_databases.py OLD.yaml NEW.yaml

Per paper roughness class (A-H, six levels each), over the cells with an answer in both files: the median
and 90th percentile of the relative change of the cell mean, new / old - 1, and of its absolute value,
and the cells that have an answer in one file only.
"""
import sys

import numpy as np
import yaml

CLASS_EDGES = [8, 32, 128, 512, 2048, 8192, 32768]  # S(Omega0) [1e-6 m^3] between classes A..H


def class_of(s0):
    return "ABCDEFGH"[int(np.searchsorted(CLASS_EDGES, s0, side="right"))]


def cells(path):
    with open(path) as f:
        db = yaml.safe_load(f)
    out = {}
    for level in db["levels"]:
        for cell in level["cells"]:
            ok = cell.get("failed_runs", 0) == 0 and cell.get("mean_mps2") is not None
            out[(round(level["s0"], 6), cell["speed_mps"])] = cell["mean_mps2"] if ok else None
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    old, new = cells(sys.argv[1]), cells(sys.argv[2])
    if set(old) != set(new):
        sys.exit("the two databases do not share one grid of levels and speeds")
    print("| class | cells compared | median change | p90 change | median abs change | p90 abs change | answer in one file only |")
    print("|---|---|---|---|---|---|---|")
    for letter in "ABCDEFGH":
        keys = sorted(k for k in old if class_of(k[0]) == letter)
        both = [new[k] / old[k] - 1.0 for k in keys if old[k] is not None and new[k] is not None and old[k] > 0]
        one = sum(1 for k in keys if (old[k] is None) != (new[k] is None))
        if not both:
            print(f"| {letter} | 0 | | | | | {one} |")
            continue
        change = np.array(both)
        print(f"| {letter} | {len(both)} | {100 * np.median(change):+.2f} % | {100 * np.percentile(change, 90):+.2f} % | "
              f"{100 * np.median(np.abs(change)):.2f} % | {100 * np.percentile(np.abs(change), 90):.2f} % | {one} |")


if __name__ == "__main__":
    main()
