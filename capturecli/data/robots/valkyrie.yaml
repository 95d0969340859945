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
      # A 70 mm pad on the palm's inner face (x = 19.3 mm in leftPalm, the palm mesh's extent there), its
      # centre 70 mm down the palm from the wrist, its normal the palm's (+x, where the fingers close). So thick a
      # pad because the forearm's collision box (fitted to its mesh: 65 mm from its axis) stands 46 mm proud of
      # the palm's face, and the forearm lies along the face the palm holds. Measured on valkyrie_va_5kg's box:
      # with a 10 mm plate the forearm cut 17 mm into the face; with 50 mm it came within 1-4 mm along most
      # carried paths (5 mm are kept); with 70 mm the face is 24 mm proud of the forearm.
      plate:
        radius_m: 0.04
        thickness_m: 0.07
        face: {position_m: [0.0893, 0.07, 0.0], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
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
        thickness_m: 0.07
        face: {position_m: [0.0893, -0.07, 0.0], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
    limits:
      acceleration_rad_s2: [4.0, 4.0, 4.0, 4.0, 6.0, 6.0, 6.0]
    servo: {kp: [7600.0, 7600.0, 2600.0, 2600.0, 1040.0, 560.0, 560.0], damping_ratio: 1.0}
lock_unlisted: true
# The boxes fitted to the shoulder and elbow meshes overlap across joints (the shoulder roll link and the torso,
# the shoulder yaw link and the forearm) and sit within 10 mm of the torso's box wherever the shoulder turns
# (the yaw link): parts up to three joints apart (the whole shoulder against the torso) are not kept apart by
# the planner; the elbow, forearm and hand are.
self_collision_skip_joints: 3
