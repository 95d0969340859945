# Issue 11: how much momentum the pipeline captures with gravity when the plan arrives moving (precontact.arrival:
# moving) and the contact phase is short (1.3 s): scenarios/fast_fig7_12kg_040.yaml (12.5 kg, Fig 7's geometry)
# with the platform from 0.04 to 0.6 m/s, every case at x = -0.1 m at T (x0 = -0.1 - 10 v, v = p / 12.5 kg).
# Compare sweeps/speed_envelope.yaml: the paper's rest-to-rest arrival and 5 s contact phase.
name: speed_envelope_moving
description: The 12.5 kg capture arriving moving, platform speeds 0.04-0.6 m/s (momentum 0.5-7.5 kg m/s), end to end.
base: ../scenarios/fast_fig7_12kg_040.yaml
mode: grid
parameters:
  - name: momentum_kg_m_s
    values: [0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.5]
    targets:
      - {path: "platform.motion.velocity_m_s[0]", scale: 0.08}
      - {path: "platform.motion.pose.position_m[0]", scale: -0.8, offset: -0.1}
      - {path: "object.pose.position_m[0]", scale: -0.8, offset: -0.1}
stages: [optimise-postcontact, plan-precontact, simulate-contact]
metrics: [success, peak_palm_force_n, contact_impulse_left_n_s, contact_impulse_right_n_s,
          max_box_tracking_error_post_mm, touch_speed_left_m_s, touch_speed_right_m_s, peak_force_n]
figure: [success, peak_palm_force_n, touch_speed_right_m_s, max_box_tracking_error_post_mm]
