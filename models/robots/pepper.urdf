<?xml version="1.0"?>
<!-- SoftBank Pepper 1.0: kinematics, limits and lumped masses only (no fingers, no sensor frames). Arm lengths agree with the MDH table of the Pepper thesis (Table 4.1); see models/robots/README.md. -->
<robot name="pepper">
  <joint name="HeadYaw" type="revolute"><parent link="torso"/><child link="Neck"/><origin xyz="-0.038 0 0.1699" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.428" velocity="7.33998"/></joint>
  <link name="Neck"><inertial><origin xyz="-0.002 0 -0.026"/><mass value="0.274"/>
    <inertia ixx="0.00034" ixy="0" ixz="0" iyy="0.00049" iyz="0" izz="0.00022"/></inertial></link>
  <joint name="HeadPitch" type="revolute"><parent link="Neck"/><child link="Head"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.706858" upper="0.637045" effort="2.666" velocity="9.22756"/></joint>
  <link name="Head"><inertial><origin xyz="0.003 0 0.112"/><mass value="1.519"/>
    <inertia ixx="0.00597" ixy="0" ixz="0" iyy="0.00591" iyz="0" izz="0.0057"/></inertial></link>
  <joint name="HipRoll" type="revolute"><parent link="torso"/><child link="Hip"/><origin xyz="0 0 -0.139" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.514872" upper="0.514872" effort="10.1884" velocity="2.27032"/></joint>
  <link name="Hip"><inertial><origin xyz="0 0 -0.06"/><mass value="1.023"/>
    <inertia ixx="0.00502" ixy="0" ixz="0" iyy="0.00641" iyz="0" izz="0.00441"/></inertial></link>
  <joint name="HipPitch" type="revolute"><parent link="Hip"/><child link="Pelvis"/><origin xyz="0 0 -0.079" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.03847" upper="1.03847" effort="19.787" velocity="2.93276"/></joint>
  <link name="Pelvis"><inertial><origin xyz="0.002 0 -0.097"/><mass value="2.459"/>
    <inertia ixx="0.03435" ixy="0" ixz="0" iyy="0.03031" iyz="0" izz="0.01438"/></inertial></link>
  <joint name="KneePitch" type="revolute"><parent link="Pelvis"/><child link="Tibia"/><origin xyz="0 0 -0.268" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.514872" upper="0.514872" effort="27.702" velocity="2.93276"/></joint>
  <link name="Tibia"><inertial><origin xyz="0.002 0 -0.186"/><mass value="11.601"/>
    <inertia ixx="0.12923" ixy="0" ixz="0" iyy="0.12284" iyz="0" izz="0.10817"/></inertial></link>
  <joint name="base_footprint_joint" type="fixed"><parent link="Tibia"/><child link="base_footprint"/><origin xyz="0 0 -0.334" rpy="0 0 0"/></joint>
  <link name="base_footprint"/>
  <link name="base_link"/>
  <joint name="base_link_fixedjoint" type="fixed"><parent link="base_link"/><child link="torso"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 0"/></joint>
  <link name="torso"><inertial><origin xyz="0.003 0 -0.01"/><mass value="3.995"/>
    <inertia ixx="0.04528" ixy="0" ixz="0" iyy="0.04327" iyz="0" izz="0.02589"/></inertial></link>
  <joint name="LShoulderPitch" type="revolute"><parent link="torso"/><child link="LShoulder"/><origin xyz="-0.057 0.1497 0.0868" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.428" velocity="7.33998"/></joint>
  <link name="LShoulder"><inertial><origin xyz="0 -0.019 0.001"/><mass value="0.312"/>
    <inertia ixx="0.00036" ixy="0" ixz="0" iyy="0.00014" iyz="0" izz="0.0004"/></inertial></link>
  <joint name="LShoulderRoll" type="revolute"><parent link="LShoulder"/><child link="LBicep"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" effort="2.666" velocity="9.22756"/></joint>
  <link name="LBicep"><inertial><origin xyz="0.082 0.013 -0.01"/><mass value="0.505"/>
    <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.00126" iyz="0" izz="0.00116"/></inertial></link>
  <joint name="LElbowYaw" type="revolute"><parent link="LBicep"/><child link="LElbow"/><origin xyz="0.1812 0.015 0.0001" rpy="0 -0.1571 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.428" velocity="7.33998"/></joint>
  <link name="LElbow"><inertial><origin xyz="-0.023 0 0.001"/><mass value="0.275"/>
    <inertia ixx="0.00012" ixy="0" ixz="0" iyy="0.00033" iyz="0" izz="0.0003"/></inertial></link>
  <joint name="LElbowRoll" type="revolute"><parent link="LElbow"/><child link="LForeArm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" effort="2.666" velocity="9.22756"/></joint>
  <link name="LForeArm"><inertial><origin xyz="0.059 0.003 -0.01"/><mass value="0.166"/>
    <inertia ixx="0.00157" ixy="0" ixz="0" iyy="0.00173" iyz="0" izz="0.00027"/></inertial></link>
  <joint name="LWristYaw" type="revolute"><parent link="LForeArm"/><child link="l_wrist"/><origin xyz="0.15 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" effort="0.2014" velocity="17.3835"/></joint>
  <link name="l_wrist"><inertial><origin xyz="0.035 -0.001 -0.002"/><mass value="0.276"/>
    <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00046"/></inertial></link>
  <joint name="LHand" type="revolute"><parent link="l_wrist"/><child link="l_gripper"/><origin xyz="0.025 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.02" upper="0.98" effort="0.144" velocity="12.56"/></joint>
  <link name="l_gripper"/>
  <joint name="RShoulderPitch" type="revolute"><parent link="torso"/><child link="RShoulder"/><origin xyz="-0.057 -0.1497 0.0868" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.428" velocity="7.33998"/></joint>
  <link name="RShoulder"><inertial><origin xyz="0 0.019 0.001"/><mass value="0.312"/>
    <inertia ixx="0.00036" ixy="0" ixz="0" iyy="0.00014" iyz="0" izz="0.0004"/></inertial></link>
  <joint name="RShoulderRoll" type="revolute"><parent link="RShoulder"/><child link="RBicep"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" effort="2.666" velocity="9.22756"/></joint>
  <link name="RBicep"><inertial><origin xyz="0.082 -0.013 -0.01"/><mass value="0.505"/>
    <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.00126" iyz="0" izz="0.00116"/></inertial></link>
  <joint name="RElbowYaw" type="revolute"><parent link="RBicep"/><child link="RElbow"/><origin xyz="0.1812 -0.015 0.0001" rpy="0 -0.1571 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.428" velocity="7.33998"/></joint>
  <link name="RElbow"><inertial><origin xyz="-0.023 0 0.001"/><mass value="0.275"/>
    <inertia ixx="0.00012" ixy="0" ixz="0" iyy="0.00033" iyz="0" izz="0.0003"/></inertial></link>
  <joint name="RElbowRoll" type="revolute"><parent link="RElbow"/><child link="RForeArm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" effort="2.666" velocity="9.22756"/></joint>
  <link name="RForeArm"><inertial><origin xyz="0.059 -0.003 -0.01"/><mass value="0.166"/>
    <inertia ixx="0.00157" ixy="0" ixz="0" iyy="0.00173" iyz="0" izz="0.00027"/></inertial></link>
  <joint name="RWristYaw" type="revolute"><parent link="RForeArm"/><child link="r_wrist"/><origin xyz="0.15 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" effort="0.2014" velocity="17.3835"/></joint>
  <link name="r_wrist"><inertial><origin xyz="0.035 0.001 -0.002"/><mass value="0.276"/>
    <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00046"/></inertial></link>
  <joint name="RHand" type="revolute"><parent link="r_wrist"/><child link="r_gripper"/><origin xyz="0.025 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.02" upper="0.98" effort="0.144" velocity="12.56"/></joint>
  <link name="r_gripper"/>
  <link name="WheelFL_link"><inertial><origin xyz="0 0 0"/><mass value="1.58"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.00303" iyz="0" izz="0.00297"/></inertial></link>
  <joint name="WheelFL" type="continuous"><parent link="Tibia"/><child link="WheelFL_link"/><origin xyz="0.09 0.155 -0.264" rpy="0 0 1.0752"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="3.25" velocity="6.28319"/></joint>
  <link name="WheelB_link"><inertial><origin xyz="0 0 0"/><mass value="1.58"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.00303" iyz="0" izz="0.00297"/></inertial></link>
  <joint name="WheelB" type="continuous"><parent link="Tibia"/><child link="WheelB_link"/><origin xyz="-0.17 0 -0.264" rpy="0 0 -3.1416"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="3.25" velocity="6.28319"/></joint>
  <link name="WheelFR_link"><inertial><origin xyz="0 0 0"/><mass value="1.58"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.00303" iyz="0" izz="0.00297"/></inertial></link>
  <joint name="WheelFR" type="continuous"><parent link="Tibia"/><child link="WheelFR_link"/><origin xyz="0.09 -0.155 -0.264" rpy="0 0 -1.0752"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="3.25" velocity="6.28319"/></joint>
</robot>
