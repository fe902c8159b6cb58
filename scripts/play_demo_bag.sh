#!/usr/bin/env bash
# The demo's bag player (launch/demo.launch): `rosbag play` with the given arguments. When the bag has
# been played to its end, it ends the launch the way Ctrl-C does: SIGINT to the roslaunch that started
# this node, which then stops every node normally (the printer writes its plot and summary) and exits 0.
# It then waits for roslaunch's own SIGINT to it and exits 0, so that roslaunch reports no dead process.
# A required player would end the launch too, but with roslaunch's red "REQUIRED process has died".
# When rosbag play fails, is interrupted, or the parent is not roslaunch, it exits with rosbag's status.
set -u
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

stopping=0
trap 'stopping=1' INT TERM
rosbag play "$@"
status=$?
if [ $status -ne 0 ] || [ $stopping -ne 0 ] || ! grep -qa roslaunch "/proc/$PPID/cmdline" 2>/dev/null; then
  exit $status
fi
trap 'exit 0' INT TERM
kill -INT "$PPID"
while :; do
  sleep 1 &
  wait $!
done
