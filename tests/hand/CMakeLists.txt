# One gtest binary per hand library; the folders mirror hand/.
graspga_test_binary(hand_model_tests LABEL unit
  SOURCES model/hand_model_test.cc
  LIBS graspga_hand_fitting)
graspga_test_binary(hand_fitting_tests LABEL unit
  SOURCES fitting/hand_fitting_test.cc fitting/hand_collision_test.cc
  LIBS graspga_hand_fitting fcl)
