#!/usr/bin/python3
"""Adds a synthesized IMU to a bag of scripts/make_demo_bag.py: the simulator (`tsa simulate --trace`)
drives the bag's wheel-track profiles (<bag>.terrain.csv) at the bag's speed, and the IMU reads the chassis
ride point's vertical acceleration times --scale, with white noise and a bias, at 100 Hz, where the bag's
tf puts the vehicle. The IMU frame imu_link sits at the base frame's origin turned 90 degrees about z
(tf_static), and its messages carry the orientation of that level frame. Deterministic (--seed).

    /usr/bin/python3 scripts/add_imu_to_bag.py --bag .build/demo/demo.bag --out .build/demo/demo_imu.bag \
        --tsa .build/ws/devel/lib/terrain_speed_arbiter/tsa --scale 1.3

--bad: every 50th message is broken in turn (NaN, a spike, a frame without transform, a stamp 10 s ahead,
the linear acceleration marked invalid): the arbiter must ignore them. --stop-after S: no IMU message
after S seconds of bag time. Needs /usr/bin/python3 with rosbag.
"""
import argparse
import csv
import math
import os
import subprocess
import tempfile

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

GRAVITY_MPS2 = 9.80665
IMU_HZ = 100.0
IMU_YAW_RAD = 0.5 * math.pi  # imu_link turned about z: its x along the base's y


def simulate(tsa, vehicle, terrain_csv, speed_mps):
    """(x_m, vertical_accel_mps2) of the chassis centre of mass over the profile at a constant speed."""
    with tempfile.TemporaryDirectory() as tmp:
        trace = os.path.join(tmp, "trace.csv")
        subprocess.run([tsa, "simulate", "--vehicle", vehicle, "--profile", terrain_csv, "--speed", str(speed_mps),
                        "--trace", trace], check=True, stdout=subprocess.DEVNULL)
        with open(trace) as f:
            rows = list(csv.DictReader(f))
    x = np.array([float(r["x_m"]) for r in rows])
    a = np.array([float(r["vertical_accel_mps2"]) for r in rows])
    return x, a


def vehicle_track(bag):
    """Bag times and x of map -> base_link."""
    t, x = [], []
    for _, msg, stamp in bag.read_messages(topics=["/tf"]):
        for tr in msg.transforms:
            if tr.child_frame_id == "base_link":
                t.append(tr.header.stamp.to_sec())
                x.append(tr.transform.translation.x)
    return np.array(t), np.array(x)


def imu_static_tf(stamp):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = "base_link"
    t.child_frame_id = "imu_link"
    t.transform.rotation.z = math.sin(0.5 * IMU_YAW_RAD)
    t.transform.rotation.w = math.cos(0.5 * IMU_YAW_RAD)
    return TFMessage(transforms=[t])


def imu_message(stamp, ride_mps2):
    msg = Imu()
    msg.header.stamp = stamp
    msg.header.frame_id = "imu_link"
    # The level IMU frame's orientation in the world (the bag's base_link is level, yaw 0).
    msg.orientation.z = math.sin(0.5 * IMU_YAW_RAD)
    msg.orientation.w = math.cos(0.5 * IMU_YAW_RAD)
    msg.angular_velocity_covariance[0] = -1.0  # no rates
    msg.linear_acceleration.z = GRAVITY_MPS2 + ride_mps2
    return msg


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bag", required=True, help="bag of make_demo_bag.py (its .terrain.csv beside it)")
    parser.add_argument("--out", required=True)
    parser.add_argument("--tsa", required=True, help="the tsa tool")
    parser.add_argument("--vehicle", default=os.path.join(os.path.dirname(__file__), "..", "config", "vehicle_666.yaml"))
    parser.add_argument("--scale", type=float, default=1.0, help="the vehicle's accelerations over the model's")
    parser.add_argument("--noise", type=float, default=0.05, help="white noise [m/s^2]")
    parser.add_argument("--bias", type=float, default=0.05, help="bias on the vertical axis [m/s^2]")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--topic", default="/imu")
    parser.add_argument("--bad", action="store_true", help="break every 50th message")
    parser.add_argument("--stop-after", type=float, default=math.inf, metavar="S")
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    with rosbag.Bag(args.bag) as bag:
        t_tf, x_tf = vehicle_track(bag)
        moving = np.nonzero(np.diff(x_tf) > 0)[0]
        speed = float((x_tf[moving[-1] + 1] - x_tf[moving[0]]) / (t_tf[moving[-1] + 1] - t_tf[moving[0]]))
        x_sim, a_sim = simulate(args.tsa, args.vehicle, args.bag + ".terrain.csv", round(speed, 3))
        tmp = args.out + ".tmp"
        with rosbag.Bag(tmp, "w") as out:
            for topic, msg, stamp in bag.read_messages():
                out.write(topic, msg, stamp)
            t0 = t_tf[0]
            out.write("/tf_static", imu_static_tf(rospy.Time.from_sec(t0)), rospy.Time.from_sec(t0))
            bad_kinds = ["nan", "spike", "frame", "future", "invalid"]
            for k in range(int((t_tf[-1] - t0) * IMU_HZ) + 1):
                t = t0 + k / IMU_HZ
                if t - t0 > args.stop_after:
                    break
                x = float(np.interp(t, t_tf, x_tf))
                ride = float(np.interp(x, x_sim, a_sim, left=0.0, right=0.0))
                stamp = rospy.Time.from_sec(t)
                msg = imu_message(stamp, args.scale * ride + args.bias + rng.normal(0.0, args.noise))
                if args.bad and k % 50 == 25:
                    kind = bad_kinds[(k // 50) % len(bad_kinds)]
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
                out.write(args.topic, msg, stamp)
    os.replace(tmp, args.out)
    print("wrote %s (IMU at %.0f Hz, scale %g, vehicle at %.2f m/s)" % (args.out, IMU_HZ, args.scale, speed))


if __name__ == "__main__":
    main()
