<launch>
  <!-- RT1's computer in simulation: the link client (RT1's state out over the authenticated LCM
       link, the server's commands in, and the link-loss stop on rt1/coop/command). Used by
       sim_pair.launch (one host) and sim_host_rt1.launch (RT1's own host). The pairing key is made
       on first use (sim_node_prefix.sh key) when the file does not exist. -->
  <arg name="key_file"/>
  <arg name="lcm_url"/>           <!-- ?ttl=0 on one host, ?ttl=1 between two hosts -->
  <arg name="prefix" default="$(dirname)/../../scripts/lib/sim_node_prefix.sh"/>
  <group ns="rt1">
    <node name="link_client" pkg="tractor_coop_link" type="link_client" required="true"
          launch-prefix="$(arg prefix) key $(arg key_file) --">
      <param name="self_id" value="rt1"/>
      <param name="peer_id" value="rt2"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="key_file" value="$(arg key_file)"/>
      <remap from="diagnostics" to="/diagnostics"/>  <!-- the link's status beside the others -->
    </node>
  </group>
</launch>
