<launch>
  <!-- RT2's computer, link side: the cooperation server (default) or, with relay:=true, link_relay,
       which only relays RT1's state into this graph (rt2/rt1/state) and commands published on
       rt2/rt1/coop/command back to RT1, so the link can be tested without the server. Both command
       RT2 to stop (rt2/coop/command, "link lost") while the link is not healthy. Topics and
       parameters: docs/link.md ("Nodes") and docs/server.md. -->
  <arg name="key_file" default="/etc/tractor_coop/pair.key"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=1"/>
  <arg name="link_config" default="$(dirname)/../catkin_ws/src/tractor_coop_link/config/link.yaml"/>
  <arg name="scenario" default="$(dirname)/../config/scenarios/adjacent_rectangle.yaml"/>
  <arg name="relay" default="false"/>
  <group ns="rt2">
    <node if="$(arg relay)" name="link_relay" pkg="tractor_coop_link" type="link_relay" required="true" output="screen">
      <param name="link_config" value="$(arg link_config)"/>
      <param name="self_id" value="rt2"/>
      <param name="peer_id" value="rt1"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="key_file" value="$(arg key_file)"/>
    </node>
    <node unless="$(arg relay)" name="tractor_coop_server" pkg="tractor_coop_server" type="tractor_coop_server"
          required="true" output="screen">
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="link_config" value="$(arg link_config)"/>
      <param name="self_id" value="rt2"/>
      <param name="peer_id" value="rt1"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="key_file" value="$(arg key_file)"/>
      <!-- RT2's own topics live in this namespace; RT1 is reached over the link only. -->
      <remap from="rt2/state" to="state"/>
      <remap from="rt2/coop/command" to="coop/command"/>
      <remap from="rt1/state" to="peer/state"/>
      <remap from="rt1/coop/command" to="rt1_command"/>
    </node>
  </group>
</launch>
