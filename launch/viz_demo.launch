<launch>
  <!-- Visualisation demo. NOT the simulation: viz_demo_publisher plays the planned routes back
       kinematically (no plant, control or cooperation) and publishes rtN/state, tf map -> rtN/base_link
       and safety_status as the real nodes will. coop_markers draws plan, zones and status from them.
       rviz:=true opens rviz with config/rviz/coop.rviz (needs a display; scripts/snapshot renders offscreen). -->
  <arg name="scenario" default="$(dirname)/../config/scenarios/adjacent_rectangle.yaml"/>
  <arg name="time_scale" default="1.0"/>
  <arg name="hold_time" default="-1.0"/>
  <!-- hold_turn:=k freezes the scene hold_fraction of the way through RT1's k-th headland turn -->
  <arg name="hold_turn" default="0"/>
  <arg name="hold_fraction" default="0.5"/>
  <arg name="rviz" default="false"/>
  <include file="$(dirname)/viz_tractors.launch"/>
  <node name="viz_demo_publisher" pkg="tractor_coop_viz" type="viz_demo_publisher" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="hold_time" value="$(arg hold_time)"/>
    <param name="hold_turn" value="$(arg hold_turn)"/>
    <param name="hold_fraction" value="$(arg hold_fraction)"/>
  </node>
  <node name="coop_markers" pkg="tractor_coop_viz" type="coop_markers" required="true">
    <param name="scenario" value="$(arg scenario)"/>
  </node>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(dirname)/../config/rviz/coop.rviz"/>
</launch>
