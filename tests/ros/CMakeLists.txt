# The ROS 2 view of the wire (docs/ros2.md): rosidl's rules against idl/ (no DDS), and the
# server's viz topics read back with types made from ROS 2's own .msg files (idl/ros/upstream)
# by graspga-topic-capture, a reader that knows a type by its name only.
add_executable(graspga-topic-capture topic_capture.cc)
target_include_directories(graspga-topic-capture PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(graspga-topic-capture PRIVATE graspga_protocol)

add_test(NAME ros_interfaces_match_idl
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_interfaces_match_idl.py
          ${CMAKE_CURRENT_SOURCE_DIR}/test_ros_cdr.py
          ${CMAKE_CURRENT_SOURCE_DIR}/test_rviz_config.py)
set_tests_properties(ros_interfaces_match_idl PROPERTIES TIMEOUT 120 LABELS unit)

# Real graspga-server processes on domains 194-197.
add_test(NAME ros_viz_topics
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_viz_topics.py)
set_tests_properties(ros_viz_topics PROPERTIES TIMEOUT 300 LABELS dds
  ENVIRONMENT "GRASPGA_BUILD_DIR=${CMAKE_BINARY_DIR}")
