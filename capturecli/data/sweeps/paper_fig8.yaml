# Paper Fig 8 (section V-B): the seven (force limit, state limit) cases of the gravity-free 20 kg box at
# 1 m/s, taken together (mode zip), optimisation only.
name: paper_fig8
description: The paper's seven V-B cases.
base: ../scenarios/paper_fig8_f30_s1.yaml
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
stages: [optimise-postcontact]
metrics: [status, peak_force_n, cost_n2s, solve_time_s, iterations]
