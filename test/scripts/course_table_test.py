#!/usr/bin/python3
"""Unit test of the course runs' table (scripts/course_table.py) from `tsa drive-course --json` outputs
written here: a complete run, a run with an impassable oracle stretch, one without the oracle, a failed
run, and a run that left no JSON (tsa's error from its stderr as the status). No tsa and no ROS graph:
`python3 test/scripts/course_table_test.py --text` runs it alone."""
import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

import rosunit

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import course_table  # noqa: E402

# The layout of `tsa drive-course --json` (fields the table does not read left out).
RUN = {
    "course": "mixed", "length_m": 3000.0, "mode": "attack", "sensor": "ideal", "status": "ok",
    "distance_m": 3000.0, "time_s": 512.34, "mean_speed_mps": 5.8555,
    "exceedances": {"count": 3, "per_km": 1.0, "total_duration_s": 0.4, "list": []},
    "worst_ratio": 1.2345, "fallback_time_s": 5.1234, "fallback_share": 0.01,
    "oracle": {"time_s": 400.0, "ratio": 1.28085, "runs": 500,
               "stretches": [{"name": "A", "impassable": False}]},
    "wall_s": 100.0,
}


class CourseTableTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.directory.name, "table.md")

    def tearDown(self):
        self.directory.cleanup()

    def write(self, name, content):
        path = os.path.join(self.directory.name, name)
        with open(path, "w") as handle:
            handle.write(content if isinstance(content, str) else json.dumps(content))
        return path

    def table(self, *runs):
        """The table's lines for runs (course, mode, json path), as printed and as written."""
        argv = ["course_table.py", "--out", self.out]
        for run in runs:
            argv += ["--run"] + list(run)
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            self.assertEqual(course_table.main(argv), 0)
        with open(self.out) as handle:
            written = handle.read()
        self.assertEqual(printed.getvalue(), written)
        self.assertFalse(os.path.exists(self.out + ".partial"))
        return written.splitlines()

    def test_a_complete_run(self):
        lines = self.table(("mixed", "attack", self.write("mixed_attack_ideal.json", RUN)))
        self.assertEqual(lines[0], "| course | mode | length km | time s | mean speed m/s | exceedances per km | "
                                   "worst a/limit | fallback % | time/oracle | status |")
        self.assertEqual(lines[2], "| mixed | attack | 3.000 | 512.3 | 5.86 | 1.00 | 1.234 | 1.0 | 1.281 | ok |")

    def test_oracle_impassable_or_left_out(self):
        impassable = json.loads(json.dumps(RUN))
        impassable["oracle"]["ratio"] = None
        impassable["oracle"]["time_s"] = None
        impassable["oracle"]["stretches"][0]["impassable"] = True
        without = dict(RUN, oracle=None)
        lines = self.table(("mixed", "patrol", self.write("a.json", impassable)),
                           ("mixed", "driving", self.write("b.json", without)))
        self.assertTrue(lines[2].endswith("| 1.0 | impassable | ok |"), lines[2])
        self.assertTrue(lines[3].endswith("| 1.0 | - | ok |"), lines[3])

    def test_failed_runs_show_their_status(self):
        failed = dict(RUN, status="closed loop on course 'mixed': the vehicle overturned | at 12 m", time_s=None,
                      mean_speed_mps=None, fallback_share=None, oracle=None)
        failed["exceedances"] = dict(RUN["exceedances"], per_km=None)
        self.write("gone.err", "tsa drive-course: --mode: expected one of patrol\n(usage: tsa drive-course ...)\n\n")
        self.write("silent.err", "\nSegmentation fault\n")
        lines = self.table(("mixed", "attack", self.write("failed.json", failed)),
                           ("rough", "cruise", os.path.join(self.directory.name, "gone.json")),
                           ("trail", "attack", os.path.join(self.directory.name, "silent.json")))
        self.assertEqual(lines[2], "| mixed | attack | 3.000 | - | - | - | 1.234 | - | - | "
                                   "closed loop on course 'mixed': the vehicle overturned \\| at 12 m |")
        self.assertEqual(lines[3], "| rough | cruise | - | - | - | - | - | - | - | --mode: expected one of patrol |")
        self.assertEqual(lines[4], "| trail | attack | - | - | - | - | - | - | - | Segmentation fault |")
        lines = self.table(("trail", "attack", os.path.join(self.directory.name, "nothing.json")))
        self.assertEqual(lines[2], "| trail | attack | - | - | - | - | - | - | - | no output |")


if __name__ == "__main__":
    rosunit.unitrun("terrain_speed_arbiter", "course_table_test", CourseTableTest)
