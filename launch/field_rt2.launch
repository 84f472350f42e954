<launch>
  <!-- RT2's tractor computer (its own roscore): navigator on the real CAN bus to RT2's ECU, the
       GNSS/IMU input, the cooperation server (talks to RT1 over the radio link: safety, formation,
       turning cooperation), the tractor model. Bring-up: docs/deployment.md. RT2's nodes live in
       /rt2; the server in / (it publishes rt1/state, rt1/coop/command, rt2/coop/command, safety_status). -->
  <arg name="can_interface" default="can0" doc="SocketCAN interface to RT2's ECU (250 kbit/s, set up before launching)"/>
  <arg name="can_driver" default="socketcan" doc="socketcan | loopback (bench tests without the tractor)"/>
  <arg name="scenario" default="$(dirname)/../config/scenarios/adjacent_rectangle.yaml" doc="the job (the same file on both tractors)"/>
  <arg name="tractor_config" default="$(dirname)/../config/tractors/rt2.yaml" doc="RT2's config: the same file the scenario names for rt2"/>
  <arg name="datum" default="$(dirname)/../config/field/datum.yaml" doc="the field's geodetic datum and fix-quality limits"/>
  <arg name="link_config" default="$(dirname)/../config/field/link_rt2.yaml" doc="RT2's end of the radio link"/>
  <arg name="key_file" default="/etc/tractor_coop/pair.key" doc="pairing key (tractor_coop_keygen), the same on both tractors"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=1" doc="LCM multicast URL of the radio link"/>
  <arg name="pose_source" default="navsat" doc="navsat: NavSatFix + Imu through gnss_input; pose: a PoseStamped of base_link in map from elsewhere"/>
  <arg name="fix_topic" default="/gnss/fix" doc="sensor_msgs/NavSatFix of the receiver driver (pose_source navsat)"/>
  <arg name="imu_topic" default="/imu/data" doc="sensor_msgs/Imu with orientation (pose_source navsat)"/>
  <arg name="pose_topic" default="/gnss/pose" doc="geometry_msgs/PoseStamped of base_link in map (pose_source pose)"/>
  <arg name="respawn_navigator" default="true" doc="roslaunch restarts a navigator that dies"/>
  <arg name="journal_file" default="/var/lib/tractor_coop/rt2.journal" doc="durable progress journal: a respawned navigator resumes there ('' = none; delete it to start the job again)"/>

  <group ns="rt2">
    <param name="robot_description" command="/usr/bin/python3 $(find tractor_coop_viz)/scripts/make_urdf.py $(arg tractor_config)"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" required="true"/>

    <node name="navigator" pkg="tractor_coop_nav" type="navigator" output="screen"
          respawn="$(arg respawn_navigator)" respawn_delay="1.0">
      <param name="tractor_id" value="rt2"/>
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="can_driver" value="$(arg can_driver)"/>
      <param name="can_interface" value="$(arg can_interface)"/>
      <param name="journal_file" value="$(arg journal_file)"/>
      <remap if="$(eval pose_source == 'pose')" from="gnss/pose" to="$(arg pose_topic)"/>
    </node>

    <node if="$(eval pose_source == 'navsat')" name="gnss_input" pkg="tractor_coop_gnss" type="gnss_input"
          output="screen" required="true">
      <param name="datum_file" value="$(arg datum)"/>
      <param name="tractor_config" value="$(arg tractor_config)"/>
      <remap from="gnss/fix" to="$(arg fix_topic)"/>
      <remap from="imu/data" to="$(arg imu_topic)"/>
    </node>
  </group>

  <node name="tractor_coop_server" pkg="tractor_coop_server" type="tractor_coop_server" output="screen" required="true">
    <param name="scenario_file" value="$(arg scenario)"/>
    <param name="link_config" value="$(arg link_config)"/>
    <param name="key_file" value="$(arg key_file)"/>
    <param name="lcm_url" value="$(arg lcm_url)"/>
    <remap from="diagnostics" to="/diagnostics"/>
  </node>
</launch>
