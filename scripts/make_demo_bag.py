#!/usr/bin/python3
"""Writes the demo bag (and the bag the replay rostest plays): a terrain strip along x with a smooth
stretch, a rough stretch of the paper's class F (S(Omega0) = 4096e-6 m^3, two-slope PSD) and a 0.2 m
cosine bump, a straight path across them, tf map -> base_link, and robot-centric GridMap messages
(layer "elevation") with fresh stamps. Deterministic: numpy default_rng with a fixed seed.

    /usr/bin/python3 scripts/make_demo_bag.py --out .build/demo/demo.bag      # the demo (make demo)
    /usr/bin/python3 scripts/make_demo_bag.py --replay --out test/data/replay.bag

--replay: the vehicle stands still at x = 30 m (preview over the smooth/rough transition), then at
x = 45 m (inside the rough stretch), 4 s each, with a fixed map window and a narrower strip, so that the
rostest can recompute every decision offline exactly (test/ros/bag_replay_rostest.cpp).

--soak SECONDS: the soak run's bag (scripts/run_soak.sh): the vehicle drives back and forth along the
strip (x = 2..100 m at 4 m/s, over the smooth and rough stretches and the bump) for SECONDS of bag time,
stamps increasing throughout, with the replay bag's narrower strip to keep the file small.

Beside the bag, <out>.terrain.csv holds the left/right wheel-track heights along the path (s,z_left,
z_right; the tracks at y = +-0.8 m), for the demo's plot. Needs the workspace's devel space on
PYTHONPATH (grid_map_msgs); `source .build/ws/devel/setup.bash` does that.
"""
import argparse
import math
import os

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import PoseStamped, TransformStamped
from grid_map_msgs.msg import GridMap
from nav_msgs.msg import Path
from std_msgs.msg import Float32MultiArray, MultiArrayDimension
from tf2_msgs.msg import TFMessage

OMEGA0 = 1.0 / (2.0 * math.pi)  # the paper's reference spatial frequency [cycle/m]
RESOLUTION_M = 0.1
TRACK_HALF_WIDTH_M = 0.8        # reference vehicle: 1.6 m between the wheel tracks
SMOOTH_S0 = 4.0                 # [1e-6 m^3] class A
ROUGH_S0 = 4096.0               # [1e-6 m^3] class F
ROUGH_BEGIN_M, ROUGH_END_M = 40.0, 80.0
BUMP_CENTRE_M, BUMP_LENGTH_M, BUMP_HEIGHT_M = 95.0, 1.0, 0.2
STRIP_LENGTH_M = 135.0
BAG_START_S = 1700000000.0      # bag time of the first message [s]


def paper_psd(n, s0_m3):
    """The paper's two-slope PSD G(n) [m^3]: slope N1 = 2 below Omega0, N2 = 1.5 above."""
    n = np.maximum(n, 1e-12)
    return np.where(n <= OMEGA0, s0_m3 * (n / OMEGA0) ** -2.0, s0_m3 * (n / OMEGA0) ** -1.5)


def random_profile(rng, samples, ds_m, s0_micro_m3, min_frequency_cpm=0.01):
    """A Gaussian profile of one-sided PSD G by random harmonics: at f_k = k / (N ds) the component
    a_k cos + b_k sin with a_k, b_k ~ N(0, G(f_k) df) has variance G(f_k) df, so the sum has PSD G.
    One inverse real FFT sums them (X_k = N/2 (a_k - i b_k)); N is padded to 4x so the wrap-around of
    the periodic sum falls outside the profile."""
    n_fft = 1 << int(math.ceil(math.log2(4 * samples)))
    df = 1.0 / (n_fft * ds_m)
    f = np.arange(n_fft // 2 + 1) * df
    sigma = np.sqrt(paper_psd(f, s0_micro_m3 * 1e-6) * df)
    sigma[f < min_frequency_cpm] = 0.0
    sigma[-1] = 0.0  # Nyquist term: keep every component a full cosine-sine pair
    a = rng.standard_normal(f.size) * sigma
    b = rng.standard_normal(f.size) * sigma
    spectrum = 0.5 * n_fft * (a - 1j * b)
    return np.fft.irfft(spectrum, n=n_fft)[:samples]


def make_terrain(rng, half_width_m):
    """Heights z[ix, iy] [m] at cell centres x = ix * res, y = (iy - ny // 2) * res. Lateral nodes every
    0.8 m (the tracks lie on nodes) carry independent profiles, linearly interpolated across y."""
    nx = int(round(STRIP_LENGTH_M / RESOLUTION_M)) + 1
    ny = 2 * int(round(half_width_m / RESOLUTION_M)) + 1
    x = np.arange(nx) * RESOLUTION_M
    y = (np.arange(ny) - ny // 2) * RESOLUTION_M
    node_y = np.arange(-math.ceil(half_width_m / TRACK_HALF_WIDTH_M), math.ceil(half_width_m / TRACK_HALF_WIDTH_M) + 1) * TRACK_HALF_WIDTH_M
    taper_m = 2.0
    rough_weight = np.clip(np.minimum(x - ROUGH_BEGIN_M, ROUGH_END_M - x) / taper_m, 0.0, 1.0)
    rough_weight = 0.5 - 0.5 * np.cos(math.pi * rough_weight)
    nodes = []
    for _ in node_y:
        smooth = random_profile(rng, nx, RESOLUTION_M, SMOOTH_S0)
        rough = random_profile(rng, nx, RESOLUTION_M, ROUGH_S0)
        nodes.append(smooth + rough_weight * rough)
    nodes = np.array(nodes)  # (nodes, nx)
    z = np.empty((nx, ny))
    for ix in range(nx):
        z[ix, :] = np.interp(y, node_y, nodes[:, ix])
    bump = np.abs(x - BUMP_CENTRE_M) <= 0.5 * BUMP_LENGTH_M
    z[bump, :] += (0.5 * BUMP_HEIGHT_M * (1.0 + np.cos(2.0 * math.pi * (x[bump] - BUMP_CENTRE_M) / BUMP_LENGTH_M)))[:, None]
    z += 0.01 * x[:, None]  # a 1 % grade
    return x, y, z


def grid_map_message(z, x, y, ix0, ix1, stamp, resolution_m=RESOLUTION_M):
    """GridMap of cells ix0..ix1-1 (all y) of side resolution_m, grid_map's layout: column-major, rows
    along x, unwrapped (0, 0) at the +x,+y corner, row index growing toward -x, column index toward -y."""
    window = z[ix0:ix1, :]
    rows, cols = window.shape
    msg = GridMap()
    msg.info.header.stamp = stamp
    msg.info.header.frame_id = "map"
    msg.info.resolution = resolution_m
    msg.info.length_x = rows * resolution_m
    msg.info.length_y = cols * resolution_m
    msg.info.pose.position.x = 0.5 * (x[ix0] + x[ix1 - 1])
    msg.info.pose.position.y = 0.5 * (y[0] + y[-1])
    msg.info.pose.orientation.w = 1.0
    msg.layers = ["elevation"]
    array = Float32MultiArray()
    array.layout.dim = [MultiArrayDimension(label="column_index", size=cols, stride=rows * cols),
                        MultiArrayDimension(label="row_index", size=rows, stride=rows)]
    array.data = window[::-1, ::-1].astype(np.float32).flatten(order="F").tolist()
    msg.data = [array]
    msg.outer_start_index = 0
    msg.inner_start_index = 0
    return msg


def path_message(stamp):
    msg = Path()
    msg.header.stamp = stamp
    msg.header.frame_id = "map"
    for k in range(int((STRIP_LENGTH_M - 5.0) / 0.5) + 1):
        pose = PoseStamped()
        pose.header = msg.header
        pose.pose.position.x = 0.5 * k
        pose.pose.orientation.w = 1.0
        msg.poses.append(pose)
    return msg


def tf_message(stamp, x_m, z_m):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = "map"
    t.child_frame_id = "base_link"
    t.transform.translation.x = x_m
    t.transform.translation.z = z_m
    t.transform.rotation.w = 1.0
    return TFMessage(transforms=[t])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="bag to write")
    parser.add_argument("--replay", action="store_true", help="the replay rostest's bag (vehicle standing at two places)")
    parser.add_argument("--soak", type=float, default=0.0, metavar="SECONDS",
                        help="the soak run's bag: back and forth along the strip for SECONDS")
    parser.add_argument("--seed", type=int, default=8)
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    half_width_m = 1.5 if args.replay or args.soak > 0.0 else 3.0
    x, y, z = make_terrain(rng, half_width_m)
    iy_left = len(y) // 2 + int(round(TRACK_HALF_WIDTH_M / RESOLUTION_M))
    iy_right = len(y) // 2 - int(round(TRACK_HALF_WIDTH_M / RESOLUTION_M))

    if args.replay:
        duration_s, map_hz = 8.0, 2.0
        def vehicle_x(t):
            return 30.0 if t < 4.0 else 45.0
        def window(t):
            return int(round(25.0 / RESOLUTION_M)), int(round(80.0 / RESOLUTION_M))
    elif args.soak > 0.0:
        speed_mps, start_m, end_m = 4.0, 2.0, 100.0
        duration_s, map_hz = args.soak, 2.0
        leg_s = (end_m - start_m) / speed_mps
        def vehicle_x(t):
            phase = math.fmod(t, 2.0 * leg_s)  # triangle wave: out along the path, then back
            return start_m + speed_mps * (phase if phase <= leg_s else 2.0 * leg_s - phase)
        def window(t):
            centre = int(round(vehicle_x(t) / RESOLUTION_M))
            return max(centre - 50, 0), min(centre + 350, len(x))
    else:
        speed_mps, start_m, end_m = 4.0, 2.0, 100.0
        duration_s, map_hz = (end_m - start_m) / speed_mps + 1.0, 2.0
        def vehicle_x(t):
            return min(start_m + speed_mps * t, end_m)
        def window(t):
            # Robot-centric, as elevation_mapping publishes: 5 m behind to 35 m ahead of the vehicle.
            centre = int(round(vehicle_x(t) / RESOLUTION_M))
            return max(centre - 50, 0), min(centre + 350, len(x))

    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    tmp = args.out + ".tmp"
    with rosbag.Bag(tmp, "w") as bag:
        tf_hz = 20.0
        for k in range(int(duration_s * tf_hz) + 1):
            t = k / tf_hz
            stamp = rospy.Time.from_sec(BAG_START_S + t)
            vx = vehicle_x(t)
            bag.write("/tf", tf_message(stamp, vx, float(np.interp(vx, x, z[:, len(y) // 2])) + 0.7), stamp)
        for k in range(int(duration_s * map_hz) + 1):
            t = k / map_hz
            stamp = rospy.Time.from_sec(BAG_START_S + t)
            ix0, ix1 = window(t)
            bag.write("/elevation_map", grid_map_message(z, x, y, ix0, ix1, stamp), stamp)
        for k in range(int(duration_s) + 1):
            stamp = rospy.Time.from_sec(BAG_START_S + k)
            bag.write("/plan", path_message(stamp), stamp)
    os.replace(tmp, args.out)
    with open(args.out + ".terrain.csv", "w") as out:
        out.write("# wheel-track heights along the path (tracks at y = +-0.8 m); made by scripts/make_demo_bag.py\n")
        out.write("s,z_left,z_right\n")
        for xi, zl, zr in zip(x, z[:, iy_left], z[:, iy_right]):
            out.write("%.2f,%.5f,%.5f\n" % (xi, zl, zr))
    print("wrote %s (%.1f MB, %.0f s)" % (args.out, os.path.getsize(args.out) / 1e6, duration_s))


if __name__ == "__main__":
    main()
