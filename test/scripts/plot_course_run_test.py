#!/usr/bin/python3
"""Unit test of the course-run plot (scripts/plot_course_run.py) on a synthetic run written here in the
layout of `tsa drive-course --json` and `--trace` (doc/course.md): the PNG (header, size), the default
output names, the zoom, a run without an oracle (stretches from the trace), NaN and empty fields, and the
refusal of bad input (missing files, missing columns, an empty CSV, not JSON, an empty zoom) with exit
status 2 and a message, no traceback. No tsa and no ROS graph: `python3 test/scripts/plot_course_run_test.py
--text` runs it alone; `python3 test/scripts/plot_course_run_test.py --example OUT.png` writes the
synthetic run's plot."""
import argparse
import contextlib
import io
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import plot_course_run  # noqa: E402

HEADER = plot_course_run.COLUMNS
LIMIT = 0.8 * 9.80665  # patrol's peak limit [m/s^2]
# The synthetic course: (name, length, roughness amplitude [m], bump height [m], oracle speed [m/s]).
STRETCHES = [("class B", 120.0, 0.01, 0.0, 3.0), ("half-round 0.12 on B", 20.0, 0.01, 0.12, 1.4),
             ("class E on a curve", 120.0, 0.05, 0.0, 1.9), ("class C", 40.0, 0.02, 0.0, 3.0)]
LENGTH = sum(stretch[1] for stretch in STRETCHES)


def stretch_at(s):
    begin = 0.0
    for index, stretch in enumerate(STRETCHES):
        if begin <= s < begin + stretch[1]:
            return index, begin
        begin += stretch[1]
    return -1, None


def heights(s):
    """(z_left, z_right) of the synthetic course at s."""
    index, begin = stretch_at(s)
    _, length, rough, bump, _ = STRETCHES[index]
    z = 0.002 * s + rough * (math.sin(0.9 * s) + 0.5 * math.sin(2.3 * s + 1.0))
    u = (s - begin - 0.5 * length + 0.15) / 0.3
    if 0.0 <= u <= 1.0:
        z += bump * math.sqrt(max(0.0, 1.0 - (2.0 * u - 1.0) ** 2))
    return z + 0.3 * rough * math.sin(1.7 * s), z - 0.3 * rough * math.cos(1.3 * s)


def synthetic_run(oracle=True, spike=False):
    """(rows of the trace as lists of text fields, the summary) of a run over the synthetic course: the
    limit steps down before the bump and on the rough stretch, one fallback of 2 s, exceedances at the bump
    and on class E (with spike, an off-scale peak there)."""
    rows, t, s, speed, command, exceed = [], 0.0, -6.0, 0.5, 0.5, []
    while s < LENGTH + 8.0:
        index, begin = stretch_at(s)
        ahead, _ = stretch_at(s + 8.0)
        fallback = 60.0 <= t < 62.0
        limit = 0.6 if fallback else min(STRETCHES[i][4] + (0.0 if STRETCHES[i][3] else 0.3) for i in (index, ahead))
        command = min(limit, command + 0.1) if command < limit else max(limit, command - 0.2)
        speed += 0.6 * (command - speed)
        accel = 1.0 + 40.0 * STRETCHES[index][2] * speed * (1.0 + 0.4 * math.sin(3.1 * t) * math.sin(0.23 * t))
        if index >= 0 and STRETCHES[index][3] > 0 and abs(s - begin - 0.5 * STRETCHES[index][1]) < 0.6 * speed:
            accel = 57.0 * STRETCHES[index][3] * speed  # over a bump
        if spike and abs(s - 200.0) < 0.15:
            accel = 60.0
        if index < 0:
            accel = 0.5
        if accel > 1.1 * LIMIT and index >= 0:
            exceed.append((t, s, accel, index))
        z = heights(s) if index >= 0 else ("", "")
        rows.append(["%.1f" % t, "%.3f" % s, "%.3f" % speed, "%.3f" % command, "%.3f" % limit, "%.3f" % accel,
                     "%.5f" % LIMIT, "1" if fallback else "0", str(index),
                     "%g" % STRETCHES[index][4] if oracle and index >= 0 else "",
                     "%.4f" % z[0] if z[0] != "" else "", "%.4f" % z[1] if z[1] != "" else ""])
        t += 0.1
        s += 0.1 * speed
    merged = []
    for sample in exceed:
        if merged and sample[0] - merged[-1][-1][0] < 0.5:
            merged[-1].append(sample)
        else:
            merged.append([sample])
    listed = [{"start_s_m": group[0][1], "end_s_m": group[-1][1], "duration_s": 0.1 * len(group),
               "worst_accel_mps2": max(g[2] for g in group), "worst_ratio": max(g[2] for g in group) / LIMIT,
               "stretch": group[0][3], "stretch_name": STRETCHES[group[0][3]][0]} for group in merged]
    time_s = float(rows[-1][0])
    oracle_time = sum(length / v for _, length, _, _, v in STRETCHES)
    summary = {
        "course": "synthetic", "course_file": "/tmp/synthetic.yaml", "length_m": LENGTH, "mode": "patrol",
        "sensor": "ideal", "accel_limit_mps2": LIMIT, "status": "ok", "distance_m": LENGTH, "time_s": time_s,
        "mean_speed_mps": LENGTH / time_s,
        "exceedances": {"count": len(listed), "per_km": len(listed) / LENGTH * 1000.0,
                        "total_duration_s": sum(e["duration_s"] for e in listed), "list": listed},
        "worst_ratio": max([e["worst_ratio"] for e in listed] + [0.0]), "fallback_time_s": 2.0,
        "fallback_share": 2.0 / time_s, "decisions": len(rows), "wall_s": 1.5,
        "oracle": None if not oracle else {
            "time_s": oracle_time, "ratio": time_s / oracle_time, "runs": 42,
            "stretches": [{"name": name, "s_begin_m": sum(x[1] for x in STRETCHES[:i]),
                           "s_end_m": sum(x[1] for x in STRETCHES[:i + 1]), "speed_mps": v,
                           "breaking_speed_mps": v + 0.02, "at_top_speed": v == 3.0, "impassable": False,
                           "reason": "", "binding_criterion": "a_max_mps2"}
                          for i, (name, _, _, _, v) in enumerate(STRETCHES)]},
    }
    return rows, summary


def write_run(directory, rows=None, summary=None, header=HEADER, **options):
    """(csv path, json path) of a synthetic run written into directory."""
    default_rows, default_summary = synthetic_run(**options)
    rows = default_rows if rows is None else rows
    summary = default_summary if summary is None else summary
    csv_path, json_path = os.path.join(directory, "run.csv"), os.path.join(directory, "run.json")
    with open(csv_path, "w") as handle:
        handle.write(",".join(header) + "\n" + "".join(",".join(row) + "\n" for row in rows))
    with open(json_path, "w") as handle:
        handle.write(summary if isinstance(summary, str) else json.dumps(summary))
    return csv_path, json_path


def png_size(path):
    """(width, height) from the PNG's IHDR; fails the test unless the file starts with the PNG signature."""
    with open(path, "rb") as handle:
        head = handle.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR", "not a PNG: %r" % head[:16]
    return struct.unpack(">II", head[16:24])


class PlotCourseRunTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.directory.name, "plot.png")

    def tearDown(self):
        self.directory.cleanup()

    def run_main(self, *options):
        """(exit status, stderr) of plot_course_run.main."""
        error = io.StringIO()
        with contextlib.redirect_stderr(error), contextlib.redirect_stdout(io.StringIO()):
            status = plot_course_run.main(["plot_course_run.py"] + list(options))
        return status, error.getvalue()

    def assert_png(self, path):
        self.assertTrue(os.path.exists(path), path)
        width, height = png_size(path)
        self.assertTrue(1200 <= width <= 2000 and 800 <= height <= 1500, (width, height))
        self.assertTrue(20000 <= os.path.getsize(path) <= 3000000, os.path.getsize(path))

    def assert_refused(self, csv_path, json_path, *fragments, extra=()):
        status, error = self.run_main("--csv", csv_path, "--json", json_path, "--out", self.out, *extra)
        self.assertEqual(status, 2, error)
        for fragment in fragments:
            self.assertIn(fragment, error)
        self.assertFalse(os.path.exists(self.out))

    def figure(self, csv_path, json_path, **options):
        args = argparse.Namespace(**dict({"title": None, "from_m": None, "to_m": None}, **options))
        figure = plot_course_run.draw(plot_course_run.read_json(json_path), plot_course_run.read_csv(csv_path), args)
        self.addCleanup(plot_course_run.plt.close, figure)
        return figure

    def test_writes_a_png(self):
        csv_path, json_path = write_run(self.directory.name, spike=True)
        self.assertEqual(self.run_main("--csv", csv_path, "--json", json_path, "--out", self.out), (0, ""))
        self.assert_png(self.out)
        # By default next to the CSV; with a zoom the range is in the name.
        self.assertEqual(self.run_main("--csv", csv_path, "--json", json_path, "--from-m", "100", "--to-m", "160"),
                         (0, ""))
        self.assert_png(os.path.join(self.directory.name, "run_100-160m.png"))
        self.assertEqual(plot_course_run.default_out(
            "/x/run.csv", argparse.Namespace(from_m=None, to_m=None)), "/x/run.png")

    def test_axes_and_zoom(self):
        csv_path, json_path = write_run(self.directory.name)
        strip, profile, speeds, accel = self.figure(csv_path, json_path).axes
        for axis in (strip, profile, speeds, accel):
            self.assertEqual(axis.get_xlim(), (0.0, LENGTH))
        whole = profile.get_ylim()
        self.assertGreater(accel.get_ylim()[1], 1.1 * LIMIT)  # the bump's exceedance is on the scale
        strip, profile, speeds, accel = self.figure(csv_path, json_path, from_m=100.0, to_m=160.0).axes
        for axis in (strip, profile, speeds, accel):
            self.assertEqual(axis.get_xlim(), (100.0, 160.0))
        zoomed = profile.get_ylim()
        self.assertLess(zoomed[1] - zoomed[0], whole[1] - whole[0])  # heights rescaled to the zoom
        title = " ".join(text.get_text() for text in strip.figure.texts)
        for fragment in ("course synthetic", "mode patrol", "sensor ideal", "[s = 100 to 160 m]", "per km",
                         "time / oracle"):
            self.assertIn(fragment, title)
        labels = [text.get_text() for text in strip.texts]
        self.assertIn("1 half-round 0.12 on B", labels)

    def test_off_scale_peaks_are_marked(self):
        csv_path, json_path = write_run(self.directory.name, spike=True)
        accel = self.figure(csv_path, json_path).axes[3]
        self.assertEqual(accel.get_ylim()[1], plot_course_run.OFF_SCALE * LIMIT)
        self.assertTrue(any("off scale" in text.get_text() for text in accel.texts))

    def test_without_oracle_and_with_empty_fields(self):
        rows, summary = synthetic_run(oracle=False)
        summary["oracle"] = None
        summary["time_s"] = summary["mean_speed_mps"] = summary["worst_ratio"] = None
        summary["exceedances"]["per_km"] = None
        for row in rows[100:110]:
            row[2] = row[3] = ""  # speed and command
        rows[200][5] = "nan"
        rows[201][5] = "inf"
        csv_path, json_path = write_run(self.directory.name, rows=rows, summary=summary)
        self.assertEqual(self.run_main("--csv", csv_path, "--json", json_path, "--out", self.out), (0, ""))
        self.assert_png(self.out)
        stretches = plot_course_run.stretches_of(plot_course_run.read_json(json_path),
                                                 plot_course_run.read_csv(csv_path))
        self.assertEqual([index for index, _, _, _ in stretches], [0, 1, 2, 3])
        begin = 0.0
        for (index, name, first, last), (expected_name, length, _, _, _) in zip(stretches, STRETCHES):
            self.assertAlmostEqual(first, begin, delta=0.5)
            self.assertAlmostEqual(last, begin + length, delta=0.5)
            begin += length
        self.assertEqual(stretches[1][1], "half-round 0.12 on B")  # named by its exceedance
        title = " ".join(text.get_text() for text in self.figure(csv_path, json_path).texts)
        self.assertIn("no oracle", title)
        self.assertIn("time n/a", title)

    def test_fallback_spans(self):
        csv_path, json_path = write_run(self.directory.name)
        trace = plot_course_run.read_csv(csv_path)
        spans = plot_course_run.fallback_spans(trace)
        self.assertEqual(len(spans), 1)
        first = trace["s_m"][trace["fallback"]][0]
        self.assertEqual(spans[0][0], first)
        self.assertGreater(spans[0][1], first)

    def test_missing_files(self):
        csv_path, json_path = write_run(self.directory.name)
        missing = os.path.join(self.directory.name, "nothing.csv")
        self.assert_refused(missing, json_path, "cannot read the trace", "nothing.csv")
        self.assert_refused(csv_path, os.path.join(self.directory.name, "nothing.json"), "cannot read the summary")

    def test_bad_csv(self):
        rows, summary = synthetic_run()
        csv_path, json_path = write_run(self.directory.name, rows=[row[:-1] for row in rows], summary=summary,
                                        header=HEADER[:-1])
        self.assert_refused(csv_path, json_path, "missing column z_right_m")
        csv_path, json_path = write_run(self.directory.name, rows=[], summary=summary, header=())
        self.assert_refused(csv_path, json_path, "empty file")
        csv_path, json_path = write_run(self.directory.name, rows=[], summary=summary)
        self.assert_refused(csv_path, json_path, "no data rows")
        bad = [list(row) for row in rows]
        bad[3][2] = "fast"
        csv_path, json_path = write_run(self.directory.name, rows=bad, summary=summary)
        self.assert_refused(csv_path, json_path, "line 5, speed_mps: not a number: 'fast'")
        bad = [list(row) for row in rows]
        bad[7].pop()
        csv_path, json_path = write_run(self.directory.name, rows=bad, summary=summary)
        self.assert_refused(csv_path, json_path, "line 9: 11 fields, the header has 12")

    def test_bad_json_and_zoom(self):
        rows, summary = synthetic_run()
        csv_path, json_path = write_run(self.directory.name, rows=rows, summary="{\"course\": ")
        self.assert_refused(csv_path, json_path, "not JSON")
        for key in ("length_m", "exceedances"):
            broken = dict(summary)
            del broken[key]
            csv_path, json_path = write_run(self.directory.name, rows=rows, summary=broken)
            self.assert_refused(csv_path, json_path, "missing key " + key)
        broken = dict(summary, oracle={"stretches": [{"name": "x"}]})
        csv_path, json_path = write_run(self.directory.name, rows=rows, summary=broken)
        self.assert_refused(csv_path, json_path, "oracle.stretches[0]")
        csv_path, json_path = write_run(self.directory.name, rows=rows, summary=summary)
        self.assert_refused(csv_path, json_path, "empty zoom", extra=("--from-m", "200", "--to-m", "100"))
        self.assert_refused(csv_path, json_path, "empty zoom", extra=("--from-m", "400"))

    def test_command_line_exit_status(self):
        csv_path, json_path = write_run(self.directory.name, rows=[], header=())
        result = subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_course_run.py"), "--csv", csv_path,
                                 "--json", json_path, "--out", self.out],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("plot_course_run: ", result.stderr)
        self.assertIn("empty file", result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertFalse(os.path.exists(self.out))


def write_example(out):
    """The synthetic run's plot at out."""
    with tempfile.TemporaryDirectory() as directory:
        csv_path, json_path = write_run(directory, spike=True)
        return plot_course_run.main(["plot_course_run.py", "--csv", csv_path, "--json", json_path, "--out", out])


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--example":
        sys.exit(write_example(sys.argv[2]))
    import rosunit

    rosunit.unitrun("terrain_speed_arbiter", "plot_course_run_test", PlotCourseRunTest)
