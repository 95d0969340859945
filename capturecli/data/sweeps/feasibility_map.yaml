# A larger study (250 optimisation cases): where is the gravity-free 20 kg, 1 m/s capture feasible, as a
# function of the palm force limit and the workspace (state) limit? Fig 8 samples seven points of this map.
name: feasibility_map
description: Force limit x state limit grid for the V-B capture.
base: ../scenarios/paper_fig8_f30_s1.yaml
mode: grid
parameters:
  - name: force_limit_n
    linspace: {start: 8.0, stop: 32.0, num: 25}
    targets:
      - {path: "postcontact.wrench_limits.max[*]"}
      - {path: "postcontact.wrench_limits.min[*]", scale: -1}
  - name: state_limit_m
    linspace: {start: 0.3, stop: 1.2, num: 10}
    path: "postcontact.state_limits.x_max[0:3]"
stages: [optimise-postcontact]
metrics: [status, peak_force_n, cost_n2s, solve_time_s]
