<launch>
  <!-- One simulated tractor computer with its own roscore, as in the field (RT1: stub ECU,
       navigator and the link client), on its own lock-step sim clock at a fixed real-time factor; the
       other tractor is reached over the authenticated LCM link only. Start sim_host_rt1.launch and
       sim_host_rt2.launch on two hosts (or network namespaces: test/two_host_job_test.sh) with the
       same scenario, rate, key file and LCM URL (?ttl=1 and a multicast route between hosts).
       docs/faults.md explains the clocks. -->
  <arg name="scenario" default="$(dirname)/../config/scenarios/test_short_pair.yaml"/>
  <arg name="out" default="/tmp/tractor_coop_run/host_rt1"/>  <!-- scenario copy, candump log -->
  <arg name="rate" default="1"/>        <!-- real-time factor; the same on both hosts (the link runs on wall time) -->
  <arg name="step" default="0.05"/>     <!-- s of sim time per clock tick -->
  <arg name="run_id" default="host"/>   <!-- unique per concurrent run: loopback CAN bus name -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=1"/>
  <arg name="key_file" default="$(arg out)/pair.key"/>  <!-- the same key on both hosts; made if missing -->

  <include file="$(dirname)/include/sim_host.launch">
    <arg name="id" value="rt1"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="step" value="$(arg step)"/>
    <arg name="run_id" value="$(arg run_id)"/>
  </include>
  <include file="$(dirname)/include/sim_link_client.launch">
    <arg name="key_file" value="$(arg key_file)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
  </include>
</launch>
