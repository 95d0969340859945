# Paper section V-A, Fig 6, as the paper ran it: the same capture as paper_va_5kg.yaml in a setting that
# models the paper's MATLAB + ADAMS co-simulation (docs/contact.md, "Fig 6 as the paper ran it"):
# - the joints driven far more stiffly than a UR5 (servo kp x 10: the arms holding the box have a 28.5 Hz
#   first mode instead of 9 Hz), as near to ADAMS's imposed joint motions as this controller still captures
#   the box by its criteria (at kp x 20 the optimised squeeze errs by more than 20 %; rigid imposed motion,
#   simulation.joint_drive: imposed, loses the box);
# - each period's command held over the period (Adams Controls' zero-order hold of the plant inputs);
# - the naive baseline as the paper describes it: the interpolated path alone, no impulse feed-forward;
# - the control period 10 ms (the paper states a period only for its hardware experiment; none for the
#   co-simulation).
name: paper_va_5kg_cosim
description: >
  Paper V-A / Table I / Fig 6 in a model of the paper's co-simulation (stiff held joint drive, naive
  baseline without impulse). 5 kg box on a platform at 0.04 m/s along +x; the left arm (master) takes the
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
  naive_impulse: none
controller:
  period_s: 0.01
  servo_command: hold
  # the load-transfer force loop keeps its design against ten-times-stiffer arms: mass and damping x 10
  # (0.03 s time constant, gain per period K dt / B = 0.3 against 310 kN/m; the defaults would give 3.1,
  # past the stability limit of 2)
  load_transfer_mass_kg: 100.0
  load_transfer_damping_n_s_m: 10000.0
simulation:
  servo_stiffness_scale: 10.0
