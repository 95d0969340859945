# Issue 11: how much momentum does the whole pipeline capture today? The Fig 7 capture (10 kg, gravity on) with
# the platform from 0.04 to 1.5 m/s, every case arriving where the 0.1 m/s one does at T (x = -0.25 m at 10 s:
# the start moves back by the momentum in kg m/s, since x0 = -0.25 - v T and v = p / 10 kg), then planned,
# optimised and simulated end to end. The 5 s contact phase rides the box 5 v along x: beyond about 0.15 m/s it
# leaves the arms' reach (capture validate warns), which is where the envelope ends until the contact phase
# becomes a short, moving one (issue 11).
name: speed_envelope
description: Fig 7's 10 kg capture at platform speeds 0.04-1.5 m/s (momentum 0.4-15 kg m/s), end to end.
base: ../scenarios/paper_fig7_10kg_010.yaml
mode: grid
parameters:
  - name: momentum_kg_m_s
    values: [0.4, 0.7, 1.0, 1.2, 1.4, 1.7, 2.0, 3.0, 5.0, 10.0, 15.0]
    targets:
      - {path: "platform.motion.velocity_m_s[0]", scale: 0.1}
      - {path: "platform.motion.pose.position_m[0]", scale: -1.0, offset: -0.25}
      - {path: "object.pose.position_m[0]", scale: -1.0, offset: -0.25}
stages: [optimise-postcontact, plan-precontact, simulate-contact]
metrics: [success, peak_palm_force_n, contact_impulse_left_n_s, contact_impulse_right_n_s,
          max_box_tracking_error_post_mm, touch_speed_left_m_s, touch_speed_right_m_s, peak_force_n]
figure: [success, peak_palm_force_n, contact_impulse_right_n_s, max_box_tracking_error_post_mm]
