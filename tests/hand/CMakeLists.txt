# One gtest binary per hand library; the folders mirror hand/.
graspga_test_binary(hand_model_tests LABEL unit
  SOURCES model/hand_model_test.cc
  LIBS graspga_hand_fitting)
graspga_test_binary(hand_fitting_tests LABEL unit
  SOURCES fitting/hand_fitting_test.cc fitting/hand_collision_test.cc
  LIBS graspga_hand_fitting fcl)

# The held-out check: graspga-offline's reported fingertips against kinematics from the URDF
# alone (numpy and ElementTree, no KDL).
add_test(NAME hand_urdf_forward_kinematics
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf_forward_kinematics.py)
set_tests_properties(hand_urdf_forward_kinematics PROPERTIES LABELS unit TIMEOUT 300
  ENVIRONMENT "GRASPGA_BUILD_DIR=${CMAKE_BINARY_DIR}")
