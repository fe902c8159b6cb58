#!/usr/bin/python3
"""Writes the model check's bag from the project's closed-loop course runner: `tsa drive-course` drives a
course (default test/data/model_check_course.yaml) in a mode at the arbiter's published limit, tracing the
chassis every 10 ms; the bag holds what a vehicle would have recorded on that drive:

  /tf              map -> base_link at 50 Hz (the centre of mass along the course, laid straight along x)
  /tf_static       base_link -> imu_link (the IMU at the base's origin, turned 90 degrees about z)
  /elevation_map   robot-centric GridMaps at 2 Hz (5 m behind to 40 m ahead, 0.05 m cells, layer elevation),
                   linear across y between the course's wheel tracks
  /plan            the path along the course, at 1 Hz
  IMU topics       sensor_msgs/Imu at 100 Hz: the ride point's vertical acceleration times a scale, plus
                   white noise and a bias, with the level orientation; one topic per --imu TOPIC=SCALE

The simulator drove the course's profiles along a straight line, so laying the course straight is what it
drove. --bad TOPIC breaks every 50th message of that topic in turn (NaN, a spike, a frame without
transform, a stamp 10 s ahead, the linear acceleration marked invalid); --stop TOPIC=S sends nothing on it
after S seconds. Deterministic (--seed).

    /usr/bin/python3 scripts/make_imu_bag.py --out /tmp/model_check.bag --imu /imu_rough=1.3 --imu /imu=1.0

Needs the workspace sourced (grid_map_msgs, and the tsa tool found in lib/terrain_speed_arbiter/ under
CMAKE_PREFIX_PATH unless --tsa is given).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_demo_bag import BAG_START_S, grid_map_message  # noqa: E402

GRAVITY_MPS2 = 9.80665
IMU_HZ, TF_HZ, MAP_HZ, PLAN_HZ = 100.0, 50.0, 2.0, 1.0
CELL_M = 0.05
HALF_WIDTH_M = 1.5
TRACK_HALF_WIDTH_M = 0.8
MAP_BEHIND_M, MAP_AHEAD_M = 5.0, 40.0
LEAD_IN_M = 40.0    # ground before the course (flat), longer than the course runner's 30 m lead-in
RUN_OUT_M = 60.0    # and after it
IMU_YAW_RAD = 0.5 * math.pi
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def find_tsa():
    """The package's tsa tool in the sourced workspace (devel or install space), as catkin finds executables."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = os.path.join(prefix, "lib", "terrain_speed_arbiter", "tsa")
        if prefix and os.access(candidate, os.X_OK):
            return candidate
    raise SystemExit("make_imu_bag: no lib/terrain_speed_arbiter/tsa under CMAKE_PREFIX_PATH (source the workspace, or --tsa)")


def drive(tsa, course, mode, workdir):
    """The course runner's trace {column: array} and the course's wheel tracks (s, z_left, z_right)."""
    trace, profile = os.path.join(workdir, "trace.csv"), os.path.join(workdir, "profile.csv")
    subprocess.run(tsa + ["drive-course", "--course", course, "--mode", mode, "--no-oracle", "--trace", trace,
                          "--trace-period", "0.01", "--profile-out", profile], check=True, stdout=subprocess.DEVNULL)
    with open(trace) as f:
        rows = list(csv.DictReader(f))
    columns = {name: np.array([float(r[name]) for r in rows]) for name in ("time_s", "com_s_m", "accel_mps2", "speed_mps")}
    tracks = np.loadtxt(profile, delimiter=",", skiprows=1)
    return columns, tracks


def strip_heights(tracks):
    """Cells x, y and heights z[ix, iy]: the tracks from the profile, flat before and after, linear across y
    between the tracks and level beyond them."""
    s, z_left, z_right = tracks[:, 0], tracks[:, 1], tracks[:, 2]
    x = np.arange(-LEAD_IN_M, s[-1] + RUN_OUT_M + CELL_M / 2, CELL_M)
    left, right = np.interp(x, s, z_left), np.interp(x, s, z_right)
    ny = 2 * int(round(HALF_WIDTH_M / CELL_M)) + 1
    y = (np.arange(ny) - ny // 2) * CELL_M
    w = np.clip((y + TRACK_HALF_WIDTH_M) / (2.0 * TRACK_HALF_WIDTH_M), 0.0, 1.0)  # 0 on the right track, 1 on the left
    z = right[:, None] + (left - right)[:, None] * w[None, :]
    return x, y, z


def transform(stamp, parent, child, x_m=0.0, z_m=0.0, yaw_rad=0.0):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x_m
    t.transform.translation.z = z_m
    t.transform.rotation.z = math.sin(0.5 * yaw_rad)
    t.transform.rotation.w = math.cos(0.5 * yaw_rad)
    return t


def path_message(stamp, x_from, x_to):
    msg = Path()
    msg.header.stamp = stamp
    msg.header.frame_id = "map"
    for x in np.arange(x_from, x_to, 0.5):
        pose = PoseStamped()
        pose.header = msg.header
        pose.pose.position.x = float(x)
        pose.pose.orientation.w = 1.0
        msg.poses.append(pose)
    return msg


def imu_message(stamp, ride_mps2):
    msg = Imu()
    msg.header.stamp = stamp
    msg.header.frame_id = "imu_link"
    msg.orientation.z = math.sin(0.5 * IMU_YAW_RAD)  # the level IMU frame in the world (the base's yaw is 0)
    msg.orientation.w = math.cos(0.5 * IMU_YAW_RAD)
    msg.angular_velocity_covariance[0] = -1.0  # no rates
    msg.linear_acceleration.z = GRAVITY_MPS2 + ride_mps2
    return msg


def break_message(msg, kind, t):
    if kind == "nan":
        msg.linear_acceleration.x = float("nan")
    elif kind == "spike":
        msg.linear_acceleration.z = 1e4
    elif kind == "frame":
        msg.header.frame_id = "no_such_frame"
    elif kind == "future":
        msg.header.stamp = rospy.Time.from_sec(t + 10.0)
    else:
        msg.linear_acceleration_covariance[0] = -1.0


def key_value(text, name):
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise SystemExit("make_imu_bag: %s expects TOPIC=VALUE, got '%s'" % (name, text))
    return key, float(value)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("--course", default=os.path.join(ROOT, "test", "data", "model_check_course.yaml"))
    parser.add_argument("--mode", default="driving")
    parser.add_argument("--tsa", help="the tsa tool (default: lib/terrain_speed_arbiter/tsa under CMAKE_PREFIX_PATH)")
    parser.add_argument("--imu", action="append", default=[], metavar="TOPIC=SCALE", help="an IMU topic and its scale")
    parser.add_argument("--bad", action="append", default=[], metavar="TOPIC")
    parser.add_argument("--stop", action="append", default=[], metavar="TOPIC=S")
    parser.add_argument("--noise", type=float, default=0.05, help="white noise [m/s^2]")
    parser.add_argument("--bias", type=float, default=0.05, help="bias on the vertical axis [m/s^2]")
    parser.add_argument("--seed", type=int, default=25)
    args = parser.parse_args()
    imus = [key_value(text, "--imu") for text in args.imu] or [("/imu", 1.0)]
    stops = dict(key_value(text, "--stop") for text in args.stop)
    tsa = [args.tsa or find_tsa()]

    with tempfile.TemporaryDirectory() as workdir:
        trace, tracks = drive(tsa, args.course, args.mode, workdir)
    x, y, z = strip_heights(tracks)
    t_trace, s_trace, a_trace = trace["time_s"], trace["com_s_m"], trace["accel_mps2"]
    duration_s = float(t_trace[-1])
    centre = len(y) // 2
    rng = np.random.default_rng(args.seed)

    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    tmp = args.out + ".tmp"
    with rosbag.Bag(tmp, "w") as bag:
        t0 = rospy.Time.from_sec(BAG_START_S)
        bag.write("/tf_static", TFMessage(transforms=[transform(t0, "base_link", "imu_link", yaw_rad=IMU_YAW_RAD)]), t0)
        for k in range(int(duration_s * TF_HZ) + 1):
            t = k / TF_HZ
            stamp = rospy.Time.from_sec(BAG_START_S + t)
            s = float(np.interp(t, t_trace, s_trace))
            bag.write("/tf", TFMessage(transforms=[transform(stamp, "map", "base_link", s, float(np.interp(s, x, z[:, centre])) + 0.7)]), stamp)
        for k in range(int(duration_s * MAP_HZ) + 1):
            t = k / MAP_HZ
            stamp = rospy.Time.from_sec(BAG_START_S + t)
            s = float(np.interp(t, t_trace, s_trace))
            ix0 = max(0, int(round((s - MAP_BEHIND_M - x[0]) / CELL_M)))
            ix1 = min(len(x), int(round((s + MAP_AHEAD_M - x[0]) / CELL_M)))
            bag.write("/elevation_map", grid_map_message(z, x, y, ix0, ix1, stamp, CELL_M), stamp)
        for k in range(int(duration_s * PLAN_HZ) + 1):
            stamp = rospy.Time.from_sec(BAG_START_S + k / PLAN_HZ)
            bag.write("/plan", path_message(stamp, x[0], x[-1]), stamp)
        kinds = ["nan", "spike", "frame", "future", "invalid"]
        for topic, scale in imus:
            for k in range(int(duration_s * IMU_HZ) + 1):
                t = k / IMU_HZ
                if t > stops.get(topic, math.inf):
                    break
                stamp = rospy.Time.from_sec(BAG_START_S + t)
                ride = float(np.interp(t, t_trace, a_trace))
                msg = imu_message(stamp, scale * ride + args.bias + rng.normal(0.0, args.noise))
                if topic in args.bad and k % 50 == 25:
                    break_message(msg, kinds[(k // 50) % len(kinds)], BAG_START_S + t)
                bag.write(topic, msg, stamp)
    os.replace(tmp, args.out)
    print("make_imu_bag: wrote %s (%.0f s, %.1f MB; %s)" % (args.out, duration_s, os.path.getsize(args.out) / 1e6,
                                                           ", ".join("%s x %g" % imu for imu in imus)))


if __name__ == "__main__":
    main()
