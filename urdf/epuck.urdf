<?xml version="1.0"?>
<!--
  e-puck-sized differential-drive robot (DESIGN section 4). Units SI; frame REP-103 (x forward,
  y left, z up). The base_link origin is the centre of the wheel axle, 0.0205 m above the floor.
  The centre of mass sits 8 mm below it (batteries low in the shell), so the robot hangs stably
  on its wheels like a pendulum and the casters carry no weight at rest. pybullet reports and
  resets a base pose at the centre of mass: x, y and yaw are the robot's, z is 0.0125 m.

  Total mass 0.15 kg (body 0.13, wheels 0.01 each). Collision shapes are chosen to be cheap and
  to drive true: the wheels touch the floor through spheres of the wheel radius (one contact point
  directly under the axle, no cylinder-edge rocking), and two small spheres at the front and back
  of the base act as frictionless casters (lfbullet/sim/robot.py sets the friction), 0.3 mm
  clear of the floor, so the body cannot pitch more than about a degree. The body is a cylinder
  of diameter 0.074 m whose bottom clears the floor by 5 mm.

  ps0..ps7 are massless frames on the body rim at the e-puck IR sensor yaws (ps0 front-right,
  negative yaw; ps7 front-left), 0.033 m above the floor, each with x pointing outwards.
  "camera" is a massless frame at the front of the body looking along x.
-->
<robot name="epuck">
  <material name="shell"><color rgba="0.2 0.6 0.3 1"/></material>
  <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.008"/>
      <mass value="0.13"/>
      <inertia ixx="6.64e-5" ixy="0" ixz="0" iyy="6.64e-5" iyz="0" izz="8.90e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007"/>
      <geometry><cylinder radius="0.037" length="0.045"/></geometry>
      <material name="shell"/>
    </visual>
    <visual>
      <origin xyz="0.03 0 0.0295"/>
      <geometry><box size="0.012 0.012 0.002"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.007"/>
      <geometry><cylinder radius="0.037" length="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.030 0 -0.0162"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.030 0 -0.0162"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1.07e-6" ixy="0" ixz="0" iyy="2.10e-6" iyz="0" izz="1.07e-6"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.005"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.0205"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.026 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.01" velocity="6.28"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1.07e-6" ixy="0" ixz="0" iyy="2.10e-6" iyz="0" izz="1.07e-6"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0205" length="0.005"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.0205"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.026 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.01" velocity="6.28"/>
  </joint>

  <link name="ps0">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps0"/>
    <origin xyz="0.03535 -0.01094 0.0125" rpy="0 0 -0.30020"/>
  </joint>
  <link name="ps1">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps1"/>
    <origin xyz="0.02575 -0.02657 0.0125" rpy="0 0 -0.80111"/>
  </joint>
  <link name="ps2">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps2"/>
    <origin xyz="0.00000 -0.03700 0.0125" rpy="0 0 -1.57080"/>
  </joint>
  <link name="ps3">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps3"/>
    <origin xyz="-0.03252 -0.01765 0.0125" rpy="0 0 -2.64417"/>
  </joint>
  <link name="ps4">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps4_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps4"/>
    <origin xyz="-0.03242 0.01782 0.0125" rpy="0 0 2.63894"/>
  </joint>
  <link name="ps5">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps5_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps5"/>
    <origin xyz="0.00000 0.03700 0.0125" rpy="0 0 1.57080"/>
  </joint>
  <link name="ps6">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps6_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps6"/>
    <origin xyz="0.02580 0.02653 0.0125" rpy="0 0 0.79936"/>
  </joint>
  <link name="ps7">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="ps7_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ps7"/>
    <origin xyz="0.03536 0.01088 0.0125" rpy="0 0 0.29845"/>
  </joint>

  <link name="camera">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera"/>
    <origin xyz="0.037 0 0.0075" rpy="0 0 0"/>
  </joint>
</robot>
