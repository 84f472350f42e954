<launch>
  <!-- The part every simulated tractor computer with its own roscore runs (sim_host_rt1.launch,
       sim_host_rt2.launch): its own lock-step sim clock, free-running at a fixed real-time factor
       (`rate`) within the lock step of this host's ECU and navigator, and the tractor itself
       (include/sim_tractor.launch). Two such hosts share no clock: they meet only over the LCM link,
       which runs on the steady (wall) clock, so both clocks must run at the same rate (docs/faults.md). -->
  <arg name="id"/>                <!-- rt1 | rt2 -->
  <arg name="scenario"/>          <!-- the job (any path; copied with absolute references to out) -->
  <arg name="out"/>               <!-- this host's output folder: scenario.yaml, candump log -->
  <arg name="rate"/>              <!-- real-time factor; > 0: both hosts must use the same -->
  <arg name="step" default="0.05"/>
  <arg name="run_id"/>            <!-- unique per concurrent run: loopback CAN bus name -->
  <arg name="prefix" default="$(dirname)/../../scripts/lib/sim_node_prefix.sh"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/sim/scenario_file"
         command="/usr/bin/python3 $(dirname)/../../scripts/lib/sim_scenario.py $(arg scenario) $(arg out)/scenario.yaml"/>

  <node name="sim_clock" pkg="tractor_coop_sim" type="sim_clock" required="true"
        launch-prefix="$(arg prefix) wait-ready /sim_clock/startup_markers --">
    <param name="step" value="$(arg step)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="startup_timeout" value="60"/>
    <param name="silence_timeout" value="5"/>
    <!-- Read by the launch-prefix only: the last registration of each participant before its timer. -->
    <rosparam param="startup_markers" subst_value="true">["pub /$(arg id)/ground_truth/pose /$(arg id)/ecu_stub", "sub /$(arg id)/coop/command /$(arg id)/navigator"]</rosparam>
    <!-- ECU and navigator only: RT2's server creates its timer after the first tick and there is no
         recorder on the host to admit it (docs/main_job.md); at a capped rate it keeps up unpaced. -->
    <rosparam param="participants" subst_value="true">[/$(arg id)/ecu_stub, /$(arg id)/navigator]</rosparam>
  </node>

  <include file="$(dirname)/sim_tractor.launch">
    <arg name="id" value="$(arg id)"/>
    <arg name="scenario" value="$(arg out)/scenario.yaml"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="candump_log" value="$(arg out)/candump_$(arg id).log"/>
  </include>
</launch>
