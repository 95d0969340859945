# Paper section V-A / Fig 5 on the paper's own simulation robot, NASA's Valkyrie (robot file `valkyrie`: 7-joint
# arms; legs, torso, neck and fingers locked). The V-A box (5 kg, 0.25 x 0.2 x 0.2 m) rides a platform at
# 0.04 m/s; the palms take its left and right sides; lift it 0.2 m in 5 s with palm wrenches limited to +-80 per
# component (Table I). What differs from the paper's V-A, and why (measured with the carried-path check):
# - the box moves away from the robot, along the palms' faces: Valkyrie's palms cannot cross its midline with
#   their faces turned inwards (so not across its front), and a box coming towards it brings the elbows into the
#   torso;
# - the phases are 4 / 7 / 12 s (V-A: 10 / 15 / 20) and the approach 1.5 s (default 2.5): the box is within
#   the arms' reach from about 0.38 to 0.56 m in front of the pelvis, so it may travel only 0.16 m before
#   contact ends (0.04 m/s over a 10 s pre-contact phase would start it inside the robot);
# - the goal keeps the yaw the box rides with (a goal of rpy 0 turns it a quarter turn) and is 5 cm back towards
#   the robot, where the wrists keep clear of their limits.
name: valkyrie_va_5kg
description: >
  Paper V-A / Fig 5 on Valkyrie. 5 kg box on a platform moving away from the robot at 0.04 m/s; the left palm
  (master) takes the box's +y side, the right palm its -y side; lift 0.2 m in 5 s.
seed: 0
robot:
  model: valkyrie
  master: left
  left:
    q_init_rad: [0.0, -0.5, 0.0, -0.8, 0.0, 0.0, 0.0]
  right:
    q_init_rad: [0.0, 0.5, 0.0, 0.8, 0.0, 0.0, 0.0]
object:
  size_m: [0.25, 0.2, 0.2]
  mass_kg: 5.0
  # yaw -pi/2: the box's x axis (its 0.25 m edge) points along the world's -y, across the robot's front
  pose: {position_m: [0.24, 0.0, 1.1], rpy_rad: [0.0, 0.0, -1.5707963267948966]}
  friction: {mu: 0.75, mu_torsion_m: 0.02}
platform:
  size_m: [0.2, 0.4, 0.3]
  motion:
    type: constant_velocity
    pose: {position_m: [0.24, 0.0, 0.85]}
    velocity_m_s: [0.04, 0.0, 0.0]
phases: {precontact_end_s: 4.0, contact_end_s: 7.0, postcontact_end_s: 12.0}
controller: {approach_duration_s: 1.5}
contact:
  left: {face: "-x"}
  right: {face: "+x"}
  standoff_m: 0.05
postcontact:
  goal: {position_m: [-0.05, 0.0, 0.2], rpy_rad: [0.0, 0.0, -1.5707963267948966]}  # the yaw it rides with
  wrench_limits: {min: [-80, -80, -80, -80, -80, -80], max: [80, 80, 80, 80, 80, 80]}
  state_limits:
    x_min: [-0.6, -0.6, 0.0, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    x_max: [0.6, 0.6, 0.6, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  gravity: true
  friction_margin: 2.0
  knots: 51
