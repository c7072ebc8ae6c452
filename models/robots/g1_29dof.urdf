<?xml version="1.0"?>
<!-- Unitree G1, 29 DoF (rev 1.0, mode_machine 5): kinematics, limits and lumped masses only. See models/robots/README.md. -->
<robot name="g1_29dof">
  <link name="pelvis"><inertial><origin xyz="0 0 -0.076"/><mass value="3.813"/>
    <inertia ixx="0.01055" ixy="0" ixz="0" iyy="0.00931" iyz="0" izz="0.00792"/></inertial></link>
  <link name="left_hip_pitch_link"><inertial><origin xyz="0.003 0.048 -0.026"/><mass value="1.35"/>
    <inertia ixx="0.00181" ixy="0" ixz="0" iyy="0.00142" iyz="0" izz="0.00128"/></inertial></link>
  <joint name="left_hip_pitch_joint" type="revolute"><parent link="pelvis"/><child link="left_hip_pitch_link"/><origin xyz="0 0.0645 -0.1027" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5307" upper="2.8798" effort="88" velocity="32"/></joint>
  <link name="left_hip_roll_link"><inertial><origin xyz="0.03 -0.001 -0.088"/><mass value="1.52"/>
    <inertia ixx="0.00238" ixy="0" ixz="0" iyy="0.00241" iyz="0" izz="0.00166"/></inertial></link>
  <joint name="left_hip_roll_joint" type="revolute"><parent link="left_hip_pitch_link"/><child link="left_hip_roll_link"/><origin xyz="0 0.052 -0.0305" rpy="0 -0.1749 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="2.9671" effort="139" velocity="20"/></joint>
  <link name="left_hip_yaw_link"><inertial><origin xyz="-0.058 -0.011 -0.151"/><mass value="1.702"/>
    <inertia ixx="0.00578" ixy="0" ixz="0" iyy="0.00761" iyz="0" izz="0.00315"/></inertial></link>
  <joint name="left_hip_yaw_joint" type="revolute"><parent link="left_hip_roll_link"/><child link="left_hip_yaw_link"/><origin xyz="0.025 0 -0.1241" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.7576" upper="2.7576" effort="88" velocity="32"/></joint>
  <link name="left_knee_link"><inertial><origin xyz="0.005 0.004 -0.121"/><mass value="1.932"/>
    <inertia ixx="0.01133" ixy="0" ixz="0" iyy="0.01128" iyz="0" izz="0.00152"/></inertial></link>
  <joint name="left_knee_joint" type="revolute"><parent link="left_hip_yaw_link"/><child link="left_knee_link"/><origin xyz="-0.0783 0.0021 -0.1773" rpy="0 0.1749 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.087267" upper="2.8798" effort="139" velocity="20"/></joint>
  <link name="left_ankle_pitch_link"><inertial><origin xyz="-0.007 0 0.011"/><mass value="0.074"/>
    <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="left_ankle_pitch_joint" type="revolute"><parent link="left_knee_link"/><child link="left_ankle_pitch_link"/><origin xyz="0 -0.0001 -0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.87267" upper="0.5236" effort="35" velocity="30"/></joint>
  <link name="left_ankle_roll_link"><inertial><origin xyz="0.027 0 -0.016"/><mass value="0.608"/>
    <inertia ixx="0.00022" ixy="0" ixz="0" iyy="0.00162" iyz="0" izz="0.00167"/></inertial></link>
  <joint name="left_ankle_roll_joint" type="revolute"><parent link="left_ankle_pitch_link"/><child link="left_ankle_roll_link"/><origin xyz="0 0 -0.0176" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="35" velocity="30"/></joint>
  <link name="right_hip_pitch_link"><inertial><origin xyz="0.003 -0.048 -0.026"/><mass value="1.35"/>
    <inertia ixx="0.00181" ixy="0" ixz="0" iyy="0.00142" iyz="0" izz="0.00128"/></inertial></link>
  <joint name="right_hip_pitch_joint" type="revolute"><parent link="pelvis"/><child link="right_hip_pitch_link"/><origin xyz="0 -0.0645 -0.1027" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5307" upper="2.8798" effort="88" velocity="32"/></joint>
  <link name="right_hip_roll_link"><inertial><origin xyz="0.03 0.001 -0.088"/><mass value="1.52"/>
    <inertia ixx="0.00238" ixy="0" ixz="0" iyy="0.00241" iyz="0" izz="0.00166"/></inertial></link>
  <joint name="right_hip_roll_joint" type="revolute"><parent link="right_hip_pitch_link"/><child link="right_hip_roll_link"/><origin xyz="0 -0.052 -0.0305" rpy="0 -0.1749 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.9671" upper="0.5236" effort="139" velocity="20"/></joint>
  <link name="right_hip_yaw_link"><inertial><origin xyz="-0.058 0.011 -0.151"/><mass value="1.702"/>
    <inertia ixx="0.00578" ixy="0" ixz="0" iyy="0.00761" iyz="0" izz="0.00315"/></inertial></link>
  <joint name="right_hip_yaw_joint" type="revolute"><parent link="right_hip_roll_link"/><child link="right_hip_yaw_link"/><origin xyz="0.025 0 -0.1241" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.7576" upper="2.7576" effort="88" velocity="32"/></joint>
  <link name="right_knee_link"><inertial><origin xyz="0.005 -0.004 -0.121"/><mass value="1.932"/>
    <inertia ixx="0.01133" ixy="0" ixz="0" iyy="0.01128" iyz="0" izz="0.00152"/></inertial></link>
  <joint name="right_knee_joint" type="revolute"><parent link="right_hip_yaw_link"/><child link="right_knee_link"/><origin xyz="-0.0783 -0.0021 -0.1773" rpy="0 0.1749 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.087267" upper="2.8798" effort="139" velocity="20"/></joint>
  <link name="right_ankle_pitch_link"><inertial><origin xyz="-0.007 0 0.011"/><mass value="0.074"/>
    <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="right_ankle_pitch_joint" type="revolute"><parent link="right_knee_link"/><child link="right_ankle_pitch_link"/><origin xyz="0 0.0001 -0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.87267" upper="0.5236" effort="35" velocity="30"/></joint>
  <link name="right_ankle_roll_link"><inertial><origin xyz="0.027 0 -0.016"/><mass value="0.608"/>
    <inertia ixx="0.00022" ixy="0" ixz="0" iyy="0.00162" iyz="0" izz="0.00167"/></inertial></link>
  <joint name="right_ankle_roll_joint" type="revolute"><parent link="right_ankle_pitch_link"/><child link="right_ankle_roll_link"/><origin xyz="0 0 -0.0176" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="35" velocity="30"/></joint>
  <link name="waist_yaw_link"><inertial><origin xyz="0.003 0 0.018"/><mass value="0.214"/>
    <inertia ixx="0.00011" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00016"/></inertial></link>
  <joint name="waist_yaw_joint" type="revolute"><parent link="pelvis"/><child link="waist_yaw_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="88" velocity="32"/></joint>
  <link name="waist_roll_link"><inertial><origin xyz="0 0 0"/><mass value="0.086"/>
    <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="waist_roll_joint" type="revolute"><parent link="waist_yaw_link"/><child link="waist_roll_link"/><origin xyz="-0.004 0 0.044" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.52" upper="0.52" effort="35" velocity="30"/></joint>
  <link name="torso_link"><inertial><origin xyz="0.001 0 0.151"/><mass value="6.78"/>
    <inertia ixx="0.05905" ixy="0" ixz="0" iyy="0.04701" iyz="0" izz="0.02565"/></inertial></link>
  <joint name="waist_pitch_joint" type="revolute"><parent link="waist_roll_link"/><child link="torso_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.52" upper="0.52" effort="35" velocity="30"/></joint>
  <link name="head_link"><inertial><origin xyz="0.005 0 0.45"/><mass value="1.036"/>
    <inertia ixx="0.00409" ixy="0" ixz="0" iyy="0.00419" iyz="0" izz="0.00181"/></inertial></link>
  <joint name="head_joint" type="fixed"><parent link="torso_link"/><child link="head_link"/><origin xyz="0.004 0 -0.044" rpy="0 0 0"/></joint>
  <link name="left_shoulder_pitch_link"><inertial><origin xyz="0 0.036 -0.012"/><mass value="0.718"/>
    <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00045" iyz="0" izz="0.00042"/></inertial></link>
  <joint name="left_shoulder_pitch_joint" type="revolute"><parent link="torso_link"/><child link="left_shoulder_pitch_link"/><origin xyz="0.004 0.1002 0.2478" rpy="0.2793 0.0001 -0.0002"/><axis xyz="0 1 0"/>
    <limit lower="-3.0892" upper="2.6704" effort="25" velocity="37"/></joint>
  <link name="left_shoulder_roll_link"><inertial><origin xyz="0 0.007 -0.063"/><mass value="0.643"/>
    <inertia ixx="0.00062" ixy="0" ixz="0" iyy="0.00069" iyz="0" izz="0.00039"/></inertial></link>
  <joint name="left_shoulder_roll_joint" type="revolute"><parent link="left_shoulder_pitch_link"/><child link="left_shoulder_roll_link"/><origin xyz="0 0.038 -0.0138" rpy="-0.2792 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5882" upper="2.2515" effort="25" velocity="37"/></joint>
  <link name="left_shoulder_yaw_link"><inertial><origin xyz="0.011 -0.003 -0.072"/><mass value="0.734"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.00106" iyz="0" izz="0.00044"/></inertial></link>
  <joint name="left_shoulder_yaw_joint" type="revolute"><parent link="left_shoulder_roll_link"/><child link="left_shoulder_yaw_link"/><origin xyz="0 0.0062 -0.1032" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="25" velocity="37"/></joint>
  <link name="left_elbow_link"><inertial><origin xyz="0.065 0.004 -0.01"/><mass value="0.6"/>
    <inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00042" iyz="0" izz="0.00042"/></inertial></link>
  <joint name="left_elbow_joint" type="revolute"><parent link="left_shoulder_yaw_link"/><child link="left_elbow_link"/><origin xyz="0.0158 0 -0.0805" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="2.0944" effort="25" velocity="37"/></joint>
  <joint name="left_wrist_roll_joint" type="revolute"><parent link="left_elbow_link"/><child link="left_wrist_roll_link"/><origin xyz="0.1 0.0019 -0.01" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.972222054" upper="1.972222054" effort="25" velocity="37"/></joint>
  <link name="left_wrist_roll_link"><inertial><origin xyz="0.017 0.001 0"/><mass value="0.085"/>
    <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00004" iyz="0" izz="0.00005"/></inertial></link>
  <joint name="left_wrist_pitch_joint" type="revolute"><parent link="left_wrist_roll_link"/><child link="left_wrist_pitch_link"/><origin xyz="0.038 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.614429558" upper="1.614429558" effort="5" velocity="22"/></joint>
  <link name="left_wrist_pitch_link"><inertial><origin xyz="0.023 -0.001 -0.001"/><mass value="0.484"/>
    <inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00043"/></inertial></link>
  <joint name="left_wrist_yaw_joint" type="revolute"><parent link="left_wrist_pitch_link"/><child link="left_wrist_yaw_link"/><origin xyz="0.046 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.614429558" upper="1.614429558" effort="5" velocity="22"/></joint>
  <link name="left_wrist_yaw_link"><inertial><origin xyz="0.022 0 0.001"/><mass value="0.085"/>
    <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00006" iyz="0" izz="0.00004"/></inertial></link>
  <joint name="left_hand_palm_joint" type="fixed"><parent link="left_wrist_yaw_link"/><child link="left_rubber_hand"/><origin xyz="0.0415 0.003 0" rpy="0 0 0"/></joint>
  <link name="left_rubber_hand"><inertial><origin xyz="0.054 -0.003 0.002"/><mass value="0.17"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00028" iyz="0" izz="0.00022"/></inertial></link>
  <link name="right_shoulder_pitch_link"><inertial><origin xyz="0 -0.036 -0.012"/><mass value="0.718"/>
    <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00045" iyz="0" izz="0.00042"/></inertial></link>
  <joint name="right_shoulder_pitch_joint" type="revolute"><parent link="torso_link"/><child link="right_shoulder_pitch_link"/><origin xyz="0.004 -0.1002 0.2478" rpy="-0.2793 0.0001 0.0002"/><axis xyz="0 1 0"/>
    <limit lower="-3.0892" upper="2.6704" effort="25" velocity="37"/></joint>
  <link name="right_shoulder_roll_link"><inertial><origin xyz="0 -0.007 -0.063"/><mass value="0.643"/>
    <inertia ixx="0.00062" ixy="0" ixz="0" iyy="0.00069" iyz="0" izz="0.00039"/></inertial></link>
  <joint name="right_shoulder_roll_joint" type="revolute"><parent link="right_shoulder_pitch_link"/><child link="right_shoulder_roll_link"/><origin xyz="0 -0.038 -0.0138" rpy="0.2792 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.2515" upper="1.5882" effort="25" velocity="37"/></joint>
  <link name="right_shoulder_yaw_link"><inertial><origin xyz="0.011 0.003 -0.072"/><mass value="0.734"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.00106" iyz="0" izz="0.00044"/></inertial></link>
  <joint name="right_shoulder_yaw_joint" type="revolute"><parent link="right_shoulder_roll_link"/><child link="right_shoulder_yaw_link"/><origin xyz="0 -0.0062 -0.1032" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="25" velocity="37"/></joint>
  <link name="right_elbow_link"><inertial><origin xyz="0.065 -0.004 -0.01"/><mass value="0.6"/>
    <inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00042" iyz="0" izz="0.00042"/></inertial></link>
  <joint name="right_elbow_joint" type="revolute"><parent link="right_shoulder_yaw_link"/><child link="right_elbow_link"/><origin xyz="0.0158 0 -0.0805" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="2.0944" effort="25" velocity="37"/></joint>
  <joint name="right_wrist_roll_joint" type="revolute"><parent link="right_elbow_link"/><child link="right_wrist_roll_link"/><origin xyz="0.1 -0.0019 -0.01" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.972222054" upper="1.972222054" effort="25" velocity="37"/></joint>
  <link name="right_wrist_roll_link"><inertial><origin xyz="0.017 -0.001 0"/><mass value="0.085"/>
    <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00004" iyz="0" izz="0.00005"/></inertial></link>
  <joint name="right_wrist_pitch_joint" type="revolute"><parent link="right_wrist_roll_link"/><child link="right_wrist_pitch_link"/><origin xyz="0.038 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.614429558" upper="1.614429558" effort="5" velocity="22"/></joint>
  <link name="right_wrist_pitch_link"><inertial><origin xyz="0.023 0.001 -0.001"/><mass value="0.484"/>
    <inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00043"/></inertial></link>
  <joint name="right_wrist_yaw_joint" type="revolute"><parent link="right_wrist_pitch_link"/><child link="right_wrist_yaw_link"/><origin xyz="0.046 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.614429558" upper="1.614429558" effort="5" velocity="22"/></joint>
  <link name="right_wrist_yaw_link"><inertial><origin xyz="0.022 0 0.001"/><mass value="0.085"/>
    <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00006" iyz="0" izz="0.00004"/></inertial></link>
  <joint name="right_hand_palm_joint" type="fixed"><parent link="right_wrist_yaw_link"/><child link="right_rubber_hand"/><origin xyz="0.0415 -0.003 0" rpy="0 0 0"/></joint>
  <link name="right_rubber_hand"><inertial><origin xyz="0.054 0.003 0.002"/><mass value="0.17"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00028" iyz="0" izz="0.00022"/></inertial></link>
</robot>
