<launch>
  <!-- The paper's two-tractor field job with every real node, on one host and one roscore but each
       tractor in its namespace as if on its own computer: per tractor the stub ECU on its loopback
       CAN bus, the navigator and robot_state_publisher (include/sim_tractor.launch); on RT1 the link
       client, on RT2 the cooperation server, talking over the authenticated LCM link only. The
       lock-step sim clock never runs ahead of the ECUs, navigators, server and recorder; the metrics
       recorder ends the launch when both routes are done (or fails it on the time limit / a stall).
       scripts/run uses this; docs/main_job.md explains arguments and mechanism. -->
  <arg name="scenario" default="$(dirname)/../config/scenarios/adjacent_rectangle.yaml"/>
  <arg name="safety_model" default=""/>  <!-- circle | rectangle; "" = the scenario's -->
  <arg name="pass_order" default=""/>    <!-- adjacent | skipN; "" = the scenario's -->
  <arg name="spacing" default=""/>       <!-- m, formation set spacing; "" = the scenario's -->
  <arg name="out" default="/tmp/tractor_coop_run/pair"/>  <!-- metrics, time series, bag, CAN and LCM logs -->
  <arg name="rate" default="0"/>         <!-- real-time factor cap; 0 = as fast as the nodes keep up -->
  <arg name="step" default="0.05"/>      <!-- s of sim time per clock tick -->
  <arg name="run_id" default="pair"/>    <!-- unique per concurrent run: CAN bus names -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>  <!-- unique port per concurrent run -->
  <arg name="key_file" default="$(arg out)/pair.key"/>  <!-- made on first use when missing -->
  <arg name="rviz" default="false"/>     <!-- false = headless -->
  <!-- true: coop_snapshot renders config/rviz/coop.rviz offscreen (Xvfb + Mesa) into $(arg out)/snapshots:
       by default one picture per headland turn of RT1 (mid-turn, T_F 5); not a lock-step participant
       (it renders from its buffer of tf, states and markers, so the clock is never held). docs/visualization.md -->
  <arg name="snapshots" default="false"/>
  <arg name="snapshot_args" default="--on-turn --turn-tractors rt1"/>
  <arg name="snapshot_dir" default="$(arg out)/snapshots"/>
  <arg name="record_bag" default="true"/>
  <arg name="record_lcm" default="true"/>
  <arg name="progress_file" default="$(arg out)/progress.txt"/>
  <arg name="expected_total_time" default="0"/>
  <arg name="time_limit" default="7200"/>
  <arg name="recorder_required" default="true"/>  <!-- false in rostests: the test node ends the run -->
  <arg name="prefix" default="$(dirname)/../scripts/lib/sim_node_prefix.sh"/>
  <!-- Fault tests (docs/faults.md): the pose through a simulated receiver and gnss_input, navigators
       respawned by roslaunch, progress journals <journal_dir>/rtN.journal ("" = none). -->
  <arg name="gnss_receiver" default="false"/>
  <arg name="navigator_respawn" default="false"/>
  <arg name="navigator_respawn_delay" default="1.0"/>  <!-- s wall -->
  <arg name="journal_dir" default=""/>

  <param name="/use_sim_time" value="true"/>
  <!-- The run's scenario: the file with the overrides above (written while this file is parsed). -->
  <param name="/sim/scenario_file"
         command="/usr/bin/python3 $(dirname)/../scripts/lib/sim_scenario.py $(arg scenario) $(arg out)/scenario.yaml --safety-model '$(arg safety_model)' --pass-order '$(arg pass_order)' --spacing '$(arg spacing)'"/>

  <node name="sim_clock" pkg="tractor_coop_sim" type="sim_clock" required="true"
        launch-prefix="$(arg prefix) wait-ready /sim_clock/startup_markers --">
    <param name="step" value="$(arg step)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="startup_timeout" value="60"/>
    <param name="silence_timeout" value="5"/>
    <!-- Read by the launch-prefix only: the last registration of each participant before its timer. -->
    <rosparam param="startup_markers">["pub /rt1/ground_truth/pose /rt1/ecu_stub", "sub /rt1/coop/command /rt1/navigator", "pub /rt2/ground_truth/pose /rt2/ecu_stub", "sub /rt2/coop/command /rt2/navigator", "sub /rt2/state /rt2/tractor_coop_server", "pub /metrics_recorder/progress /metrics_recorder"]</rosparam>
    <!-- gnss_receiver: each receiver chain too (gnss_sim, gnss_input acknowledge per GNSS epoch, after
         publishing it, so a navigator's next cycle has the pose of the epoch before it; docs/faults.md).
         They need no startup marker: they react to latched messages, not to a timer. -->
    <rosparam param="participants" subst_value="true">$(eval '[/rt1/ecu_stub, /rt1/navigator, /rt2/ecu_stub, /rt2/navigator, /rt2/tractor_coop_server, /metrics_recorder' + (', /rt1/gnss_sim, /rt1/gnss_input, /rt2/gnss_sim, /rt2/gnss_input' if gnss_receiver else '') + ']')</rosparam>
  </node>

  <include file="$(dirname)/include/sim_tractor.launch">
    <arg name="id" value="rt1"/>
    <arg name="scenario" value="$(arg out)/scenario.yaml"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="candump_log" value="$(arg out)/candump_rt1.log"/>
    <arg name="gnss_receiver" value="$(arg gnss_receiver)"/>
    <arg name="navigator_respawn" value="$(arg navigator_respawn)"/>
    <arg name="navigator_respawn_delay" value="$(arg navigator_respawn_delay)"/>
    <arg name="journal_file" value="$(eval arg('journal_dir') + '/rt1.journal' if arg('journal_dir') else '')"/>
    <arg name="lockstep_command" value="true"/>
  </include>
  <include file="$(dirname)/include/sim_tractor.launch">
    <arg name="id" value="rt2"/>
    <arg name="scenario" value="$(arg out)/scenario.yaml"/>
    <arg name="run_id" value="$(arg run_id)"/>
    <arg name="candump_log" value="$(arg out)/candump_rt2.log"/>
    <arg name="gnss_receiver" value="$(arg gnss_receiver)"/>
    <arg name="navigator_respawn" value="$(arg navigator_respawn)"/>
    <arg name="navigator_respawn_delay" value="$(arg navigator_respawn_delay)"/>
    <arg name="journal_file" value="$(eval arg('journal_dir') + '/rt2.journal' if arg('journal_dir') else '')"/>
    <arg name="lockstep_command" value="true"/>
  </include>

  <!-- RT1's computer: the link client (RT1 state out, the server's commands in). -->
  <include file="$(dirname)/include/sim_link_client.launch">
    <arg name="key_file" value="$(arg key_file)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="prefix" value="$(arg prefix)"/>
  </include>
  <!-- RT2's computer: the cooperation server, reaching RT1 over the link only. -->
  <include file="$(dirname)/include/sim_coop_server.launch">
    <arg name="scenario" value="$(arg out)/scenario.yaml"/>
    <arg name="key_file" value="$(arg key_file)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="prefix" value="$(arg prefix)"/>
    <arg name="lockstep_states" value="true"/>
  </include>

  <!-- The observer (not part of either tractor): metrics, markers, bag, LCM log. -->
  <node name="metrics_recorder" pkg="tractor_coop_sim" type="metrics_recorder" required="$(arg recorder_required)" output="screen">
    <param name="scenario_file" value="$(arg out)/scenario.yaml"/>
    <param name="out_dir" value="$(arg out)"/>
    <param name="progress_file" value="$(arg progress_file)"/>
    <param name="expected_total_time" value="$(arg expected_total_time)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="run_name" value="pair"/>
    <param name="wait_for_link" value="true"/>
    <param name="lockstep_inputs" value="true"/>  <!-- each sample waits for the states, poses, status of its time -->
    <remap from="safety_status" to="rt2/safety_status"/>
  </node>
  <node name="coop_markers" pkg="tractor_coop_viz" type="coop_markers">
    <param name="scenario" value="$(arg out)/scenario.yaml"/>
    <remap from="safety_status" to="rt2/safety_status"/>
  </node>
  <node if="$(arg record_bag)" name="rosbag_record" pkg="rosbag" type="record"
        args="--lz4 -O $(arg out)/run.bag /clock /tf /tf_static /rt1/state /rt2/state /rt1/coop/command /rt2/coop/command /rt2/rt1_command /rt2/safety_status /rt1/ground_truth/pose /rt2/ground_truth/pose /markers /rt1/planned_path /rt2/planned_path"/>
  <!-- link_recorder on the link's URL into an LCM log (the prefix runs it in place of the named helper
       executable; it receives through the link's hardened parser, never liblcm's). -->
  <node if="$(arg record_lcm)" name="lcm_logger" pkg="tractor_coop_sim" type="tractor_coop_job"
        launch-prefix="$(arg prefix) lcm-log $(arg lcm_url) $(arg out)/link.lcmlog --"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(dirname)/../config/rviz/coop.rviz"/>
  <node if="$(arg snapshots)" name="coop_snapshot" pkg="tractor_coop_viz" type="coop_snapshot"
        launch-prefix="xvfb-run -a -s '-screen 0 1280x1024x24'"
        args="--config $(dirname)/../config/rviz/coop.rviz --out-dir $(arg snapshot_dir) --timeout $(arg time_limit) $(arg snapshot_args)">
    <env name="LIBGL_ALWAYS_SOFTWARE" value="1"/>
    <remap from="safety_status" to="rt2/safety_status"/>
  </node>
</launch>
