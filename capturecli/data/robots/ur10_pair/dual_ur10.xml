<!-- Written by tools/derive_ur10_pair.py from capturecli/robot/mjcf.py (UR10 data: capturecli/robot/ur10.py); palm sites and plates come from ur10_pair.yaml. Do not edit. -->
<mujoco model="dual_ur10">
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
    <body name="left_base_link" pos="0 -0.40000000000000002 0.5" quat="1 0 0 0">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.0061063308908 0.0061063308908 0.01125"/>
      <geom name="left_base_c0" class="robot_collision" type="cylinder" size="0.09 0.05" pos="0 0 0.05"/>
      <body name="left_shoulder_link" pos="0 0 0.1273" quat="1 0 0 0">
        <inertial pos="0 0 0" mass="7.7779999999999996" diaginertia="0.031474325166666657 0.031474325166666657 0.021875624999999996"/>
        <joint name="left_shoulder_pan" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.20000000000000001" actuatorfrcrange="-330 330"/>
        <geom name="left_shoulder_link_c0" class="robot_collision" type="capsule" fromto="0 0 -0.040000000000000001 0 0 0.040000000000000001" size="0.075"/>
        <body name="left_upper_arm_link" pos="0 0.220941 0" quat="0.70710678118654746 0 0.70710678118654746 0">
          <inertial pos="0 0 0.30599999999999999" mass="12.93" diaginertia="0.42175397249999996 0.42175397249999996 0.036365624999999992"/>
          <joint name="left_shoulder_lift" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.20000000000000001" actuatorfrcrange="-330 330"/>
          <geom name="left_upper_arm_link_c0" class="robot_collision" type="sphere" pos="0 0 0" size="0.075"/>
          <geom name="left_upper_arm_link_c1" class="robot_collision" type="capsule" fromto="0 0 0.089999999999999997 0 0 0.52000000000000002" size="0.06"/>
          <geom name="left_upper_arm_link_c2" class="robot_collision" type="capsule" fromto="0 0 0.61199999999999999 0 -0.050000000000000003 0.61199999999999999" size="0.06"/>
          <body name="left_forearm_link" pos="0 -0.1719 0.61199999999999999" quat="1 0 0 0">
            <inertial pos="0 0 0.28615000000000002" mass="3.8700000000000001" diaginertia="0.111069738525 0.111069738525 0.010884375"/>
            <joint name="left_elbow" axis="0 1 0" range="-3.1415926535897931 3.1415926535897931" armature="0.050000000000000003" actuatorfrcrange="-150 150"/>
            <geom name="left_forearm_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.070000000000000007 0 0 0.5" size="0.05"/>
            <body name="left_wrist_1_link" pos="0 0 0.57230000000000003" quat="0.70710678118654746 0 0.70710678118654746 0">
              <inertial pos="0 0 0" mass="1.96" diaginertia="0.0051082499999999991 0.0051082499999999991 0.0055124999999999992"/>
              <joint name="left_wrist_1" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
              <geom name="left_wrist_1_link_c0" class="robot_collision" type="capsule" fromto="0 0.01 0 0 0.070000000000000007 0" size="0.05"/>
              <body name="left_wrist_2_link" pos="0 0.1149 0" quat="1 0 0 0">
                <inertial pos="0 0 0" mass="1.96" diaginertia="0.0051082499999999991 0.0051082499999999991 0.0055124999999999992"/>
                <joint name="left_wrist_2" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
                <geom name="left_wrist_2_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.050000000000000003 0 0 0.070000000000000007" size="0.05"/>
                <body name="left_wrist_3_link" pos="0 0 0.1157" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.20200000000000001" diaginertia="0.00052646249999999996 0.00052646249999999996 0.00056812499999999995"/>
                  <joint name="left_wrist_3" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
                  <geom name="left_wrist_3_link_c0" class="robot_collision" type="capsule" fromto="0 0.029999999999999999 0 0 0.059999999999999998 0" size="0.045"/>
                  <body name="left_palm_link" pos="0 0.092200000000000004 0" quat="0.70710678118654746 -0.70710678118654746 -0 -0">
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
    <geom name="left_pedestal" class="robot_collision" type="cylinder" size="0.09 0.2475" pos="0 -0.40000000000000002 0.2475"/>
    <body name="right_base_link" pos="0 1.3 0.5" quat="6.123233995736766e-17 0 0 1">
      <inertial pos="0 0 0" mass="4.0" diaginertia="0.0061063308908 0.0061063308908 0.01125"/>
      <geom name="right_base_c0" class="robot_collision" type="cylinder" size="0.09 0.05" pos="0 0 0.05"/>
      <body name="right_shoulder_link" pos="0 0 0.1273" quat="1 0 0 0">
        <inertial pos="0 0 0" mass="7.7779999999999996" diaginertia="0.031474325166666657 0.031474325166666657 0.021875624999999996"/>
        <joint name="right_shoulder_pan" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.20000000000000001" actuatorfrcrange="-330 330"/>
        <geom name="right_shoulder_link_c0" class="robot_collision" type="capsule" fromto="0 0 -0.040000000000000001 0 0 0.040000000000000001" size="0.075"/>
        <body name="right_upper_arm_link" pos="0 0.220941 0" quat="0.70710678118654746 0 0.70710678118654746 0">
          <inertial pos="0 0 0.30599999999999999" mass="12.93" diaginertia="0.42175397249999996 0.42175397249999996 0.036365624999999992"/>
          <joint name="right_shoulder_lift" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.20000000000000001" actuatorfrcrange="-330 330"/>
          <geom name="right_upper_arm_link_c0" class="robot_collision" type="sphere" pos="0 0 0" size="0.075"/>
          <geom name="right_upper_arm_link_c1" class="robot_collision" type="capsule" fromto="0 0 0.089999999999999997 0 0 0.52000000000000002" size="0.06"/>
          <geom name="right_upper_arm_link_c2" class="robot_collision" type="capsule" fromto="0 0 0.61199999999999999 0 -0.050000000000000003 0.61199999999999999" size="0.06"/>
          <body name="right_forearm_link" pos="0 -0.1719 0.61199999999999999" quat="1 0 0 0">
            <inertial pos="0 0 0.28615000000000002" mass="3.8700000000000001" diaginertia="0.111069738525 0.111069738525 0.010884375"/>
            <joint name="right_elbow" axis="0 1 0" range="-3.1415926535897931 3.1415926535897931" armature="0.050000000000000003" actuatorfrcrange="-150 150"/>
            <geom name="right_forearm_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.070000000000000007 0 0 0.5" size="0.05"/>
            <body name="right_wrist_1_link" pos="0 0 0.57230000000000003" quat="0.70710678118654746 0 0.70710678118654746 0">
              <inertial pos="0 0 0" mass="1.96" diaginertia="0.0051082499999999991 0.0051082499999999991 0.0055124999999999992"/>
              <joint name="right_wrist_1" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
              <geom name="right_wrist_1_link_c0" class="robot_collision" type="capsule" fromto="0 0.01 0 0 0.070000000000000007 0" size="0.05"/>
              <body name="right_wrist_2_link" pos="0 0.1149 0" quat="1 0 0 0">
                <inertial pos="0 0 0" mass="1.96" diaginertia="0.0051082499999999991 0.0051082499999999991 0.0055124999999999992"/>
                <joint name="right_wrist_2" axis="0 0 1" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
                <geom name="right_wrist_2_link_c0" class="robot_collision" type="capsule" fromto="0 0 0.050000000000000003 0 0 0.070000000000000007" size="0.05"/>
                <body name="right_wrist_3_link" pos="0 0 0.1157" quat="1 0 0 0">
                  <inertial pos="0 0 0" mass="0.20200000000000001" diaginertia="0.00052646249999999996 0.00052646249999999996 0.00056812499999999995"/>
                  <joint name="right_wrist_3" axis="0 1 0" range="-6.2831853071795862 6.2831853071795862" armature="0.02" actuatorfrcrange="-54 54"/>
                  <geom name="right_wrist_3_link_c0" class="robot_collision" type="capsule" fromto="0 0.029999999999999999 0 0 0.059999999999999998 0" size="0.045"/>
                  <body name="right_palm_link" pos="0 0.092200000000000004 0" quat="0.70710678118654746 -0.70710678118654746 -0 -0">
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
    <geom name="right_pedestal" class="robot_collision" type="cylinder" size="0.09 0.2475" pos="0 1.3 0.2475"/>
    </body>
  </worldbody>
  <contact>
    <exclude body1="left_base_link" body2="left_shoulder_link"/>
    <exclude body1="right_base_link" body2="right_shoulder_link"/>
  </contact>
  <actuator>
    <intvelocity name="left_shoulder_pan_servo" joint="left_shoulder_pan" kp="13200.0" dampratio="1.0" forcerange="-330 330" ctrlrange="-2.1600000000000001 2.1600000000000001" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_shoulder_lift_servo" joint="left_shoulder_lift" kp="13200.0" dampratio="1.0" forcerange="-330 330" ctrlrange="-2.1600000000000001 2.1600000000000001" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_elbow_servo" joint="left_elbow" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-3.1415926535897931 3.1415926535897931"/>
    <intvelocity name="left_wrist_1_servo" joint="left_wrist_1" kp="1540.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_wrist_2_servo" joint="left_wrist_2" kp="1540.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="left_wrist_3_servo" joint="left_wrist_3" kp="770.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_shoulder_pan_servo" joint="right_shoulder_pan" kp="13200.0" dampratio="1.0" forcerange="-330 330" ctrlrange="-2.1600000000000001 2.1600000000000001" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_shoulder_lift_servo" joint="right_shoulder_lift" kp="13200.0" dampratio="1.0" forcerange="-330 330" ctrlrange="-2.1600000000000001 2.1600000000000001" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_elbow_servo" joint="right_elbow" kp="6000.0" dampratio="1.0" forcerange="-150 150" ctrlrange="-3.1499999999999999 3.1499999999999999" actrange="-3.1415926535897931 3.1415926535897931"/>
    <intvelocity name="right_wrist_1_servo" joint="right_wrist_1" kp="1540.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_wrist_2_servo" joint="right_wrist_2" kp="1540.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
    <intvelocity name="right_wrist_3_servo" joint="right_wrist_3" kp="770.0" dampratio="1.0" forcerange="-54 54" ctrlrange="-3.2000000000000002 3.2000000000000002" actrange="-6.2831853071795862 6.2831853071795862"/>
  </actuator>
  <sensor>
    <force name="left_ft_force" site="left_ft"/>
    <torque name="left_ft_torque" site="left_ft"/>
    <force name="right_ft_force" site="right_ft"/>
    <torque name="right_ft_torque" site="right_ft"/>
  </sensor>
</mujoco>
