# Issue 11: the largest momentum captured end to end with gravity on the dual UR5: Fig 7's capture with a 12.5 kg
# box at 0.4 m/s (5 kg m/s, 4x Fig 7's), arriving moving. The plan's last ride (precontact.arrival: moving; the
# stage picks a 1.2 s ride with leads of 0.1 and 0.2 m) takes both palms from rest to the box's velocity at their
# standoff poses at T, so the arms meet the box instead of waiting for it (at rest the plan cannot be timed); a
# short contact phase (1.3 s: 0.6 s approach, 0.3 s squeeze ramp, 0.2 s load transfer) keeps
# the whole capture in the arms' reach: the box rides 0.52 m between T and post-contact. The squeeze needs
# 12.5 kg x 9.81 / (2 x 0.375) = 164 N per palm: the normal limit is 200 N. Limits reached (measured): the
# ride at 98 % of the joint acceleration limits; the left shoulder-lift torque 80 % of its effort limit.
name: fast_fig7_12kg_040
description: >
  Fig 7's capture at 5 kg m/s with gravity: a 12.5 kg box on a platform at 0.4 m/s along +x, met by a moving
  arrival, squeezed within a 1.3 s contact phase, lifted 0.2 m and stopped in 5 s.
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
  mass_kg: 12.5
  pose: {position_m: [-4.1, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-4.1, 0.45, 0.3]}
    velocity_m_s: [0.4, 0.0, 0.0]
phases: {precontact_end_s: 10.0, contact_end_s: 11.3, postcontact_end_s: 16.3}
contact:
  left: {face: "-x"}
  right: {face: "+x"}
  standoff_m: 0.05
precontact:
  arrival: {mode: moving}
controller:
  approach_duration_s: 0.6
  velocity_match_s: 0.3
  force_ramp_duration_s: 0.3
  load_transfer_s: 0.2
postcontact:
  goal: {position_m: [0.0, 0.0, 0.2], rpy_rad: [0.0, 0.0, 0.0]}
  wrench_limits: {min: [-200, -80, -80, -80, -80, -80], max: [200, 80, 80, 80, 80, 80]}
  state_limits:
    x_min: [0.0, 0.0, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [0.6, 0.6, 0.6, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: true
  friction_margin: 2.0
  knots: 51
