#include "tests/infer/test_robots.h"

namespace stickbot::test {

const char* const kToyUrdf = R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="base"><inertial><origin xyz="0 0 0.05"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="a"><inertial><origin xyz="0.1 0 0" rpy="0 0.3 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="b"/>
  <link name="c"><inertial><origin xyz="0 0.1 0"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="d"><inertial><origin xyz="0 0 0.1"/><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="e"><inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="m"><inertial><origin xyz="0 0 -0.1"/><mass value="0.4"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2" rpy="0.1 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
  <joint name="fix" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0" rpy="0.2 -0.4 0.6"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0 0.1 0.05" rpy="0 0 0.5"/><axis xyz="1 1 0"/><limit lower="-1.5" upper="1.5" effort="10" velocity="4"/></joint>
  <joint name="slide" type="prismatic"><parent link="c"/><child link="d"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 0 1"/><limit lower="-0.1" upper="0.2" effort="10" velocity="0.5"/></joint>
  <joint name="spin" type="continuous"><parent link="d"/><child link="e"/>
    <origin xyz="0 0 0.15" rpy="-0.3 0.2 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="mim" type="revolute"><parent link="base"/><child link="m"/>
    <origin xyz="0 -0.2 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="3"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="tipj" type="fixed"><parent link="m"/><child link="tip"/><origin xyz="0 0 -0.25"/></joint>
</robot>
)";

std::vector<RealRobot> real_robots() {
  return {
      {"g1_29", "robots/unitree_g1/g1_29dof_rev_1_0.urdf",
       {"left_wrist_yaw_link", "right_ankle_roll_link", "head_link", "torso_link", "right_elbow_link"}},
      {"g1_23", "robots/unitree_g1/g1_23dof_rev_1_0.urdf", {"left_wrist_roll_rubber_hand", "left_ankle_roll_link"}},
      {"h1", "robots/unitree_h1/h1.urdf", {"left_elbow_link", "right_ankle_link", "torso_link"}},
      {"nao", "robots/nao/nao_V50.urdf", {"l_wrist", "r_sole", "Head", "r_gripper", "RFinger13_link"}},
      {"pepper", "robots/pepper/pepper_1.0.urdf", {"l_wrist", "r_gripper", "Head", "Tibia"}},
  };
}

}  // namespace stickbot::test
