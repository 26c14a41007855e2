<?xml version="1.0"?>
<!-- Shadow Dexterous Hand, goalbench's own description (see README.md): link frames, joint axes,
     ranges, dynamics and inertials are the numbers published in Gymnasium-Robotics' hand/robot.xml
     and shared.xml; the forearm boxes and all visuals are ours. Checked by
     tests/robots/shadow_hand_test.cpp against the reference model in MuJoCo. -->
<robot name="shadow_hand">
  <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="skin"><color rgba="0.87 0.72 0.6 1"/></material>

  <!-- The task places this root at the reference mount pose (1 1.25 0.15, euler 1.5708 0 3.14159). -->
  <link name="hand_mount">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>

  <link name="forearm">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0.001 -0.002 0.29"/>
      <mass value="4"/>
      <inertia ixx="0.00999990950560537" ixy="-4.7268880596787e-07" ixz="-1.50334414762712e-05" iyy="0.00999753095527946" iyz="-7.85257421792466e-05" izz="0.00750255953911516"/>
    </inertial>
    <!-- Ours: two boxes for the reference's convex forearm mesh, from its bounds (README.md). -->
    <collision name="C_forearm0">
      <origin xyz="0 0.01 0.131"/>
      <geometry><box size="0.135 0.135 0.182"/></geometry>
    </collision>
    <collision name="C_forearm1">
      <origin xyz="0 0.005 0.243"/>
      <geometry><box size="0.068 0.076 0.042"/></geometry>
    </collision>
    <visual name="V_forearm0">
      <origin xyz="0 0.01 0.131"/>
      <geometry><box size="0.135 0.135 0.182"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="V_forearm1">
      <origin xyz="0 0.005 0.243"/>
      <geometry><box size="0.068 0.076 0.042"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="hand_mount_to_forearm" type="fixed">
    <origin xyz="0 0.01 0"/>
    <parent link="hand_mount"/>
    <child link="forearm"/>
  </joint>

  <link name="wrist">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0.003 0 0.016"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision name="C_wrist">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.015" length="0.02"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_wrist">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.015" length="0.02"/></geometry>
      <material name="grey"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="WRJ1" type="revolute">
    <origin xyz="0 0 0.256"/>
    <parent link="forearm"/>
    <child link="wrist"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.489" upper="0.14" effort="4.785" velocity="10"/>
    <dynamics damping="0.5" friction="0.001"/>
    <goalbench armature="0.005"/>
  </joint>

  <link name="palm">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0.006 0 0.036"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision name="C_palm0">
      <origin xyz="0.011 0 0.038"/>
      <geometry><box size="0.064 0.0222 0.098"/></geometry>
    </collision>
    <collision name="C_palm1">
      <origin xyz="-0.032 0 0.014"/>
      <geometry><box size="0.022 0.0222 0.05"/></geometry>
    </collision>
    <visual name="V_palm0">
      <origin xyz="0.011 0 0.038"/>
      <geometry><box size="0.064 0.0222 0.098"/></geometry>
      <material name="skin"/>
    </visual>
    <visual name="V_palm1">
      <origin xyz="-0.032 0 0.014"/>
      <geometry><box size="0.022 0.0222 0.05"/></geometry>
      <material name="skin"/>
    </visual>
  </link>

  <joint name="WRJ0" type="revolute">
    <origin xyz="0 0 0.034"/>
    <parent link="wrist"/>
    <child link="palm"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.698" upper="0.489" effort="2.175" velocity="10"/>
    <dynamics damping="0.5" friction="0.001"/>
    <goalbench armature="0.005"/>
  </joint>

  <link name="ffknuckle">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="FFJ3" type="revolute">
    <origin xyz="0.033 0 0.095"/>
    <parent link="palm"/>
    <child link="ffknuckle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="ffproximal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.023"/>
      <mass value="0.014"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_ffproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_ffproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="FFJ2" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="ffknuckle"/>
    <child link="ffproximal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="ffmiddle">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.011"/>
      <mass value="0.012"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_ffmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_ffmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="FFJ1" type="revolute">
    <origin xyz="0 0 0.045"/>
    <parent link="ffproximal"/>
    <child link="ffmiddle"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="ffdistal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_ffdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_ffdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="FFJ0" type="revolute">
    <origin xyz="0 0 0.025"/>
    <parent link="ffmiddle"/>
    <child link="ffdistal"/>
    <axis xyz="1 0 0"/>
    <!-- Unactuated: follows FFJ1 through the reference's tendons (effort 0). -->
    <limit lower="0" upper="1.571" effort="0" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="mfknuckle">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="MFJ3" type="revolute">
    <origin xyz="0.011 0 0.099"/>
    <parent link="palm"/>
    <child link="mfknuckle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="mfproximal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.023"/>
      <mass value="0.014"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_mfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_mfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="MFJ2" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mfknuckle"/>
    <child link="mfproximal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="mfmiddle">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.012"/>
      <mass value="0.012"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_mfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_mfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="MFJ1" type="revolute">
    <origin xyz="0 0 0.045"/>
    <parent link="mfproximal"/>
    <child link="mfmiddle"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="mfdistal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_mfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_mfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="MFJ0" type="revolute">
    <origin xyz="0 0 0.025"/>
    <parent link="mfmiddle"/>
    <child link="mfdistal"/>
    <axis xyz="1 0 0"/>
    <!-- Unactuated: follows MFJ1 through the reference's tendons (effort 0). -->
    <limit lower="0" upper="1.571" effort="0" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="rfknuckle">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="RFJ3" type="revolute">
    <origin xyz="-0.011 0 0.095"/>
    <parent link="palm"/>
    <child link="rfknuckle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="rfproximal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.023"/>
      <mass value="0.014"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_rfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_rfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="RFJ2" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="rfknuckle"/>
    <child link="rfproximal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="rfmiddle">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.012"/>
      <mass value="0.012"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_rfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_rfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="RFJ1" type="revolute">
    <origin xyz="0 0 0.045"/>
    <parent link="rfproximal"/>
    <child link="rfmiddle"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="rfdistal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_rfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_rfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="RFJ0" type="revolute">
    <origin xyz="0 0 0.025"/>
    <parent link="rfmiddle"/>
    <child link="rfdistal"/>
    <axis xyz="1 0 0"/>
    <!-- Unactuated: follows RFJ1 through the reference's tendons (effort 0). -->
    <limit lower="0" upper="1.571" effort="0" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="lfmetacarpal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="-0.014 0.001 0.014"/>
      <mass value="0.075"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_lfmetacarpal">
      <origin xyz="-0.0165 0 0.01"/>
      <geometry><box size="0.019 0.0222 0.05"/></geometry>
    </collision>
    <visual name="V_lfmetacarpal">
      <origin xyz="-0.0165 0 0.01"/>
      <geometry><box size="0.019 0.0222 0.05"/></geometry>
      <material name="skin"/>
    </visual>
  </link>

  <joint name="LFJ4" type="revolute">
    <origin xyz="-0.017 0 0.044"/>
    <parent link="palm"/>
    <child link="lfmetacarpal"/>
    <axis xyz="0.571 0 0.821"/>
    <limit lower="0" upper="0.785" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="lfknuckle">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="LFJ3" type="revolute">
    <origin xyz="-0.017 0 0.044"/>
    <parent link="lfmetacarpal"/>
    <child link="lfknuckle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="lfproximal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.023"/>
      <mass value="0.014"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_lfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_lfproximal">
      <origin xyz="0 0 0.0225"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="LFJ2" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="lfknuckle"/>
    <child link="lfproximal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.9" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="lfmiddle">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.012"/>
      <mass value="0.012"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_lfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_lfmiddle">
      <origin xyz="0 0 0.0125"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="LFJ1" type="revolute">
    <origin xyz="0 0 0.045"/>
    <parent link="lfproximal"/>
    <child link="lfmiddle"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="lfdistal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_lfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_lfdistal">
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="LFJ0" type="revolute">
    <origin xyz="0 0 0.025"/>
    <parent link="lfmiddle"/>
    <child link="lfdistal"/>
    <axis xyz="1 0 0"/>
    <!-- Unactuated: follows LFJ1 through the reference's tendons (effort 0). -->
    <limit lower="0" upper="1.571" effort="0" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="thbase">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="THJ4" type="revolute">
    <origin xyz="0.034 -0.009 0.029" rpy="0 0.785 0"/>
    <parent link="palm"/>
    <child link="thbase"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047" upper="1.047" effort="2.3722" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="thproximal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.017"/>
      <mass value="0.016"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_thproximal">
      <origin xyz="0 0 0.019"/>
      <geometry><cylinder radius="0.013" length="0.038"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_thproximal">
      <origin xyz="0 0 0.019"/>
      <geometry><cylinder radius="0.013" length="0.038"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="THJ3" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="thbase"/>
    <child link="thproximal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.222" effort="1.45" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="thhub">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="THJ2" type="revolute">
    <origin xyz="0 0 0.038"/>
    <parent link="thproximal"/>
    <child link="thhub"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.209" upper="0.209" effort="0.99" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="thmiddle">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.016"/>
      <mass value="0.016"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_thmiddle">
      <origin xyz="0 0 0.016"/>
      <geometry><cylinder radius="0.011" length="0.032"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_thmiddle">
      <origin xyz="0 0 0.016"/>
      <geometry><cylinder radius="0.011" length="0.032"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="THJ1" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="thhub"/>
    <child link="thmiddle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="0.524" effort="0.99" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <link name="thdistal">
    <contact>
      <lateral_friction value="1"/>
      <spinning_friction value="0.005"/>
      <rolling_friction value="0.001"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.016"/>
      <mass value="0.016"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
    <collision name="C_thdistal">
      <origin xyz="0 0 0.013"/>
      <geometry><cylinder radius="0.00918" length="0.026"/></geometry>
      <goalbench shape="capsule"/>
    </collision>
    <visual name="V_thdistal">
      <origin xyz="0 0 0.013"/>
      <geometry><cylinder radius="0.00918" length="0.026"/></geometry>
      <material name="skin"/>
      <goalbench shape="capsule"/>
    </visual>
  </link>

  <joint name="THJ0" type="revolute">
    <origin xyz="0 0 0.032"/>
    <parent link="thmiddle"/>
    <child link="thdistal"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.571" upper="0" effort="0.81" velocity="10"/>
    <dynamics damping="0.1" friction="0.001"/>
    <goalbench armature="0.001"/>
  </joint>

  <!-- Fingertips: the reference sites S_fftip ... S_thtip, massless frames without geometry. -->
  <link name="fftip"/>
  <joint name="fftip_joint" type="fixed">
    <origin xyz="0 0 0.026"/>
    <parent link="ffdistal"/>
    <child link="fftip"/>
  </joint>
  <link name="mftip"/>
  <joint name="mftip_joint" type="fixed">
    <origin xyz="0 0 0.026"/>
    <parent link="mfdistal"/>
    <child link="mftip"/>
  </joint>
  <link name="rftip"/>
  <joint name="rftip_joint" type="fixed">
    <origin xyz="0 0 0.026"/>
    <parent link="rfdistal"/>
    <child link="rftip"/>
  </joint>
  <link name="lftip"/>
  <joint name="lftip_joint" type="fixed">
    <origin xyz="0 0 0.026"/>
    <parent link="lfdistal"/>
    <child link="lftip"/>
  </joint>
  <link name="thtip"/>
  <joint name="thtip_joint" type="fixed">
    <origin xyz="0 0 0.0275"/>
    <parent link="thdistal"/>
    <child link="thtip"/>
  </joint>
</robot>
