# Pre-contact planning through a narrow gap: a wall at y = 0.3 m in front of the left arm (x from -1.3 to
# 0 m, z from 0.52 to 2 m) with a vertical slot 0.234 m wide where the left forearm crosses it at the
# pre-contact posture; the left arm must reach through the slot (bench/precontact_cases.py, tests/precontact).
name: obstacles_narrow_gap
description: >
  The V-A capture with a wall in front of the left arm and a 0.234 m slot to reach the box through.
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
  - name: wall_left
    shape: {kind: box, size_m: [0.706, 0.04, 1.48]}
    motion:
      type: static
      pose: {position_m: [-0.947, 0.3, 1.26]}
  - name: wall_right
    shape: {kind: box, size_m: [0.36, 0.04, 1.48]}
    motion:
      type: static
      pose: {position_m: [-0.18, 0.3, 1.26]}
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
