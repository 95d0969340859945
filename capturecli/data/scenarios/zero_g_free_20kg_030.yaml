# Issue 11: a free-floating object in zero gravity, captured end to end: 20 kg drifting at 0.3 m/s along +x
# (6 kg m/s) between the two arms, nothing under it (platform.solid: false: the platform is only the drift the
# object has until the robot touches it; robot and object without gravity). Fig 7's geometry and the moving
# arrival of fast_fig7_12kg_040.yaml (the palms meet the leading and trailing faces at the box's velocity), a
# 1.3 s contact phase, then the box is stopped and moved 0.2 m up in 5 s.
# Zero gravity leaves the optimal squeeze near zero (no weight to hold): postcontact.min_normal_force_n keeps
# every palm pressing with at least 20 N. Measured without it (the default 1 N floor): here the optimum squeezes
# 3.7 N and brakes so gently that the box leaves the left arm's reach (simulate-contact's arm check, exit 3);
# the V-A box free-floating in zero gravity (1.2 N squeeze) ends with the left palm off it.
name: zero_g_free_20kg_030
description: >
  A 20 kg object drifting at 0.3 m/s in zero gravity (6 kg m/s, no platform), met by a moving arrival, squeezed
  with at least 20 N per palm, stopped and moved 0.2 m in 5 s.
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
  pose: {position_m: [-3.1, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-3.1, 0.45, 0.3]}
    velocity_m_s: [0.3, 0.0, 0.0]
  solid: false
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
  gravity: false
  min_normal_force_n: 20.0
  friction_margin: 2.0
  knots: 51
