<launch>
  <!-- The simulator with a short reactive drive that reports what the sensors saw. Sim time runs
       as fast as the machine allows but never ahead of demo_drive's decision cycle. -->
  <arg name="world" default="comp4034_training"/>
  <arg name="speed" default="0"/>
  <arg name="seed" default="0"/>
  <arg name="duration" default="40.0" doc="sim seconds to drive"/>
  <include file="$(find minitask5)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="sync_topics" value="[/demo_drive/heartbeat]"/>
  </include>
  <node pkg="minitask5" type="demo_drive" name="demo_drive" output="screen" required="true">
    <param name="duration" value="$(arg duration)"/>
  </node>
</launch>
