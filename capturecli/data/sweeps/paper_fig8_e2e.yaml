# Paper Fig 8's seven (force limit, state limit) cases end to end on ur10_pair (issue 11): 20 kg at 1 m/s in zero
# gravity, every stage. Measured (2026-12-22): the three cases the optimisation proves infeasible (10 N and 11 N at
# 1 m, 30 N at 0.4 m) exit 3 at optimise-postcontact; the other four are captured (post-contact tracking 2.05-2.15
# mm, touch 16-26 mm/s; docs/contact.md, "The Fig 8 objects at 1 m/s on two UR10s"). About 30 s.
#   capture sweep sweeps/paper_fig8_e2e.yaml -o out/fig8_e2e
name: paper_fig8_e2e
description: The paper's seven V-B cases with the arms in the loop (two UR10s).
base: ../scenarios/paper_fig8_f20_s1_e2e.yaml
mode: zip
parameters:
  - name: force_limit_n
    values: [10, 11, 15, 20, 30, 30, 30]
    targets:
      - {path: "postcontact.wrench_limits.max[*]"}
      - {path: "postcontact.wrench_limits.min[*]", scale: -1}
  - name: state_limit_m
    values: [1.0, 1.0, 1.0, 1.0, 1.0, 0.6, 0.4]
    path: "postcontact.state_limits.x_max[0:3]"
stages: [optimise-postcontact, plan-precontact, simulate-contact]
metrics: [status, peak_force_n, cost_n2s, success, max_box_tracking_error_post_mm, touch_speed_left_m_s, touch_speed_right_m_s]
