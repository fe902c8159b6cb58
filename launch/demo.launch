<?xml version="1.0"?>
<!-- The demo (`make demo`): replays a bag of a terrain strip (smooth, rough class F, a 0.2 m bump), a
     path across it and tf map -> base_link, runs the speed arbiter on it and prints every mode's limit
     as the vehicle moves; when the bag ends everything shuts down and the printer writes a PNG.
     The bag is made by scripts/make_demo_bag.py (scripts/run_demo.sh makes it when missing). -->
<launch>
  <arg name="bag" default="$(find terrain_speed_arbiter)/.build/demo/demo.bag" doc="bag from scripts/make_demo_bag.py"/>
  <arg name="png" default="$(find terrain_speed_arbiter)/.build/demo/demo_speed_profile.png" doc="plot written at the end"/>
  <arg name="database" default="$(find terrain_speed_arbiter)/config/accel_db_vehicle_666.yaml"/>
  <arg name="mode" default="driving"/>
  <arg name="rate" default="1.0" doc="bag playback rate"/>

  <param name="use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="demo_bag" required="true" output="log"
        args="--clock --quiet --delay=2 --rate=$(arg rate) $(arg bag)"/>

  <include file="$(find terrain_speed_arbiter)/launch/speed_arbiter.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="database" value="$(arg database)"/>
    <arg name="output" value="log"/>
  </include>

  <node pkg="terrain_speed_arbiter" type="print_limits.py" name="print_limits" output="screen">
    <param name="png" value="$(arg png)"/>
    <param name="terrain_csv" value="$(arg bag).terrain.csv"/>
  </node>
</launch>
