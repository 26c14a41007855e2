<?xml version="1.0"?>
<!--
  Fetch mobile manipulator, fixed base, for goalbench.

  Kinematics (link offsets, joint axes and ranges), joint damping and armature and the inertials
  are those of Gymnasium-Robotics' fetch/robot.xml (MuJoCo, see README.md). The geometry is our
  own: boxes and cylinders that cover where each real link is, except the two finger boxes, which
  are exactly the reference's (grasping depends on them).

  Differences from the reference:
  - No base slide joints: the base is fixed and the task places it in the world.
  - No camera, estop or laser frames (massless or nearly so, and nothing refers to them).
  - head_tilt_joint: the reference sets ref="0.06", so its model pose is at qpos 0.06. Here q = 0
    is that pose, and the range -0.76..1.45 (reference qpos) becomes -0.82..1.39.
  - forearm_roll_joint: the reference's joint spring (stiffness 10) is not carried.
  - Joint <limit> effort and velocity are required by URDF; the reference has neither and goalbench
    ignores them, so they are placeholders.
  - `grip` is the reference's site robot0:grip, as a massless link.

  Extensions, read by goalbench::robots::load_urdf and ignored by other URDF tools:
  - <goalbench armature="A"/> inside a <joint>: rotor inertia added in joint space (kg m^2 for
    revolute, kg for prismatic joints), MuJoCo's joint armature.
  - <contact> inside a <link> (pybullet's element): lateral_friction, spinning_friction,
    rolling_friction and restitution of that link's collision shapes; used on the fingers, which
    carry the reference's friction="1 0.05 0.01". Other links keep MuJoCo's default 1 0.005 0.0001.
-->
<robot name="fetch">
  <material name="white"><color rgba="1 1 1 1"/></material>
  <material name="grey"><color rgba="0.356 0.361 0.376 1"/></material>
  <material name="blue"><color rgba="0.086 0.506 0.767 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.0036 0 0.0014" rpy="-0.0281556 0.0079888 1.4129527"/>
      <mass value="70.1294"/>
      <inertia ixx="1.2869" ixy="0" ixz="0" iyy="1.2236" iyz="0" izz="0.9868"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1845"/>
      <geometry><cylinder radius="0.28" length="0.349"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1845"/>
      <geometry><cylinder radius="0.28" length="0.349"/></geometry>
    </collision>
  </link>

  <joint name="torso_lift_joint" type="prismatic">
    <origin xyz="-0.0869 0 0.3774"/>
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0386" upper="0.3861" effort="1000" velocity="1"/>
    <dynamics damping="1e7"/>
    <goalbench armature="1"/>
  </joint>
  <link name="torso_lift_link">
    <inertial>
      <origin xyz="-0.0013 -0.0009 0.2935" rpy="0.0000441 0.0672209 0.0370232"/>
      <mass value="10.7796"/>
      <inertia ixx="0.3365" ixy="0" ixz="0" iyy="0.3354" iyz="0" izz="0.0943"/>
    </inertial>
    <!-- The column, and the mount the shoulder sits on. -->
    <visual>
      <origin xyz="-0.107 0 0.3158"/>
      <geometry><box size="0.156 0.3 0.5745"/></geometry>
      <material name="white"/>
    </visual>
    <visual>
      <origin xyz="0.0705 0 0.275"/>
      <geometry><box size="0.199 0.14 0.05"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.107 0 0.3158"/>
      <geometry><box size="0.156 0.3 0.5745"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0705 0 0.275"/>
      <geometry><box size="0.199 0.14 0.05"/></geometry>
    </collision>
  </link>

  <joint name="head_pan_joint" type="revolute">
    <origin xyz="0.0531 0 0.603"/>
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="1000" velocity="10"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="head_pan_link">
    <inertial>
      <origin xyz="0.0321 0.0161 0.039" rpy="1.6086846 -1.44611 0.0218373"/>
      <mass value="2.2556"/>
      <inertia ixx="0.0185" ixy="0" ixz="0" iyy="0.0128" iyz="0" izz="0.0095"/>
    </inertial>
    <visual>
      <origin xyz="0.036 0 0.055"/>
      <geometry><box size="0.322 0.286 0.116"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.036 0 0.055"/>
      <geometry><box size="0.322 0.286 0.116"/></geometry>
    </collision>
  </link>

  <joint name="head_tilt_joint" type="revolute">
    <origin xyz="0.1425 0 0.058"/>
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.82" upper="1.39" effort="1000" velocity="10"/>
    <dynamics damping="1000"/>
    <goalbench armature="1"/>
  </joint>
  <link name="head_tilt_link">
    <inertial>
      <origin xyz="0.0081 0.0025 0.0113" rpy="1.6010115 -0.7878203 -0.0203705"/>
      <mass value="0.9087"/>
      <inertia ixx="0.0063" ixy="0" ixz="0" iyy="0.0059" iyz="0" izz="0.0014"/>
    </inertial>
    <visual>
      <geometry><box size="0.11 0.21 0.11"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <geometry><box size="0.11 0.21 0.11"/></geometry>
    </collision>
  </link>

  <!-- The arm. Each link: a cylinder along its length (x), and for the flex joints a knuckle
       cylinder along the joint axis (y). -->
  <joint name="shoulder_pan_joint" type="revolute">
    <origin xyz="0.1195 0 0.3486"/>
    <parent link="torso_lift_link"/>
    <child link="shoulder_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6056" upper="1.6056" effort="1000" velocity="10"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="shoulder_pan_link">
    <inertial>
      <origin xyz="0.0927 -0.0056 0.0564" rpy="-2.0572785 -1.1019003 -1.1131038"/>
      <mass value="2.5587"/>
      <inertia ixx="0.009" ixy="0" ixz="0" iyy="0.0086" iyz="0" izz="0.0041"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03625"/>
      <geometry><cylinder radius="0.052" length="0.1685"/></geometry>
      <material name="white"/>
    </visual>
    <visual>
      <origin xyz="0.08875 0 0.06"/>
      <geometry><box size="0.1775 0.104 0.12"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03625"/>
      <geometry><cylinder radius="0.052" length="0.1685"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.08875 0 0.06"/>
      <geometry><box size="0.1775 0.104 0.12"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <origin xyz="0.117 0 0.06"/>
    <parent link="shoulder_pan_link"/>
    <child link="shoulder_lift_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.221" upper="1.518" effort="1000" velocity="10"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="shoulder_lift_link">
    <inertial>
      <origin xyz="0.1432 0.0072 -0.0001" rpy="1.5707963 0 1.8049203"/>
      <mass value="2.6615"/>
      <inertia ixx="0.0116" ixy="0" ixz="0" iyy="0.0112" iyz="0" izz="0.0023"/>
    </inertial>
    <visual>
      <origin xyz="0 0.00925 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1225"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.086 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.172"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.00925 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1225"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.086 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.172"/></geometry>
    </collision>
  </link>

  <joint name="upperarm_roll_joint" type="continuous">
    <origin xyz="0.219 0 0"/>
    <parent link="shoulder_lift_link"/>
    <child link="upperarm_roll_link"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="upperarm_roll_link">
    <inertial>
      <origin xyz="0.1165 0.0014 0" rpy="-3.103125 -1.5707963 0"/>
      <mass value="2.3311"/>
      <inertia ixx="0.0047" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.0019"/>
    </inertial>
    <visual>
      <origin xyz="0.0685 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.233"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.0685 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.233"/></geometry>
    </collision>
  </link>

  <joint name="elbow_flex_joint" type="revolute">
    <origin xyz="0.133 0 0"/>
    <parent link="upperarm_roll_link"/>
    <child link="elbow_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.251" upper="2.251" effort="1000" velocity="10"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="elbow_flex_link">
    <inertial>
      <origin xyz="0.1279 0.0073 0" rpy="1.5707963 0 1.8228551"/>
      <mass value="2.1299"/>
      <inertia ixx="0.0086" ixy="0" ixz="0" iyy="0.0084" iyz="0" izz="0.002"/>
    </inertial>
    <visual>
      <origin xyz="0 0.00925 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.052" length="0.1225"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.083 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.166"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.00925 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.052" length="0.1225"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.083 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.166"/></geometry>
    </collision>
  </link>

  <joint name="forearm_roll_joint" type="continuous">
    <origin xyz="0.197 0 0"/>
    <parent link="elbow_flex_link"/>
    <child link="forearm_roll_link"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="3.5247"/>
    <goalbench armature="2.7538"/>
  </joint>
  <link name="forearm_roll_link">
    <inertial>
      <origin xyz="0.1097 -0.0266 0" rpy="-2.9390189 -1.5707963 0"/>
      <mass value="1.6563"/>
      <inertia ixx="0.0035" ixy="0" ixz="0" iyy="0.0031" iyz="0" izz="0.0015"/>
    </inertial>
    <visual>
      <origin xyz="0.07225 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.2085"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.07225 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.2085"/></geometry>
    </collision>
  </link>

  <joint name="wrist_flex_joint" type="revolute">
    <origin xyz="0.1245 0 0"/>
    <parent link="forearm_roll_link"/>
    <child link="wrist_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.16" upper="2.16" effort="1000" velocity="10"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="wrist_flex_link">
    <inertial>
      <origin xyz="0.0882 0.0009 -0.0001" rpy="1.5707963 0 1.6123986"/>
      <mass value="1.725"/>
      <inertia ixx="0.0042" ixy="0" ixz="0" iyy="0.0042" iyz="0" izz="0.0018"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0065 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.052" length="0.121"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin xyz="0.05825 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.1165"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.0065 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.052" length="0.121"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05825 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.1165"/></geometry>
    </collision>
  </link>

  <joint name="wrist_roll_joint" type="continuous">
    <origin xyz="0.1385 0 0"/>
    <parent link="wrist_flex_link"/>
    <child link="wrist_roll_link"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="50"/>
    <goalbench armature="1"/>
  </joint>
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0.0095 0.0004 -0.0002"/>
      <mass value="0.1354"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="-0.00175 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.0425"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.00175 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.052" length="0.0425"/></geometry>
    </collision>
  </link>

  <joint name="gripper_joint" type="fixed">
    <origin xyz="0.1664 0 0"/>
    <parent link="wrist_roll_link"/>
    <child link="gripper_link"/>
  </joint>
  <link name="gripper_link">
    <inertial>
      <origin xyz="-0.09 -0.0001 -0.0017" rpy="-3.1415927 -1.5707963 0"/>
      <mass value="1.5175"/>
      <inertia ixx="0.0024" ixy="0" ixz="0" iyy="0.0019" iyz="0" izz="0.0013"/>
    </inertial>
    <!-- The palm, stopping short of the fingers' travel. -->
    <visual>
      <origin xyz="-0.097 0 0"/>
      <geometry><box size="0.114 0.126 0.08"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.097 0 0"/>
      <geometry><box size="0.114 0.126 0.08"/></geometry>
    </collision>
  </link>

  <!-- The fingers: the reference's boxes (half size 0.0385 0.007 0.0135), joints and masses. -->
  <joint name="r_gripper_finger_joint" type="prismatic">
    <origin xyz="0 0.0159 0"/>
    <parent link="gripper_link"/>
    <child link="r_gripper_finger_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="1000" velocity="1"/>
    <dynamics damping="1000"/>
    <goalbench armature="100"/>
  </joint>
  <link name="r_gripper_finger_link">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.05"/>
      <rolling_friction value="0.01"/>
    </contact>
    <inertial>
      <origin xyz="-0.01 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.008 0"/>
      <geometry><box size="0.077 0.014 0.027"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.008 0"/>
      <geometry><box size="0.077 0.014 0.027"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_finger_joint" type="prismatic">
    <origin xyz="0 -0.0159 0"/>
    <parent link="gripper_link"/>
    <child link="l_gripper_finger_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="1000" velocity="1"/>
    <dynamics damping="1000"/>
    <goalbench armature="100"/>
  </joint>
  <link name="l_gripper_finger_link">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.05"/>
      <rolling_friction value="0.01"/>
    </contact>
    <inertial>
      <origin xyz="-0.01 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual>
      <origin xyz="0 0.008 0"/>
      <geometry><box size="0.077 0.014 0.027"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.008 0"/>
      <geometry><box size="0.077 0.014 0.027"/></geometry>
    </collision>
  </link>

  <!-- The grasp point between the fingers (the reference's site robot0:grip). -->
  <joint name="grip_joint" type="fixed">
    <origin xyz="0.02 0 0"/>
    <parent link="gripper_link"/>
    <child link="grip"/>
  </joint>
  <link name="grip"/>

  <joint name="torso_fixed_joint" type="fixed">
    <origin xyz="-0.0869 0 0.3774"/>
    <parent link="base_link"/>
    <child link="torso_fixed_link"/>
  </joint>
  <link name="torso_fixed_link">
    <inertial>
      <origin xyz="-0.0722 0.0057 0.2656" rpy="0.0502133 0.0348396 0.0228851"/>
      <mass value="13.2775"/>
      <inertia ixx="0.3865" ixy="0" ixz="0" iyy="0.3394" iyz="0" izz="0.1009"/>
    </inertial>
    <visual>
      <origin xyz="-0.1 0 0.212"/>
      <geometry><box size="0.136 0.31 0.462"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="-0.1 0 0.212"/>
      <geometry><box size="0.136 0.31 0.462"/></geometry>
    </collision>
  </link>
</robot>
