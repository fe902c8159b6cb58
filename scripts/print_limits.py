#!/usr/bin/python3
"""The demo's printer (launch/demo.launch): prints each mode's decided limit as the vehicle moves along
the path, and at shutdown (when the bag ends) writes a PNG of the speeds over the terrain and the summary
of every decision tick (scripts/demo_summary.py: per mode the shares verified by simulation, from the
database and fallback; per tick the share of each status) as JSON, and prints it.

Parameters (private): ~terrain_csv (s,z_left,z_right beside the bag, from scripts/make_demo_bag.py),
~png (plot to write), ~summary (summary JSON to write), ~print_summary (print the summary table at
shutdown, default true), ~every_m (print a line each time the vehicle has moved this far, default 2 m),
~map_frame (map), ~base_frame (base_link): the vehicle's position is the map -> base_frame
transform on /tf (a direct parent-child pair, as in the demo bag).
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rospy  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402
from terrain_speed_arbiter.msg import SpeedLimits  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # demo_summary.py sits beside this file
import demo_summary  # noqa: E402

STATUS = {0: "OK", 1: "DEGRADED", 2: "FAILSAFE"}
SOURCE = {0: "db", 1: "sim", 2: "fallback"}


class Printer:
    def __init__(self):
        self.every_m = rospy.get_param("~every_m", 2.0)
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.base_frame = rospy.get_param("~base_frame", "base_link")
        self.png = rospy.get_param("~png", "")
        self.terrain_csv = rospy.get_param("~terrain_csv", "")
        self.summary_json = rospy.get_param("~summary", "")
        self.print_summary = rospy.get_param("~print_summary", True)
        self.ticks = []  # demo_summary.tick_record of every SpeedLimits message received
        self.x = None  # latest map -> base_frame x [m] (Debian has no Python tf2_ros: read /tf directly)
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=50)
        self.samples = []  # (x, commanded, {mode: max_speed}, status)
        self.last_printed_x = None
        self.modes = []
        rospy.Subscriber("speed_limits", SpeedLimits, self.on_limits, queue_size=20)

    def on_tf(self, msg):
        for t in msg.transforms:
            if t.header.frame_id.lstrip("/") == self.map_frame and t.child_frame_id.lstrip("/") == self.base_frame:
                self.x = t.transform.translation.x

    def vehicle_x(self):
        return self.x

    def on_limits(self, msg):
        self.ticks.append(demo_summary.tick_record(msg))
        x = self.vehicle_x()
        if x is None:
            return
        if not self.modes:
            self.modes = [limit.mode for limit in msg.limits]
            rospy.loginfo("demo: x [m] | " + " | ".join("%-12s" % m for m in self.modes)
                          + " | commanded (%s) | status | road" % msg.active_mode)
        speeds = {limit.mode: limit.max_speed for limit in msg.limits}
        self.samples.append((x, msg.commanded_speed, speeds, msg.status))
        if self.last_printed_x is not None and x - self.last_printed_x < self.every_m:
            return
        self.last_printed_x = x
        cells = " | ".join("%5.2f m/s %-3s" % (l.max_speed, SOURCE.get(l.source, "?")) for l in msg.limits)
        road = "class %s S0 %.0f, step %.2f m" % (msg.road.road_class or "-", msg.road.roughness,
                                                  msg.road.max_step_height)
        line = "demo: %5.1f | %s | %5.2f m/s | %-8s | %s" % (x, cells, msg.commanded_speed,
                                                             STATUS.get(msg.status, "?"), road)
        if msg.status != 0 and msg.reason:
            line += " (" + msg.reason + ")"
        print(line, flush=True)

    def write_summary(self):
        summary = demo_summary.summarize(self.ticks)
        if self.summary_json:
            os.makedirs(os.path.dirname(os.path.abspath(self.summary_json)), exist_ok=True)
            demo_summary.write_json(summary, self.summary_json)
            print("demo: wrote %s (%d ticks)" % (self.summary_json, summary["ticks"]), flush=True)
        if self.print_summary:
            print(demo_summary.format_table(summary), flush=True)

    def write_plot(self):
        if not self.png:
            return
        if not self.samples:
            print("demo: no speed limits received, no plot", flush=True)
            return
        fig, (ax_z, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(10, 6.5), gridspec_kw={"height_ratios": [1, 1.6]})
        if self.terrain_csv and os.path.exists(self.terrain_csv):
            s, zl, zr = [], [], []
            with open(self.terrain_csv) as f:
                for row in csv.DictReader(line for line in f if not line.startswith("#")):
                    s.append(float(row["s"]))
                    zl.append(float(row["z_left"]))
                    zr.append(float(row["z_right"]))
            ax_z.plot(s, zl, lw=0.7, label="left track")
            ax_z.plot(s, zr, lw=0.7, label="right track")
            ax_z.legend(loc="upper left", fontsize=8)
        ax_z.set_ylabel("height [m]")
        ax_z.set_title("terrain_speed_arbiter demo: limits per mode as the vehicle drives the path")
        xs = [sample[0] for sample in self.samples]
        for mode in self.modes:
            ax_v.plot(xs, [sample[2].get(mode, float("nan")) for sample in self.samples], lw=1.2, label=mode)
        ax_v.plot(xs, [sample[1] for sample in self.samples], "k--", lw=1.0, label="commanded (active mode)")
        ax_v.set_xlabel("vehicle position along the path [m]")
        ax_v.set_ylabel("speed limit [m/s]")
        ax_v.set_ylim(bottom=0.0)
        ax_v.grid(alpha=0.3)
        ax_v.legend(loc="upper right", fontsize=8)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(self.png)), exist_ok=True)
        fig.savefig(self.png, dpi=110)
        print("demo: wrote %s (%d samples, x %.1f .. %.1f m)" % (self.png, len(self.samples), min(xs), max(xs)),
              flush=True)


def main():
    rospy.init_node("print_limits")
    printer = Printer()
    # When the bag ends, its player (scripts/play_demo_bag.sh) has roslaunch shut everything down, and
    # rospy.spin returns.
    rospy.spin()
    printer.write_plot()
    printer.write_summary()


if __name__ == "__main__":
    main()
