# The ROS 2 interface package of graspga; build it in a colcon workspace on a ROS 2 host.
# Its messages mirror idl/graspga.idl field by field (tests/ros/interfaces_match_idl.py).
cmake_minimum_required(VERSION 3.16)
project(graspga_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(unique_identifier_msgs REQUIRED)
find_package(action_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ObjectPoints.msg"
  "msg/ContactModel.msg"
  "msg/SearchParameters.msg"
  "msg/HandConfiguration.msg"
  "msg/Grasp.msg"
  "msg/GenerationStats.msg"
  "msg/HandConstraints.msg"
  "msg/ObjectFrame.msg"
  "action/PlanGrasps.action"
  DEPENDENCIES builtin_interfaces unique_identifier_msgs action_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
