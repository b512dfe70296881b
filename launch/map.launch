<launch>
  <!-- Serve a map on /map: a map_server YAML (map:=...yaml) or a world rasterised as a laser SLAM
       would map it (world:=NAME_OR_PATH). Uses the package's map_publisher, which needs no
       map_server. -->
  <arg name="world" default="comp4034_training" doc="world name or path, used when map is empty"/>
  <arg name="map" default="" doc="map_server YAML to serve instead of a world"/>
  <arg name="resolution" default="0.05" doc="cell size (m) when rasterising a world"/>
  <node pkg="minitask5" type="map_publisher" name="map_publisher" output="screen" required="true">
    <param name="map" value="$(arg map)"/>
    <param name="world" value="$(arg world)" unless="$(eval bool(arg('map')))"/>
    <param name="resolution" value="$(arg resolution)"/>
  </node>
</launch>
