name: valkyrie
description: >-
  NASA's Valkyrie humanoid (the paper's simulation, section V-A, Fig 5): two 7-joint arms on a torso,
  standing on its feet. Torso, legs, neck, head lidar and fingers are locked at 0 (torso upright, legs
  straight, fingers open), so the arms share no moving joint. Each palm carries a flat round contact plate.
  The model is derived from NASA JSC's val_description by tools/derive_valkyrie.py (valkyrie/SOURCE.md).
source: {file: valkyrie/valkyrie.urdf}
base: {position_m: [0.0, 0.0, 1.171429], rpy_rad: [0.0, 0.0, 0.0]}  # the pelvis; the soles on z = 0
arms:
  left:
    joints: [leftShoulderPitch, leftShoulderRoll, leftShoulderYaw, leftElbowPitch, leftForearmYaw,
             leftWristRoll, leftWristPitch]
    palm:
      frame: leftPalm
      # A 10 mm plate on the palm's inner face (x = 19.3 mm in leftPalm, the palm mesh's extent there), its
      # centre 60 mm down the palm from the wrist, its normal the palm's (+x, where the fingers close).
      plate:
        radius_m: 0.04
        thickness_m: 0.01
        face: {position_m: [0.0293, 0.06, 0.0], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
    limits:  # position, speed and effort from the URDF; acceleration chosen for planning (in no URDF)
      acceleration_rad_s2: [4.0, 4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    # kp = effort limit / 0.025 rad (the torque saturates 1.4 degrees off the set-point, as the UR5 shoulder's)
    servo: {kp: [7600.0, 7600.0, 2600.0, 2600.0, 1040.0, 560.0, 560.0], damping_ratio: 1.0}
  right:
    joints: [rightShoulderPitch, rightShoulderRoll, rightShoulderYaw, rightElbowPitch, rightForearmYaw,
             rightWristRoll, rightWristPitch]
    palm:
      frame: rightPalm
      plate:
        radius_m: 0.04
        thickness_m: 0.01
        face: {position_m: [0.0293, -0.06, 0.0], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
    limits:
      acceleration_rad_s2: [4.0, 4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [7600.0, 7600.0, 2600.0, 2600.0, 1040.0, 560.0, 560.0], damping_ratio: 1.0}
lock_unlisted: true
