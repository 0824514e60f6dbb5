# What users install: the C++ package (cmake --install, find_package(graspga)) and the Python
# wheel, each checked from outside the tree against a real graspga-server. Label "install".
add_test(NAME install_cpp_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME install_python_wheel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wheel_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install_cpp_consumer install_python_wheel PROPERTIES LABELS install TIMEOUT 600)
