# Issue 11: paper Fig 8's (20 N, 1 m) case end to end with the arms in the loop, 20 kg at 1 m/s (20 kg m/s) in zero
# gravity. The dual UR5 cannot do it (the box travels about 1.5 m during the capture; the UR5 pair's common reach
# along a path is about 0.5 m), so this runs on ur10_pair: two UR10s facing each other across the path
# (capturecli/data/robots/ur10_pair.yaml). The object floats free (platform.solid: false), its side faces 0.75 m
# from the base axes: at 1 m/s the shoulder pans need 74 % of their 2.16 rad/s; nearer bases need more than 100 %.
# Timeline, forced by the arms' reach (about +-1 m along the path): at T = 10 s the box is at x = -0.55 m; the
# moving arrival's ride (0.8 s, chosen by the ladder) starts the palms at x = -0.95 m; a 0.5 s contact phase
# (0.28 s approach from a 3 cm standoff, 0.15 s squeeze ramp, 0.05 s load transfer) ends with the box at
# x = -0.05 m; the optimum then brakes it by friction (the paper's -y/+y faces) to rest 0.89 m further on (state
# limit 1 m) and brings it back to 0.2 m above frame P. A longer contact phase takes the braking out of the
# elbows' speed limit at the far end of the path (measured: 0.7 s -> 1.18x at x = 1.03 m).
# Beyond the paper's controller and physics, each measured (docs/contact.md, "The Fig 8 objects at 1 m/s on two
# UR10s"): the squeeze axis's impedance damping 500 N s/m (2000 elsewhere: the squeeze builds 4x faster after the
# touch); the arms' inverse dynamics fed forward (controller.inertia_feedforward: without it the arms lag while
# they brake the box); the palms' and the box's contacts in MuJoCo's direct stiffness form
# (simulation.object_contact: with the default contacts the palms vibrate against the faces and the box creeps
# 4.3 mm; tracking 5.9 mm).
# Measured (capture run, 2026-12-22): success; touch at 16 / 26 mm/s (bound 50), post-contact tracking 2.07 mm
# (bound 2.5), final error 1.2 mm, joint speeds at most 74 % and torques 8 % of their limits; seeds 1-4 likewise.
name: paper_fig8_f20_s1_e2e
description: >
  Paper V-B / Fig 8 (20 N, 1 m) end to end on two UR10s: 20 kg at 1 m/s in zero gravity, met by a moving arrival,
  squeezed within 0.5 s and stopped by friction within 1 m.
seed: 0
robot:
  model: ur10_pair
  master: left
  left:
    q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]
  right:
    q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]
object:
  size_m: [0.25, 0.2, 0.2]
  mass_kg: 20.0
  pose: {position_m: [-10.55, 0.45, 0.6]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.5, 0.4, 0.4]
  motion:
    type: constant_velocity
    pose: {position_m: [-10.55, 0.45, 0.3]}
    velocity_m_s: [1.0, 0.0, 0.0]
  solid: false
phases: {precontact_end_s: 10.0, contact_end_s: 10.5, postcontact_end_s: 16.5}
contact:
  left: {face: "-y"}
  right: {face: "+y"}
  standoff_m: 0.03
precontact:
  arrival: {mode: moving}
controller:
  impedance: {damping: [2000.0, 2000.0, 500.0, 20.0, 20.0, 20.0]}
  inertia_feedforward: true
  approach_duration_s: 0.28
  velocity_match_s: 0.1
  force_ramp_duration_s: 0.15
  load_transfer_s: 0.05
postcontact:
  goal: {position_m: [0.0, 0.0, 0.2], rpy_rad: [0.0, 0.0, 0.0]}
  wrench_limits: {min: [-20, -20, -20, -20, -20, -20], max: [20, 20, 20, 20, 20, 20]}
  state_limits:
    x_min: [0.0, 0.0, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [1, 1, 1, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: false
  friction_margin: 2.0
  knots: 51
simulation:
  object_contact: {stiffness_1_s2: 1.0e+5, damping_1_s: 1200.0}
success:
  max_tracking_error_m: 0.0025  # issue 11's bound
  # The squeeze is not among issue 11's criteria for these cases; it swings by 7-8 N (std) at 130-160 Hz with the
  # physics (docs/contact.md): up to 1.5x its target, measured 14-24 N off at its worst sample, 2.4-3.1 N RMS.
  max_squeeze_error_fraction: 1.5
