# A robot hand at a grasp (docs/hands.md), in the object's frame and unit; angles in radians.
# Empty: no hand was asked for.
string hand
# The palm link's frame.
geometry_msgs/Pose palm
string[] joint_names
# At the grasp, in joint_names' order.
float64[] joint_positions
# The hand opened before closing.
float64[] pre_grasp_positions
# The finger at each contact.
string[<=5] fingers
# D x (x y z): each fingertip sphere's centre.
float64[<=15] tip_centres
# Each tip centre's distance to its target.
float64[<=5] tip_distances
# Least distance of a link to the object's points.
float64 clearance
