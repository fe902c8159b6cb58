<?xml version="1.0"?>
<!-- The speed arbiter, to include beside your planner:
     <include file="$(find terrain_speed_arbiter)/launch/speed_arbiter.launch">
       <arg name="map_topic" value="/elevation_mapping/elevation_map"/>
       <arg name="plan_topic" value="/move_base/GlobalPlanner/plan"/>
     </include>
     Then `rostopic echo /speed_limit` is the active mode's limit in m/s. -->
<launch>
  <arg name="map_type" default="grid_map" doc="grid_map | cloud | octomap"/>
  <arg name="map_topic" default="elevation_map" doc="topic of the map (for octomap: the octomap_binary topic)"/>
  <arg name="plan_topic" default="plan" doc="nav_msgs/Path of the planner"/>
  <arg name="mode" default="driving" doc="initial operation mode"/>
  <arg name="vehicle" default="$(find terrain_speed_arbiter)/config/vehicle_666.yaml"/>
  <arg name="database" default="$(find terrain_speed_arbiter)/config/accel_db_vehicle_666.yaml"/>
  <arg name="modes" default="$(find terrain_speed_arbiter)/config/modes.yaml"/>
  <arg name="config" default="$(find terrain_speed_arbiter)/config/arbiter.yaml" doc="node parameters"/>
  <arg name="node_name" default="speed_arbiter"/>
  <arg name="output" default="screen"/>
  <arg name="rviz" default="false" doc="open RViz with config/rviz/speed_arbiter.rviz (map, tracks coloured by speed, limit, path, vehicle)"/>

  <node pkg="terrain_speed_arbiter" type="speed_arbiter_node" name="$(arg node_name)" output="$(arg output)" required="false">
    <rosparam command="load" file="$(arg config)"/>
    <param name="map_type" value="$(arg map_type)"/>
    <param name="initial_mode" value="$(arg mode)"/>
    <param name="vehicle_file" value="$(arg vehicle)"/>
    <param name="database_file" value="$(arg database)"/>
    <param name="modes_file" value="$(arg modes)"/>
    <remap from="elevation_map" to="$(arg map_topic)" if="$(eval map_type == 'grid_map')"/>
    <remap from="terrain_cloud" to="$(arg map_topic)" if="$(eval map_type == 'cloud')"/>
    <remap from="octomap_binary" to="$(arg map_topic)" if="$(eval map_type == 'octomap')"/>
    <remap from="plan" to="$(arg plan_topic)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find terrain_speed_arbiter)/config/rviz/speed_arbiter.rviz"/>
</launch>
