# The paper's push law (eq. 23) against a law of one's own (trials/proportional_law.py, found
# beside the base trial) on the same 20 random goals: one results table, one row per trial
# (grids multiply: 2 laws x 20 sampled goals); `pushcli report` compares them per law.
base: ../trials/push-icetea.yaml
trials: 20
seed: 0
vary:
  goal: {uniform: {low: [0.60, -0.20, -0.5], high: [0.80, 0.10, 0.5]}}
  controller.law: {grid: [paper, "proportional_law:ProportionalLaw"]}
