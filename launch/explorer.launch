<launch>
  <!-- The explorer alone: for a TurtleBot3 (or Gazebo) with a move_base action server (the ROS
       navigation stack, or this package's navigator). Topics follow TurtleBot3 and can be changed. -->
  <arg name="params" default="$(find minitask5)/config/explorer.yaml" doc="explorer parameter file"/>
  <arg name="planner_params" default="" doc="parameters for the planner behind move_base, loaded on top of params (config/explorer_move_base.yaml for the real move_base with config/move_base/)"/>
  <arg name="overrides" default="" doc="a second parameter file loaded on top (e.g. config/original_design.yaml)"/>
  <arg name="scan_topic" default="scan"/>
  <arg name="camera_topic" default="camera/rgb/image_raw" doc="camera/color/image_raw on a real TurtleBot3"/>
  <arg name="camera_info_topic" default="camera/rgb/camera_info"/>
  <arg name="camera_transport" default="raw" doc="raw (sensor_msgs/Image) or compressed (CompressedImage on camera_topic/compressed, as the Waffle Pi's raspicam_node)"/>
  <arg name="initial_pose_x" default="0.0" doc="where the robot starts in the map frame, when the explorer localises itself (no amcl, no SLAM)"/>
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="time_limit" default="600.0" doc="sim seconds before the mission ends (0: none)"/>
  <arg name="report_path" default="" doc="report JSON ('' = $ROS_HOME/minitask5/report.json)"/>
  <arg name="keepout_margin" default="0.05" doc="m the published tiles are grown by: move_base keeps only the footprint's edge off a tile cell's centre (0 with this package's navigator, which keeps tile_clearance)"/>
  <arg name="prebuilt_map_topic" default="" doc="start the grid from this map topic (e.g. /map); '' = from scratch"/>
  <node pkg="minitask5" type="explorer" name="explorer" output="screen" required="true">
    <rosparam file="$(arg params)" command="load"/>
    <rosparam file="$(arg planner_params)" command="load" if="$(eval arg('planner_params') != '')"/>
    <rosparam file="$(arg overrides)" command="load" if="$(eval arg('overrides') != '')"/>
    <param name="camera_topic" value="$(arg camera_topic)"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <param name="camera_transport" value="$(arg camera_transport)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="report_path" value="$(arg report_path)"/>
    <param name="prebuilt_map_topic" value="$(arg prebuilt_map_topic)"/>
    <param name="keepout_margin" value="$(arg keepout_margin)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
  </node>
</launch>
