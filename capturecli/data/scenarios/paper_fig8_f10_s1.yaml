# Paper section V-B (Fig 8): a 20 kg box moving at 1 m/s, gravity off; post-contact palm force limit
# 10 N per component and state limit 1 m per axis. An optimisation study: the arms cannot track a
# box at 1 m/s for the whole contact phase, so plan-precontact reports it out of reach.
# Choices the paper leaves implicit (docs/postcontact.md says why): the palms squeeze across the motion,
# on the -y/+y faces, so both palms stop the box by friction; the same friction as V-A (mu 0.75,
# mu' 0.02 m, designed with margin 2: mu 0.375); a 6 s post-contact horizon (phases 10/15/21 s); the
# goal 0.2 m above the start as in V-A; state limits [0, 1] m on each position axis as in Table I.
name: paper_fig8_f10_s1
description: >
  Paper V-B / Fig 8. 20 kg box at 1 m/s, gravity off, force limit 10 N, state limit 1 m.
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
  mass_kg: 20.0
  pose: {position_m: [-15.0, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-15.0, 0.45, 0.3]}
    velocity_m_s: [1.0, 0.0, 0.0]
phases: {precontact_end_s: 10.0, contact_end_s: 15.0, postcontact_end_s: 21.0}
contact:
  left: {face: "-y"}
  right: {face: "+y"}
  standoff_m: 0.05
postcontact:
  goal: {position_m: [0.0, 0.0, 0.2], rpy_rad: [0.0, 0.0, 0.0]}
  wrench_limits: {min: [-10, -10, -10, -10, -10, -10], max: [10, 10, 10, 10, 10, 10]}
  state_limits:
    x_min: [0.0, 0.0, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [1, 1, 1, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: false
  friction_margin: 2.0
  knots: 51
