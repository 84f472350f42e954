cmake_minimum_required(VERSION 3.10)
project(tractor_coop_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

add_message_files(FILES
  TractorState.msg
  CoopCommand.msg
  EcuStatus.msg
  EmergencyStop.msg
  EmergencyStopResume.msg
  EmergencyStopState.msg
  SafetyStatus.msg
  SimAck.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
