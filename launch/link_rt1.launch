<launch>
  <!-- RT1's computer, link side: link_client sends RT1's state (rt1/state) to the cooperation
       server on RT2 over the authenticated LCM link and republishes the server's commands on
       rt1/coop/command; while the link is not healthy it commands RT1 to stop ("link lost").
       Topics and parameters: docs/link.md, "Nodes". Between two computers use ttl=1 and a
       multicast route on the radio interface (ip route add 224.0.0.0/4 dev <if>). -->
  <arg name="key_file" default="/etc/tractor_coop/pair.key"/>  <!-- tractor_coop_keygen, mode 0600 -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=1"/>
  <arg name="link_config" default="$(dirname)/../catkin_ws/src/tractor_coop_link/config/link.yaml"/>
  <group ns="rt1">
    <node name="link_client" pkg="tractor_coop_link" type="link_client" required="true" output="screen">
      <param name="link_config" value="$(arg link_config)"/>
      <param name="self_id" value="rt1"/>
      <param name="peer_id" value="rt2"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="key_file" value="$(arg key_file)"/>
    </node>
  </group>
</launch>
