<?xml version="1.0"?>
<!-- A small differential-drive robot carrying a UWB tag on a mast (uwb_tag) and a second tag mounted
     low behind the body (uwb_tag_rear), which the body shadows for anchors ahead of the robot.
     Frames follow REP-103: x forward, y left, z up. base_footprint lies on the floor. -->
<robot name="uwbsim_diff_drive">
  <material name="body_grey"><color rgba="0.35 0.37 0.42 1.0"/></material>
  <material name="wheel_black"><color rgba="0.08 0.08 0.08 1.0"/></material>
  <material name="mast_silver"><color rgba="0.75 0.75 0.78 1.0"/></material>
  <material name="tag_orange"><color rgba="1.0 0.55 0.0 1.0"/></material>

  <link name="base_footprint"/>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><box size="0.50 0.40 0.20"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><box size="0.50 0.40 0.20"/></geometry>
    </collision>
  </link>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>

  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0.10 0.23 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0.10 -0.23 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="caster">
    <visual>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.18 0 -0.01" rpy="0 0 0"/>
  </joint>

  <link name="mast">
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.50"/></geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.50"/></geometry>
    </collision>
  </link>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast"/>
    <origin xyz="0.10 0 0.20" rpy="0 0 0"/>
  </joint>

  <!-- Tag on top of the mast: 0.05 + 0.20 + 0.50 + 0.05 = 0.80 m above the floor. -->
  <link name="uwb_tag">
    <visual>
      <geometry><box size="0.06 0.04 0.02"/></geometry>
      <material name="tag_orange"/>
    </visual>
    <collision>
      <geometry><box size="0.06 0.04 0.02"/></geometry>
    </collision>
  </link>
  <joint name="uwb_tag_joint" type="fixed">
    <parent link="mast"/>
    <child link="uwb_tag"/>
    <origin xyz="0 0 0.55" rpy="0 0 0"/>
  </joint>

  <!-- A tag 5 cm behind the body at mid height (0.15 m above the floor): the body shadows it. -->
  <link name="uwb_tag_rear">
    <visual>
      <geometry><box size="0.02 0.06 0.04"/></geometry>
      <material name="tag_orange"/>
    </visual>
  </link>
  <joint name="uwb_tag_rear_joint" type="fixed">
    <parent link="base_link"/>
    <child link="uwb_tag_rear"/>
    <origin xyz="-0.30 0 0.10" rpy="0 0 0"/>
  </joint>
</robot>
