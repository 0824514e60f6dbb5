<?xml version="1.0"?>
<!-- A 3-finger, 8-joint hand after the Barrett BH8 hand, written by graspga from its published
     figures: a palm of 45 mm radius, finger bases 25 mm from its axis, links of 50, 70 and 58 mm,
     the distal link bent by 42 degrees. The Barrett hand couples its joints; this model leaves
     every joint free within its limits. The palm faces +z; lengths in metres, angles in radians.
     Collision geometry: a cylinder for the palm, boxes for links, a 10 mm sphere at each tip. -->
<robot name="barrett3">
  <link name="palm">
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="f1_spread" type="revolute">
    <parent link="palm"/>
    <child link="f1_base"/>
    <origin xyz="-0.025 0.025 0" rpy="0 0 3.14159265358979"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.14159" effort="1" velocity="1"/>
  </joint>
  <link name="f1_base">
    <collision>
      <origin xyz="0.025 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.05 0.025 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f1_proximal" type="revolute">
    <parent link="f1_base"/>
    <child link="f1_link_1"/>
    <origin xyz="0.05 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44" effort="1" velocity="1"/>
  </joint>
  <link name="f1_link_1">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f1_distal" type="revolute">
    <parent link="f1_link_1"/>
    <child link="f1_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 -0.733 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.84" effort="1" velocity="1"/>
  </joint>
  <link name="f1_link_2">
    <collision>
      <origin xyz="0.024 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f1_tip_joint" type="fixed">
    <parent link="f1_link_2"/>
    <child link="f1_tip"/>
    <origin xyz="0.048 0 0" rpy="0 0 0"/>
  </joint>
  <link name="f1_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="f2_spread" type="revolute">
    <parent link="palm"/>
    <child link="f2_base"/>
    <origin xyz="-0.025 -0.025 0" rpy="0 0 3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.14159" effort="1" velocity="1"/>
  </joint>
  <link name="f2_base">
    <collision>
      <origin xyz="0.025 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.05 0.025 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f2_proximal" type="revolute">
    <parent link="f2_base"/>
    <child link="f2_link_1"/>
    <origin xyz="0.05 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44" effort="1" velocity="1"/>
  </joint>
  <link name="f2_link_1">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f2_distal" type="revolute">
    <parent link="f2_link_1"/>
    <child link="f2_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 -0.733 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.84" effort="1" velocity="1"/>
  </joint>
  <link name="f2_link_2">
    <collision>
      <origin xyz="0.024 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="f2_tip_joint" type="fixed">
    <parent link="f2_link_2"/>
    <child link="f2_tip"/>
    <origin xyz="0.048 0 0" rpy="0 0 0"/>
  </joint>
  <link name="f2_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="thumb_mount" type="fixed">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_base">
    <collision>
      <origin xyz="0.025 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.05 0.025 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_proximal" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_link_1"/>
    <origin xyz="0.05 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.44" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_link_1">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_distal" type="revolute">
    <parent link="thumb_link_1"/>
    <child link="thumb_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 -0.733 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.84" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_link_2">
    <collision>
      <origin xyz="0.024 0 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_2"/>
    <child link="thumb_tip"/>
    <origin xyz="0.048 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
