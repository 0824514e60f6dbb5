# graspga hand description (docs/hands.md): the URDF beside it, and what the URDF cannot say.
name: allegro4
urdf: allegro4.urdf
palm: palm
fingers:                 # the thumb opposes the others; each tip link's origin is its sphere centre
  - {name: thumb, tip: thumb_tip, radius: 0.012, thumb: true}
  - {name: index, tip: index_tip, radius: 0.012}
  - {name: middle, tip: middle_tip, radius: 0.012}
  - {name: ring, tip: ring_tip, radius: 0.012}
pre_grasp:
  opening: 0.5           # the pre-grasp lies this far from the grasp towards the open pose
  open_pose: {thumb_joint_0: 0.263}   # joints not named: 0, clamped into their limits
