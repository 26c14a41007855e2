<?xml version="1.0"?>
<!--
  Franka Emika Panda with its hand, for goalbench (the panda-gym tasks).

  Kinematics and dynamics are the published ones, as pybullet_data's franka_panda/panda.urdf
  states them (the robot panda-gym loads): joint origins, axes, types, position limits, efforts
  and velocities; link masses, centres of mass and inertias (0.1 on the diagonal for every link,
  as there). Link and joint names and the link order are the same, so pybullet's link numbering
  holds: the end effector panda_grasptarget is link 11 there (12 here, counting the root).

  The geometry is our own: cylinders and boxes sized from the extents of the real
  links, no mesh. The finger pads are boxes whose inner faces meet at zero opening, as the real
  fingers do. See README.md.

  Extension read by goalbench::robots::load_urdf: pybullet's <contact> element on the fingers
  (lateral friction 1.0; spinning friction 0.001 as panda-gym sets it).
-->
<robot name="panda">
  <material name="white"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="panda_link0">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="2.9"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="-0.041 0 0.07"/>
      <geometry><box size="0.226 0.19 0.14"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.041 0 0.07"/>
      <geometry><box size="0.226 0.19 0.14"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="87" velocity="2.1750"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 -0.04 -0.05"/>
      <mass value="2.7"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0685"/>
      <geometry><cylinder radius="0.055" length="0.192"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0685"/>
      <geometry><cylinder radius="0.055" length="0.192"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.8326" upper="1.8326" effort="87" velocity="2.1750"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.04 0.06"/>
      <mass value="2.73"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0695 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.194"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.0695 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.194"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="87" velocity="2.1750"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.01 0.01 -0.05"/>
      <mass value="2.04"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.033"/>
      <geometry><cylinder radius="0.055" length="0.121"/></geometry>
      <material name="white"/>
    </visual>
    <visual>
      <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.11"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.033"/>
      <geometry><cylinder radius="0.055" length="0.121"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.11"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="0.0" effort="87" velocity="2.1750"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.03 0.03 0.02"/>
      <mass value="2.08"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="-0.0825 0.035 0" rpy="-1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.125"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="-0.0825 0.035 0" rpy="-1.57079632679 0 0"/>
      <geometry><cylinder radius="0.055" length="0.125"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="12" velocity="2.6100"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0.04 -0.12"/>
      <mass value="3"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0.02 -0.105"/>
      <geometry><cylinder radius="0.05" length="0.260"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0.02 -0.105"/>
      <geometry><cylinder radius="0.05" length="0.260"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0873" upper="3.8223" effort="12" velocity="2.6100"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.04 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.048" length="0.136"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.048" length="0.136"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="12" velocity="2.6100"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0 0 0.08"/>
      <mass value="0.2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0795"/>
      <geometry><cylinder radius="0.045" length="0.055"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0795"/>
      <geometry><cylinder radius="0.045" length="0.055"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>
  <link name="panda_link8">
    <inertial>
      <mass value="0.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>

  <joint name="panda_hand_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397"/>
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
  </joint>
  <link name="panda_hand">
    <inertial>
      <origin xyz="0 0 0.04"/>
      <mass value="0.81"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.002 0.02"/>
      <geometry><box size="0.064 0.204 0.092"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.002 0.02"/>
      <geometry><box size="0.064 0.204 0.092"/></geometry>
    </collision>
  </link>

  <link name="panda_leftfinger">
    <contact>
      <lateral_friction value="1.0"/>
      <spinning_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0.01 0.02"/>
      <mass value="0.1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0.012 0.0345"/>
      <geometry><box size="0.02 0.024 0.039"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.012 0.0345"/>
      <geometry><box size="0.02 0.024 0.039"/></geometry>
    </collision>
  </link>
  <link name="panda_rightfinger">
    <contact>
      <lateral_friction value="1.0"/>
      <spinning_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 -0.01 0.02"/>
      <mass value="0.1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.012 0.0345"/>
      <geometry><box size="0.02 0.024 0.039"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.012 0.0345"/>
      <geometry><box size="0.02 0.024 0.039"/></geometry>
    </collision>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>

  <link name="panda_grasptarget">
    <inertial>
      <mass value="0.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="panda_grasptarget_hand" type="fixed">
    <origin xyz="0 0 0.105" rpy="0 0 0"/>
    <parent link="panda_hand"/>
    <child link="panda_grasptarget"/>
  </joint>
</robot>
