# The hand and the scene (docs/search.md, "Hand and scene constraints"). Lengths in the
# object's unit. ROS 2's zero defaults are taken as sent: set fingers (3, 4 or 5).
# Contacts per grasp: 3, 4 or 5.
int32 fingers
# Largest distance between two contacts; 0: no limit.
float64 max_span
# Smallest distance between two contacts; 0: no limit.
float64 min_separation
# 4 per halfspace: nx ny nz d (excludes the points p with n . p > d).
float64[] exclude_halfspace
# 6 per box: x0 y0 z0 x1 y1 z1.
float64[] exclude_box
# Empty, or dx dy dz deg: contacts only where the inward normal is within deg of (dx, dy, dz).
float64[<=4] approach
# A bundled hand fitted to the best grasps (docs/hands.md); empty: none.
string hand_model
# Best grasps the hand is tried on; 0: 300.
int32 hand_candidates
