// SPDX-License-Identifier: BSD-3-Clause
// The built-in arm's URDF (see builtin_arm.h). Link i's frame sits on joint i; at q = 0 every
// frame is parallel to the base and the arm stands along +z. Joint heights above the previous
// joint are those of the iiwa 14 (0.1575 + 0.2025 = 0.36, 0.2045 + 0.2155 = 0.42,
// 0.1845 + 0.2155 = 0.40, 0.081 + 0.045 = 0.126). Each link's shapes end short of the next
// link's, so that at q = 0 only neighbours touch.
#include "wsm/robot/builtin_arm.h"

namespace wsm::robot {

namespace {

constexpr std::string_view kUrdf = R"urdf(<?xml version="1.0"?>
<robot name="wsm_arm">
  <link name="wsm_link_0">
    <collision><origin xyz="0 0 0.07"/><geometry><cylinder radius="0.09" length="0.14"/></geometry></collision>
  </link>
  <link name="wsm_link_1">
    <collision><origin xyz="0 0 0.09"/><geometry><cylinder radius="0.07" length="0.18"/></geometry></collision>
  </link>
  <link name="wsm_link_2">
    <collision><geometry><sphere radius="0.075"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.07" length="0.16"/></geometry></collision>
  </link>
  <link name="wsm_link_3">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.07" length="0.17"/></geometry></collision>
  </link>
  <link name="wsm_link_4">
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0 0 0.09"/><geometry><cylinder radius="0.065" length="0.14"/></geometry></collision>
  </link>
  <!-- Short of the wrist, so that the flange clears it with joint 6 at its limits. -->
  <link name="wsm_link_5">
    <collision><origin xyz="0 0 0.065"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <link name="wsm_link_6">
    <collision><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <link name="wsm_link_7">
    <collision><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.05" length="0.045"/></geometry></collision>
  </link>
  <!-- The hand: wrist box, palm spanning the open fingers (0.085 + 2 x 0.01 along y). -->
  <link name="wsm_hand">
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.07 0.07 0.1"/></geometry></collision>
    <collision><origin xyz="0 0 0.12"/><geometry><box size="0.06 0.105 0.04"/></geometry></collision>
  </link>
  <!-- Fingers: the inner face on the joint's plane y = 0, so the opening is the sum of the joints. -->
  <link name="wsm_finger_left">
    <collision><origin xyz="0 0.005 0.025"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision>
  </link>
  <link name="wsm_finger_right">
    <collision><origin xyz="0 -0.005 0.025"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision>
  </link>

  <joint name="wsm_joint_1" type="revolute">
    <parent link="wsm_link_0"/><child link="wsm_link_1"/>
    <origin xyz="0 0 0.1575"/><axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="320" velocity="1.48"/>
  </joint>
  <joint name="wsm_joint_2" type="revolute">
    <parent link="wsm_link_1"/><child link="wsm_link_2"/>
    <origin xyz="0 0 0.2025"/><axis xyz="0 1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="320" velocity="1.48"/>
  </joint>
  <joint name="wsm_joint_3" type="revolute">
    <parent link="wsm_link_2"/><child link="wsm_link_3"/>
    <origin xyz="0 0 0.2045"/><axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="176" velocity="1.75"/>
  </joint>
  <joint name="wsm_joint_4" type="revolute">
    <parent link="wsm_link_3"/><child link="wsm_link_4"/>
    <origin xyz="0 0 0.2155"/><axis xyz="0 1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="176" velocity="1.31"/>
  </joint>
  <joint name="wsm_joint_5" type="revolute">
    <parent link="wsm_link_4"/><child link="wsm_link_5"/>
    <origin xyz="0 0 0.1845"/><axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="110" velocity="2.27"/>
  </joint>
  <joint name="wsm_joint_6" type="revolute">
    <parent link="wsm_link_5"/><child link="wsm_link_6"/>
    <origin xyz="0 0 0.2155"/><axis xyz="0 1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="40" velocity="2.36"/>
  </joint>
  <joint name="wsm_joint_7" type="revolute">
    <parent link="wsm_link_6"/><child link="wsm_link_7"/>
    <origin xyz="0 0 0.081"/><axis xyz="0 0 1"/>
    <limit lower="-3.05432619099" upper="3.05432619099" effort="40" velocity="2.36"/>
  </joint>
  <!-- The flange, 0.045 above joint 7. -->
  <joint name="wsm_hand_joint" type="fixed">
    <parent link="wsm_link_7"/><child link="wsm_hand"/>
    <origin xyz="0 0 0.045"/>
  </joint>
  <joint name="wsm_finger_joint_left" type="prismatic">
    <parent link="wsm_hand"/><child link="wsm_finger_left"/>
    <origin xyz="0 0 0.14"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="70" velocity="0.1"/>
  </joint>
  <joint name="wsm_finger_joint_right" type="prismatic">
    <parent link="wsm_hand"/><child link="wsm_finger_right"/>
    <origin xyz="0 0 0.14"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="70" velocity="0.1"/>
  </joint>
</robot>
)urdf";

}  // namespace

std::string_view builtin_urdf() { return kUrdf; }

}  // namespace wsm::robot
