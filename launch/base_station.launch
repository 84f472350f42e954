<launch>
  <!-- Optional base station: rviz and the cooperation markers on a third machine (a laptop at the
       field edge), joined to RT2's roscore, which carries both tractors' states (the server
       republishes RT1's from the link) and the safety status. Start it from any machine with
       ROS_MASTER_URI=http://<rt2>:11311; the <machine> tag then runs the nodes on `base_address`
       over ssh (roslaunch's remote launch: key-based ssh as `base_user`, the repo built at the same
       path there, `env_loader` the catkin devel space's env.sh). base_address:=localhost (the
       default) runs them right here without ssh. docs/deployment.md, "Base station". -->
  <arg name="base_address" default="localhost" doc="host name or IP of the base station"/>
  <arg name="base_user" default="$(optenv USER root)" doc="ssh user on the base station"/>
  <arg name="env_loader" default="$(dirname)/../catkin_ws/devel/env.sh" doc="catkin env.sh on the base station"/>
  <arg name="scenario" default="$(dirname)/../config/scenarios/adjacent_rectangle.yaml" doc="the job the tractors run"/>
  <arg name="rviz" default="true" doc="false: markers only (e.g. for rostopic or a recording)"/>

  <machine name="base_station" address="$(arg base_address)" user="$(arg base_user)"
           env-loader="$(arg env_loader)" timeout="20.0"/>

  <node machine="base_station" name="coop_markers" pkg="tractor_coop_viz" type="coop_markers" required="true">
    <param name="scenario" value="$(arg scenario)"/>
  </node>
  <node if="$(arg rviz)" machine="base_station" name="rviz" pkg="rviz" type="rviz"
        args="-d $(dirname)/../config/rviz/coop.rviz"/>
</launch>
