name: ur10_pair
description: >-
  Two UR10 arms (1.3 m reach) on 0.5 m pedestals facing each other across an object's path, 1.7 m apart
  (bases at y = -0.4 m and y = 1.3 m, the right one turned half a turn): the large-momentum layout, where
  a 0.2 m wide box riding along x at y = 0.45 m has its side faces 0.75 m from the base axes and stays within
  both arms' reach over about 2 m of its path. Each arm has
  a force/torque sensor and a flat round palm on its flange, as the dual UR5. The model file is the
  project's own MJCF (tools/derive_ur10_pair.py writes it from capturecli/robot/mjcf.py and the UR10 data
  of capturecli/robot/ur10.py); every joint is an arm joint.
source: {file: ur10_pair/dual_ur10.xml}
arms:
  left:
    joints: [left_shoulder_pan, left_shoulder_lift, left_elbow, left_wrist_1, left_wrist_2, left_wrist_3]
    base:
      body: left_base_link
      pose: {position_m: [0.0, -0.4, 0.5], rpy_rad: [0.0, 0.0, 0.0]}
    palm:
      frame: left_palm_link  # the tool flange (tool0)
      # The face: past the 37.5 mm sensor and the 10 mm plate, along the flange normal (as the dual UR5's).
      plate: {radius_m: 0.06, thickness_m: 0.01, face: {position_m: [0.0, 0.0, 0.0475]}}
    limits:  # position, speed and effort from the model (UR10 data); acceleration for planning, as the UR5's
      speed_rad_s: [2.16, 2.16, 3.15, 3.2, 3.2, 3.2]
      acceleration_rad_s2: [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [13200.0, 13200.0, 6000.0, 1540.0, 1540.0, 770.0], damping_ratio: 1.0}
  right:
    joints: [right_shoulder_pan, right_shoulder_lift, right_elbow, right_wrist_1, right_wrist_2, right_wrist_3]
    base:
      body: right_base_link
      pose: {position_m: [0.0, 1.3, 0.5], rpy_rad: [0.0, 0.0, 3.141592653589793]}
    palm:
      frame: right_palm_link
      plate: {radius_m: 0.06, thickness_m: 0.01, face: {position_m: [0.0, 0.0, 0.0475]}}
    limits:
      speed_rad_s: [2.16, 2.16, 3.15, 3.2, 3.2, 3.2]
      acceleration_rad_s2: [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [13200.0, 13200.0, 6000.0, 1540.0, 1540.0, 770.0], damping_ratio: 1.0}
