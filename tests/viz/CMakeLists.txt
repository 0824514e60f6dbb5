# The viz library (viz/): one gtest binary, the files mirror viz/.
graspga_test_binary(viz_tests LABEL unit
  SOURCES viz_messages_test.cc viz_recording_test.cc
  LIBS graspga_viz graspga_hand_fitting)
