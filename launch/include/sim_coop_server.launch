<launch>
  <!-- RT2's computer in simulation: the cooperation server. Its rt2/* and rt1/* names are remapped
       into RT2's namespace: RT1 is reached over the link only (/rt2/peer/state is RT1's state as
       received, /rt2/rt1_command the server's record of what it sent). Used by sim_pair.launch (one
       host) and sim_host_rt2.launch (RT2's own host). -->
  <arg name="scenario"/>          <!-- the run's scenario file (absolute) -->
  <arg name="key_file"/>
  <arg name="lcm_url"/>
  <arg name="prefix" default="$(dirname)/../../scripts/lib/sim_node_prefix.sh"/>
  <!-- true on one sim clock with both tractors (sim_pair.launch): each cycle waits for both states
       of the same cycle (docs/main_job.md); false on RT2's own host (RT1's stamps are another clock's) -->
  <arg name="lockstep_states" default="false"/>
  <group ns="rt2">
    <node name="tractor_coop_server" pkg="tractor_coop_server" type="tractor_coop_server" required="true"
          launch-prefix="$(arg prefix) key $(arg key_file) --">
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="self_id" value="rt2"/>
      <param name="peer_id" value="rt1"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="key_file" value="$(arg key_file)"/>
      <param name="lockstep_states" value="$(arg lockstep_states)"/>
      <remap from="rt2/state" to="state"/>
      <remap from="rt2/coop/command" to="coop/command"/>
      <remap from="rt1/state" to="peer/state"/>
      <remap from="rt1/coop/command" to="rt1_command"/>
      <remap from="diagnostics" to="/diagnostics"/>  <!-- the link's status beside the others -->
      <remap from="rt2/estop_state" to="estop_state"/>  <!-- e-stop relay with RT2's navigator -->
      <remap from="rt2/estop" to="estop"/>
      <remap from="rt2/estop_resume" to="estop_resume"/>
    </node>
  </group>
</launch>
