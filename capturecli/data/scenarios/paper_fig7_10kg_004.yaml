# Paper section V-B (Fig 7): the V-A case with a 10 kg box on a platform moving at 0.04 m/s; capture it and lift it
# 0.2 m above the platform in 5 s, gravity on (limits below).
name: paper_fig7_10kg_004
description: >
  Paper V-B / Fig 7. 10 kg box on a platform at 0.04 m/s along +x; the left arm (master) takes the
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
  mass_kg: 10.0
  pose: {position_m: [-0.5, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-0.5, 0.45, 0.3]}
    velocity_m_s: [0.04, 0.0, 0.0]
phases: {precontact_end_s: 10.0, contact_end_s: 15.0, postcontact_end_s: 20.0}
contact:
  left: {face: "-x"}
  right: {face: "+x"}
  standoff_m: 0.05
postcontact:
  goal: {position_m: [0.0, 0.0, 0.2], rpy_rad: [0.0, 0.0, 0.0]}
  # Table I's +-80 N cannot hold 10 kg: with the design friction mu / margin = 0.375 each palm needs
  # a 131 N normal force. The paper does not give Fig 7's limits; the normal (x) limit is 160 N here.
  wrench_limits: {min: [-160, -80, -80, -80, -80, -80], max: [160, 80, 80, 80, 80, 80]}
  state_limits:
    x_min: [0.0, 0.0, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [0.6, 0.6, 0.6, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: true
  friction_margin: 2.0
  knots: 51
