#!/usr/bin/python3
"""The soak run's recorder (scripts/run_soak.sh): logs every speed_limits message as it is received, one
CSV line each: receive time on the ROS clock (sim time under use_sim_time), wall time, status and
commanded speed. The script's analysis reads the gaps between receives from it.

Parameters (private): ~out (CSV file to write).
"""
import time

import rospy
from terrain_speed_arbiter.msg import SpeedLimits


def main():
    rospy.init_node("soak_recorder")
    out = open(rospy.get_param("~out"), "w", buffering=1)
    out.write("receive_sim_s,receive_wall_s,status,commanded_speed_mps\n")

    def on_limits(msg):
        out.write("%.4f,%.4f,%d,%.4f\n" % (rospy.get_rostime().to_sec(), time.time(), msg.status, msg.commanded_speed))

    rospy.Subscriber("speed_limits", SpeedLimits, on_limits, queue_size=100)
    rospy.spin()
    out.close()


if __name__ == "__main__":
    main()
