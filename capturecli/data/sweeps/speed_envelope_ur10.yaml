# Issue 11: the momentum envelope on two UR10s (ur10_pair), 20 kg in zero gravity from 0.04 to 1.5 m/s
# (0.8 to 30 kg m/s), every case met by a moving arrival with the box where the 1 m/s one is at T (x = -0.55 m at
# 10 s: x0 = -0.55 - 10 v, v = p / 20 kg), squeezed within 0.5 s and braked by friction within 1 m (Fig 8's (20 N,
# 1 m) limits; scenarios/paper_fig8_f20_s1_e2e.yaml), planned, optimised and simulated end to end.
#   capture sweep sweeps/speed_envelope_ur10.yaml -o out/speed_envelope_ur10
name: speed_envelope_ur10
description: 20 kg at 0.04-1.5 m/s (0.8-30 kg m/s) in zero gravity on two UR10s, end to end.
base: ../scenarios/paper_fig8_f20_s1_e2e.yaml
mode: grid
parameters:
  - name: momentum_kg_m_s
    values: [0.8, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 24.0, 30.0]
    targets:
      - {path: "platform.motion.velocity_m_s[0]", scale: 0.05}
      - {path: "platform.motion.pose.position_m[0]", scale: -0.5, offset: -0.55}
      - {path: "object.pose.position_m[0]", scale: -0.5, offset: -0.55}
  # Zero gravity leaves nothing to squeeze for but the braking: without a floor the slower objects' optimum
  # squeezes under the 2 N a touch needs (measured: 0.8-10 kg m/s "left palm not touching the box").
  - name: min_normal_force_n
    values: [10.0]
    path: "postcontact.min_normal_force_n"
stages: [optimise-postcontact, plan-precontact, simulate-contact]
metrics: [success, peak_palm_force_n, contact_impulse_left_n_s, contact_impulse_right_n_s,
          max_box_tracking_error_post_mm, touch_speed_left_m_s, touch_speed_right_m_s, peak_force_n]
figure: [success, peak_palm_force_n, contact_impulse_right_n_s, max_box_tracking_error_post_mm]
