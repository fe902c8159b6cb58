<?xml version="1.0"?>
<!-- The demo (`make demo`): replays a bag of a terrain strip (smooth, rough class F, a 0.2 m bump), a
     path across it and tf map -> base_link, runs the speed arbiter on it and prints every mode's limit
     as the vehicle moves; when the bag ends, its player (scripts/play_demo_bag.sh) shuts the launch down
     as Ctrl-C does, and the printer writes a PNG and the summary of the decision ticks (JSON), and
     prints that summary. The bag is made by scripts/make_demo_bag.py (scripts/run_demo.sh makes it when
     missing). -->
<launch>
  <arg name="bag" default="$(find terrain_speed_arbiter)/.build/demo/demo.bag" doc="bag from scripts/make_demo_bag.py"/>
  <arg name="png" default="$(find terrain_speed_arbiter)/.build/demo/demo_speed_profile.png" doc="plot written at the end"/>
  <arg name="summary" default="$(eval png.rsplit('/', 1)[0] + '/demo_summary.json')" doc="summary JSON written at the end (beside the plot)"/>
  <arg name="print_summary" default="true" doc="print the summary table at the end"/>
  <arg name="database" default="$(find terrain_speed_arbiter)/config/accel_db_vehicle_666.yaml"/>
  <arg name="mode" default="driving"/>
  <arg name="rate" default="1.0" doc="bag playback rate"/>
  <arg name="rviz" default="false" doc="open RViz on the demo (config/rviz/speed_arbiter.rviz)"/>

  <param name="use_sim_time" value="true"/>

  <node pkg="terrain_speed_arbiter" type="play_demo_bag.sh" name="demo_bag" output="log"
        args="--clock --quiet --delay=2 --rate=$(arg rate) $(arg bag)"/>

  <include file="$(find terrain_speed_arbiter)/launch/speed_arbiter.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="database" value="$(arg database)"/>
    <arg name="output" value="log"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <node pkg="terrain_speed_arbiter" type="print_limits.py" name="print_limits" output="screen">
    <param name="png" value="$(arg png)"/>
    <param name="summary" value="$(arg summary)"/>
    <param name="print_summary" value="$(arg print_summary)"/>
    <param name="terrain_csv" value="$(arg bag).terrain.csv"/>
  </node>
</launch>
