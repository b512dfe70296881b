<launch>
  <!-- The whole mission with the real ROS navigation stack: the simulator, move_base (navfn + DWA with
       config/move_base/, planning on the explorer's own grid and its tiles) and the explorer. Needs
       move_base (Ubuntu: ros-noetic-navigation; Debian: a source build, see docs/real_robot.md); minitask5 does not
       depend on it. move_base's planners run at their own rates on sim time: keep speed at 1. -->
  <arg name="world" default="comp4034_training"/>
  <arg name="speed" default="1.0" doc="real-time factor; move_base's control loop assumes 1"/>
  <arg name="seed" default="0"/>
  <arg name="model" default="waffle" doc="waffle, waffle_pi or burger (move_base's footprint; the simulator is a waffle)"/>
  <arg name="time_limit" default="600.0" doc="sim seconds before the mission ends"/>
  <arg name="report_path" default=""/>
  <arg name="stats_path" default=""/>
  <arg name="explorer_overrides" default="" doc="explorer parameters on top of config/explorer.yaml"/>
  <arg name="sim_params" default="$(find minitask5)/config/sim.yaml"/>
  <include file="$(find minitask5)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="stats_path" value="$(arg stats_path)"/>
    <arg name="sim_params" value="$(arg sim_params)"/>
    <arg name="sync_topics" value="[/explorer/heartbeat]"/>
  </include>
  <include file="$(find minitask5)/launch/navigation.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="map_topic" value="/explorer/map"/>
  </include>
  <include file="$(find minitask5)/launch/explorer.launch">
    <arg name="time_limit" value="$(arg time_limit)"/>
    <arg name="report_path" value="$(arg report_path)"/>
    <arg name="planner_params" value="$(find minitask5)/config/explorer_move_base.yaml"/>
    <arg name="overrides" value="$(arg explorer_overrides)"/>
  </include>
</launch>
