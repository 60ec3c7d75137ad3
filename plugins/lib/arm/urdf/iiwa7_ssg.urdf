<?xml version="1.0"?>
<!-- KUKA LBR iiwa 7 R800 with the ATI Gamma F/T sensor, the SSG adapter and the
     Soft ScoopGripper frame {H}. Written from the public kinematic data (issue 5,
     thesis appendix A.2); numbers and their sources: docs/arm.md.
     All joint frames are parallel to {base} at q = 0 (arm straight up); the joint
     axes z, y, z, -y, z, y, z follow KUKA's sign convention, so that the thesis's
     q_home and q_final (section 3.3.2) mean the same pose as on the real robot.
     Collision: capsules (a cylinder plus a sphere on each end, valid URDF) and cylinders.
     The gripper's collision shapes are NOT here: they come from one place in C++
     (ssg::arm::GripperShapes, from the hand model), see docs/arm.md. -->
<robot name="iiwa7_ssg">
  <link name="iiwa_link_0">
    <inertial>
      <origin xyz="0 0 0.0700" rpy="0 0 0"/>
      <mass value="3.0000"/>
      <inertia ixx="0.013125" ixy="0" ixz="0" iyy="0.013125" iyz="0" izz="0.015000"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.710423" effort="176"/>
  </joint>
  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <mass value="3.4525"/>
      <inertia ixx="0.014616" ixy="0" ixz="0" iyy="0.014616" iyz="0" izz="0.008459"/>
    </inertial>
    <!-- capsule r 0.07 m from z 0 to 0.19 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.19"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.710423" effort="176"/>
  </joint>
  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0 0 0.1050" rpy="0 0 0"/>
      <mass value="3.4821"/>
      <inertia ixx="0.017062" ixy="0" ixz="0" iyy="0.017062" iyz="0" izz="0.008531"/>
    </inertial>
    <!-- capsule r 0.07 m from z 0 to 0.21 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.1050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.21"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.745329" effort="110"/>
  </joint>
  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <mass value="4.0562"/>
      <inertia ixx="0.017171" ixy="0" ixz="0" iyy="0.017171" iyz="0" izz="0.009938"/>
    </inertial>
    <!-- capsule r 0.07 m from z 0 to 0.19 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.19"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="2.268928" effort="110"/>
  </joint>
  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <mass value="3.4822"/>
      <inertia ixx="0.014154" ixy="0" ixz="0" iyy="0.014154" iyz="0" izz="0.007356"/>
    </inertial>
    <!-- capsule r 0.065 m from z 0 to 0.19 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.0950" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.19"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="2.443461" effort="110"/>
  </joint>
  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0 0 0.1050" rpy="0 0 0"/>
      <mass value="2.1633"/>
      <inertia ixx="0.009897" ixy="0" ixz="0" iyy="0.009897" iyz="0" izz="0.003894"/>
    </inertial>
    <!-- capsule r 0.06 m from z 0 to 0.21 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.1050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.21"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="3.141593" effort="40"/>
  </joint>
  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <mass value="2.3466"/>
      <inertia ixx="0.003395" ixy="0" ixz="0" iyy="0.003395" iyz="0" izz="0.004224"/>
    </inertial>
    <!-- capsule r 0.06 m from z 0 to 0.081 m: cylinder + two end spheres -->
    <collision>
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.081"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.081" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326" upper="3.054326" velocity="3.141593" effort="40"/>
  </joint>
  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.3129"/>
      <inertia ixx="0.000211" ixy="0" ixz="0" iyy="0.000211" iyz="0" izz="0.000317"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.045"/></geometry>
    </collision>
  </link>
  <!-- Mounting flange A7 (DIN ISO 9409-1-A50): 0.045 m past joint 7, so joint 6 to flange is 0.126 m. -->
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="iiwa_link_ee"/>
  <!-- ATI Gamma F/T sensor: 75.4 mm diameter, 33.3 mm thick, 0.255 kg (ATI datasheet). -->
  <joint name="ft_sensor_joint" type="fixed">
    <parent link="iiwa_link_ee"/>
    <child link="ft_sensor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ft_sensor">
    <inertial>
      <origin xyz="0 0 0.0167" rpy="0 0 0"/>
      <mass value="0.2550"/>
      <inertia ixx="0.000114" ixy="0" ixz="0" iyy="0.000114" iyz="0" izz="0.000181"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01665" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0377" length="0.0333"/></geometry>
    </collision>
  </link>
  <!-- SSG adapter plate between the sensor and the gripper's wrist: 15 mm aluminium disc. -->
  <joint name="ssg_adapter_joint" type="fixed">
    <parent link="ft_sensor"/>
    <child link="ssg_adapter"/>
    <origin xyz="0 0 0.0333" rpy="0 0 0"/>
  </joint>
  <link name="ssg_adapter">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.1200"/>
      <inertia ixx="0.000044" ixy="0" ixz="0" iyy="0.000044" iyz="0" izz="0.000084"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.015"/></geometry>
    </collision>
  </link>
  <!-- The gripper's frame {H} (docs/hand.md, docs/arm.md): origin on the palm face at the
       scoop hinge, y along the approach (= flange z), z normal to the scoop towards the
       fingers (= -flange y). The wrist (130 x 105 x 85 mm, Table 3.1) sits between the
       adapter and the palm face, the flange axis through the middle of its back face,
       so {H} is 85 mm past the adapter along the flange axis, 52.5 mm below it and
       32 mm to its -x side ({H}'s origin is off the fingers' mid-plane, docs/hand.md). -->
  <joint name="ssg_hand_joint" type="fixed">
    <parent link="ssg_adapter"/>
    <child link="ssg_hand"/>
    <origin xyz="-0.032 0.0525 0.1" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="ssg_hand">
    <!-- 0.6 kg (estimate: 3D-printed wrist, two motors, soft fingers) as a solid box of the wrist. -->
    <inertial>
      <origin xyz="0.032 -0.0425 0.0525" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.000913" ixy="0" ixz="0" iyy="0.001396" iyz="0" izz="0.001206"/>
    </inertial>
  </link>
</robot>
