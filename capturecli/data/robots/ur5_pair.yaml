name: ur5_pair
description: >-
  Two UR5 arms on pedestals 0.9 m apart (the paper's hardware experiment), each with a force/torque sensor
  and a flat round palm on its flange. The model file is the project's own dual-UR5 MJCF
  (tools/derive_ur5_pair.py writes it from capturecli/robot/mjcf.py); every joint is an arm joint.
source: {file: ur5_pair/dual_ur5.xml}
arms:
  left:
    joints: [left_shoulder_pan, left_shoulder_lift, left_elbow, left_wrist_1, left_wrist_2, left_wrist_3]
    base:
      body: left_base_link
      pose: {position_m: [-0.45, 0.0, 0.5], rpy_rad: [0.0, 0.0, 0.0]}
    palm:
      frame: left_palm_link  # the tool flange (tool0)
      # The face: past the 37.5 mm sensor and the 10 mm plate, along the flange normal.
      plate: {radius_m: 0.06, thickness_m: 0.01, face: {position_m: [0.0, 0.0, 0.0475]}}
    limits:  # position and effort from the model (UR5 data); speed from the URDF, acceleration for planning
      speed_rad_s: [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]
      acceleration_rad_s2: [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [6000.0, 6000.0, 4000.0, 800.0, 800.0, 400.0], damping_ratio: 1.0}
  right:
    joints: [right_shoulder_pan, right_shoulder_lift, right_elbow, right_wrist_1, right_wrist_2, right_wrist_3]
    base:
      body: right_base_link
      pose: {position_m: [0.45, 0.0, 0.5], rpy_rad: [0.0, 0.0, 0.0]}
    palm:
      frame: right_palm_link
      plate: {radius_m: 0.06, thickness_m: 0.01, face: {position_m: [0.0, 0.0, 0.0475]}}
    limits:
      speed_rad_s: [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]
      acceleration_rad_s2: [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [6000.0, 6000.0, 4000.0, 800.0, 800.0, 400.0], damping_ratio: 1.0}
