# Pre-contact planning that is impossible in time: a block slides onto the left palm's target behind the
# passing box (at 8.5-9 s, clear of it), sits there until 0.1 s before T and then leaves; no motion within the
# joint acceleration limits arrives in the 0.1 s left, and plan-precontact says so at once
# (bench/precontact_cases.py, tests/precontact). (Until 2026-12-22 the block sat there from t = 0, inside the
# box's path.)
name: obstacles_late_opening
description: >
  The V-A capture with a block on the left palm's pre-contact target that leaves 0.1 s before T: impossible
  within the acceleration limits.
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
  - name: late_block
    shape: {kind: box, size_m: [0.24, 0.3, 0.3]}
    motion:
      type: waypoints
      waypoints:
        - {t_s: 0.0, position_m: [-0.4, 1.6, 0.66]}
        - {t_s: 8.5, position_m: [-0.4, 1.6, 0.66]}
        - {t_s: 9.0, position_m: [-0.4, 0.45, 0.66]}
        - {t_s: 9.9, position_m: [-0.4, 0.45, 0.66]}
        - {t_s: 9.95, position_m: [-0.4, 1.6, 0.66]}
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
