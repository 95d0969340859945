<!-- Written by tools/derive_ur5_pair.py from capturecli/robot/mjcf.py (UR5 data: capturecli/robot/ur5.py), bases of scenario paper_va_5kg; palm sites and plates come from ur5_pair.yaml. Do not edit. -->
<mujoco model="dual_ur5">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="robot_collision">
      <geom contype="1" conaffinity="7" group="3" rgba="0.6 0.65 0.7 1"/>
    </default>
    <default class="robot_palm">
      <geom contype="1" conaffinity="7" group="3" condim="4" rgba="0.2 0.2 0.25 1"/>
    </default>
  </default>
  <worldbody>
    <body name="robot">
    <body name="left_base_link" pos="-0.45000000000000001 0 0.5" quat="1 0 0 0">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.0044 0.0044 0.0072"/>
      <geom name="left_base_c0" class="robot_collision" type="cylinder" size="0.075 0.043" pos="0 0 0.043"/>
      <body name="left_shoulder_link" pos="0 0 0.089159000000000002" quat="1 0 0 0">
        <inertial pos="0 0 0" mass="3.7000000000000002" diaginertia="0.010267499999999999 0.010267499999999999 0.0066600000000000001"/>
        <joint name="left_shoulder_pan" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.10000000000000001" actuatorfrcrange="-150 150"/>
        <geom name="left_shoulder_link_c0" class="robot_collision" type="capsule" fromto="0 0 -0.029999999999999999 0 0 0.029999999999999999" size="0.06"/>
        <body name="left_upper_arm_link" pos="0 0.13585 0" quat="0.70710678118654746 0 0.70710678118654746 0">
          <inertial pos="0 0 0.28000000000000003" mass="8.3930000000000007" diaginertia="0.22689076666666672 0.22689076666666672 0.0151074"/>
          <joint name="left_shoulder_lift" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.10000000000000001" actuatorfrcrange="-150 150"/>
          <geom name="left_upper_arm_link_c0" class="robot_collision" type="sphere" pos="0 0 0" size="0.06"/>
          <geom name="left_upper_arm_link_c1" class="robot_collision" type="capsule" fromto="0 0 0.070000000000000007 0 0 0.35999999999999999" size="0.05"/>
          <geom name="left_upper_arm_link_c2" class="robot_collision" type="capsule" fromto="0 0 0.42499999999999999 0 -0.029999999999999999 0.42499999999999999" size="0.05"/>
          <body name="left_forearm_link" pos="0 -0.1197 0.42499999999999999" quat="1 0 0 0">
            <inertial pos="0 0 0.25" mass="2.2749999999999999" diaginertia="0.049443333333333332 0.049443333333333332 0.0040949999999999997"/>
            <joint name="left_elbow" axis="0 1 0" range="-3.1415926535897931 3.1415926535897931" armature="0.050000000000000003" actuatorfrcrange="-150 150"/>
            <geom name="left_forearm_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.059999999999999998 0 0 0.34999999999999998" size="0.04"/>
            <body name="left_wrist_1_link" pos="0 0 0.39224999999999999" quat="0.70710678118654746 0 0.70710678118654746 0">
              <inertial pos="0 0 0" mass="1.2190000000000001" diaginertia="0.0025598999999999999 0.0025598999999999999 0.0021941999999999999"/>
              <joint name="left_wrist_1" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
              <geom name="left_wrist_1_link_c0" class="robot_collision" type="capsule" fromto="0 0.01 0 0 0.050000000000000003 0" size="0.0425"/>
              <body name="left_wrist_2_link" pos="0 0.092999999999999999 0" quat="1 0 0 0">
                <inertial pos="0 0 0" mass="1.2190000000000001" diaginertia="0.0025598999999999999 0.0025598999999999999 0.0021941999999999999"/>
                <joint name="left_wrist_2" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
                <geom name="left_wrist_2_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.050000000000000003 0 0 0.059999999999999998" size="0.0425"/>
                <body name="left_wrist_3_link" pos="0 0 0.094649999999999998" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.18790000000000001" diaginertia="0.00039459 0.00039459 0.00033822000000000002"/>
                  <joint name="left_wrist_3" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
                  <geom name="left_wrist_3_link_c0" class="robot_collision" type="capsule" fromto="0 0.029999999999999999 0 0 0.059999999999999998 0" size="0.0375"/>
                  <body name="left_palm_link" pos="0 0.082299999999999998 0" quat="0.70710678118654746 -0.70710678118654746 -0 -0">
                    <inertial pos="0 0 0.030730198601206255" mass="0.60536280592892788" diaginertia="0.00050335513041903737 0.00050335513041903737 0.00076059055067207013"/>
                    <site name="left_ft" pos="0 0 0" size="0.01"/>
                    <geom name="left_ft_body" class="robot_collision" type="cylinder" size="0.0375 0.018749999999999999" pos="0 0 0.018749999999999999"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <geom name="left_pedestal" class="robot_collision" type="cylinder" size="0.075 0.2475" pos="-0.45000000000000001 0 0.2475"/>
    <body name="right_base_link" pos="0.45000000000000001 0 0.5" quat="1 0 0 0">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.0044 0.0044 0.0072"/>
      <geom name="right_base_c0" class="robot_collision" type="cylinder" size="0.075 0.043" pos="0 0 0.043"/>
      <body name="right_shoulder_link" pos="0 0 0.089159000000000002" quat="1 0 0 0">
        <inertial pos="0 0 0" mass="3.7000000000000002" diaginertia="0.010267499999999999 0.010267499999999999 0.0066600000000000001"/>
        <joint name="right_shoulder_pan" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.10000000000000001" actuatorfrcrange="-150 150"/>
        <geom name="right_shoulder_link_c0" class="robot_collision" type="capsule" fromto="0 0 -0.029999999999999999 0 0 0.029999999999999999" size="0.06"/>
        <body name="right_upper_arm_link" pos="0 0.13585 0" quat="0.70710678118654746 0 0.70710678118654746 0">
          <inertial pos="0 0 0.28000000000000003" mass="8.3930000000000007" diaginertia="0.22689076666666672 0.22689076666666672 0.0151074"/>
          <joint name="right_shoulder_lift" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.10000000000000001" actuatorfrcrange="-150 150"/>
          <geom name="right_upper_arm_link_c0" class="robot_collision" type="sphere" pos="0 0 0" size="0.06"/>
          <geom name="right_upper_arm_link_c1" class="robot_collision" type="capsule" fromto="0 0 0.070000000000000007 0 0 0.35999999999999999" size="0.05"/>
          <geom name="right_upper_arm_link_c2" class="robot_collision" type="capsule" fromto="0 0 0.42499999999999999 0 -0.029999999999999999 0.42499999999999999" size="0.05"/>
          <body name="right_forearm_link" pos="0 -0.1197 0.42499999999999999" quat="1 0 0 0">
            <inertial pos="0 0 0.25" mass="2.2749999999999999" diaginertia="0.049443333333333332 0.049443333333333332 0.0040949999999999997"/>
            <joint name="right_elbow" axis="0 1 0" range="-3.1415926535897931 3.1415926535897931" armature="0.050000000000000003" actuatorfrcrange="-150 150"/>
            <geom name="right_forearm_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.059999999999999998 0 0 0.34999999999999998" size="0.04"/>
            <body name="right_wrist_1_link" pos="0 0 0.39224999999999999" quat="0.70710678118654746 0 0.70710678118654746 0">
              <inertial pos="0 0 0" mass="1.2190000000000001" diaginertia="0.0025598999999999999 0.0025598999999999999 0.0021941999999999999"/>
              <joint name="right_wrist_1" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
              <geom name="right_wrist_1_link_c0" class="robot_collision" type="capsule" fromto="0 0.01 0 0 0.050000000000000003 0" size="0.0425"/>
              <body name="right_wrist_2_link" pos="0 0.092999999999999999 0" quat="1 0 0 0">
                <inertial pos="0 0 0" mass="1.2190000000000001" diaginertia="0.0025598999999999999 0.0025598999999999999 0.0021941999999999999"/>
                <joint name="right_wrist_2" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
                <geom name="right_wrist_2_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.050000000000000003 0 0 0.059999999999999998" size="0.0425"/>
                <body name="right_wrist_3_link" pos="0 0 0.094649999999999998" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.18790000000000001" diaginertia="0.00039459 0.00039459 0.00033822000000000002"/>
                  <joint name="right_wrist_3" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-28 28"/>
                  <geom name="right_wrist_3_link_c0" class="robot_collision" type="capsule" fromto="0 0.029999999999999999 0 0 0.059999999999999998 0" size="0.0375"/>
                  <body name="right_palm_link" pos="0 0.082299999999999998 0" quat="0.70710678118654746 -0.70710678118654746 -0 -0">
                    <inertial pos="0 0 0.030730198601206255" mass="0.60536280592892788" diaginertia="0.00050335513041903737 0.00050335513041903737 0.00076059055067207013"/>
                    <site name="right_ft" pos="0 0 0" size="0.01"/>
                    <geom name="right_ft_body" class="robot_collision" type="cylinder" size="0.0375 0.018749999999999999" pos="0 0 0.018749999999999999"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <geom name="right_pedestal" class="robot_collision" type="cylinder" size="0.075 0.2475" pos="0.45000000000000001 0 0.2475"/>
    </body>
  </worldbody>
  <contact>
    <exclude body1="left_base_link" body2="left_shoulder_link"/>
    <exclude body1="right_base_link" body2="right_shoulder_link"/>
  </contact>
  <actuator>
    <intvelocity name="left_shoulder_pan_servo" joint="left_shoulder_pan" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_shoulder_lift_servo" joint="left_shoulder_lift" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_elbow_servo" joint="left_elbow" kp="4000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-3.1415926535897931 3.1415926535897931"/>
    <intvelocity name="left_wrist_1_servo" joint="left_wrist_1" kp="800.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_wrist_2_servo" joint="left_wrist_2" kp="800.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_wrist_3_servo" joint="left_wrist_3" kp="400.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_shoulder_pan_servo" joint="right_shoulder_pan" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_shoulder_lift_servo" joint="right_shoulder_lift" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_elbow_servo" joint="right_elbow" kp="4000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-3.1415926535897931 3.1415926535897931"/>
    <intvelocity name="right_wrist_1_servo" joint="right_wrist_1" kp="800.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_wrist_2_servo" joint="right_wrist_2" kp="800.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_wrist_3_servo" joint="right_wrist_3" kp="400.0" dampratio="1.0" forcerange="-28 28" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
  </actuator>
  <sensor>
    <force name="left_ft_force" site="left_ft"/>
    <torque name="left_ft_torque" site="left_ft"/>
    <force name="right_ft_force" site="right_ft"/>
    <torque name="right_ft_torque" site="right_ft"/>
  </sensor>
</mujoco>
