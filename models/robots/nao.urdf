<?xml version="1.0"?>
<!-- SoftBank NAO V5 (H25): authored from Aldebaran's published link lengths, masses and joint limits. See models/robots/README.md. -->
<robot name="nao">
  <link name="base_link"/>
  <link name="torso"><inertial><origin xyz="-0.00413 0 0.04342"/><mass value="1.04956"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="Neck"><inertial><origin xyz="-1e-05 0 -0.02742"/><mass value="0.07842"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="Head"><inertial><origin xyz="-0.00112 0 0.05258"/><mass value="0.60533"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LShoulder"><inertial><origin xyz="-0.00165 -0.02663 0.00014"/><mass value="0.09304"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LBicep"><inertial><origin xyz="0.02455 0.00563 0.0033"/><mass value="0.15777"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LElbow"><inertial><origin xyz="-0.02744 0 -0.00014"/><mass value="0.06483"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LForeArm"><inertial><origin xyz="0.02556 0.00281 0.00076"/><mass value="0.07761"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="l_wrist"><inertial><origin xyz="0.03434 -0.00088 0.00308"/><mass value="0.18533"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LPelvis"><inertial><origin xyz="-0.00781 -0.01114 0.02661"/><mass value="0.06981"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LHip"><inertial><origin xyz="-0.01549 0.00029 -0.00515"/><mass value="0.14053"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LThigh"><inertial><origin xyz="0.00138 0.00221 -0.05373"/><mass value="0.38968"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LTibia"><inertial><origin xyz="0.00453 0.00225 -0.04936"/><mass value="0.30142"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="LAnklePitch"><inertial><origin xyz="0.00045 0.00029 0.00685"/><mass value="0.13416"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="l_ankle"><inertial><origin xyz="0.02542 0.0033 -0.03239"/><mass value="0.17184"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RShoulder"><inertial><origin xyz="-0.00165 0.02663 0.00014"/><mass value="0.09304"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RBicep"><inertial><origin xyz="0.02455 -0.00563 0.0033"/><mass value="0.15777"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RElbow"><inertial><origin xyz="-0.02744 0 -0.00014"/><mass value="0.06483"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RForeArm"><inertial><origin xyz="0.02556 -0.00281 0.00076"/><mass value="0.07761"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="r_wrist"><inertial><origin xyz="0.03434 0.00088 0.00308"/><mass value="0.18533"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RPelvis"><inertial><origin xyz="-0.00781 0.01114 0.02661"/><mass value="0.06981"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RHip"><inertial><origin xyz="-0.01549 -0.00029 -0.00515"/><mass value="0.14053"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RThigh"><inertial><origin xyz="0.00138 -0.00221 -0.05373"/><mass value="0.38968"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RTibia"><inertial><origin xyz="0.00453 -0.00225 -0.04936"/><mass value="0.30142"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="RAnklePitch"><inertial><origin xyz="0.00045 -0.00029 0.00685"/><mass value="0.13416"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="r_ankle"><inertial><origin xyz="0.02542 -0.0033 -0.03239"/><mass value="0.17184"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <link name="l_gripper"/>
  <link name="r_gripper"/>
  <link name="l_sole"/>
  <link name="r_sole"/>
  <joint name="base_link_fixedjoint" type="fixed"><parent link="base_link"/><child link="torso"/><origin xyz="0 0 0"/></joint>
  <joint name="HeadYaw" type="revolute"><parent link="torso"/><child link="Neck"/><origin xyz="0 0 0.1265"/><axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" velocity="8.26797" effort="1.547"/></joint>
  <joint name="HeadPitch" type="revolute"><parent link="Neck"/><child link="Head"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.671952" upper="0.514872" velocity="7.19407" effort="1.532"/></joint>
  <joint name="LHipYawPitch" type="revolute"><parent link="torso"/><child link="LPelvis"/><origin xyz="0 0.05 -0.085"/><axis xyz="0 0.707106 -0.707106"/>
    <limit lower="-1.14529" upper="0.740718" velocity="4.16174" effort="3.348"/></joint>
  <joint name="LHipRoll" type="revolute"><parent link="LPelvis"/><child link="LHip"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.379435" upper="0.79046" velocity="4.16174" effort="3.348"/></joint>
  <joint name="LHipPitch" type="revolute"><parent link="LHip"/><child link="LThigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" velocity="6.40239" effort="3.023"/></joint>
  <joint name="LKneePitch" type="revolute"><parent link="LThigh"/><child link="LTibia"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" velocity="6.40239" effort="3.023"/></joint>
  <joint name="LAnklePitch" type="revolute"><parent link="LTibia"/><child link="LAnklePitch"/><origin xyz="0 0 -0.1029"/><axis xyz="0 1 0"/>
    <limit lower="-1.18944" upper="0.922581" velocity="6.40239" effort="3.023"/></joint>
  <joint name="LAnkleRoll" type="revolute"><parent link="LAnklePitch"/><child link="l_ankle"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.397761" upper="0.768992" velocity="4.16174" effort="3.348"/></joint>
  <joint name="RHipYawPitch" type="revolute"><parent link="torso"/><child link="RPelvis"/><origin xyz="0 -0.05 -0.085"/><axis xyz="0 0.707106 0.707106"/>
    <limit lower="-1.14529" upper="0.740718" velocity="4.16174" effort="3.348"/><mimic joint="LHipYawPitch" multiplier="1" offset="0"/></joint>
  <joint name="RHipRoll" type="revolute"><parent link="RPelvis"/><child link="RHip"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.79046" upper="0.379435" velocity="4.16174" effort="3.348"/></joint>
  <joint name="RHipPitch" type="revolute"><parent link="RHip"/><child link="RThigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" velocity="6.40239" effort="3.0226"/></joint>
  <joint name="RKneePitch" type="revolute"><parent link="RThigh"/><child link="RTibia"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" velocity="6.40239" effort="3.0226"/></joint>
  <joint name="RAnklePitch" type="revolute"><parent link="RTibia"/><child link="RAnklePitch"/><origin xyz="0 0 -0.1029"/><axis xyz="0 1 0"/>
    <limit lower="-1.1863" upper="0.932006" velocity="6.40239" effort="3.0226"/></joint>
  <joint name="RAnkleRoll" type="revolute"><parent link="RAnklePitch"/><child link="r_ankle"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.768992" upper="0.397761" velocity="4.16174" effort="3.348"/></joint>
  <joint name="LShoulderPitch" type="revolute"><parent link="torso"/><child link="LShoulder"/><origin xyz="0 0.098 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="8.26797" effort="1.329"/></joint>
  <joint name="LShoulderRoll" type="revolute"><parent link="LShoulder"/><child link="LBicep"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.314159" upper="1.32645" velocity="7.19407" effort="1.7835"/></joint>
  <joint name="LElbowYaw" type="revolute"><parent link="LBicep"/><child link="LElbow"/><origin xyz="0.105 0.015 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="8.26797" effort="1.547"/></joint>
  <joint name="LElbowRoll" type="revolute"><parent link="LElbow"/><child link="LForeArm"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.54462" upper="-0.0349066" velocity="7.19407" effort="1.532"/></joint>
  <joint name="LWristYaw" type="revolute"><parent link="LForeArm"/><child link="l_wrist"/><origin xyz="0.05595 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="24.6229" effort="0.4075"/></joint>
  <joint name="LHand" type="revolute"><parent link="l_wrist"/><child link="l_gripper"/><origin xyz="0.05775 0 -0.01231"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.0" velocity="8.33" effort="0.292"/></joint>
  <joint name="RShoulderPitch" type="revolute"><parent link="torso"/><child link="RShoulder"/><origin xyz="0 -0.098 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="8.26797" effort="1.329"/></joint>
  <joint name="RShoulderRoll" type="revolute"><parent link="RShoulder"/><child link="RBicep"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.32645" upper="0.314159" velocity="7.19407" effort="1.783"/></joint>
  <joint name="RElbowYaw" type="revolute"><parent link="RBicep"/><child link="RElbow"/><origin xyz="0.105 -0.015 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="8.26797" effort="1.547"/></joint>
  <joint name="RElbowRoll" type="revolute"><parent link="RElbow"/><child link="RForeArm"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0349066" upper="1.54462" velocity="7.19407" effort="1.532"/></joint>
  <joint name="RWristYaw" type="revolute"><parent link="RForeArm"/><child link="r_wrist"/><origin xyz="0.05595 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="24.6229" effort="0.4075"/></joint>
  <joint name="RHand" type="revolute"><parent link="r_wrist"/><child link="r_gripper"/><origin xyz="0.05775 0 -0.01231"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.0" velocity="8.33" effort="0.292"/></joint>
  <joint name="LLeg_effector_fixedjoint" type="fixed"><parent link="l_ankle"/><child link="l_sole"/><origin xyz="0 0 -0.04511"/></joint>
  <joint name="RLeg_effector_fixedjoint" type="fixed"><parent link="r_ankle"/><child link="r_sole"/><origin xyz="0 0 -0.04511"/></joint>
</robot>
