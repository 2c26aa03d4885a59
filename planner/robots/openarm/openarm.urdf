<?xml version="1.0"?>
<!--
  OpenArm v1.0, one arm with its parallel gripper (fingers closed, folded into the hand), no geometry.
  Resolved from enactic/openarm_description @ af6f035 (Apache-2.0): urdf/arm/openarm_arm.xacro with
  config/arm/v10/{kinematics,joint_limits,inertials}.yaml and urdf/ee/openarm_hand*.xacro with
  config/hand/openarm_hand/inertials.yaml. The arm is the description's right arm (reflect = +1: its
  meshes unmirrored, joint 7 about +y), mounted upright on its own base: the bimanual body's mounting
  rotation and the joint-2 offset that goes with it are left out, so q = 0 stands the arm straight up.
  The two fingers (2 x 0.036 kg) are folded into the hand inertial at their closed position: mass,
  CoM and inertia combined with the parallel-axis theorem. The upstream file has no joint damping or
  friction; acceleration limits and the collision capsules live in openarm.yaml.
  The <mujoco> block is read only by MuJoCo's URDF importer (urdfdom ignores it): keep every link as
  a body so that link frames (flange, hand, TCP) survive, and run at 1 kHz.
-->
<robot name="openarm">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" strippath="true" balanceinertia="false"/>
    <option timestep="0.001"/>
  </mujoco>

  <link name="openarm_link0">
    <inertial>
      <origin xyz="-0.0009483362816297526 0.0001580207020448382 0.03076860287587199" rpy="0 0 0"/>
      <mass value="1.1432284943239561"/>
      <inertia ixx="0.001128" iyy="0.000962" izz="0.00147" ixy="-4.0e-06" ixz="-3.3e-05" iyz="-7.0e-06"/>
    </inertial>
  </link>

  <joint name="openarm_joint1" type="revolute">
    <parent link="openarm_link0"/>
    <child link="openarm_link1"/>
    <origin xyz="0 0 0.0625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.396263" upper="3.490659" velocity="16.754666" effort="40"/>
  </joint>
  <link name="openarm_link1">
    <inertial>
      <origin xyz="0.0011467657911800769 3.319987657026362e-05 0.05395284380736254" rpy="0 0 0"/>
      <mass value="1.1416684646202298"/>
      <inertia ixx="0.001567" iyy="0.001273" izz="0.001016" ixy="-1.0e-06" ixz="-2.9e-05" iyz="1e-06"/>
    </inertial>
  </link>

  <joint name="openarm_joint2" type="revolute">
    <parent link="openarm_link1"/>
    <child link="openarm_link2"/>
    <origin xyz="-0.0301 0 0.06" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.745329" upper="1.745329" velocity="16.754666" effort="40"/>
  </joint>
  <link name="openarm_link2">
    <inertial>
      <origin xyz="0.00839629182351943 -2.0145102027597523e-08 0.03256649300522363" rpy="0 0 0"/>
      <mass value="0.2775092746011571"/>
      <inertia ixx="0.000359" iyy="0.000376" izz="0.000232" ixy="1e-06" ixz="-0.000109" iyz="1e-06"/>
    </inertial>
  </link>

  <joint name="openarm_joint3" type="revolute">
    <parent link="openarm_link2"/>
    <child link="openarm_link3"/>
    <origin xyz="0.0301 0 0.06625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796" upper="1.570796" velocity="5.445426" effort="27"/>
  </joint>
  <link name="openarm_link3">
    <inertial>
      <origin xyz="-0.002104752099628911 0.0005549085042607548 0.08847470545721961" rpy="0 0 0"/>
      <mass value="1.073863338202347"/>
      <inertia ixx="0.004372" iyy="0.004319" izz="0.000661" ixy="1e-06" ixz="1.1e-05" iyz="-3.6e-05"/>
    </inertial>
  </link>

  <joint name="openarm_joint4" type="revolute">
    <parent link="openarm_link3"/>
    <child link="openarm_link4"/>
    <origin xyz="0 0.0315 0.15375" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.443461" velocity="5.445426" effort="27"/>
  </joint>
  <link name="openarm_link4">
    <inertial>
      <origin xyz="-0.0029006831074562967 -0.03030575826634669 0.06339637422196209" rpy="0 0 0"/>
      <mass value="0.5598534566833373"/>
      <inertia ixx="0.000623" iyy="0.000511" izz="0.000334" ixy="-1.0e-06" ixz="-1.9e-05" iyz="3.8e-05"/>
    </inertial>
  </link>

  <joint name="openarm_joint5" type="revolute">
    <parent link="openarm_link4"/>
    <child link="openarm_link5"/>
    <origin xyz="0 -0.0315 0.0955" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796" upper="1.570796" velocity="20.943946" effort="7"/>
  </joint>
  <link name="openarm_link5">
    <inertial>
      <origin xyz="-0.003049665024221911 0.0008866902457326625 0.043079803024980934" rpy="0 0 0"/>
      <mass value="0.5506588026168502"/>
      <inertia ixx="0.000423" iyy="0.000445" izz="0.000324" ixy="-8.0e-06" ixz="6.0e-06" iyz="-6.0e-06"/>
    </inertial>
  </link>

  <joint name="openarm_joint6" type="revolute">
    <parent link="openarm_link5"/>
    <child link="openarm_link6"/>
    <origin xyz="0.0375 0 0.1205" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785398" upper="0.785398" velocity="20.943946" effort="7"/>
  </joint>
  <link name="openarm_link6">
    <inertial>
      <origin xyz="-0.037136587005447405 0.00033230528343419053 -9.498374522309838e-05" rpy="0 0 0"/>
      <mass value="0.385202773187987"/>
      <inertia ixx="0.000143" iyy="0.000157" izz="0.000159" ixy="1e-06" ixz="1e-06" iyz="1e-06"/>
    </inertial>
  </link>

  <joint name="openarm_joint7" type="revolute">
    <parent link="openarm_link6"/>
    <child link="openarm_link7"/>
    <origin xyz="-0.0375 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="1.570796" velocity="20.943946" effort="7"/>
  </joint>
  <link name="openarm_link7">
    <inertial>
      <origin xyz="6.875510271106056e-05 0.01266175250761268 0.06951945409987448" rpy="0 0 0"/>
      <mass value="0.3859771327380578"/>
      <inertia ixx="0.000639" iyy="0.000497" izz="0.000342" ixy="1e-06" ixz="1e-06" iyz="8.9e-05"/>
    </inertial>
  </link>

  <!-- Flange. -->
  <joint name="openarm_joint8" type="fixed">
    <parent link="openarm_link7"/>
    <child link="openarm_link8"/>
    <origin xyz="1e-06 0.0205 0" rpy="0 0 0"/>
  </joint>
  <link name="openarm_link8"/>

  <joint name="openarm_hand_joint" type="fixed">
    <parent link="openarm_link8"/>
    <child link="openarm_hand"/>
    <origin xyz="0 -0.025 0.1001" rpy="0 0 0"/>
  </joint>
  <link name="openarm_hand">
    <!-- Hand 0.3 kg at (0, 0.002, 0.019), plus both fingers closed (finger joints at 0). -->
    <inertial>
      <origin xyz="0.00124964107 0.00277463493 0.0224797569" rpy="0 0 0"/>
      <mass value="0.372050907"/>
      <inertia ixx="0.000162619" iyy="0.000275927" izz="0.00021303" ixy="1.50043e-06" ixz="-3.73625e-06" iyz="-1.17571e-06"/>
    </inertial>
  </link>

  <joint name="openarm_hand_tcp_joint" type="fixed">
    <parent link="openarm_hand"/>
    <child link="openarm_hand_tcp"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="openarm_hand_tcp"/>
</robot>
