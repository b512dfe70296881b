<launch>
  <!-- The move_base-compatible navigator: serves the move_base action and move_base_simple/goal,
       plans on map_topic with tiles from keepout_topic, drives cmd_vel. For a real robot with the
       ROS navigation stack, run move_base instead (launch/navigation.launch). -->
  <arg name="map_topic" default="/map" doc="prebuilt /map, or /explorer/map when exploring"/>
  <arg name="keepout_topic" default="/explorer/keepout" doc="OccupancyGrid of blue tiles (100 = keep out)"/>
  <arg name="params" default="$(find minitask5)/config/navigator.yaml" doc="navigator parameter file"/>
  <arg name="overrides" default="" doc="a second parameter file loaded on top (e.g. config/faults/navigator_faults.yaml)"/>
  <arg name="respawn" default="false" doc="restart the navigator if it dies"/>
  <arg name="seed" default="0" doc="seed of injected faults (~fault_seed)"/>
  <node pkg="minitask5" type="navigator" name="navigator" output="screen" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam file="$(arg params)" command="load"/>
    <rosparam file="$(arg overrides)" command="load" if="$(eval arg('overrides') != '')"/>
    <param name="fault_seed" value="$(arg seed)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="keepout_topic" value="$(arg keepout_topic)"/>
  </node>
</launch>
