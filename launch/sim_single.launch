<launch>
  <!-- The single-tractor baseline: RT1 alone (stub ECU, navigator, robot_state_publisher) on the
       lock-step sim clock, with the metrics recorder that ends the launch when the route is done.
       scripts/run runs it after sim_pair.launch; docs/main_job.md explains the clock. -->
  <arg name="scenario" default="$(dirname)/../config/scenarios/single.yaml"/>
  <arg name="out" default="/tmp/tractor_coop_run/single"/>   <!-- metrics.json, timeseries.csv, bag, logs -->
  <arg name="rate" default="0"/>         <!-- real-time factor cap; 0 = as fast as the nodes keep up -->
  <arg name="step" default="0.05"/>      <!-- s of sim time per clock tick -->
  <arg name="run_id" default="single"/>  <!-- unique per concurrent run: loopback CAN bus name -->
  <arg name="rviz" default="false"/>
  <arg name="record_bag" default="true"/>
  <arg name="progress_file" default="$(arg out)/progress.txt"/>
  <arg name="expected_total_time" default="0"/>
  <arg name="time_limit" default="7200"/>

  <arg name="prefix" default="$(dirname)/../scripts/lib/sim_node_prefix.sh"/>

  <param name="/use_sim_time" value="true"/>
  <!-- Copy of the scenario with absolute file references (written while this file is parsed). -->
  <param name="/sim/scenario_file"
         command="/usr/bin/python3 $(dirname)/../scripts/lib/sim_scenario.py $(arg scenario) $(arg out)/scenario.yaml"/>

  <node name="sim_clock" pkg="tractor_coop_sim" type="sim_clock" required="true"
        launch-prefix="$(arg prefix) wait-ready /sim_clock/startup_markers --">
    <param name="step" value="$(arg step)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="startup_timeout" value="60"/>
    <param name="silence_timeout" value="5"/>
    <!-- Read by the launch-prefix only: the last registration of each participant before its timer. -->
    <rosparam param="startup_markers">["pub /rt1/ground_truth/pose /rt1/ecu_stub", "sub /rt1/coop/command /rt1/navigator", "pub /metrics_recorder/progress /metrics_recorder"]</rosparam>
    <rosparam param="participants">[/rt1/ecu_stub, /rt1/navigator, /metrics_recorder]</rosparam>
  </node>

  <include file="$(dirname)/include/sim_tractor.launch">
    <arg name="id" value="rt1"/>
    <arg name="scenario" value="$(arg out)/scenario.yaml"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="candump_log" value="$(arg out)/candump_rt1.log"/>
  </include>

  <node name="metrics_recorder" pkg="tractor_coop_sim" type="metrics_recorder" required="true" output="screen">
    <param name="scenario_file" value="$(arg out)/scenario.yaml"/>
    <param name="out_dir" value="$(arg out)"/>
    <param name="progress_file" value="$(arg progress_file)"/>
    <param name="expected_total_time" value="$(arg expected_total_time)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="run_name" value="single"/>
    <param name="lockstep_inputs" value="true"/>  <!-- each sample waits for the state and pose of its time -->
  </node>

  <node if="$(arg record_bag)" name="rosbag_record" pkg="rosbag" type="record"
        args="--lz4 -O $(arg out)/run.bag /clock /tf /tf_static /rt1/state /rt1/gnss/pose /rt1/ground_truth/pose /rt1/plan"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(dirname)/../config/rviz/coop.rviz"/>
</launch>
