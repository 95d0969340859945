# Paper Fig 7 (section V-B): (5 kg, 0.04 m/s), (10 kg, 0.04 m/s), (10 kg, 0.1 m/s), gravity on,
# optimisation only. The base allows 160 N along the palm normal (10 kg needs 131 N; see the base file).
name: paper_fig7
description: The paper's three mass/speed cases.
base: ../scenarios/paper_fig7_10kg_004.yaml
mode: zip
parameters:
  - name: mass_kg
    values: [5.0, 10.0, 10.0]
    path: object.mass_kg
  - name: speed_m_s
    values: [0.04, 0.04, 0.1]
    path: "platform.motion.velocity_m_s[0]"
stages: [optimise-postcontact]
metrics: [status, peak_force_n, cost_n2s, squeeze_force_n, solve_time_s]
