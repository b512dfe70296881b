<launch>
  <!-- The embedded headless simulator: a TurtleBot3 waffle in a world file, on the topics, types
       and frames of Gazebo + turtlebot3_gazebo. All nodes run on sim time from /clock. -->
  <arg name="world" default="comp4034_training" doc="world name (worlds/) or path to a world YAML"/>
  <arg name="speed" default="1.0" doc="real-time factor; 0 = as fast as the nodes keep up"/>
  <arg name="seed" default="0" doc="seed of every random source"/>
  <arg name="headless" default="true" doc="false opens a camera window (needs image_view)"/>
  <arg name="rviz" default="false" doc="start RViz (needs rviz)"/>
  <arg name="explorer" default="false" doc="also run the explorer (issue 6)"/>
  <arg name="navigator" default="false" doc="also run the move_base-compatible navigator (issue 4)"/>
  <arg name="sim_params" default="$(find minitask5)/config/sim.yaml" doc="sim parameter file"/>
  <arg name="stats_path" default="" doc="write the sim's final statistics JSON here"/>
  <arg name="time_limit" default="0.0" doc="sim seconds after which the simulator stops (0: never)"/>
  <arg name="sync_topics" default="[]" doc="heartbeat topics (std_msgs/Header) that sim time must not outrun"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="minitask5" type="sim" name="sim" output="screen" required="true">
    <rosparam file="$(arg sim_params)" command="load"/>
    <param name="world" value="$(arg world)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="stats_path" value="$(arg stats_path)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <rosparam param="sync_topics" subst_value="true">$(arg sync_topics)</rosparam>
  </node>

  <group if="$(arg navigator)">
    <include file="$(find minitask5)/launch/navigator.launch"/>
  </group>
  <group if="$(arg explorer)">
    <include file="$(find minitask5)/launch/explorer.launch"/>
  </group>

  <node unless="$(arg headless)" pkg="image_view" type="image_view" name="camera_view">
    <remap from="image" to="camera/rgb/image_raw"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find minitask5)/config/minitask5.rviz"/>
</launch>
