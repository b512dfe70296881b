<launch>
  <!-- move_base for a TurtleBot3 (waffle or burger) with the explorer's blue tiles wired into both
       costmaps: ~keepout as a static layer of the global costmap, ~keepout_cloud as a marking-only
       obstacle layer of the local costmap. Needs the ROS navigation stack (move_base, navfn,
       dwa_local_planner), which minitask5 itself does not require; start it beside explorer.launch.
       Without a map server, plan on the explorer's own grid: map_topic:=/explorer/map. -->
  <arg name="model" default="$(optenv TURTLEBOT3_MODEL waffle)" doc="waffle, waffle_pi or burger"/>
  <arg name="map_topic" default="/map" doc="the map the global costmap's static layer reads"/>
  <arg name="explorer" default="/explorer" doc="the explorer node's name (its ~keepout and ~keepout_cloud)"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <arg name="odom_topic" default="/odom"/>
  <arg name="body" value="$(eval 'burger' if arg('model') == 'burger' else 'waffle')" doc="waffle_pi shares the waffle's body"/>
  <arg name="common" value="$(find minitask5)/config/move_base/costmap_common_$(arg body).yaml"/>
  <node pkg="move_base" type="move_base" name="move_base" output="screen" respawn="false">
    <rosparam file="$(find minitask5)/config/move_base/move_base.yaml" command="load"/>
    <rosparam file="$(arg common)" command="load" ns="global_costmap"/>
    <rosparam file="$(arg common)" command="load" ns="local_costmap"/>
    <rosparam file="$(find minitask5)/config/move_base/global_costmap.yaml" command="load"/>
    <rosparam file="$(find minitask5)/config/move_base/local_costmap.yaml" command="load"/>
    <rosparam file="$(find minitask5)/config/move_base/dwa_$(arg body).yaml" command="load"/>
    <param name="global_costmap/static_layer/map_topic" value="$(arg map_topic)"/>
    <param name="global_costmap/keepout_layer/map_topic" value="$(arg explorer)/keepout"/>
    <param name="local_costmap/tile_layer/tiles/topic" value="$(arg explorer)/keepout_cloud"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
  </node>
</launch>
