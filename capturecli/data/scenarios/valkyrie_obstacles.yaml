# valkyrie_va_5kg (the paper's Fig 5 case on Valkyrie; see that file for what differs from V-A) with two moving
# obstacles the pre-contact plan must avoid (the paper's Fig 5 shows its arms "without colliding with other
# moving objects"): the arms wait for the drone and pass above or beside the hook.
name: valkyrie_obstacles
description: >
  valkyrie_va_5kg with moving obstacles in the arms' way: a hovering drone where the left palm's straight path
  passes, leaving at 3.5-4.5 s, and a crane hook coming down through the right palm's path (at its height at
  about 5 s); the platform starts at 2 s, so the arms have 6 s to go around them.
seed: 0
robot:
  model: valkyrie
  master: left
  left:
    q_init_rad: [0.0, -0.5, 0.0, -0.8, 0.0, 0.0, 0.0]
  right:
    q_init_rad: [0.0, 0.5, 0.0, 0.8, 0.0, 0.0, 0.0]
object:
  size_m: [0.25, 0.2, 0.2]
  mass_kg: 5.0
  # yaw -pi/2: the box's x axis (its 0.25 m edge) points along the world's -y, across the robot's front
  pose: {position_m: [0.24, 0.0, 1.1], rpy_rad: [0.0, 0.0, -1.5707963267948966]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.2, 0.4, 0.3]
  motion:  # at rest until 2 s, then away from the robot at 0.04 m/s: 2 s more for the arms to go around
    type: waypoints
    waypoints:
      - {t_s: 0.0, position_m: [0.24, 0.0, 0.85]}
      - {t_s: 2.0, position_m: [0.24, 0.0, 0.85]}
      - {t_s: 14.0, position_m: [0.72, 0.0, 0.85]}
obstacles:
  # A drone hovering where the left palm's straight-line path passes at t ~ 1.6 s, then flying off up and out.
  - name: drone
    shape: {kind: sphere, radius_m: 0.08}
    motion:
      type: waypoints
      waypoints:
        - {t_s: 0.0, position_m: [0.38, 0.52, 1.14]}
        - {t_s: 3.5, position_m: [0.38, 0.52, 1.14]}
        - {t_s: 4.5, position_m: [0.6, 0.9, 1.6]}
  # A crane hook coming down at 0.25 m/s through the right palm's path (the palm's height at about t = 3 s).
  - name: hook
    shape: {kind: cylinder, radius_m: 0.04, length_m: 0.3}
    motion:
      type: constant_velocity
      pose: {position_m: [0.37, -0.48, 2.4]}
      velocity_m_s: [0.0, 0.0, -0.25]
phases: {precontact_end_s: 6.0, contact_end_s: 9.0, postcontact_end_s: 14.0}
controller: {approach_duration_s: 1.5}
contact:
  left: {face: "-x"}
  right: {face: "+x"}
  standoff_m: 0.05
postcontact:
  goal: {position_m: [-0.05, 0.0, 0.2], rpy_rad: [0.0, 0.0, -1.5707963267948966]}  # the yaw it rides with
  wrench_limits: {min: [-80, -80, -80, -80, -80, -80], max: [80, 80, 80, 80, 80, 80]}
  state_limits:
    x_min: [-0.6, -0.6, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [0.6, 0.6, 0.6, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: true
  friction_margin: 2.0
  knots: 51
