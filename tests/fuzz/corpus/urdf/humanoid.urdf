<?xml version="1.0"?>
<!--
  Humanoid upper body for sticky hands, anchored at the pelvis like the SARCOS of
  Hale & Pollick 2000.

  Frames. The base link (pelvis) frame IS the robot frame of the paper: origin at the sacrum,
  x the robot's left, y up, z forward. The simulation's world frame is this frame (gravity
  along -y). Every joint origin below has zero rotation on the moving chain, so at q = 0
  every link frame is parallel to the robot frame: the arms hang straight down with the palms
  facing forward (the anatomical position), the head and eyes look forward (+z).

  Joints: 13 revolute (neck 2, eyes 2 x 2, left arm 7). The torso is rigid on the pelvis
  (a fixed joint: the trunk stays still during the exercise, so it carries no DOF), and so
  is the right arm, held in a relaxed rest pose.

  Signs (right-hand rule about the axis written on each joint):
    neck_pan, *_eye_pan      +y   positive turns the gaze to the robot's left
    neck_tilt, *_eye_tilt    +x   positive pitches the gaze down
    l_shoulder_flex          -x   positive raises the arm forward (flexion)
    l_shoulder_abd           +z   positive raises the arm sideways (abduction)
    l_humeral_rot            -y   positive turns the forearm toward the body (internal rot.)
    l_elbow                  -x   positive bends the elbow (flexion); 0 = straight
    l_wrist_rot              -y   positive pronates (palm turns toward the body, then back)
    l_wrist_flex             -x   positive flexes (palm side), negative extends
    l_wrist_dev              +z   positive radial deviation (thumb side), negative ulnar

  Masses and lengths: an adult of about 75 kg and 1.75 m (segment fractions after Winter's
  anthropometric tables); inertias of simple solids. Small intermediate links between
  co-located joints (shoulder, wrist, eye gimbals) stand for the actuators. The simulator
  raises every moving link's principal inertia to at least 1e-3 kg m^2 (WorldParams), which
  keeps explicit PD torques at 500 Hz stable; the values here are the physical ones.

  Colliders: only the palm (a flat box; its normal is the palm link's +z) touches the
  partner. Links without a <collision> get a tiny, non-colliding sphere in the simulator.
  l_palm_center is a massless frame at the centre of the palm surface, normal +z.
-->
<robot name="sticky_humanoid">

  <material name="body"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="joint"><color rgba="0.35 0.35 0.40 1"/></material>
  <material name="palm"><color rgba="0.22 0.50 0.82 1"/></material>
  <material name="eye"><color rgba="0.95 0.95 0.95 1"/></material>

  <!-- ============================ trunk ============================ -->
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0.02 0.07"/>
      <mass value="10.0"/>
      <inertia ixx="0.0667" iyy="0.108" izz="0.108" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07"/>
      <geometry><box size="0.30 0.20 0.20"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <joint name="torso_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0"/>
  </joint>

  <link name="torso">
    <inertial>
      <origin xyz="0 0.28 0.06"/>
      <mass value="26.0"/>
      <inertia ixx="0.545" iyy="0.309" izz="0.680" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0.30 0.06"/>
      <geometry><box size="0.32 0.44 0.20"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <!-- ============================ neck and head ============================ -->
  <joint name="neck_pan" type="revolute">
    <parent link="torso"/>
    <child link="neck"/>
    <origin xyz="0 0.52 0.04"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="4"/>
  </joint>

  <link name="neck">
    <inertial>
      <origin xyz="0 0.05 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00146" iyy="0.00125" izz="0.00146" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.10"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="neck_tilt" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <origin xyz="0 0.10 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="0.8" effort="20" velocity="4"/>
  </joint>

  <link name="head">
    <inertial>
      <origin xyz="0 0.10 0.02"/>
      <mass value="4.5"/>
      <inertia ixx="0.018" iyy="0.018" izz="0.018" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0.11 0.01"/>
      <geometry><sphere radius="0.09"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <!-- eyes: cameras on a pan-tilt gimbal each, optical axis +z -->
  <joint name="l_eye_pan" type="revolute">
    <parent link="head"/>
    <child link="l_eye_gimbal"/>
    <origin xyz="0.032 0.12 0.085"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.7" effort="1" velocity="10"/>
  </joint>

  <link name="l_eye_gimbal">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="2e-6" iyy="2e-6" izz="2e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="l_eye_tilt" type="revolute">
    <parent link="l_eye_gimbal"/>
    <child link="l_eye"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="1" velocity="10"/>
  </joint>

  <link name="l_eye">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="1.7e-6" iyy="1.7e-6" izz="1.7e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.012"/></geometry>
      <material name="eye"/>
    </visual>
  </link>

  <joint name="r_eye_pan" type="revolute">
    <parent link="head"/>
    <child link="r_eye_gimbal"/>
    <origin xyz="-0.032 0.12 0.085"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.7" effort="1" velocity="10"/>
  </joint>

  <link name="r_eye_gimbal">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="2e-6" iyy="2e-6" izz="2e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="r_eye_tilt" type="revolute">
    <parent link="r_eye_gimbal"/>
    <child link="r_eye"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="1" velocity="10"/>
  </joint>

  <link name="r_eye">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="1.7e-6" iyy="1.7e-6" izz="1.7e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.012"/></geometry>
      <material name="eye"/>
    </visual>
  </link>

  <!-- ============================ left arm (7 DOF) ============================ -->
  <!-- shoulder: three co-located axes at the glenohumeral joint -->
  <joint name="l_shoulder_flex" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder_flex_link"/>
    <origin xyz="0.18 0.45 0.03"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.8" upper="2.8" effort="80" velocity="4"/>
  </joint>

  <link name="l_shoulder_flex_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="5e-5" iyy="5e-5" izz="5e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="l_shoulder_abd" type="revolute">
    <parent link="l_shoulder_flex_link"/>
    <child link="l_shoulder_abd_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.4" upper="2.6" effort="80" velocity="4"/>
  </joint>

  <link name="l_shoulder_abd_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="5e-5" iyy="5e-5" izz="5e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="l_humeral_rot" type="revolute">
    <parent link="l_shoulder_abd_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.2" upper="1.3" effort="40" velocity="4"/>
  </joint>

  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 -0.13 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0160" iyy="0.0020" izz="0.0160" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.30"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 -0.30 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0" upper="2.5" effort="50" velocity="4"/>
  </joint>

  <link name="l_forearm">
    <inertial>
      <origin xyz="0 -0.11 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0071" iyy="0.00074" izz="0.0071" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.13 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.26"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <!-- wrist: pronation about the forearm, then flexion and deviation at the wrist -->
  <joint name="l_wrist_rot" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_wrist_rot_link"/>
    <origin xyz="0 -0.26 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2" upper="2.7" effort="10" velocity="5"/>
  </joint>

  <link name="l_wrist_rot_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="l_wrist_flex" type="revolute">
    <parent link="l_wrist_rot_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.2" upper="1.3" effort="10" velocity="5"/>
  </joint>

  <link name="l_wrist_flex_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="l_wrist_dev" type="revolute">
    <parent link="l_wrist_flex_link"/>
    <child link="l_palm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.35" effort="10" velocity="5"/>
  </joint>

  <!-- the hand that touches the partner: palm normal +z, fingers along -y -->
  <link name="l_palm">
    <inertial>
      <origin xyz="0 -0.06 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.000398" iyy="0.000263" izz="0.000615" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.06 0"/>
      <geometry><box size="0.08 0.10 0.025"/></geometry>
      <material name="palm"/>
    </visual>
    <collision>
      <origin xyz="0 -0.06 0"/>
      <geometry><box size="0.08 0.10 0.025"/></geometry>
    </collision>
  </link>

  <joint name="l_palm_center_joint" type="fixed">
    <parent link="l_palm"/>
    <child link="l_palm_center"/>
    <origin xyz="0 -0.06 0.0125"/>
  </joint>

  <link name="l_palm_center"/>

  <!-- ============================ right arm (fixed rest pose) ============================ -->
  <!-- hanging slightly forward and out, elbow a little bent, palm turned toward the thigh -->
  <joint name="r_shoulder_fixed" type="fixed">
    <parent link="torso"/>
    <child link="r_upper_arm"/>
    <origin xyz="-0.18 0.45 0.03" rpy="-0.1 0 -0.1"/>
  </joint>

  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 -0.13 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.0176" iyy="0.0022" izz="0.0176" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.30"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <joint name="r_elbow_fixed" type="fixed">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 -0.30 0" rpy="-0.4 0 0"/>
  </joint>

  <link name="r_forearm">
    <inertial>
      <origin xyz="0 -0.11 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.0077" iyy="0.0008" izz="0.0077" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.13 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.26"/></geometry>
      <material name="body"/>
    </visual>
  </link>

  <joint name="r_wrist_fixed" type="fixed">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 -0.26 0" rpy="0 1.3 0"/>
  </joint>

  <link name="r_hand">
    <inertial>
      <origin xyz="0 -0.06 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.000398" iyy="0.000263" izz="0.000615" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.06 0"/>
      <geometry><box size="0.08 0.10 0.025"/></geometry>
      <material name="palm"/>
    </visual>
  </link>

</robot>
