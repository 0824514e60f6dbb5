# graspga hand description (docs/hands.md): the URDF beside it, and what the URDF cannot say.
name: barrett3
urdf: barrett3.urdf
palm: palm
fingers:                 # the thumb opposes the others; each tip link's origin is its sphere centre
  - {name: thumb, tip: thumb_tip, radius: 0.01, thumb: true}
  - {name: f1, tip: f1_tip, radius: 0.01}
  - {name: f2, tip: f2_tip, radius: 0.01}
pre_grasp:
  opening: 0.5           # the pre-grasp lies this far from the grasp towards the open pose
  open_pose: {}          # joints not named: 0 (open flat), clamped into their limits
