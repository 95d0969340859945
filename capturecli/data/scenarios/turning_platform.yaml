# Pre-contact planning on a turning platform: the V-A capture with the platform (and the box on it)
# turning about z by 0.3 rad over the 20 s while it drives along +x; the palm targets at T turn with the box
# (bench/precontact_cases.py, tests/precontact).
name: turning_platform
description: >
  The V-A capture on a platform that turns 0.3 rad about z over 20 s while driving along +x.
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
  # along +x at 0.04 m/s as in V-A, turning about z by 0.3 rad over the 20 s (the box rides it)
  motion:
    type: waypoints
    waypoints:
      - {t_s: 0.0, position_m: [-0.5, 0.45, 0.3], rpy_rad: [0.0, 0.0, 0.0]}
      - {t_s: 20.0, position_m: [0.3, 0.45, 0.3], rpy_rad: [0.0, 0.0, 0.3]}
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
