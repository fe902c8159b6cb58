#!/usr/bin/python3
"""The install test's probe (scripts/test_install.sh) of a running speed_arbiter_node with no input: speed_limit
at its rate, speed_limits with every mode, ~markers and /diagnostics advertised, ~set_mode switching the mode
and refusing an unknown one. Prints one line per check; exit status 1 when one fails.

    /usr/bin/python3 scripts/check_installed_node.py [--node /speed_arbiter] [--prefix DIR]

--prefix: the node's executable must lie under DIR (the install space, not a devel space).
"""
import argparse
import os
import sys
import time
import xmlrpc.client

import rospy
import rosnode
from std_msgs.msg import Float64


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--node", default="/speed_arbiter")
    parser.add_argument("--prefix")
    args = parser.parse_args()
    rospy.init_node("check_installed_node", anonymous=True)
    from terrain_speed_arbiter.msg import SpeedLimits
    from terrain_speed_arbiter.srv import SetMode

    failures = []

    def check(ok, what):
        print("%s %s" % ("ok  " if ok else "FAIL", what))
        if not ok:
            failures.append(what)

    deadline = time.time() + 30.0
    while time.time() < deadline and args.node not in rosnode.get_node_names():
        time.sleep(0.5)
    check(args.node in rosnode.get_node_names(), "node %s is up" % args.node)
    if args.prefix:
        pid = None
        try:
            _, _, api = rospy.get_master().lookupNode(args.node)
            pid = xmlrpc.client.ServerProxy(api).getPid("/check")[2]
        except Exception as error:  # noqa: BLE001 (the reason goes into the check)
            print("     cannot ask the node for its pid: %s" % error)
        exe = os.path.realpath("/proc/%s/exe" % pid) if pid else ""
        check(exe.startswith(os.path.realpath(args.prefix) + os.sep), "the node runs from the install space (%s)" % exe)

    stamps = []
    rospy.Subscriber("/speed_limit", Float64, lambda msg: stamps.append(time.time()))
    latest = {}
    rospy.Subscriber("/speed_limits", SpeedLimits, lambda msg: latest.update(msg=msg))
    time.sleep(4.0)
    rate = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 2 else 0.0
    check(8.0 <= rate <= 12.0, "speed_limit at %.1f Hz (10 expected)" % rate)
    msg = latest.get("msg")
    check(msg is not None and [l.mode for l in msg.limits] == ["patrol", "driving", "attack", "retreat"],
          "speed_limits with every mode")
    check(msg is not None and msg.status == SpeedLimits.STATUS_FAILSAFE and "map" in msg.reason,
          "no input: FAILSAFE naming the map (%s)" % (msg.reason if msg else "no message"))
    topics = dict(rospy.get_published_topics())
    check(args.node + "/markers" in topics, "~markers advertised")
    check("/diagnostics" in topics, "/diagnostics advertised")

    service = args.node + "/set_mode"
    try:
        rospy.wait_for_service(service, timeout=10.0)
        set_mode = rospy.ServiceProxy(service, SetMode)
        switched = set_mode("patrol")
        check(switched.success, "set_mode patrol: %s" % switched.message)
        time.sleep(0.5)
        check(latest["msg"].active_mode == "patrol", "speed_limits' active mode patrol")
        refused = set_mode("cruise")
        check(not refused.success and "patrol" in refused.message, "set_mode cruise refused: %s" % refused.message)
    except (rospy.ROSException, rospy.ServiceException) as error:
        check(False, "set_mode: %s" % error)
    print("check_installed_node: %d failed" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
