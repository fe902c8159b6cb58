#!/usr/bin/python3
"""Unit test of the demo's summary (scripts/demo_summary.py): the per-mode shares verified / simulation
unverified / database / fallback and the per-tick status shares, from tick records, the table and the
JSON. No ROS graph: `python3 test/scripts/demo_summary_test.py --text` runs it alone."""
import json
import os
import sys
import tempfile
import types
import unittest

import rosunit

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import demo_summary  # noqa: E402

DB, SIM, FALLBACK = demo_summary.SOURCE_DATABASE, demo_summary.SOURCE_SIMULATION, demo_summary.SOURCE_FALLBACK
OK, DEGRADED, FAILSAFE = 0, 1, 2


def tick(status, *limits):
    return {"status": status,
            "limits": [{"mode": mode, "source": source, "verified": verified} for mode, source, verified in limits]}


class DemoSummaryTest(unittest.TestCase):
    def setUp(self):
        # Five ticks of two modes: patrol verified 2, database 1, fallback 2; driving verified 1,
        # simulation unverified 1, database 3. Status OK 2, DEGRADED 2, FAILSAFE 1.
        self.ticks = [
            tick(OK, ("patrol", DB, False), ("driving", DB, False)),
            tick(OK, ("patrol", SIM, True), ("driving", DB, False)),
            tick(DEGRADED, ("patrol", FALLBACK, False), ("driving", SIM, False)),
            tick(DEGRADED, ("patrol", SIM, True), ("driving", SIM, True)),
            tick(FAILSAFE, ("patrol", FALLBACK, False), ("driving", DB, False)),
        ]

    def test_counts_and_shares_per_mode(self):
        summary = demo_summary.summarize(self.ticks)
        self.assertEqual(summary["ticks"], 5)
        self.assertEqual(list(summary["modes"]), ["patrol", "driving"])
        patrol = summary["modes"]["patrol"]
        self.assertEqual(patrol["ticks"], 5)
        self.assertEqual(patrol["counts"], {"verified": 2, "simulation_unverified": 0, "database": 1, "fallback": 2})
        self.assertAlmostEqual(patrol["shares"]["verified"], 0.4)
        self.assertAlmostEqual(patrol["shares"]["database"], 0.2)
        self.assertAlmostEqual(patrol["shares"]["fallback"], 0.4)
        driving = summary["modes"]["driving"]
        self.assertEqual(driving["counts"], {"verified": 1, "simulation_unverified": 1, "database": 3, "fallback": 0})
        self.assertAlmostEqual(driving["shares"]["simulation_unverified"], 0.2)
        self.assertAlmostEqual(driving["shares"]["database"], 0.6)
        for entry in summary["modes"].values():
            self.assertAlmostEqual(sum(entry["shares"].values()), 1.0)

    def test_status_shares_per_tick(self):
        status = demo_summary.summarize(self.ticks)["status"]
        self.assertEqual(status["counts"], {"ok": 2, "degraded": 2, "failsafe": 1})
        self.assertAlmostEqual(status["shares"]["degraded"], 0.4)
        self.assertAlmostEqual(status["shares"]["failsafe"], 0.2)

    def test_a_mode_missing_from_some_ticks_counts_over_its_own_ticks(self):
        ticks = self.ticks + [tick(OK, ("attack", SIM, True))]
        summary = demo_summary.summarize(ticks)
        self.assertEqual(summary["ticks"], 6)
        self.assertEqual(summary["modes"]["attack"]["ticks"], 1)
        self.assertAlmostEqual(summary["modes"]["attack"]["shares"]["verified"], 1.0)
        self.assertAlmostEqual(summary["modes"]["patrol"]["shares"]["verified"], 0.4)

    def test_no_tick(self):
        summary = demo_summary.summarize([])
        self.assertEqual(summary["ticks"], 0)
        self.assertEqual(summary["modes"], {})
        self.assertEqual(summary["status"]["shares"], {"ok": 0.0, "degraded": 0.0, "failsafe": 0.0})
        self.assertIn("0 decision ticks", demo_summary.format_table(summary))

    def test_tick_record_of_a_message(self):
        limit = types.SimpleNamespace(mode="retreat", source=SIM, verified=True, max_speed=9.0)
        msg = types.SimpleNamespace(status=DEGRADED, limits=[limit])
        self.assertEqual(demo_summary.tick_record(msg), tick(DEGRADED, ("retreat", SIM, True)))

    def test_table_and_json(self):
        summary = demo_summary.summarize(self.ticks)
        table = demo_summary.format_table(summary)
        self.assertNotIn("\033", table)
        lines = table.splitlines()
        self.assertIn("5 decision ticks", lines[0])
        patrol_row = next(line for line in lines if line.split()[0] == "patrol")
        self.assertEqual(patrol_row.split(), ["patrol", "5", "40.0", "%", "0.0", "%", "20.0", "%", "40.0", "%"])
        self.assertIn("DEGRADED 40.0 % (2)", lines[-1])
        with tempfile.TemporaryDirectory() as directory:
            path = os.path.join(directory, "demo_summary.json")
            demo_summary.write_json(summary, path)
            with open(path) as f:
                self.assertEqual(json.load(f), summary)


if __name__ == "__main__":
    rosunit.unitrun("terrain_speed_arbiter", "demo_summary_test", DemoSummaryTest)
