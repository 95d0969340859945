# Pre-contact planning: a wall stands between the arms and the box until t = 5 s and is gone upwards by
# t = 6 s, so the arms must wait behind it and then reach the box in the 4 s left (bench/precontact_cases.py,
# tests/precontact).
name: obstacles_wall_leaves
description: >
  The V-A capture with a wall between the arms and the box that lifts away at 5-6 s: the arms wait behind
  it, then go to the pre-contact posture in time.
seed: 0
robot:
  master: left
  left:
    base: {position_m: [-0.45, 0.0, 0.5], rpy_rad: [0.0, 0.0, 0.0]}
    q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]
  right:
    base: {position_m: [0.45, 0.0, 0.5], rpy_rad: [0.0, 0.0, 0.0]}
    q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]
object:
  size_m: [0.25, 0.2, 0.2]
  mass_kg: 5.0
  pose: {position_m: [-0.5, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-0.5, 0.45, 0.3]}
    velocity_m_s: [0.04, 0.0, 0.0]
obstacles:
  - name: wall
    shape: {kind: box, size_m: [2.6, 0.04, 1.5]}
    motion:
      type: waypoints
      waypoints:
        - {t_s: 0.0, position_m: [0.0, 0.3, 1.27]}
        - {t_s: 5.0, position_m: [0.0, 0.3, 1.27]}
        - {t_s: 6.0, position_m: [0.0, 0.3, 3.5]}
phases: {precontact_end_s: 10.0, contact_end_s: 15.0, postcontact_end_s: 20.0}
contact:
  left: {face: "-x"}
  right: {face: "+x"}
  standoff_m: 0.05
postcontact:
  goal: {position_m: [0.0, 0.0, 0.2], rpy_rad: [0.0, 0.0, 0.0]}
  wrench_limits: {min: [-80, -80, -80, -80, -80, -80], max: [80, 80, 80, 80, 80, 80]}
  state_limits:
    x_min: [0.0, 0.0, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [0.6, 0.6, 0.6, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: true
  friction_margin: 2.0
  knots: 51
