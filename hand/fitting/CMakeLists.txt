# graspga_hand_fitting: a hand fitted to a grasp's contacts: KDL kinematics, FCL collisions, a
# bounded Levenberg-Marquardt and the accept rule (docs/hands.md).
add_library(graspga_hand_fitting hand_kinematics.cc hand_collision.cc hand_fitting.cc
  grasp_hand_fit.cc)
target_link_libraries(graspga_hand_fitting PUBLIC graspga_hand_model graspga_request PRIVATE fcl)
set_target_properties(graspga_hand_fitting PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspga_export_library(graspga_hand_fitting hand_fitting)
