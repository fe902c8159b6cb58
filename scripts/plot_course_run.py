#!/usr/bin/python3
"""Plots one closed-loop course run, from `tsa drive-course --course FILE --mode NAME --json > RUN.json
--trace RUN.csv`, against the front wheels' arc length s along the course (doc/course.md):
  1. the course profile: the left and right track heights, the stretch boundaries and names;
  2. the speeds: the published limit, the driven speed, the command, the oracle's constant speed per
     stretch (a step line), the intervals at the fallback shaded;
  3. the largest |vertical chassis acceleration| per trace row against the mode's peak limit and the
     exceedance threshold 1.1 x limit, the run's exceedances marked with their worst ratio.
The title gives the course, mode, sensor, time, mean speed, exceedances per km and time / oracle.

usage: /usr/bin/python3 scripts/plot_course_run.py --csv RUN.csv --json RUN.json [--out OUT.png]
           [--title TEXT] [--from-m A] [--to-m B]
--out defaults to RUN.png next to the CSV (RUN_A-Bm.png with a zoom). --title replaces the title's first
line (course, mode, sensor); the line of numbers stays. --from-m/--to-m zoom on [A, B] m of arc length
(default the whole course, 0 to its length). The stretch names and boundaries come from the JSON's oracle
stretches when it has them, else from the trace's stretch column (names from the exceedances). Empty,
nan and null fields (off the course, no oracle) are gaps. Exit status 2 for bad input (a missing or
unreadable file, a CSV without the expected columns or rows, JSON not of `tsa drive-course --json`'s
layout, an empty zoom), 1 when the PNG cannot be written. Needs python3-matplotlib.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

NAME = "plot_course_run"
COLUMNS = ("time_s", "s_m", "speed_mps", "command_mps", "limit_mps", "peak_accel_mps2", "accel_limit_mps2",
           "fallback", "stretch", "oracle_mps", "z_left_m", "z_right_m")
NULLS = ("", "nan", "-nan", "null", "none", "na", "n/a")
MARGIN = 1.1          # an exceedance is the peak limit exceeded by more than 10 % (CourseDriveOptions)
OFF_SCALE = 2.5       # the acceleration axis stops at this many limits; higher peaks are marked at its top
NAME_CHARS = 24       # stretch labels are cut to this many characters
LABEL_GAP_IN = 0.11   # least distance between two vertical labels [in]
FIG_W, LEFT, RIGHT = 15.0, 0.055, 0.855  # figure width [in] and the axes' extent (legends right of them)


class InputError(Exception):
    """Bad input (exit status 2)."""


def number(value):
    """A finite float, or None (null, NaN, infinite, not a number)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def fmt(value, spec="%.1f", unit=""):
    value = number(value)
    return "n/a" if value is None else (spec % value) + unit


# ---------------------------------------------------------------------------------------------- input


def read_csv(path):
    """{column: numpy array} of the trace, NaN for empty fields; stretch as int (-1 off the course),
    fallback as bool. Raises InputError."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError) as error:
        raise InputError("cannot read the trace: %s" % error)
    except csv.Error as error:
        raise InputError("%s: not CSV: %s" % (path, error))
    rows = [(line, row) for line, row in enumerate(rows, 1) if any(field.strip() for field in row)]
    if not rows:
        raise InputError("%s: empty file (expected the header %s)" % (path, ",".join(COLUMNS)))
    header = [field.strip().lstrip("\ufeff") for field in rows[0][1]]
    missing = [column for column in COLUMNS if column not in header]
    if missing:
        raise InputError("%s: missing column%s %s (the header has %s)" % (
            path, "s" if len(missing) > 1 else "", ", ".join(missing), ",".join(header) or "nothing"))
    if len(rows) < 2:
        raise InputError("%s: no data rows after the header" % path)
    where = {column: header.index(column) for column in COLUMNS}
    values = {column: [] for column in COLUMNS}
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise InputError("%s line %d: %d fields, the header has %d" % (path, line, len(row), len(header)))
        for column in COLUMNS:
            text = row[where[column]].strip()
            if text.lower() in NULLS:
                values[column].append(math.nan)
                continue
            try:
                value = float(text)
            except ValueError:
                raise InputError("%s line %d, %s: not a number: %r" % (path, line, column, text))
            values[column].append(value if math.isfinite(value) else math.nan)
    trace = {column: np.array(values[column], dtype=float) for column in COLUMNS}
    if not np.isfinite(trace["s_m"]).any():
        raise InputError("%s: no row with a value of s_m" % path)
    stretch = trace["stretch"]
    trace["stretch"] = np.where(np.isfinite(stretch), stretch, -1).astype(int)
    trace["fallback"] = np.nan_to_num(trace["fallback"]) != 0
    return trace


def read_json(path):
    """The run's summary, checked for what the plot uses. Raises InputError."""
    try:
        with open(path) as handle:
            data = json.load(handle)
    except (OSError, UnicodeDecodeError) as error:
        raise InputError("cannot read the summary: %s" % error)
    except ValueError as error:  # json.JSONDecodeError is a ValueError
        raise InputError("%s: not JSON: %s" % (path, error))
    if not isinstance(data, dict):
        raise InputError("%s: expected a JSON object, got %s" % (path, type(data).__name__))
    missing = [key for key in ("course", "mode", "length_m", "accel_limit_mps2", "exceedances", "oracle")
               if key not in data]
    if missing:
        raise InputError("%s: missing key%s %s" % (path, "s" if len(missing) > 1 else "", ", ".join(missing)))
    length = number(data["length_m"])
    if length is None or length <= 0:
        raise InputError("%s: length_m: expected a number > 0, got %r" % (path, data["length_m"]))
    exceedances = data["exceedances"]
    if exceedances is None:
        exceedances = {"list": []}
    if not isinstance(exceedances, dict) or not isinstance(exceedances.get("list", []), list):
        raise InputError("%s: exceedances: expected an object with an array \"list\"" % path)
    for index, entry in enumerate(exceedances.get("list", [])):
        if not isinstance(entry, dict) or number(entry.get("start_s_m")) is None \
                or number(entry.get("end_s_m")) is None:
            raise InputError("%s: exceedances.list[%d]: expected an object with numbers start_s_m and end_s_m"
                             % (path, index))
    oracle = data["oracle"]
    if oracle is not None:
        if not isinstance(oracle, dict) or not isinstance(oracle.get("stretches"), list):
            raise InputError("%s: oracle: expected null or an object with an array \"stretches\"" % path)
        for index, stretch in enumerate(oracle["stretches"]):
            if not isinstance(stretch, dict) or number(stretch.get("s_begin_m")) is None \
                    or number(stretch.get("s_end_m")) is None:
                raise InputError("%s: oracle.stretches[%d]: expected an object with numbers s_begin_m and s_end_m"
                                 % (path, index))
    data["exceedances"] = exceedances
    return data


# ---------------------------------------------------------------------------------------------- content


def stretches_of(data, trace):
    """[(index, name, s_begin, s_end)]: the oracle's stretches, else the trace's stretch column (boundaries
    halfway between the two rows either side, names from the exceedances)."""
    oracle = data.get("oracle")
    if oracle and oracle["stretches"]:
        return [(index, str(stretch.get("name") or ""), float(stretch["s_begin_m"]), float(stretch["s_end_m"]))
                for index, stretch in enumerate(oracle["stretches"])]
    names = {}
    for entry in data["exceedances"].get("list", []):
        if isinstance(entry.get("stretch"), int) and isinstance(entry.get("stretch_name"), str):
            names[entry["stretch"]] = entry["stretch_name"]
    s, index = trace["s_m"], trace["stretch"]
    keep = np.isfinite(s)
    s, index = s[keep], index[keep]
    length = float(data["length_m"])
    spans = []  # [index, name, begin, end]
    for i in range(len(s)):
        if i and index[i] == index[i - 1]:
            continue
        boundary = 0.5 * (s[i - 1] + s[i]) if i else s[i]
        if spans and spans[-1][3] is None:
            spans[-1][3] = boundary
        if index[i] >= 0:
            spans.append([int(index[i]), names.get(int(index[i]), ""), boundary, None])
    if spans and spans[-1][3] is None:
        spans[-1][3] = s[-1]
    clamp = lambda value: float(min(max(value, 0.0), length))  # noqa: E731
    return [(index_, name, clamp(begin), clamp(end)) for index_, name, begin, end in spans]


def runs(mask):
    """[(first, last)] index ranges where mask is true."""
    result, start = [], None
    for i, value in enumerate(mask):
        if value and start is None:
            start = i
        elif not value and start is not None:
            result.append((start, i - 1))
            start = None
    if start is not None:
        result.append((start, len(mask) - 1))
    return result


def fallback_spans(trace):
    """[(s_from, s_to)] where the supervisor was at its fallback: from the first such row to the next row."""
    s = trace["s_m"]
    spans = []
    for first, last in runs(trace["fallback"] & np.isfinite(s)):
        end = s[last + 1] if last + 1 < len(s) and np.isfinite(s[last + 1]) else s[last]
        spans.append((float(s[first]), float(end)))
    return spans


def visible_range(values, s, low, high):
    """(min, max) of the finite values whose s lies within [low, high] (a row beyond either end included),
    or None."""
    order = np.isfinite(s)
    inside = order & (s >= low) & (s <= high)
    index = np.nonzero(inside)[0]
    if len(index):
        index = np.concatenate([index, [max(index[0] - 1, 0), min(index[-1] + 1, len(s) - 1)]])
    chosen = values[index] if len(index) else np.array([])
    chosen = chosen[np.isfinite(chosen)]
    return (float(chosen.min()), float(chosen.max())) if len(chosen) else None


def accel_limit(data, trace):
    """The mode's peak limit [m/s^2]: the JSON's, else the trace's column; None when neither has one."""
    limit = number(data.get("accel_limit_mps2"))
    column = trace["accel_limit_mps2"][np.isfinite(trace["accel_limit_mps2"])]
    if limit is None and len(column):
        limit = float(np.median(column))
    elif limit is not None and len(column) and np.max(np.abs(column - limit)) > 1e-6 * max(limit, 1.0):
        print("%s: warning: the trace's accel_limit_mps2 (%g..%g) is not the summary's %g; are they of one run?"
              % (NAME, column.min(), column.max(), limit), file=sys.stderr)
    return limit


def oracle_steps(data, trace):
    """(s, speed, as steps, [(s_begin, s_end)] of the impassable stretches) of the oracle's line: the JSON's
    stretches, else the trace's column (when the run had an oracle)."""
    oracle = data.get("oracle")
    xs, ys, impassable = [], [], []
    if oracle and oracle["stretches"]:
        for stretch in oracle["stretches"]:
            begin, end, speed = float(stretch["s_begin_m"]), float(stretch["s_end_m"]), number(stretch.get("speed_mps"))
            if stretch.get("impassable") is True:
                impassable.append((begin, end))
                speed = None
            if xs and xs[-1] != begin:  # not contiguous: no riser
                xs.append(xs[-1])
                ys.append(math.nan)
            xs += [begin, end]
            ys += [math.nan if speed is None else speed] * 2
        return np.array(xs), np.array(ys), False, impassable
    return trace["s_m"], trace["oracle_mps"], True, impassable


def title_lines(data, args, zoomed, low, high):
    course = data.get("course") if isinstance(data.get("course"), str) else "?"
    heading = "course %s" % course
    if isinstance(data.get("course_file"), str) and data["course_file"]:
        heading += " (%s, %g m)" % (os.path.basename(data["course_file"]), data["length_m"])
    else:
        heading += " (%g m)" % data["length_m"]
    heading += " - mode %s, sensor %s" % (data.get("mode") or "?", data.get("sensor") or "n/a")
    if args.title is not None:
        heading = args.title
    if zoomed:
        heading += "  [s = %g to %g m]" % (low, high)
    status = data.get("status")
    if status not in (None, "ok", True):
        heading += "  - status: %s" % status
    exceedances = data["exceedances"]
    count = exceedances.get("count")
    if not isinstance(count, int):
        count = len(exceedances.get("list", []))
    oracle = data.get("oracle")
    ratio = number(oracle.get("ratio")) if oracle else None
    if oracle and ratio is None and number(oracle.get("time_s")) and number(data.get("time_s")):
        ratio = data["time_s"] / oracle["time_s"]
    numbers = "time %s, mean speed %s, exceedances %d (%s per km, %s, worst %s limit), fallback %s" % (
        fmt(data.get("time_s"), "%.1f", " s"), fmt(data.get("mean_speed_mps"), "%.2f", " m/s"), count,
        fmt(exceedances.get("per_km"), "%.2f"), fmt(exceedances.get("total_duration_s"), "%.1f", " s"),
        fmt(data.get("worst_ratio"), "%.2f", " x"), fmt(data.get("fallback_time_s"), "%.1f", " s"))
    if oracle:
        numbers += ", time / oracle %s (oracle %s)" % (fmt(ratio, "%.2f"), fmt(oracle.get("time_s"), "%.1f", " s"))
    else:
        numbers += ", no oracle"
    return heading, numbers


# ---------------------------------------------------------------------------------------------- plot


def label_stretches(axis, stretches, low, high, width_in):
    """Vertical stretch labels at the middle of each stretch's visible part, moved right within the stretch
    to clear the one before, left out when they cannot; returns how many were left out."""
    last, left_out = -1e9, 0
    per_in = (high - low) / width_in  # [m / in]
    for index, name, begin, end in stretches:
        a, b = max(begin, low), min(end, high)
        if b <= a:
            continue
        at_in = max((0.5 * (a + b) - low) / per_in, last + LABEL_GAP_IN)
        if low + at_in * per_in > b:
            left_out += 1
            continue
        last = at_in
        text = ("%d %s" % (index, name)).strip()
        if len(text) > NAME_CHARS:
            text = text[:NAME_CHARS - 1] + "\u2026"
        axis.text(low + at_in * per_in, 0.03, text, rotation=90, ha="center", va="bottom", fontsize=7, color="0.25",
                  transform=blended_transform_factory(axis.transData, axis.transAxes))
    return left_out


def set_ylim(axis, extent, floor=None, pad=0.08):
    if extent is None:
        return
    low, high = extent
    if floor is not None:
        low = min(low, floor)
    span = high - low if high > low else max(abs(high), 1e-3)
    axis.set_ylim(low - (0 if floor is not None and low == floor else pad * span), high + pad * span)


def draw(data, trace, args):
    """The figure; its axes are (strip, profile, speeds, accel)."""
    length = float(data["length_m"])
    zoomed = args.from_m is not None or args.to_m is not None
    low = 0.0 if args.from_m is None else args.from_m
    high = length if args.to_m is None else args.to_m
    s = trace["s_m"]
    stretches = stretches_of(data, trace)
    limit = accel_limit(data, trace)

    names = [("%d %s" % (index, name)).strip() for index, name, begin, end in stretches if end > low and begin < high]
    names_in = 0.25 + 0.047 * min(max([len(text) for text in names] + [6]), NAME_CHARS)
    heights = [names_in, 2.3, 2.8, 2.5]
    top_in, bottom_in, gap_in = 0.75, 0.55, 0.3
    fig_h = top_in + bottom_in + sum(heights) + gap_in * 2
    figure = plt.figure(figsize=(FIG_W, fig_h))
    grid = figure.add_gridspec(4, 1, height_ratios=heights, left=LEFT, right=RIGHT, top=1 - top_in / fig_h,
                               bottom=bottom_in / fig_h, hspace=gap_in * 3 / sum(heights[1:]))
    strip = figure.add_subplot(grid[0])
    profile = figure.add_subplot(grid[1], sharex=strip)
    speeds = figure.add_subplot(grid[2], sharex=strip)
    accel = figure.add_subplot(grid[3], sharex=strip)
    heading, numbers = title_lines(data, args, zoomed, low, high)
    figure.text(0.5, 1 - 0.12 / fig_h, heading, ha="center", va="top", fontsize=11, fontweight="bold")
    figure.text(0.5, 1 - 0.40 / fig_h, numbers, ha="center", va="top", fontsize=9)

    # The stretch strip: alternate shading, boundaries, names.
    strip.set_xlim(low, high)
    strip.set_ylim(0, 1)
    strip.set_yticks([])
    for side in ("top", "right", "left"):
        strip.spines[side].set_visible(False)
    strip.tick_params(axis="x", which="both", bottom=False, labelbottom=False)
    for position, (index, name, begin, end) in enumerate(stretches):
        if position % 2 == 0:
            strip.axvspan(begin, end, color="0.93", zorder=0)
    left_out = label_stretches(strip, stretches, low, high, FIG_W * (RIGHT - LEFT))
    source = "the oracle's" if data.get("oracle") and data["oracle"]["stretches"] else "from the trace"
    note = "stretches: %s" % source
    if left_out:
        note += ";\n%d name%s left out,\nzoom with\n--from-m/--to-m" % (left_out, "s" if left_out > 1 else "")
    strip.text(1.006, 0.5, note, transform=strip.transAxes, ha="left", va="center", fontsize=7, color="0.35")
    boundaries = sorted({begin for _, _, begin, _ in stretches} | {end for _, _, _, end in stretches})
    for axis in (strip, profile, speeds, accel):
        for boundary in boundaries:
            if low <= boundary <= high:
                axis.axvline(boundary, color="0.78", linewidth=0.6, zorder=1)
        if axis is not strip:
            axis.grid(alpha=0.25)
            if low < 0:  # before the start and after the end: off the course
                axis.axvspan(low, 0.0, color="0.85", alpha=0.5, zorder=0, linewidth=0)
            if high > length:
                axis.axvspan(length, high, color="0.85", alpha=0.5, zorder=0, linewidth=0)

    # (1) The profile.
    profile.plot(s, trace["z_left_m"], color="C0", linewidth=0.9, label="left track", zorder=3)
    profile.plot(s, trace["z_right_m"], color="C3", linewidth=0.9, alpha=0.85, label="right track", zorder=3)
    extents = [e for e in (visible_range(trace[key], s, low, high) for key in ("z_left_m", "z_right_m")) if e]
    if extents:
        set_ylim(profile, (min(e[0] for e in extents), max(e[1] for e in extents)))
    else:
        profile.text(0.5, 0.5, "no track heights in this range", transform=profile.transAxes, ha="center",
                     color="0.4")
    profile.set_ylabel("track height [m]")
    profile.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, frameon=False)

    # (2) The speeds.
    handles = [
        speeds.plot(s, trace["limit_mps"], color="C2", linewidth=1.3, drawstyle="steps-post", label="published limit",
                    zorder=3)[0],
        speeds.plot(s, trace["speed_mps"], color="C0", linewidth=1.3, label="driven speed", zorder=4)[0],
        speeds.plot(s, trace["command_mps"], color="black", linewidth=0.8, linestyle="--", label="command",
                    zorder=5)[0]]
    ox, oy, as_steps, impassable = oracle_steps(data, trace)
    if np.isfinite(oy).any():
        handles.append(speeds.plot(ox, oy, color="C4", linewidth=2.6, alpha=0.55, label="oracle (per stretch)",
                                   drawstyle="steps-post" if as_steps else "default", zorder=2)[0])
    for begin, end in impassable:
        speeds.axvspan(begin, end, facecolor="none", edgecolor="C3", hatch="//", linewidth=0, zorder=0)
    if impassable:
        handles.append(Patch(facecolor="none", edgecolor="C3", hatch="//", label="oracle: impassable"))
    for first, last in fallback_spans(trace):
        width = max(last - first, 0.002 * (high - low))
        speeds.axvspan(first, first + width, color="orange", alpha=0.3, linewidth=0, zorder=0)
    if trace["fallback"].any():
        handles.append(Patch(color="orange", alpha=0.3, label="at the fallback (%s)"
                             % fmt(data.get("fallback_time_s"), "%.1f", " s")))
    series = ((trace["limit_mps"], s), (trace["speed_mps"], s), (trace["command_mps"], s), (oy, ox))
    extents = [e for e in (visible_range(v, x, low, high) for v, x in series) if e]
    speeds.set_ylim(0.0, 1.1 * max([e[1] for e in extents] + [0.5]))
    speeds.set_ylabel("speed [m/s]")
    speeds.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, frameon=False)

    # (3) The acceleration.
    peak = trace["peak_accel_mps2"]
    handles = []
    line, = accel.plot(s, peak, color="C0", linewidth=0.7, drawstyle="steps-pre", label="a_max per 0.1 s row",
                       zorder=3)
    handles.append(line)
    extent = visible_range(peak, s, low, high)
    top = max(extent[1] if extent else 0.0, MARGIN * limit if limit else 0.0) * 1.08 or 1.0
    if limit:
        handles.append(accel.axhline(limit, color="C2", linewidth=1.2, label="limit %.2f m/s^2" % limit, zorder=2))
        handles.append(accel.axhline(MARGIN * limit, color="C3", linewidth=1.0, linestyle="--",
                                     label="%.1f x limit" % MARGIN, zorder=2))
        if top > OFF_SCALE * limit * 1.08:
            top = OFF_SCALE * limit
            over = np.isfinite(peak) & (peak > top) & (s >= low) & (s <= high)
            accel.plot(s[over], np.full(over.sum(), top), linestyle="none", marker="^", color="C0", markersize=5,
                       clip_on=False, zorder=6)
            accel.text(0.995, 0.97, "^ off scale (up to %.1f m/s^2)" % np.nanmax(peak[over]), transform=accel.transAxes,
                       ha="right", va="top", fontsize=7, color="0.3")
    accel.set_ylim(0.0, top)
    listed = data["exceedances"].get("list", [])
    placed, width_in, height_in = [], FIG_W * (RIGHT - LEFT), heights[3]  # the ratio labels drawn, in inches
    for entry in listed:
        begin, end = float(entry["start_s_m"]), float(entry["end_s_m"])
        if end < low or begin > high:
            continue
        width = max(end - begin, 0.002 * (high - low))
        accel.axvspan(begin, begin + width, color="C3", alpha=0.25, linewidth=0, zorder=1)
        worst = number(entry.get("worst_accel_mps2"))
        near = np.nonzero(np.isfinite(peak) & (s >= begin - 0.5) & (s <= end + 0.5))[0]
        where = float(s[near[np.argmax(peak[near])]]) if len(near) else 0.5 * (begin + end)
        if worst is None and len(near):
            worst = float(np.max(peak[near]))
        if worst is None:
            continue
        y = min(worst, top)
        accel.plot([where], [y], marker="v" if worst > top else "o", color="C3", markersize=5, zorder=7, clip_on=False)
        offset = -9 if y > 0.9 * top else 3  # [pt]
        at = ((where - low) / (high - low) * width_in, y / top * height_in + offset / 72.0)
        ratio = number(entry.get("worst_ratio"))
        if ratio is not None and all(abs(at[0] - x) > 0.42 or abs(at[1] - y_) > 0.14 for x, y_ in placed):
            accel.annotate("%.2f x" % ratio, (where, y), xytext=(3, offset),
                           textcoords="offset points", fontsize=7, color="C3", zorder=8)
            placed.append(at)
    handles.append(Patch(color="C3", alpha=0.25, label="exceedances (%d)" % len(listed)))
    accel.set_ylabel("|vertical accel| [m/s^2]")
    accel.set_xlabel("arc length s of the front wheels along the course [m]")
    accel.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, frameon=False)
    accel.set_xlim(low, high)
    for axis in (profile, speeds):
        axis.tick_params(labelbottom=False)
    return figure


def plot(data, trace, args, out):
    figure = draw(data, trace, args)
    try:
        figure.savefig(out, dpi=100)
    finally:
        plt.close(figure)


# ---------------------------------------------------------------------------------------------- main


def default_out(csv_path, args):
    stem = os.path.splitext(csv_path)[0]
    if args.from_m is not None or args.to_m is not None:
        stem += "_%s-%sm" % ("%g" % args.from_m if args.from_m is not None else "0",
                             "%g" % args.to_m if args.to_m is not None else "end")
    return stem + ".png"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--csv", required=True, help="the run's trace (tsa drive-course --trace RUN.csv)")
    parser.add_argument("--json", required=True, help="the run's summary (tsa drive-course --json > RUN.json)")
    parser.add_argument("--out", help="PNG to write (default: RUN.png next to the CSV)")
    parser.add_argument("--title", help="replaces the title's first line")
    parser.add_argument("--from-m", type=float, help="zoom: the left end of the s axis [m] (default 0)")
    parser.add_argument("--to-m", type=float, help="zoom: the right end of the s axis [m] (default the length)")
    args = parser.parse_args(argv[1:])
    for option in ("from_m", "to_m"):
        value = getattr(args, option)
        if value is not None and not math.isfinite(value):
            parser.error("--%s: expected a finite number, got %s" % (option.replace("_", "-"), value))
    try:
        data = read_json(args.json)
        trace = read_csv(args.csv)
        low = 0.0 if args.from_m is None else args.from_m
        high = float(data["length_m"]) if args.to_m is None else args.to_m
        if not high > low:
            raise InputError("empty zoom: --from-m %g is not below --to-m %g (the course is %g m)"
                             % (low, high, data["length_m"]))
    except InputError as error:
        print("%s: %s" % (NAME, error), file=sys.stderr)
        return 2
    out = args.out or default_out(args.csv, args)
    try:
        plot(data, trace, args, out)
    except OSError as error:
        print("%s: cannot write %s: %s" % (NAME, out, error), file=sys.stderr)
        return 1
    print("%s: wrote %s" % (NAME, out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
