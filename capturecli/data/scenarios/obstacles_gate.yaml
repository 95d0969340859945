# Pre-contact planning: a gate slides across the left arm's way, above the box's path (z 0.73-1.23 m), at
# t = 2.5-3 s, stays closed until 7 s and slides out by 7.5 s: the left arm gets past it before it closes or
# after it opens (bench/precontact_cases.py, tests/precontact). (Until 2026-12-22 the gate hung to z = 0.45 m
# and cut through the box, which the physics then pushed off the platform.)
name: obstacles_gate
description: >
  The V-A capture with a gate across the left palm's approach to the box, closed from 3 s to 7 s.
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
  - name: gate
    shape: {kind: box, size_m: [0.04, 0.5, 0.5]}
    motion:
      type: waypoints
      waypoints:
        - {t_s: 0.0, position_m: [-0.4, 1.4, 0.98]}
        - {t_s: 2.5, position_m: [-0.4, 1.4, 0.98]}
        - {t_s: 3.0, position_m: [-0.4, 0.45, 0.98]}
        - {t_s: 7.0, position_m: [-0.4, 0.45, 0.98]}
        - {t_s: 7.5, position_m: [-0.4, 1.4, 0.98]}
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
