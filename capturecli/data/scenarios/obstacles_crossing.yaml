# The default capture (paper V-A) with moving obstacles whose motion is known, crossing the arms'
# straight-line (joint-space) path during pre-contact: the planner must go around them in time
# (tests/precontact/test_plan.py asserts that the straight line collides with them).
name: obstacles_crossing
description: >
  The V-A capture with two moving obstacles crossing the space the arms sweep on the way to the
  pre-contact posture: an overhead load on a conveyor and a hovering sphere. The left arm (master) takes the
  box's -x face, the right arm its +x face; lift 0.2 m in 5 s.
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
  # A load on an overhead conveyor, moving along -x through the space the left wrist sweeps at t ~ 4-5 s.
  - name: overhead_load
    shape: {kind: box, size_m: [0.2, 0.2, 0.2]}
    motion:
      type: constant_velocity
      pose: {position_m: [0.57, 0.32, 1.2]}
      velocity_m_s: [-0.3, 0.0, 0.0]
  # A hovering sphere (a drone) crossing the right wrist's straight-line path at t ~ 6-7 s, then leaving.
  - name: hover_sphere
    shape: {kind: sphere, radius_m: 0.08}
    motion:
      type: waypoints
      waypoints:
        - {t_s: 0.0, position_m: [0.62, 1.2, 1.0]}
        - {t_s: 4.0, position_m: [0.62, 0.9, 1.0]}
        - {t_s: 8.0, position_m: [0.62, 0.1, 1.0]}
        - {t_s: 10.0, position_m: [1.3, 0.1, 1.0]}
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
