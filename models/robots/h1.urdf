<?xml version="1.0"?>
<!-- Unitree H1, 19 DoF: kinematics, limits and lumped masses only. See models/robots/README.md. -->
<robot name="h1">
  <link name="pelvis"><inertial><origin xyz="0 0 -0.047"/><mass value="5.983"/>
    <inertia ixx="0.04917" ixy="0" ixz="0" iyy="0.00903" iyz="0" izz="0.05316"/></inertial></link>
  <link name="left_hip_yaw_link"><inertial><origin xyz="-0.061 0 0.008"/><mass value="2.965"/>
    <inertia ixx="0.00532" ixy="0" ixz="0" iyy="0.00502" iyz="0" izz="0.0041"/></inertial></link>
  <joint name="left_hip_yaw_joint" type="revolute"><parent link="pelvis"/><child link="left_hip_yaw_link"/><origin xyz="0 0.0875 -0.1742" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.43" upper="0.43" effort="200" velocity="23"/></joint>
  <link name="left_hip_roll_link"><inertial><origin xyz="-0.005 -0.014 0"/><mass value="2.715"/>
    <inertia ixx="0.00308" ixy="0" ixz="0" iyy="0.00437" iyz="0" izz="0.00348"/></inertial></link>
  <joint name="left_hip_roll_joint" type="revolute"><parent link="left_hip_yaw_link"/><child link="left_hip_roll_link"/><origin xyz="0.0395 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.43" upper="0.43" effort="200" velocity="23"/></joint>
  <link name="left_hip_pitch_link"><inertial><origin xyz="0.008 -0.029 -0.083"/><mass value="4.953"/>
    <inertia ixx="0.09627" ixy="0" ixz="0" iyy="0.09531" iyz="0" izz="0.00831"/></inertial></link>
  <joint name="left_hip_pitch_joint" type="revolute"><parent link="left_hip_roll_link"/><child link="left_hip_pitch_link"/><origin xyz="0 0.1154 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="2.53" effort="200" velocity="23"/></joint>
  <link name="left_knee_link"><inertial><origin xyz="0.003 -0.005 -0.144"/><mass value="2.824"/>
    <inertia ixx="0.02379" ixy="0" ixz="0" iyy="0.02451" iyz="0" izz="0.00324"/></inertial></link>
  <joint name="left_knee_joint" type="revolute"><parent link="left_hip_pitch_link"/><child link="left_knee_link"/><origin xyz="0 0 -0.4" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.26" upper="2.05" effort="300" velocity="14"/></joint>
  <link name="left_ankle_link"><inertial><origin xyz="0.043 0 -0.042"/><mass value="0.725"/>
    <inertia ixx="0.00024" ixy="0" ixz="0" iyy="0.0033" iyz="0" izz="0.00315"/></inertial></link>
  <joint name="left_ankle_joint" type="revolute"><parent link="left_knee_link"/><child link="left_ankle_link"/><origin xyz="0 0 -0.4" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.87" upper="0.52" effort="40" velocity="9"/></joint>
  <link name="right_hip_yaw_link"><inertial><origin xyz="-0.061 0 0.008"/><mass value="2.965"/>
    <inertia ixx="0.00532" ixy="0" ixz="0" iyy="0.00502" iyz="0" izz="0.0041"/></inertial></link>
  <joint name="right_hip_yaw_joint" type="revolute"><parent link="pelvis"/><child link="right_hip_yaw_link"/><origin xyz="0 -0.0875 -0.1742" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.43" upper="0.43" effort="200" velocity="23"/></joint>
  <link name="right_hip_roll_link"><inertial><origin xyz="-0.005 0.014 0"/><mass value="2.715"/>
    <inertia ixx="0.00308" ixy="0" ixz="0" iyy="0.00437" iyz="0" izz="0.00348"/></inertial></link>
  <joint name="right_hip_roll_joint" type="revolute"><parent link="right_hip_yaw_link"/><child link="right_hip_roll_link"/><origin xyz="0.0395 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.43" upper="0.43" effort="200" velocity="23"/></joint>
  <link name="right_hip_pitch_link"><inertial><origin xyz="0.008 0.029 -0.083"/><mass value="4.953"/>
    <inertia ixx="0.09627" ixy="0" ixz="0" iyy="0.09531" iyz="0" izz="0.00831"/></inertial></link>
  <joint name="right_hip_pitch_joint" type="revolute"><parent link="right_hip_roll_link"/><child link="right_hip_pitch_link"/><origin xyz="0 -0.1154 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="2.53" effort="200" velocity="23"/></joint>
  <link name="right_knee_link"><inertial><origin xyz="0.003 0.005 -0.144"/><mass value="2.824"/>
    <inertia ixx="0.02379" ixy="0" ixz="0" iyy="0.02451" iyz="0" izz="0.00324"/></inertial></link>
  <joint name="right_knee_joint" type="revolute"><parent link="right_hip_pitch_link"/><child link="right_knee_link"/><origin xyz="0 0 -0.4" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.26" upper="2.05" effort="300" velocity="14"/></joint>
  <link name="right_ankle_link"><inertial><origin xyz="0.043 0 -0.042"/><mass value="0.725"/>
    <inertia ixx="0.00024" ixy="0" ixz="0" iyy="0.0033" iyz="0" izz="0.00315"/></inertial></link>
  <joint name="right_ankle_joint" type="revolute"><parent link="right_knee_link"/><child link="right_ankle_link"/><origin xyz="0 0 -0.4" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.87" upper="0.52" effort="40" velocity="9"/></joint>
  <link name="torso_link"><inertial><origin xyz="0 0.003 0.205"/><mass value="17.789"/>
    <inertia ixx="0.4873" ixy="0" ixz="0" iyy="0.40963" iyz="0" izz="0.12785"/></inertial></link>
  <joint name="torso_joint" type="revolute"><parent link="pelvis"/><child link="torso_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.35" upper="2.35" effort="200" velocity="23"/></joint>
  <link name="left_shoulder_pitch_link"><inertial><origin xyz="0.005 0.054 -0.016"/><mass value="1.142"/>
    <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.00087" iyz="0" izz="0.00097"/></inertial></link>
  <joint name="left_shoulder_pitch_joint" type="revolute"><parent link="torso_link"/><child link="left_shoulder_pitch_link"/><origin xyz="0.0055 0.1553 0.43" rpy="0.4363 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.87" upper="2.87" effort="40" velocity="9"/></joint>
  <link name="left_shoulder_roll_link"><inertial><origin xyz="0.001 0.001 -0.094"/><mass value="0.852"/>
    <inertia ixx="0.00157" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.00102"/></inertial></link>
  <joint name="left_shoulder_roll_joint" type="revolute"><parent link="left_shoulder_pitch_link"/><child link="left_shoulder_roll_link"/><origin xyz="-0.0055 0.0565 -0.0165" rpy="-0.4363 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.34" upper="3.11" effort="40" velocity="9"/></joint>
  <link name="left_shoulder_yaw_link"><inertial><origin xyz="0.014 0.003 -0.163"/><mass value="0.862"/>
    <inertia ixx="0.00366" ixy="0" ixz="0" iyy="0.00408" iyz="0" izz="0.00066"/></inertial></link>
  <joint name="left_shoulder_yaw_joint" type="revolute"><parent link="left_shoulder_roll_link"/><child link="left_shoulder_yaw_link"/><origin xyz="0 0 -0.1343" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="4.45" effort="18" velocity="20"/></joint>
  <link name="left_elbow_link"><inertial><origin xyz="0.165 0 -0.016"/><mass value="0.745"/>
    <inertia ixx="0.00042" ixy="0" ixz="0" iyy="0.00601" iyz="0" izz="0.006"/></inertial></link>
  <joint name="left_elbow_joint" type="revolute"><parent link="left_shoulder_yaw_link"/><child link="left_elbow_link"/><origin xyz="0.0185 0 -0.198" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.25" upper="2.61" effort="18" velocity="20"/></joint>
  <link name="right_shoulder_pitch_link"><inertial><origin xyz="0.005 -0.054 -0.016"/><mass value="1.142"/>
    <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.00087" iyz="0" izz="0.00097"/></inertial></link>
  <joint name="right_shoulder_pitch_joint" type="revolute"><parent link="torso_link"/><child link="right_shoulder_pitch_link"/><origin xyz="0.0055 -0.1553 0.43" rpy="-0.4363 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.87" upper="2.87" effort="40" velocity="9"/></joint>
  <link name="right_shoulder_roll_link"><inertial><origin xyz="0.001 -0.001 -0.094"/><mass value="0.852"/>
    <inertia ixx="0.00157" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.00102"/></inertial></link>
  <joint name="right_shoulder_roll_joint" type="revolute"><parent link="right_shoulder_pitch_link"/><child link="right_shoulder_roll_link"/><origin xyz="-0.0055 -0.0565 -0.0165" rpy="0.4363 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.11" upper="0.34" effort="40" velocity="9"/></joint>
  <link name="right_shoulder_yaw_link"><inertial><origin xyz="0.014 -0.003 -0.163"/><mass value="0.862"/>
    <inertia ixx="0.00366" ixy="0" ixz="0" iyy="0.00408" iyz="0" izz="0.00066"/></inertial></link>
  <joint name="right_shoulder_yaw_joint" type="revolute"><parent link="right_shoulder_roll_link"/><child link="right_shoulder_yaw_link"/><origin xyz="0 0 -0.1343" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.45" upper="1.3" effort="18" velocity="20"/></joint>
  <link name="right_elbow_link"><inertial><origin xyz="0.165 0 -0.016"/><mass value="0.745"/>
    <inertia ixx="0.00042" ixy="0" ixz="0" iyy="0.00601" iyz="0" izz="0.006"/></inertial></link>
  <joint name="right_elbow_joint" type="revolute"><parent link="right_shoulder_yaw_link"/><child link="right_elbow_link"/><origin xyz="0.0185 0 -0.198" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.25" upper="2.61" effort="18" velocity="20"/></joint>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed"><parent link="torso_link"/><child link="imu_link"/><origin xyz="-0.0445 -0.0189 0.2776" rpy="0 0 0"/></joint>
  <link name="d435_left_imager_link"/>
  <joint name="d435_left_imager_joint" type="fixed"><parent link="torso_link"/><child link="d435_left_imager_link"/><origin xyz="0.1085 0.0175 0.6932" rpy="-2.4573 0 -1.5708"/><axis xyz="0 0 0"/></joint>
  <link name="d435_rgb_module_link"/>
  <joint name="d435_rgb_module_joint" type="fixed"><parent link="torso_link"/><child link="d435_rgb_module_link"/><origin xyz="0.1085 0.0325 0.6932" rpy="-2.4573 0 -1.5708"/><axis xyz="0 0 0"/></joint>
</robot>
