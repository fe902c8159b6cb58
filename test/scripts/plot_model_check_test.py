#!/usr/bin/python3
"""Unit test of the model check plot (scripts/plot_model_check.py) from `rostopic echo -p` CSVs of
ModelCheck written here: the PNG with two arbiters, only checked stretches plotted, and the refusal of a
CSV of another message, one with no checked stretch or a field that is not a number (exit status 2). No
ROS graph: `python3 test/scripts/plot_model_check_test.py --text` runs it alone."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import rosunit

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import plot_model_check  # noqa: E402

HEADER = ("%time,field.header.seq,field.checked,field.reason,field.stretch_start,field.stretch_end,field.speed,"
          "field.predicted,field.measured,field.ratio,field.estimate,field.estimate_lower,field.estimate_upper,"
          "field.scale\n")


def row(start, checked, predicted=0.0, measured=0.0, estimate=1.0, scale=1.0):
    return "%d,0,%d,%s,%g,%g,5.0,%g,%g,%g,%g,%g,%g,%g\n" % (
        start * 1e8, 1 if checked else 0, "" if checked else "too smooth", start, start + 10, predicted, measured,
        measured / predicted if predicted else 0.0, estimate, 0.9 * estimate, 1.1 * estimate, scale)


class PlotModelCheckTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.directory.name, "check.png")

    def tearDown(self):
        self.directory.cleanup()

    def write(self, name, content):
        path = os.path.join(self.directory.name, name)
        with open(path, "w") as handle:
            handle.write(content)
        return path

    def run_main(self, *series):
        error = io.StringIO()
        with contextlib.redirect_stderr(error):
            status = plot_model_check.main(["--out", self.out] + list(series))
        return status, error.getvalue()

    def test_two_arbiters_give_a_png_of_their_checked_stretches(self):
        rough = self.write("rough.csv", HEADER + row(0, False) + row(10, True, 4.0, 5.2, 1.1, 1.1) +
                           row(20, True, 5.0, 6.5, 1.2, 1.2))
        nominal = self.write("nominal.csv", HEADER + row(10, True, 4.0, 4.1) + row(20, True, 5.0, 4.9))
        self.assertEqual(len(plot_model_check.read_checks(rough)), 2)
        self.assertEqual(self.run_main("rough=" + rough, "nominal=" + nominal), (0, ""))
        with open(self.out, "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")

    def test_bad_input_is_refused_with_status_2(self):
        cases = [
            ("other.csv", "%time,field.data\n1,2\n", "not a ModelCheck CSV"),
            ("unchecked.csv", HEADER + row(0, False), "no checked stretch"),
            ("empty.csv", "", "no rows"),
            ("text.csv", HEADER + ",".join(f if i != 7 else "fast" for i, f in enumerate(row(10, True, 4.0, 5.0).split(","))),
             "not a number"),
        ]
        for name, content, fragment in cases:
            status, error = self.run_main("x=" + self.write(name, content))
            self.assertEqual(status, 2, name)
            self.assertIn(fragment, error, name)
            self.assertFalse(os.path.exists(self.out))
        status, error = self.run_main("no_label.csv")
        self.assertEqual(status, 2)
        self.assertIn("expected LABEL=FILE.csv", error)
        status, error = self.run_main("x=" + os.path.join(self.directory.name, "missing.csv"))
        self.assertEqual(status, 2)
        self.assertIn("cannot read", error)


if __name__ == "__main__":
    rosunit.unitrun("terrain_speed_arbiter", "plot_model_check", PlotModelCheckTest)
