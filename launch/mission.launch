<launch>
  <!-- The whole mission in the embedded simulator: sim + navigator (planning on the explorer's own
       grid and keepout layer) + explorer, sim time as fast as both nodes keep up (speed 0). -->
  <arg name="world" default="comp4034_training"/>
  <arg name="speed" default="0" doc="real-time factor; 0 = as fast as the nodes keep up"/>
  <arg name="seed" default="0"/>
  <arg name="profile" default="gazebo" doc="gazebo: the simulator as Gazebo's TurtleBot3; tb3_real: as a real Waffle Pi (config/sim_tb3_real.yaml: LDS zeros, compressed camera, odometry drift, no localiser; the explorer localises itself)"/>
  <arg name="initial_pose_x" default="0.0" doc="with profile tb3_real: where the robot starts in the explorer's map frame (the world's spawn to report in world coordinates)"/>
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="time_limit" default="600.0" doc="sim seconds before the mission ends"/>
  <arg name="report_path" default=""/>
  <arg name="stats_path" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="navigator_map" default="" doc="a map_server YAML for the navigator to plan on (served on /map); '' = the explorer's own grid"/>
  <arg name="explorer_overrides" default="" doc="explorer parameters on top of config/explorer.yaml (config/original_design.yaml)"/>
  <arg name="sim_params" default="$(eval find('minitask5') + ('/config/sim_tb3_real.yaml' if arg('profile') == 'tb3_real' else '/config/sim.yaml'))" doc="sim parameter file (config/sim_noisy.yaml: all noise on; config/faults/sim_faults.yaml: noise and faults)"/>
  <arg name="navigator_overrides" default="" doc="navigator parameters on top of config/navigator.yaml (config/faults/navigator_faults.yaml)"/>
  <arg name="navigator_respawn" default="false" doc="restart the navigator if it dies"/>
  <include file="$(find minitask5)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="stats_path" value="$(arg stats_path)"/>
    <arg name="sim_params" value="$(arg sim_params)"/>
    <arg name="sync_topics" value="[/explorer/heartbeat, /navigator/heartbeat]"/>
  </include>
  <node pkg="minitask5" type="serve_map" name="map_server" args="$(arg navigator_map)" output="screen"
        required="true" if="$(eval arg('navigator_map') != '')"/>
  <include file="$(find minitask5)/launch/navigator.launch">
    <arg name="map_topic" value="$(eval '/map' if arg('navigator_map') else '/explorer/map')"/>
    <arg name="keepout_topic" value="/explorer/keepout"/>
    <arg name="overrides" value="$(arg navigator_overrides)"/>
    <arg name="respawn" value="$(arg navigator_respawn)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(find minitask5)/launch/explorer.launch">
    <arg name="time_limit" value="$(arg time_limit)"/>
    <arg name="report_path" value="$(arg report_path)"/>
    <arg name="overrides" value="$(arg explorer_overrides)"/>
    <arg name="camera_transport" value="$(eval 'compressed' if arg('profile') == 'tb3_real' else 'raw')"/>
    <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <arg name="keepout_margin" value="0.0"/>  <!-- the navigator keeps tile_clearance from the tiles themselves -->
  </include>
</launch>
