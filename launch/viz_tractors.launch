<launch>
  <!-- Both tractor models: robot_description generated from the tractor configs (the same files the
       safety model reads) and one robot_state_publisher each. Frames come prefixed from the URDF
       (rt1/base_link, rt1/implement, ...); map -> rtN/base_link is the navigator's (or the demo's). -->
  <arg name="rt1_config" default="$(dirname)/../config/tractors/rt1.yaml"/>
  <arg name="rt2_config" default="$(dirname)/../config/tractors/rt2.yaml"/>
  <group ns="rt1">
    <param name="robot_description" command="/usr/bin/python3 $(dirname)/../scripts/lib/make_urdf.py $(arg rt1_config)"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" required="true"/>
  </group>
  <group ns="rt2">
    <param name="robot_description" command="/usr/bin/python3 $(dirname)/../scripts/lib/make_urdf.py $(arg rt2_config)"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" required="true"/>
  </group>
</launch>
