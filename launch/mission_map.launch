<launch>
  <!-- The mission with a prebuilt map: the simulator, the map served on /map (map_server if
       installed, else minitask5's map_publisher), the navigator planning on /map, and the explorer
       starting its grid from /map, so that it only searches what the camera has not seen.
       The map must be of the simulated world (rosrun minitask5 world_to_map WORLD DIR makes one). -->
  <arg name="world" default="comp4034_training"/>
  <arg name="map" default="$(find minitask5)/config/maps/comp4034_training/comp4034_training.yaml" doc="map_server YAML of the world"/>
  <arg name="speed" default="0" doc="real-time factor; 0 = as fast as the nodes keep up"/>
  <arg name="seed" default="0"/>
  <arg name="profile" default="gazebo" doc="gazebo: the simulator as Gazebo's TurtleBot3; tb3_real: as a real Waffle Pi (config/sim_tb3_real.yaml: LDS zeros, compressed camera, odometry drift, no localiser; the explorer localises itself)"/>
  <arg name="initial_pose_x" default="-1.5" doc="with profile tb3_real: where the robot starts on the map (the explorer localises itself against it; the default is the training world's spawn)"/>
  <arg name="initial_pose_y" default="4.2"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="time_limit" default="600.0" doc="sim seconds before the mission ends"/>
  <arg name="report_path" default=""/>
  <arg name="stats_path" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="explorer_overrides" default="" doc="explorer parameters on top of config/explorer.yaml (config/original_design.yaml)"/>
  <arg name="sim_params" default="$(eval find('minitask5') + ('/config/sim_tb3_real.yaml' if arg('profile') == 'tb3_real' else '/config/sim.yaml'))"/>
  <include file="$(find minitask5)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="stats_path" value="$(arg stats_path)"/>
    <arg name="sim_params" value="$(arg sim_params)"/>
    <arg name="sync_topics" value="[/explorer/heartbeat, /navigator/heartbeat]"/>
  </include>
  <node pkg="minitask5" type="serve_map" name="map_server" args="$(arg map)" output="screen" required="true"/>
  <include file="$(find minitask5)/launch/navigator.launch">
    <arg name="map_topic" value="/map"/>
    <arg name="keepout_topic" value="/explorer/keepout"/>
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
    <arg name="prebuilt_map_topic" value="/map"/>
  </include>
</launch>
