<launch>
  <!-- One simulated tractor computer, in its namespace (rt1 or rt2): the stub ECU (vehicle plant,
       GNSS/IMU) on its own loopback CAN bus, the navigator on that bus, and robot_state_publisher for
       the fixed frames. ECU and navigator read the same job (scenario file): the ECU takes its
       tractor config, planned start pose and GNSS seed from it (rt2: sim.seed + 1, as the batch
       simulator). Every node runs on sim time; ECU and navigator are lock-step
       participants of the sim clock (see docs/main_job.md).
       gnss_receiver:=true routes the pose as in the field: the ECU's measured pose -> gnss_sim
       (NavSatFix + Imu around the datum, with fault inputs) -> gnss_input -> the navigator's
       gnss/pose; both are then lock-step participants too (the including file lists them), each
       acknowledging a GNSS epoch after publishing it (off for the main job).
       navigator_respawn:=true lets roslaunch restart a killed navigator (then it is not required),
       which resumes from journal_file when one is given (fault tests, docs/faults.md). -->
  <arg name="id"/>                <!-- rt1 | rt2 -->
  <arg name="scenario"/>          <!-- the run's scenario file (absolute) -->
  <arg name="run_id"/>            <!-- makes the loopback CAN bus name unique per run -->
  <arg name="candump_log" default=""/>
  <arg name="tractor_config" default="$(dirname)/../../config/tractors/$(arg id).yaml"/>
  <arg name="ecu_cycle" default="0.05"/>  <!-- s, ECU and plant step (the batch simulator's dt) -->
  <arg name="bus_directory" default="/tmp/tractor_coop_can"/>
  <arg name="gnss_receiver" default="false"/>  <!-- true: the pose through NavSatFix/Imu and gnss_input -->
  <arg name="datum_file" default="$(dirname)/../../config/field/datum.yaml"/>
  <arg name="navigator_respawn" default="false"/>
  <!-- s wall before the restart; longer than sim_clock's silence_timeout lets sim time run without it -->
  <arg name="navigator_respawn_delay" default="1.0"/>
  <arg name="journal_file" default=""/>     <!-- navigator's ~journal_file; "" = none -->
  <!-- true on one sim clock with the server (sim_pair.launch): each navigator cycle waits for the
       server's command of the cycle before (docs/main_job.md); false between two hosts (two clocks) -->
  <arg name="lockstep_command" default="false"/>

  <group ns="$(arg id)">
    <node name="ecu_stub" pkg="tractor_coop_can" type="ecu_stub" required="true" output="screen">
      <param name="driver" value="loopback"/>
      <param name="bus" value="$(arg id)_$(arg run_id)"/>
      <param name="bus_directory" value="$(arg bus_directory)"/>
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="tractor_id" value="$(arg id)"/>
      <param name="cycle_period" value="$(arg ecu_cycle)"/>
      <param name="candump_log" value="$(arg candump_log)"/>
      <remap if="$(arg gnss_receiver)" from="gnss/pose" to="gnss/measured_pose"/>
    </node>
    <group if="$(arg gnss_receiver)">
      <node name="gnss_sim" pkg="tractor_coop_gnss" type="gnss_sim" required="true" output="screen">
        <param name="datum_file" value="$(arg datum_file)"/>
        <param name="tractor_config" value="$(arg tractor_config)"/>
      </node>
      <node name="gnss_input" pkg="tractor_coop_gnss" type="gnss_input" required="true" output="screen">
        <param name="datum_file" value="$(arg datum_file)"/>
        <param name="tractor_config" value="$(arg tractor_config)"/>
      </node>
    </group>
    <node name="navigator" pkg="tractor_coop_nav" type="navigator" required="$(eval not navigator_respawn)"
          respawn="$(arg navigator_respawn)" respawn_delay="$(arg navigator_respawn_delay)" output="screen">
      <param name="tractor_id" value="$(arg id)"/>
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="can_driver" value="loopback"/>
      <param name="can_interface" value="$(arg id)_$(arg run_id)"/>
      <param name="lockstep_pose" value="true"/>  <!-- each cycle waits for the pose of its GNSS epoch -->
      <param name="lockstep_command" value="$(arg lockstep_command)"/>
      <param if="$(eval journal_file != '')" name="journal_file" value="$(arg journal_file)"/>
    </node>
    <param name="robot_description" command="/usr/bin/python3 $(find tractor_coop_viz)/scripts/make_urdf.py $(arg tractor_config)"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  </group>
</launch>
